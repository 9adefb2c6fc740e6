"""danaus.control.monte_carlo: any map gives the same result value for value (the builtin
map, Dask on a LocalCluster of two workers, Rust's rayon), equal to the command line's
`danaus fly --monte-carlo` monte_carlo.csv; the run function pickles."""

import pickle

import numpy as np
import pytest

import danaus
from conftest import run_cli

RUNS = 4
# Short flights: the Monte Carlo's rows, not the convergence, are under test.
WINGBEATS = 15


@pytest.fixture(scope="module")
def trimmed():
    return danaus.control.trim(model="thorax")


@pytest.fixture(scope="module")
def serial(trimmed):
    return danaus.control.monte_carlo(trimmed, RUNS, wingbeats=WINGBEATS)


def test_serial_rows(serial):
    assert len(serial) == RUNS
    d = serial.to_dict()
    assert list(d["run_count"]) == list(range(RUNS)) and d["run_count"].dtype == np.int64
    # Every run's perturbation lies within the amplitudes (the default --perturb:
    # vx 0.1 m/s, vz 0.05 m/s, q 57.3 deg/s = 1.0001 rad/s, roll 1 deg, pitch 2 deg) and
    # the runs differ.
    assert np.all(np.abs(d["vx_mps"]) <= 0.1) and np.all(np.abs(d["pitch_deg"]) <= 2.0)
    assert np.all(np.abs(d["q_radps"]) <= np.radians(57.3))
    assert np.all(d["vy_mps"] == 0.0) and len(set(d["vx_mps"])) == RUNS
    assert np.all(d["wingbeats_flown_count"] == WINGBEATS)
    s = serial.summary
    assert s["runs"] == RUNS and s["wingbeats"] == WINGBEATS and s["controller"] == "lqr"
    assert s["rows"] == RUNS and s["success_rate"] == serial.success_rate
    pd = pytest.importorskip("pandas")
    assert len(serial.to_pandas()) == RUNS


def test_equals_the_cli_and_rayon(trimmed, serial, cli, tmp_path):
    out = tmp_path / "mc"
    r = run_cli(
        cli, "fly", "--monte-carlo", str(RUNS), "--wingbeats", str(WINGBEATS), "-o", str(out),
        "--no-figures",
    )
    assert r.returncode == 0, r.stderr
    assert serial.to_csv() == (out / "monte_carlo.csv").read_text()
    assert serial.to_json() == (out / "monte_carlo.json").read_text()
    run = danaus.control.MonteCarloRun(trimmed, RUNS, wingbeats=WINGBEATS)
    assert run.run_all() == serial


def test_dask_local_cluster(trimmed, serial):
    distributed = pytest.importorskip("dask.distributed")
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=False, dashboard_address=None
    ) as cluster, distributed.Client(cluster) as client:
        result = danaus.control.monte_carlo(
            trimmed, RUNS, wingbeats=WINGBEATS,
            map=lambda f, rs: client.gather(client.map(f, rs)),
        )
    assert result == serial
    assert result.to_csv() == serial.to_csv()


def test_pickles(trimmed):
    back = pickle.loads(pickle.dumps(trimmed))
    # The trim is deterministic: trimmed again, the same values.
    assert back.to_dict()["parameters"] == trimmed.to_dict()["parameters"]
    assert back.kinematics_toml == trimmed.kinematics_toml
    run = danaus.control.MonteCarloRun(trimmed, RUNS, wingbeats=3, perturb={"vx": 0.05})
    again = pickle.loads(pickle.dumps(run))
    assert again(2) == run(2) and len(again) == RUNS


def test_bad_runs(trimmed):
    with pytest.raises(ValueError, match="runs"):
        danaus.control.MonteCarloRun(trimmed, 0)
    run = danaus.control.MonteCarloRun(trimmed, 2, wingbeats=1)
    with pytest.raises(danaus.InvalidInputError, match="2 runs"):
        run(2)
    with pytest.raises(danaus.InvalidInputError, match="run 1"):
        danaus.control.MonteCarloResult.from_rows(run, [run(0)])
    with pytest.raises(danaus.InvalidInputError, match="two shards"):
        danaus.control.MonteCarloResult.from_rows(run, [run(0), run(0), run(1)])
