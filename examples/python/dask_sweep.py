"""A parameter sweep on Dask: wingbeat frequency x stroke-plane angle.

Starts a local Dask cluster (or connects to ``--scheduler``), maps the sweep's points
over it with ``danaus.sweep(spec, map=...)`` (each point releases the GIL and pickles),
checks the result against the serial run value for value, and writes ``sweep.csv``
(byte for byte the command line's ``danaus sweep``).

    python examples/python/dask_sweep.py [--scheduler tcp://host:8786] [--out sweep.csv]

Needs ``dask[distributed]``.
"""

from __future__ import annotations

import argparse

from dask.distributed import Client, LocalCluster

import danaus

SPEC = """
design = "grid"
outputs = ["forward_speed", "climb_rate", "power_total"]
[base]
model = "position"
wingbeats = 6
average_wingbeats = 2
[[parameters]]
name = "frequency_hz"
min = 8.0
max = 12.0
count = 5
[[parameters]]
name = "stroke_plane_deg"
min = -10.0
max = 10.0
count = 3
"""


def main() -> None:
    parser = argparse.ArgumentParser(description="a danaus sweep on Dask")
    parser.add_argument("--scheduler", help="a running Dask scheduler (default: a local cluster)")
    parser.add_argument("--out", default="sweep.csv")
    args = parser.parse_args()

    spec = danaus.SweepSpec.from_toml(SPEC, "dask_sweep.py")
    if args.scheduler:
        client = Client(args.scheduler)
    else:
        client = Client(LocalCluster(n_workers=2, threads_per_worker=1, dashboard_address=None))
    with client:
        result = danaus.sweep(spec, map=lambda f, ks: client.gather(client.map(f, ks)))
    assert result == danaus.sweep(spec), "the Dask sweep differs from the serial one"
    with open(args.out, "w") as f:
        f.write(result.to_csv())
    df = result.to_pandas() if _has_pandas() else None
    print(df if df is not None else result.to_csv())
    print(f"wrote {args.out}: {len(result)} points")


def _has_pandas() -> bool:
    try:
        import pandas  # noqa: F401
    except ImportError:
        return False
    return True


if __name__ == "__main__":
    main()
