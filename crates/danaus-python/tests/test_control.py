"""danaus.control: trim and fly equal the command line's `danaus trim` / `danaus fly`
(trim.json, kinematics.toml, trimmed.toml, closed_loop.json, wingbeats.csv,
trajectory.csv), the trim is a periodic orbit at the commanded velocity, the LQR
stabilises the (62) Monarch while the open loop does not, and the options the facade
cannot serve are its typed errors."""

import collections
import json
import threading
import time

import numpy as np
import pytest

import danaus
from conftest import run_cli

# A short flight: the closed loop's slowest multiplier is 0.876 per wingbeat
# (docs/control.md), so the default 0.1 m/s start error falls below the 1e-4 m/s success
# threshold after ln(1e-3) / ln(0.876) = 52 wingbeats; 100 leave a margin for the
# start's 1 rad/s pitch rate, which the velocity error feels later.
WINGBEATS = 100
PERTURB = {"vx": 0.1, "vz": 0.05, "q": 57.3, "roll": 1.0, "pitch": 2.0}
PERTURB_TEXT = "vx=0.1,vz=0.05,q=57.3,roll=1,pitch=2"


@pytest.fixture(scope="module")
def trimmed():
    return danaus.control.trim(model="thorax", target="forward")


@pytest.fixture(scope="module")
def lqr(trimmed):
    return danaus.control.fly(trim=trimmed, wingbeats=WINGBEATS, perturb=PERTURB)


def without_wall_time(text):
    d = json.loads(text)
    d.pop("wall_time_s")
    return d


def test_trim_fields(trimmed):
    t = trimmed
    assert t.model == "prescribed-wings" and t.iterations >= 1
    # Converged: the residual (periodicity and mean velocity) below the spec's tolerance.
    assert t.residual < t.tolerance
    # The mean velocity is one of the residual's conditions, so it is within the
    # tolerance of the recorded flight's [1.30, 0, -0.38] m/s.
    np.testing.assert_allclose(t.mean_velocity, [1.30, 0.0, -0.38], rtol=0, atol=t.tolerance)
    assert t.free == ["stroke_amplitude", "mean_stroke", "pitch_offset"]
    assert set(t.parameters) >= set(t.free)
    # Only the free parameters moved from the scenario's kinematics (p = 0).
    assert all(v == 0.0 for k, v in t.parameters.items() if k not in t.free)
    m = t.open_loop_multipliers
    assert m.shape == (9,) and np.all(np.diff(m) <= 0)
    # Open loop (62) is unstable (docs/control.md): the reason for the LQR.
    assert m[0] > 1.0
    d = t.to_dict()
    assert d["residual"] == t.residual and d["iterations"] == t.iterations
    np.testing.assert_array_equal(d["mean_velocity"], t.mean_velocity)
    assert "frequency" in t.kinematics_toml


def test_trimmed_scenario_flies_the_periodic_orbit(trimmed):
    s = trimmed.scenario
    assert s.kinematics == "inline" and s.model == "prescribed-wings" and s.wingbeats == 1.0
    traj = s.simulate()
    v = traj.velocity
    # One open-loop wingbeat from the trimmed start returns to it (periodicity, the
    # trim's residual < tolerance) up to the integration error at the trim's rtol 1e-9
    # over ~1 m/s: 1e-6 m/s bounds both by two decades.
    np.testing.assert_allclose(v[-1], v[0], rtol=0, atol=1e-6)
    # Its mean velocity, displacement over period, is the trim's.
    x, t = traj.position, traj.t
    np.testing.assert_allclose((x[-1] - x[0]) / (t[-1] - t[0]), trimmed.mean_velocity, atol=1e-6)


def test_trim_write_equals_the_cli(trimmed, cli, tmp_path):
    out = tmp_path / "cli"
    r = run_cli(cli, "trim", "--model", "thorax", "-o", str(out))
    assert r.returncode == 0, r.stderr
    mine = tmp_path / "py"
    written = trimmed.write(mine)
    assert sorted(p.name for p in written) == sorted(
        ["trim.json", "kinematics.toml", "trimmed.toml", "manifest.json"]
    )
    for name in ("kinematics.toml", "trimmed.toml"):
        assert (mine / name).read_bytes() == (out / name).read_bytes(), name
    # trim.json byte for byte but for the wall time.
    assert (mine / "trim.json").read_text() == trimmed.to_json()
    assert without_wall_time(trimmed.to_json()) == without_wall_time(
        (out / "trim.json").read_text()
    )
    manifest = [json.loads((d / "manifest.json").read_text()) for d in (mine, out)]
    for m in manifest:
        m["files"] = [f["name"] for f in m["files"]]
    assert manifest[0] == manifest[1]


