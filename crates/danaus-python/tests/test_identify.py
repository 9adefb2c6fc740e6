"""danaus.identify: the same identification as `danaus identify` (identify.json), the
run directory it writes, and one-line errors naming the bad item."""

import json
import pathlib

import pytest

import danaus
from conftest import run_cli

TRIAL = pathlib.Path(__file__).resolve().parents[3] / "data" / "trials" / "monarch_synthetic.csv"


def test_identify_equals_the_cli(cli, tmp_path):
    out = tmp_path / "cli"
    r = run_cli(cli, "identify", str(TRIAL), "--train", "1-2", "-o", str(out))
    assert r.returncode == 0, r.stderr
    cli_id = json.loads((out / "identify.json").read_text())
    py_out = tmp_path / "py"
    py_id = danaus.identify(TRIAL, train="1-2", out=py_out)
    assert py_id["converged"] == cli_id["converged"]
    assert [p["name"] for p in py_id["parameters"]] == [p["name"] for p in cli_id["parameters"]]
    for a, b in zip(py_id["parameters"], cli_id["parameters"]):
        if b["value"] is None:
            assert a["value"] is None
        else:
            assert a["value"] == pytest.approx(b["value"], rel=1e-12, abs=1e-15), a["name"]
    assert (py_out / "identify.json").exists() and (py_out / "identified.toml").exists()
    # The calibrated scenario loads and flies.
    danaus.Scenario.load(py_out / "identified.toml")


def test_identify_bad_names_are_one_line_errors():
    with pytest.raises(danaus.DanausError, match="wingspan") as e:
        danaus.identify(TRIAL, free="lift,wingspan")
    assert "\n" not in str(e.value)


def test_identify_fit_target_and_offsets_equal_the_cli(cli, tmp_path):
    out = tmp_path / "cli"
    args = ["--free", "v0,lift,drag,stroke_plane", "--fit", "both", "--train", "1-2"]
    r = run_cli(cli, "identify", str(TRIAL), *args, "-o", str(out))
    assert r.returncode == 0, r.stderr
    cli_id = json.loads((out / "identify.json").read_text())
    py_id = danaus.identify(TRIAL, free="v0,lift,drag,stroke_plane", fit="both", train="1-2")
    assert py_id["fit"] == cli_id["fit"] == "both"
    for a, b in zip(py_id["parameters"], cli_id["parameters"]):
        if b["value"] is not None:
            assert a["value"] == pytest.approx(b["value"], rel=1e-12, abs=1e-15), a["name"]
    with pytest.raises(danaus.DanausError, match="energy") as e:
        danaus.identify(TRIAL, fit="energy")
    assert "\n" not in str(e.value)


def test_identify_model_thorax_flies_the_free_thorax_and_bad_items_are_named():
    r = danaus.identify(TRIAL, model="thorax", free="lift,drag", train="1-2")
    assert r["model"] == "thorax"
    assert r["thorax"] is not None
    with pytest.raises(danaus.DanausError, match="force") as e:
        danaus.identify(TRIAL, model="thorax", fit="force")
    assert "\n" not in str(e.value)
    with pytest.raises(danaus.DanausError, match="induced_power_factor") as e:
        danaus.identify(TRIAL, free="lift,induced_power_factor")
    assert "\n" not in str(e.value)
