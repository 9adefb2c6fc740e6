"""danaus.mocap.process: the Python results equal the command line's `danaus mocap`
(frames.csv, kinematics.toml) for the synthetic trial, its C3D copy and the recorded
flight (skipped visibly when absent)."""

import numpy as np
import pytest

import danaus
from conftest import SYNTHETIC_TRIAL, recorded_trial, run_cli


def cli_mocap(cli, trial, out, *extra):
    r = run_cli(cli, "mocap", str(trial), "-o", str(out), "--no-figures", *extra)
    assert r.returncode == 0, r.stderr
    return out


def check_against_cli(result, out):
    # The same text, byte for byte ...
    assert result.frames_csv() == (out / "frames.csv").read_text()
    assert result.kinematics_toml() == (out / "kinematics.toml").read_text()
    # ... and the arrays are the unrounded values of it: frames.csv prints 9 significant
    # digits (%.9e: relative 5e-10) and degrees with 9 decimals (absolute 5e-10), the
    # time with 6 decimals (absolute 5e-7 s).
    table = np.genfromtxt(out / "frames.csv", delimiter=",", names=True, dtype=float)
    assert list(table.dtype.names) == result.columns
    for name in result.columns:
        a = np.asarray(result[name], dtype=float)
        b = table[name]
        if name == "t_s":
            tol = 5.1e-7
        elif name.endswith("_deg"):
            tol = 5.1e-10
        else:
            tol = 5.1e-10 * np.abs(b) + 1e-300
        both_nan = np.isnan(a) & np.isnan(b)
        assert np.all(both_nan | (np.abs(a - b) <= tol)), name


@pytest.fixture(scope="module")
def synthetic():
    return danaus.mocap.process(SYNTHETIC_TRIAL)


def test_synthetic_trial_equals_the_cli(synthetic, cli, tmp_path):
    check_against_cli(synthetic, cli_mocap(cli, SYNTHETIC_TRIAL, tmp_path / "out"))


def test_arrays_dtypes_and_the_fit(synthetic):
    r = synthetic
    n = len(r)
    assert n == 99 and r.rate == 200.0
    assert r["frame_count"].dtype == np.int64 and r["t_s"].dtype == np.float64
    assert r["x_m"].shape == (n,)
    # Frames are 1/rate apart (s).
    np.testing.assert_allclose(np.diff(r["t_s"]), 1.0 / r.rate, atol=1e-12)
    # The synthetic trial is the authors' kinematics: its fitted frequency is the one the
    # default scenario flies with (the fit of ~5 noisy wingbeats; 1 % is generous).
    f_paper = danaus.Scenario.default().simulate().frequency
    assert abs(r.frequency - f_paper) < 0.01 * f_paper
    sp = r.stroke_plane
    assert set(sp) >= {"beta", "beta_deg", "yaw_offset", "normal", "eigenvalues"}
    assert sp["normal"].shape == (3,) and abs(np.linalg.norm(sp["normal"]) - 1) < 1e-12
    assert sp["beta_deg"] == pytest.approx(np.degrees(sp["beta"]), rel=1e-15)
    fit = r.fit
    assert set(fit) == {"phi", "theta", "psi", "thorax_pitch", "abdomen_pitch"}
    assert fit["phi"]["an_deg"].shape == (5,) and fit["psi"]["an_deg"].shape == (1,)
    assert fit["phi"]["r_squared"] > 0.99
    # The fitted kinematics load as a scenario's kinematics file.
    assert "frequency" in r.kinematics_toml()


def test_to_pandas(synthetic):
    pd = pytest.importorskip("pandas")
    df = synthetic.to_pandas()
    assert isinstance(df, pd.DataFrame) and list(df.columns) == synthetic.columns


def test_c3d_copy_gives_the_same_result(synthetic, cli, tmp_path):
    c3d = danaus.mocap.convert(SYNTHETIC_TRIAL, tmp_path / "t.c3d", "c3d")
    r = danaus.mocap.process(c3d)
    check_against_cli(r, cli_mocap(cli, c3d, tmp_path / "out"))
    # C3D stores float32 millimetres: positions agree to float32 rounding (relative 6e-8)
    # of lab coordinates up to ~1 m, 1e-7 m, far below the 0.2 mm marker noise.
    np.testing.assert_allclose(r["x_m"], synthetic["x_m"], rtol=0, atol=1e-7)


def test_frames_and_options(cli, tmp_path):
    r = danaus.mocap.process(SYNTHETIC_TRIAL, frames="60..=120", thorax_frame="authors")
    assert r["frame_count"][0] == 60 and r["frame_count"][-1] == 120
    out = cli_mocap(
        cli, SYNTHETIC_TRIAL, tmp_path / "out", "--frames", "60..=120", "--thorax-frame", "authors"
    )
    check_against_cli(r, out)
    r2 = danaus.mocap.process(SYNTHETIC_TRIAL, frames=(60, 120), thorax_frame="authors")
    assert r2.frames_csv() == r.frames_csv()


def test_bad_inputs(tmp_path):
    with pytest.raises(danaus.ReadError, match="missing.csv"):
        danaus.mocap.process(tmp_path / "missing.csv")
    junk = tmp_path / "junk.csv"
    junk.write_text("this is not a trial\n1,2,3\n")
    with pytest.raises(danaus.MocapError, match="junk.csv"):
        danaus.mocap.process(junk)
    with pytest.raises(danaus.InvalidInputError, match="not inside the trial"):
        danaus.mocap.process(SYNTHETIC_TRIAL, frames="1..5")
    with pytest.raises(danaus.InvalidInputError, match="frame range"):
        danaus.mocap.process(SYNTHETIC_TRIAL, frames="5")
    with pytest.raises(danaus.InvalidInputError, match="thorax_frame"):
        danaus.mocap.process(SYNTHETIC_TRIAL, thorax_frame="sideways")
    with pytest.raises(danaus.InvalidInputError, match="format"):
        danaus.mocap.convert(SYNTHETIC_TRIAL, tmp_path / "x", "xlsx")
    assert issubclass(danaus.MocapError, danaus.DanausError)


def test_recorded_trial_equals_the_cli(cli, tmp_path):
    trial = recorded_trial()
    r = danaus.mocap.process(trial)
    check_against_cli(r, cli_mocap(cli, trial, tmp_path / "out"))
