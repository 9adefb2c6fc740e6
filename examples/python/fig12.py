"""The paper's Fig. 12: model (63) against the recorded flight.

The quasi-steady position dynamics (63), driven by the wing, thorax and abdomen
kinematics fitted to the trial, against the measured thorax: position (m), velocity
(m/s) and the resultant force m x_ddot - m g e3 (N), downstrokes shaded. It uses the
recorded trial 196 when ``<workspace>/../shared`` (or ``DANAUS_SHARED_DIR``) holds it,
otherwise the synthetic stand-in ``data/trials/monarch_synthetic.csv``.

    python examples/python/fig12.py [--out fig12.png]

Needs matplotlib (only this example does).
"""

from __future__ import annotations

import argparse
import os
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import danaus  # noqa: E402

WORKSPACE = pathlib.Path(__file__).resolve().parents[2]


def trial_path() -> pathlib.Path:
    shared = pathlib.Path(os.environ.get("DANAUS_SHARED_DIR", WORKSPACE.parent / "shared"))
    recorded = shared / "data" / "vicon" / "monarch_trial_196.csv"
    return recorded if recorded.exists() else WORKSPACE / "data" / "trials" / "monarch_synthetic.csv"


def shade_downstrokes(ax, t, down):
    # Contiguous runs of the downstroke flag, as spans.
    edges = np.flatnonzero(np.diff(down.astype(int))) + 1
    starts = np.r_[0, edges]
    ends = np.r_[edges, len(t) - 1]
    for a, b in zip(starts, ends):
        if down[a]:
            ax.axvspan(t[a], t[b], color="0.9", zorder=0)


def main() -> None:
    parser = argparse.ArgumentParser(description="Fig. 12: model (63) vs the recorded flight")
    parser.add_argument("--out", default="fig12.png")
    args = parser.parse_args()

    trial = trial_path()
    measured = danaus.mocap.process(trial)
    scenario = danaus.Scenario.default()
    scenario.kinematics = f"trial:{trial}"
    # Start from the measured thorax velocity at the first frame, over the measured span.
    v0 = (measured["vx_mps"][0], measured["vy_mps"][0], measured["vz_mps"][0])
    scenario.initial_velocity = v0
    scenario.seconds = float(measured["t_s"][-1])
    sim = scenario.simulate()

    t_m = measured["t_s"]
    x_m = np.stack([measured[f"{c}_m"] for c in "xyz"], axis=1)
    x_m -= x_m[0]
    v_m = np.stack([measured[f"v{c}_mps"] for c in "xyz"], axis=1)
    f_m = np.stack([measured[f"f{c}_N"] for c in "xyz"], axis=1)
    f_s = np.stack([sim[f"f_aero_{c}_N"] + sim[f"f_coupling_{c}_N"] for c in "xyz"], axis=1)

    fig, axes = plt.subplots(3, 2, figsize=(10, 8), sharex=True)
    rows = [
        ("position (m)", sim.position, x_m),
        ("velocity (m/s)", sim.velocity, v_m),
        ("force m a - m g e3 (N)", f_s, f_m),
    ]
    for r, (label, simulated, meas) in enumerate(rows):
        for c, k in enumerate((0, 2)):
            ax = axes[r, c]
            shade_downstrokes(ax, sim.t, sim["downstroke_flag"])
            ax.plot(sim.t, simulated[:, k], color="tab:blue", label="QS model (63)")
            ax.plot(t_m, meas[:, k], color="tab:red", label="experiment")
            ax.set_ylabel(f"{'xyz'[k]} {label}")
    for ax in axes[-1]:
        ax.set_xlabel("t (s)")
    axes[0, 0].legend(loc="best")
    fig.suptitle(f"Fig. 12: model (63) against {trial.name} (NED: z down)")
    fig.tight_layout()
    fig.savefig(args.out, dpi=150)
    print(f"wrote {args.out} ({trial.name}, f = {measured.frequency:.3f} Hz)")


if __name__ == "__main__":
    main()
