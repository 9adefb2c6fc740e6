"""danaus.loads equals the command line's `danaus loads` (loads.json), its
non-dimensional units are the SI values over the scales, a four-winged insect's totals
are the sums over its wings; species files load with every wing pair, and the species
hover scenarios load and run."""

import json

import numpy as np
import pytest

import danaus
from conftest import WORKSPACE, run_cli

SCENARIOS = WORKSPACE / "data" / "scenarios"
SPECIES = WORKSPACE / "data" / "species"
# numpy >= 2 names it trapezoid, older numpy trapz.
trapezoid = getattr(np, "trapezoid", None) or np.trapz
HOVER = ["fruit_fly_hover", "bumblebee_hover", "hawkmoth_hover", "dragonfly_like_hover"]


def assert_close(a, b, path="loads.json"):
    """Equal to 1e-12 relative (numbers), recursively (dicts, lists, arrays)."""
    if isinstance(b, dict):
        assert set(a) == set(b), path
        for k in b:
            assert_close(a[k], b[k], f"{path}.{k}")
    elif isinstance(b, list) and not all(isinstance(x, (int, float)) for x in b):
        assert len(a) == len(b), path
        for i, (x, y) in enumerate(zip(a, b)):
            assert_close(x, y, f"{path}[{i}]")
    elif isinstance(b, str) or isinstance(b, bool):
        assert a == b, path
    else:
        np.testing.assert_allclose(np.asarray(a, float), np.asarray(b, float), rtol=1e-12,
                                   atol=0, err_msg=path)


@pytest.mark.parametrize("name", ["fruit_fly_hover", "dragonfly_like_hover"])
def test_loads_equal_the_cli(name, cli, tmp_path):
    path = SCENARIOS / f"{name}.toml"
    out = tmp_path / "out"
    r = run_cli(cli, "loads", str(path), "--json", "-o", str(out), "--no-figures")
    assert r.returncode == 0, r.stderr
    run = danaus.loads(path)
    assert run.to_json() == (out / "loads.json").read_text()
    assert_close(run.summary, json.loads((out / "loads.json").read_text()))
    # The series is loads.csv (shortest round-trip text: parsed back, the same values).
    table = np.genfromtxt(out / "loads.csv", delimiter=",", names=True)
    assert list(table.dtype.names) == run.columns
    np.testing.assert_array_equal(run.to_numpy(), np.column_stack([table[c] for c in run.columns]))


def test_nondimensional_units_are_si_over_the_scales():
    s = danaus.Scenario.load(SCENARIOS / "fruit_fly_hover.toml")
    si = danaus.loads(s, wingbeats=2).summary
    nd = danaus.loads(s, wingbeats=2, nondimensional=True).summary
    sc = si["scales"]
    assert sc == pytest.approx(nd["scales"], rel=0)
    # rho f^2 R^4 etc. from R, f, rho (docs: the units R = f = rho = 1).
    assert sc["force_N"] == pytest.approx(
        sc["air_density_kgpm3"] * sc["frequency_Hz"] ** 2 * sc["length_m"] ** 4, rel=1e-15
    )
    # The non-dimensional run divides every instant before the means: the same values up
    # to rounding. A component that vanishes by the stroke's symmetry (the hover's
    # forward force, its moments) is rounding noise of the instantaneous loads, whose
    # size is the weight's (moments: the weight times R = 1): 1e-12 of the weight bounds
    # it by decades.
    for key, scale in (("mean_force_body_N", "force_N"), ("mean_moment_body_Nm", "moment_Nm"),
                       ("mean_power_W", "power_W"), ("weight_N", "force_N")):
        expected = np.asarray(si[key]) / sc[scale]
        np.testing.assert_allclose(nd[key], expected, rtol=1e-12,
                                   atol=1e-12 * nd["weight_N"], err_msg=key)
    np.testing.assert_allclose(nd["window"], np.asarray(si["window"]) * sc["frequency_Hz"],
                               rtol=1e-12)
    assert nd["weight_ratio"] == pytest.approx(si["weight_ratio"], rel=1e-12)


def test_four_wings_sum_and_mirror():
    run = danaus.loads(SCENARIOS / "dragonfly_like_hover.toml", wingbeats=1)
    s = run.summary
    assert run.wings == ["right", "left", "hind_right", "hind_left"]
    assert [w["name"] for w in s["per_wing"]] == run.wings
    scale = s["weight_N"]
    for key in ("mean_force_body_N", "mean_force_inertial_N", "mean_moment_body_Nm"):
        total = sum(w[key] for w in s["per_wing"])
        np.testing.assert_allclose(s[key], total, rtol=0, atol=1e-12 * scale)
    assert s["mean_power_W"] == pytest.approx(sum(w["mean_power_W"] for w in s["per_wing"]))
    # Mirror wingbeats: no mean side force (rounding of sums of ~1 N-scale terms).
    assert abs(s["mean_force_body_N"][1]) < 1e-12 * scale
    # The means are the periodic trapezoid rule over the last wingbeat of the series.
    n = s["samples_per_wingbeat"]
    fz = run["f_body_z_N"]
    assert len(run) == s["wingbeats"] * n + 1
    assert fz[-n - 1 : -1].mean() == pytest.approx(s["mean_force_body_N"][2], rel=1e-12)
    with pytest.raises(KeyError):
        run["nope"]
    pd = pytest.importorskip("pandas")
    assert list(run.to_pandas().columns) == run.columns


