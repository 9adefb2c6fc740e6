"""Trajectory: the Python columns equal the command line's trajectory.csv; dtypes, shapes
and units; the files `write` produces."""

import numpy as np
import pytest

import danaus
from conftest import run_cli

SCENARIO = """
name = "short"
model = "prescribed-thorax"
[duration]
wingbeats = 1
[output]
samples_per_wingbeat = 50
"""


def read_csv(path):
    return np.genfromtxt(path, delimiter=",", names=True, dtype=float)


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    d = tmp_path_factory.mktemp("traj")
    f = d / "short.toml"
    f.write_text(SCENARIO)
    return f, danaus.Scenario.load(f).simulate()


def test_columns_equal_the_cli_csv(run, cli, tmp_path):
    scenario_file, traj = run
    out = tmp_path / "cli"
    r = run_cli(cli, "simulate", str(scenario_file), "-o", str(out), "--no-figures")
    assert r.returncode == 0, r.stderr
    table = read_csv(out / "trajectory.csv")
    assert list(table.dtype.names) == traj.columns
    for name in traj.columns:
        a = np.asarray(traj[name], dtype=float)
        b = table[name]
        # The CSV holds the shortest text that reads back to the same f64, so the two
        # agree exactly; 1e-12 relative is the bound the interface promises.
        assert np.all(np.abs(a - b) <= 1e-12 * np.maximum(1.0, np.abs(b))), name


def test_write_produces_the_cli_files(run, cli, tmp_path):
    scenario_file, traj = run
    out = tmp_path / "py"
    written = traj.write(out)
    names = sorted(p.name for p in map(__import__("pathlib").Path, written))
    assert names == ["manifest.json", "scenario.toml", "trajectory.csv", "trajectory.mcap"]
    cli_out = tmp_path / "cli"
    assert run_cli(cli, "simulate", str(scenario_file), "-o", str(cli_out), "--no-figures").returncode == 0
    assert (out / "trajectory.csv").read_bytes() == (cli_out / "trajectory.csv").read_bytes()
    # A directory under a regular file cannot be created: an error naming it.
    blocker = tmp_path / "file.txt"
    blocker.write_text("x")
    with pytest.raises(danaus.WriteError, match="file.txt"):
        traj.write(blocker / "run")


def test_dtypes_shapes_and_units(run):
    _, traj = run
    n = len(traj)
    assert n == 51  # 1 wingbeat x 50 samples, both ends included
    assert traj["t_s"].dtype == np.float64 and traj["t_s"].shape == (n,)
    assert traj["downstroke_flag"].dtype == np.bool_
    assert traj.t.shape == (n,) and traj.position.shape == (n, 3)
    assert traj.velocity.shape == (n, 3) and traj.acceleration.shape == (n, 3)
    assert traj.attitude.shape == (n, 3, 3) and traj.right_wing_attitude.shape == (n, 3, 3)
    assert traj.to_numpy().shape == (n, len(traj.columns))
    # Samples are 1/(50 f) apart: seconds, with f in Hz.
    np.testing.assert_allclose(np.diff(traj.t), 1.0 / (50 * traj.frequency), rtol=1e-12)
    # Each column is the matching array (x_m is metres of position[:, 0], ...).
    np.testing.assert_array_equal(traj["x_m"], traj.position[:, 0])
    np.testing.assert_array_equal(traj["vz_mps"], traj.velocity[:, 2])
    # Velocity is the time derivative of position (m/s of m over s): the central
    # difference over 2h and over 4h misses it by C h^2 and 4 C h^2, so the ratio of the
    # two residuals is 4 (second order) when the columns are consistent.
    x, v, t = traj.position, traj.velocity, traj.t
    r2 = np.abs((x[3:-1] - x[1:-3]) / (t[3:-1] - t[1:-3])[:, None] - v[2:-2]).max()
    r4 = np.abs((x[4:] - x[:-4]) / (t[4:] - t[:-4])[:, None] - v[2:-2]).max()
    assert 3.5 < r4 / r2 < 4.5, (r2, r4)
    # Attitudes are rotations.
    rtr = np.einsum("nji,njk->nik", traj.attitude, traj.attitude)
    np.testing.assert_allclose(rtr, np.broadcast_to(np.eye(3), rtr.shape), atol=1e-12)
    with pytest.raises(KeyError, match="nope"):
        traj["nope"]
    assert "x_m" in traj and "nope" not in traj
    assert traj.model == "prescribed-thorax" and traj.name == "short"
    assert traj.rhs_evaluations > 0 and traj.steps > 0
    s = traj.summary()
    assert s["forward_speed"] > 0 and s["duration"] == pytest.approx(1.0 / traj.frequency)


def test_to_pandas(run):
    pd = pytest.importorskip("pandas")
    _, traj = run
    df = traj.to_pandas()
    assert isinstance(df, pd.DataFrame)
    assert list(df.columns) == traj.columns and len(df) == len(traj)
    np.testing.assert_array_equal(df["x_m"].to_numpy(), traj["x_m"])


def test_integration_error_names_the_time():
    # Ten steps cannot cover a wingbeat (an adaptive step is some 1/200 of it).
    s = danaus.Scenario.from_toml("[duration]\nwingbeats = 1\n[integrator]\nmax_steps = 10\n")
    with pytest.raises(danaus.IntegrationError) as e:
        s.simulate()
    msg = str(e.value)
    assert "integration failed" in msg and "t =" in msg and "\n" not in msg
    assert isinstance(e.value, danaus.DanausError)


EXTENDED = """
name = "short_extended"
model = "prescribed-thorax"
[duration]
wingbeats = 1.5
[output]
samples_per_wingbeat = 40
[dynamics.aero]
profile = "extended"
"""


def test_extended_flight_equals_the_cli(cli, tmp_path):
    """The extended aerodynamics (bodies, the wingbeat-updated wake) in free flight: the
    Python run and the command line's trajectory.csv are the same flight, and it is not
    the paper's."""
    f = tmp_path / "extended.toml"
    f.write_text(EXTENDED)
    traj = danaus.Scenario.load(f).simulate()
    out = tmp_path / "cli"
    r = run_cli(cli, "simulate", str(f), "-o", str(out), "--no-figures")
    assert r.returncode == 0, r.stderr
    table = read_csv(out / "trajectory.csv")
    for name in ["x_m", "z_m", "vx_mps", "vz_mps"]:
        np.testing.assert_allclose(np.asarray(traj[name], float), table[name], rtol=1e-12,
                                   atol=1e-15, err_msg=name)
    paper = tmp_path / "paper.toml"
    paper.write_text(EXTENDED.replace('profile = "extended"', 'profile = "paper"'))
    p = danaus.Scenario.load(paper).simulate()
    assert abs(np.asarray(p["z_m"], float)[-1] - table["z_m"][-1]) > 1e-4
