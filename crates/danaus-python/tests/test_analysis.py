"""floquet and abdomen_study equal the command line's; the fixed abdomen does no work."""

import json

import numpy as np
import pytest

import danaus
from conftest import run_cli


def test_floquet_equals_the_cli(cli, tmp_path):
    f = danaus.floquet(convergence_wingbeats=2)
    out = tmp_path / "fq"
    r = run_cli(cli, "floquet", "-o", str(out), "--no-figures", "--convergence-wingbeats", "2")
    assert r.returncode == 0, r.stderr
    cli_json = json.loads((out / "floquet.json").read_text())
    ours = json.loads(f.to_json())
    assert ours["multipliers"] == cli_json["multipliers"]
    assert ours["fixed_point"] == cli_json["fixed_point"]
    mu = f.multipliers
    assert mu.dtype == np.complex128 and mu.shape == (3,)
    np.testing.assert_array_equal(f.moduli, np.abs(mu))
    # The multipliers are the eigenvalues of the monodromy matrix.
    np.testing.assert_allclose(
        np.sort_complex(np.linalg.eigvals(f.monodromy)), np.sort_complex(mu), rtol=1e-9, atol=1e-12
    )
    assert f.verdict in ("stable", "unstable") and f.max_modulus == pytest.approx(np.abs(mu).max())
    assert f.labels and len(f.labels) == 3 and f.fixed_point.shape == (3,)


def test_floquet_bad_options():
    with pytest.raises(ValueError, match="rtol"):
        danaus.floquet(rtol=1e-9)
    with pytest.raises(ValueError, match="model"):
        danaus.floquet(model="rigid")
    with pytest.raises(danaus.InvalidInputError, match="full"):
        danaus.floquet(joint_frequency=100.0)


def test_abdomen_study_equals_the_cli(cli, tmp_path):
    s = danaus.abdomen_study(wingbeats=2, model="63")
    out = tmp_path / "ab"
    r = run_cli(cli, "abdomen-study", "-o", str(out), "--no-figures", "--wingbeats", "2", "--model", "63")
    assert r.returncode == 0, r.stderr
    assert s.to_csv() == (out / "abdomen_study.csv").read_text()
    d = s.to_dict()
    assert d["abdomen"] == ["measured", "fixed", "opposite"]
    # A fixed abdomen does no work: its mean joint power is exactly zero.
    assert d["power_abdomen"][d["abdomen"].index("fixed")] == 0.0
    assert d["forward_speed"].dtype == np.float64 and d["diverged"].dtype == np.bool_
    with pytest.raises(danaus.InvalidInputError, match="wingbeats"):
        danaus.abdomen_study(wingbeats=0)