def test_loads_bad_options():
    with pytest.raises(danaus.InvalidInputError, match="wingbeats"):
        danaus.loads(wingbeats=0)
    with pytest.raises(danaus.InvalidInputError, match="samples per wingbeat"):
        danaus.loads(samples_per_wingbeat=1)
    s = danaus.Scenario.default()
    s.aerodynamics = False
    with pytest.raises(danaus.InvalidInputError, match="aerodynamics"):
        danaus.loads(s)


@pytest.mark.parametrize("name", HOVER)
def test_species_hover_scenarios_load_and_lift(name):
    s = danaus.Scenario.load(SCENARIOS / f"{name}.toml")
    assert s.name == name and s.kinematics == "inline"
    assert s.morphology.endswith(".toml") and s.initial_velocity == (0.0, 0.0, 0.0)
    run = danaus.loads(s, wingbeats=1, samples_per_wingbeat=50)
    # A hovering wingbeat lifts: a positive share of the weight (the illustrative
    # kinematics are not tuned to carry exactly one weight).
    assert 0.0 < run.weight_ratio < 10.0
    # The simulated (63) run of the scenario starts.
    s.wingbeats = 0.1
    assert len(s.simulate()) > 1


def test_species_file_with_two_wing_pairs():
    m = danaus.species.load(SPECIES / "dragonfly_like.toml")
    assert isinstance(m, danaus.Morphology) and m.wing_pair_count == 2
    fore, hind = m.wing_pairs()
    assert (fore["name"], hind["name"]) == ("wing", "hind")
    # The first pair is the insect's wing and the mass model's wings.
    p = m.wing_parameters()
    for k in p:
        np.testing.assert_array_equal(fore["parameters"][k], p[k])
    mm = m.mass_model()
    np.testing.assert_array_equal(fore["right"]["joint"], mm["right_wing"]["joint"])
    np.testing.assert_array_equal(fore["right"]["inertia"], mm["right_wing"]["inertia"])
    # Hinges as the file gives them, the left the mirror of the right.
    np.testing.assert_array_equal(hind["right"]["joint"], [-3.0e-3, 3.5e-3, 0.0])
    for pair in (fore, hind):
        r, l = pair["right"], pair["left"]
        np.testing.assert_array_equal(l["joint"], r["joint"] * [1, -1, 1])
        assert l["mass"] == r["mass"]
    assert hind["right"]["mass"] == 3.0e-6
    # The hind pair's moments of area S_k = int r^k c(r) dr (m^3, m^4, m^5) against the
    # trapezoid rule on 20001 stations of its chord (the hind planform as the first wing
    # of an insect): relative error O(h^2) ~ 1e-9; 1e-7 bounds it.
    text = (SPECIES / "dragonfly_like.toml").read_text()
    head, pairs = text.split("\n[[wing_pairs]]")
    hind_planform = pairs.split("[wing_pairs.planform]")[1]
    head = head.split("[wing.planform]")[0] + "[wing.planform]" + hind_planform
    hind_only = danaus.Morphology.from_toml(head)
    span = hind["parameters"]["span"]
    assert hind_only.span == span
    r = np.linspace(0.0, span, 20001)
    c = hind_only.chord(r)
    for k, s_k in enumerate(hind["parameters"]["area_moments"], start=1):
        np.testing.assert_allclose(s_k, trapezoid(r**k * c, r), rtol=1e-7)
    np.testing.assert_allclose(hind["parameters"]["area"], trapezoid(c, r), rtol=1e-7)
    # The pairs differ (the hind wing is broader at the root).
    assert hind["parameters"]["area"] > fore["parameters"]["area"]
    assert m.aero is None


def test_species_aero_table_and_errors(tmp_path):
    fly = danaus.species.load(SPECIES / "fruit_fly.toml")
    assert fly.wing_pair_count == 1 and fly.aero["pitch_axis"] == 0.25
    assert fly.aero["coefficients"]["model"] == "berman-wang"
    assert danaus.Morphology.monarch().aero is None
    bad = tmp_path / "bad.toml"
    bad.write_text((SPECIES / "fruit_fly.toml").read_text().replace("[thorax]", "[thorax]\nmas = 1\n", 1))
    with pytest.raises(danaus.MorphologyError, match="bad.toml"):
        danaus.species.load(bad)


def test_a_start_outside_the_validity_range_warns_as_the_cli():
    """A start far above flapping flight (20 m/s: advance ratio about 7 > 5) runs with
    the command line's validity warning as a UserWarning, from simulate and from loads;
    the Fig. 12 start (J = 0.38) gives none."""
    import warnings

    s = danaus.Scenario.default()
    s.wingbeats = 0.05
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        s.simulate()
    s.initial_velocity = (20.0, 0.0, 0.0)
    with pytest.warns(UserWarning, match="advance ratio J = U / \\(2 Phi f R\\)"):
        s.simulate()
    with pytest.warns(UserWarning, match="scenario monarch_paper_x: advance ratio"):
        danaus.loads(s, wingbeats=1, samples_per_wingbeat=8)
