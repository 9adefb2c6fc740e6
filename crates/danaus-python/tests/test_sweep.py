"""danaus.sweep: any map gives the same result value for value: the builtin map, a
thread pool, a process pool, Dask on a LocalCluster, and the command line's sweep.csv."""

import concurrent.futures
import pickle

import numpy as np
import pytest

import danaus
from conftest import run_cli

SPEC = """
design = "grid"
outputs = ["forward_speed", "climb_rate", "power_total"]
[base]
model = "position"
wingbeats = 2
average_wingbeats = 1
samples_per_wingbeat = 8
[[parameters]]
name = "frequency_hz"
min = 9.0
max = 11.0
count = 3
[[parameters]]
name = "stroke_plane_deg"
min = 0.0
max = 10.0
count = 2
"""


@pytest.fixture(scope="module")
def spec():
    return danaus.SweepSpec.from_toml(SPEC)


@pytest.fixture(scope="module")
def serial(spec):
    return danaus.sweep(spec)


def test_serial_sweep_shapes(spec, serial):
    assert spec.total_points == 6 and len(serial) == 6
    assert serial.parameters.shape == (6, 2) and serial.outputs.shape == (6, 3)
    np.testing.assert_array_equal(serial.parameters, spec.points())
    assert serial.parameter_names == ["frequency_hz", "stroke_plane_deg"]
    assert serial.output_names == ["forward_speed", "climb_rate", "power_total"]
    d = serial.to_dict()
    assert d["point"].dtype == np.int64 and list(d["point"]) == list(range(6))
    assert np.all(np.isfinite(serial.outputs))


def test_equals_the_cli_and_the_rust_parallel_run(spec, serial, cli, tmp_path):
    f = tmp_path / "sweep.toml"
    f.write_text(SPEC)
    out = tmp_path / "out"
    r = run_cli(cli, "sweep", str(f), "-o", str(out), "--no-figures")
    assert r.returncode == 0, r.stderr
    assert serial.to_csv() == (out / "sweep.csv").read_text()
    assert danaus._danaus.run_sweep_parallel(spec) == serial
    # The path and text forms of the spec give the same sweep.
    assert danaus.sweep(f) == serial


def test_thread_and_process_pools(spec, serial):
    with concurrent.futures.ThreadPoolExecutor(2) as pool:
        assert danaus.sweep(spec, map=pool.map) == serial
    with concurrent.futures.ProcessPoolExecutor(2) as pool:
        assert danaus.sweep(spec, map=pool.map) == serial


def test_dask_local_cluster(spec, serial):
    distributed = pytest.importorskip("dask.distributed")
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=False, dashboard_address=None
    ) as cluster, distributed.Client(cluster) as client:
        result = danaus.sweep(spec, map=lambda f, ks: client.gather(client.map(f, ks)))
    assert result == serial
    np.testing.assert_array_equal(result.outputs, serial.outputs)


def test_pickles(spec):
    point = danaus.SweepPoint(spec, danaus.Scenario.default())
    back = pickle.loads(pickle.dumps(point))
    assert back(3) == point(3)
    assert pickle.loads(pickle.dumps(spec)).to_toml() == spec.to_toml()


def test_bad_specs_and_points(spec, tmp_path):
    with pytest.raises(danaus.AnalysisError, match="<string>"):
        danaus.SweepSpec.from_toml("outputs = []\n[[parameters]]\nname = 1\n")
    bad = SPEC.replace('"frequency_hz"', '"wing_colour"')
    with pytest.raises(danaus.AnalysisError, match="wing_colour"):
        danaus.sweep(danaus.SweepSpec.from_toml(bad))
    with pytest.raises(danaus.ReadError):
        danaus.SweepSpec.load(tmp_path / "missing.toml")
    with pytest.raises(danaus.InvalidInputError, match="6 points"):
        danaus.SweepPoint(spec)(6)
    with pytest.raises(ValueError, match="missing"):
        danaus.SweepResult.from_rows(spec, [])
