"""A Monte Carlo of closed-loop flights on Dask: the (62) Monarch trimmed for the recorded
forward flight, then flown under the LQR from perturbed starts.

Trims once here, starts a local Dask cluster (or connects to ``--scheduler``) and maps the
runs over it with ``danaus.control.monte_carlo(trim, runs, map=...)``: each run releases
the GIL and pickles (a worker that unpickles the trim trims again, deterministically, once
per worker). Run ``r``'s perturbation is drawn from ``r`` alone, so the result equals the
serial run value for value (checked here) and its CSV is byte for byte the command line's
``danaus fly --monte-carlo RUNS --wingbeats WINGBEATS``.

    python examples/python/dask_monte_carlo.py [--runs 8] [--wingbeats 100] \\
        [--scheduler tcp://host:8786] [--out monte_carlo.csv]

Needs ``dask[distributed]``.
"""

from __future__ import annotations

import argparse

from dask.distributed import Client, LocalCluster

import danaus


def main() -> None:
    parser = argparse.ArgumentParser(description="a danaus Monte Carlo on Dask")
    parser.add_argument("--runs", type=int, default=8)
    parser.add_argument("--wingbeats", type=int, default=100)
    parser.add_argument("--scheduler", help="a running Dask scheduler (default: a local cluster)")
    parser.add_argument("--out", default="monte_carlo.csv")
    args = parser.parse_args()

    trim = danaus.control.trim(model="thorax", target="forward")
    print(trim)
    # Perturbation amplitudes: run r starts within +-0.1 m/s forward, +-0.05 m/s down,
    # +-57.3 deg/s pitch rate, +-1 deg roll, +-2 deg pitch of the trimmed start.
    perturb = {"vx": 0.1, "vz": 0.05, "q": 57.3, "roll": 1.0, "pitch": 2.0}
    if args.scheduler:
        client = Client(args.scheduler)
    else:
        client = Client(LocalCluster(n_workers=2, threads_per_worker=1, dashboard_address=None))
    with client:
        result = danaus.control.monte_carlo(
            trim,
            args.runs,
            wingbeats=args.wingbeats,
            perturb=perturb,
            map=lambda f, rs: client.gather(client.map(f, rs)),
        )
    serial = danaus.control.monte_carlo(trim, args.runs, wingbeats=args.wingbeats, perturb=perturb)
    assert result == serial, "the Dask Monte Carlo differs from the serial one"
    with open(args.out, "w") as f:
        f.write(result.to_csv())
    print(result.to_pandas() if _has_pandas() else result.to_csv())
    s = result.summary
    print(
        f"wrote {args.out}: {len(result)} runs, success rate {s['success_rate']:.3f}, "
        f"worst final velocity error {s['worst_final_velocity_error_mps']:.3e} m/s"
    )


def _has_pandas() -> bool:
    try:
        import pandas  # noqa: F401
    except ImportError:
        return False
    return True


if __name__ == "__main__":
    main()