def test_trim_options_are_passed_through():
    with pytest.raises(ValueError, match="model"):
        danaus.control.trim(model="nope")
    with pytest.raises(ValueError, match="cost"):
        danaus.control.trim(cost="cheap")
    with pytest.raises(ValueError, match="target"):
        danaus.control.trim(target="up")
    with pytest.raises(ValueError, match="free"):
        danaus.control.trim(free=["wing_colour"])
    with pytest.raises(danaus.AnalysisError, match="twice"):
        danaus.control.trim(free=["mean_stroke", "mean_stroke"])
    # A model or cost the facade cannot trim is its typed error, raised before any work;
    # once it can, the hover velocity below is (the facade checks both up front).
    for kw in ({"model": "full"}, {"cost": "power"}):
        with pytest.raises(danaus.InvalidInputError) as e:
            danaus.control.trim(target="hover", velocity=(1.0, 0.0, 0.0), **kw)
        assert "--model full" in str(e.value) or "--cost power" in str(e.value) or (
            "--velocity" in str(e.value)
        )
        assert isinstance(e.value, danaus.DanausError)
    # The velocity limit of the command line's --velocity holds here too.
    for v in ((10.5, 0.0, 0.0), (0.0, float("nan"), 0.0)):
        with pytest.raises(danaus.InvalidInputError, match="velocity component"):
            danaus.control.trim(velocity=v)


def test_trim_defaults_to_the_scenarios_model_as_the_cli():
    # No model: the scenario's, as `danaus trim` (the embedded Monarch's is (63)).
    # (The Rust suite checks the same default with a (62) scenario, which costs a trim of
    # (62) here.)
    assert danaus.control.trim().model == "prescribed-thorax"


def test_fly_equals_the_cli(trimmed, lqr, cli, tmp_path):
    out = tmp_path / "fly"
    r = run_cli(
        cli, "fly", "--wingbeats", str(WINGBEATS), "--perturb", PERTURB_TEXT, "-o", str(out),
        "--no-figures",
    )
    assert r.returncode == 0, r.stderr
    assert lqr.wingbeats_csv() == (out / "wingbeats.csv").read_text()
    assert without_wall_time(lqr.to_json()) == without_wall_time(
        (out / "closed_loop.json").read_text()
    )
    # trajectory.csv holds the shortest round-trip text of every value: parsed back, it
    # is the arrays exactly.
    table = np.genfromtxt(out / "trajectory.csv", delimiter=",", names=True)
    traj = lqr.trajectory
    assert list(table.dtype.names) == traj.columns
    for name in traj.columns:
        np.testing.assert_array_equal(np.asarray(traj[name], dtype=float), table[name], name)
    # The default perturbation is the command line's.
    default = danaus.control.fly(trim=trimmed, wingbeats=2, samples_per_wingbeat=0)
    assert default.wingbeats_csv().splitlines()[1:] == lqr.wingbeats_csv().splitlines()[1:3]


def test_lqr_succeeds_open_loop_does_not(trimmed, lqr):
    assert lqr.success and lqr.diverged is None and lqr.wingbeats_flown == WINGBEATS
    assert lqr.report["max_closed_loop_modulus"] < 1.0
    e = lqr["velocity_error_mps"]
    assert e.shape == (WINGBEATS,) and e[-1] < 1e-4 < e[0]
    # The error decays at the slowest closed-loop multiplier's rate: over the 30
    # wingbeats 20-50 (past the fast modes, above the trim's accuracy) the ratio is
    # |mu|^30 within a factor 3 (the pair's phase modulates it).
    mu = lqr.closed_loop_multipliers[0]
    ratio = e[50] / e[20]
    assert mu**30 / 3 < ratio < mu**30 * 3, (ratio, mu**30)
    none = danaus.control.fly(
        trim=trimmed, controller="none", wingbeats=WINGBEATS, perturb=PERTURB,
        samples_per_wingbeat=0,
    )
    assert not none.success
    assert none.report["max_closed_loop_modulus"] > 1.0
    v = none["velocity_error_mps"]
    assert v[-1] > 10 * v[0] or none.diverged is not None
    # Open loop every wingbeat flies the trimmed parameters.
    params = np.stack([none[c] for c in none.columns[19:]], axis=1)
    np.testing.assert_array_equal(params, np.broadcast_to(none.trim_params, params.shape))


