"""How much a Python call costs over the same Rust call.

For the main job (simulating the default scenario, the paper's Fig. 12 run: 5 wingbeats
of model (63), 501 samples), for one vectorised aerodynamic evaluation of 1e5 wing
states and for 50 closed-loop wingbeats of (62) about its trim (``danaus.control.fly``),
it times the Python call (arguments in, numpy arrays out) and the pure-Rust work timed
inside Rust (``danaus._danaus.simulate_seconds``, ``wing_load_seconds``,
``fly_seconds``), each the best of ``--repeats`` runs, and prints the ratio. ``--check``
fails when a ratio is above 1.10 (the interface's promise). Build in release for
meaningful numbers::

    maturin develop --release && python bench/bench.py --check
"""

from __future__ import annotations

import argparse
import sys
import time

import numpy as np

import danaus
from danaus import _danaus


def best_of(f, repeats: int) -> float:
    best = float("inf")
    for _ in range(repeats):
        start = time.perf_counter()
        f()
        best = min(best, time.perf_counter() - start)
    return best


def states(n: int, seed: int = 0):
    rng = np.random.default_rng(seed)
    angles = rng.uniform(-1.0, 1.0, size=(n, 3))
    # Rotations exp(a1 e1^) exp(a2 e2^) exp(a3 e3^), built with numpy.
    c, s = np.cos(angles), np.sin(angles)
    one, zero = np.ones(n), np.zeros(n)
    rx = np.stack([[one, zero, zero], [zero, c[:, 0], -s[:, 0]], [zero, s[:, 0], c[:, 0]]]).transpose(2, 0, 1)
    ry = np.stack([[c[:, 1], zero, s[:, 1]], [zero, one, zero], [-s[:, 1], zero, c[:, 1]]]).transpose(2, 0, 1)
    rz = np.stack([[c[:, 2], -s[:, 2], zero], [s[:, 2], c[:, 2], zero], [zero, zero, one]]).transpose(2, 0, 1)
    q = rx @ ry @ rz
    omega = rng.normal(scale=20.0, size=(n, 3))
    return np.ascontiguousarray(q), omega


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=7)
    parser.add_argument("--states", type=int, default=100_000)
    parser.add_argument("--wingbeats", type=int, default=50, help="wingbeats of the fly bench")
    parser.add_argument("--check", action="store_true", help="fail above a ratio of 1.10")
    args = parser.parse_args()

    scenario = danaus.Scenario.default()
    scenario.simulate()  # warm up
    rust = _danaus.simulate_seconds(scenario, args.repeats)
    python = best_of(scenario.simulate, args.repeats)
    rows = [("simulate (default scenario)", python, rust)]

    aero = danaus.aero.QuasiSteady()
    q, omega = states(args.states)
    rust = _danaus.wing_load_seconds(aero, "right", q, omega, args.repeats)
    python = best_of(lambda: aero.wing_load("right", q, omega), args.repeats)
    rows.append((f"wing_load ({args.states} states)", python, rust))

    trim = danaus.control.trim()  # (62) forward flight, once (untimed)
    wb = args.wingbeats
    rust = _danaus.fly_seconds(trim, wb, args.repeats)
    python = best_of(lambda: danaus.control.fly(trim=trim, wingbeats=wb), args.repeats)
    rows.append((f"control.fly ({wb} wingbeats, LQR)", python, rust))

    ok = True
    print(f"{'call':34} {'python (ms)':>12} {'rust (ms)':>10} {'ratio':>7}")
    for name, p, r in rows:
        ratio = p / r
        ok &= ratio <= 1.10
        print(f"{name:34} {1e3 * p:12.3f} {1e3 * r:10.3f} {ratio:7.3f}")
    return 0 if ok or not args.check else 1


if __name__ == "__main__":
    sys.exit(main())