def test_flight_log_tables(lqr):
    pd = pytest.importorskip("pandas")
    df = lqr.to_pandas()
    assert list(df.columns) == lqr.columns and len(df) == len(lqr) == WINGBEATS
    assert lqr["wingbeat_count"].dtype == np.int64 and lqr["saturated_flag"].dtype == bool
    assert "vx_mps" in lqr and "nope" not in lqr
    with pytest.raises(KeyError, match="nope"):
        lqr["nope"]
    df = lqr.trajectory.to_pandas()
    assert isinstance(df, pd.DataFrame) and len(df) > WINGBEATS


def test_fly_trims_the_scenario_first(trimmed):
    s = danaus.Scenario.default()
    s.initial_time = 0.1
    # As danaus trim: the start time is ignored (a trimmed wingbeat starts at phase 0),
    # with a warning, so the trim and the flight are those of the default scenario.
    with pytest.warns(UserWarning, match="ignored"):
        f = danaus.control.fly(s, wingbeats=3, samples_per_wingbeat=0)
    g = danaus.control.fly(trim=trimmed, wingbeats=3, samples_per_wingbeat=0)
    assert f.wingbeats_csv() == g.wingbeats_csv()
    assert len(f.trajectory) == 0
    assert trimmed.warnings == []


def test_fly_releases_the_gil(trimmed):
    # While a flight runs in another thread, this thread keeps running Python. Were the
    # GIL held for the call, no bytecode of this thread could run inside the call's
    # window (20 ms margins cover the interpreter's 5 ms switch interval at both ends),
    # so the count of loop iterations stamped inside it would be exactly zero.
    window = []
    done = threading.Event()

    def fly():
        t0 = time.perf_counter()
        danaus.control.fly(trim=trimmed, wingbeats=50, samples_per_wingbeat=0)
        window.extend([t0, time.perf_counter()])
        done.set()

    worker = threading.Thread(target=fly)
    bins = collections.Counter()
    worker.start()
    while not done.is_set():
        bins[int(time.perf_counter() * 100)] += 1  # 10 ms bins
    worker.join()
    t0, t1 = window
    inside = sum(n for b, n in bins.items() if t0 + 0.02 <= b / 100 and (b + 1) / 100 <= t1 - 0.02)
    assert t1 - t0 > 0.1 and inside > 0, (t1 - t0, inside)


def test_fly_bad_options(trimmed):
    with pytest.raises(danaus.InvalidInputError, match="vw"):
        danaus.control.fly(trim=trimmed, wingbeats=1, perturb={"vw": 1.0})
    with pytest.raises(danaus.InvalidInputError, match="roll"):
        danaus.control.fly(trim=trimmed, wingbeats=1, perturb="roll=400")
    with pytest.raises(danaus.InvalidInputError, match="axis"):
        danaus.control.fly(trim=trimmed, wingbeats=1, gust="step:w:1@0")
    with pytest.raises(ValueError, match="controller"):
        danaus.control.fly(trim=trimmed, controller="pid")
    with pytest.raises(ValueError, match="wingbeats"):
        danaus.control.fly(trim=trimmed, wingbeats=0)
    with pytest.raises(ValueError, match="not both"):
        danaus.control.fly(danaus.Scenario.default(), trim=trimmed)
    with pytest.raises(TypeError, match="perturb"):
        danaus.control.fly(trim=trimmed, perturb=3)
    position = danaus.control.trim(model="position")
    with pytest.raises(danaus.InvalidInputError, match=r"\(62\)"):
        danaus.control.fly(trim=position, wingbeats=1)
