"""Scenario: construction, attribute access, TOML and pickle round trips."""

import copy
import pickle

import pytest

import danaus


def test_default_is_the_fig12_run():
    s = danaus.Scenario.default()
    assert s.model == "prescribed-thorax"
    assert s.wingbeats == 5.0 and s.seconds is None
    assert s.initial_position == (0.0, 0.0, 0.0)
    assert s.initial_velocity == (1.0, 0.0, -0.3)
    assert s.morphology == "monarch" and s.kinematics == "monarch-paper"
    assert s.integrator == "dopri5" and s.rtol == 1e-8 and s.atol == 1e-10
    assert s.samples_per_wingbeat == 100
    assert s.gravity and s.aerodynamics and s.wind == (0.0, 0.0, 0.0)


def test_attributes_set_and_check():
    s = danaus.Scenario.default()
    s.model = "62"
    assert s.model == "prescribed-wings"
    s.seconds = 0.25
    assert s.seconds == 0.25 and s.wingbeats is None
    s.abdomen = "opposite"
    assert s.abdomen == "opposite"
    s.initial_velocity = (0.5, 0.0, 0.0)
    assert s.initial_velocity == (0.5, 0.0, 0.0)
    s.initial_thorax_pitch = 0.5
    assert s.initial_thorax_pitch == 0.5
    s.name = "x"
    assert s.name == "x"
    # A rejected value leaves the scenario as it was.
    with pytest.raises(danaus.ScenarioError, match="duration.seconds"):
        s.seconds = -1.0
    assert s.seconds == 0.25
    with pytest.raises(danaus.ScenarioError, match="samples_per_wingbeat"):
        s.samples_per_wingbeat = 0
    with pytest.raises(danaus.ScenarioError, match="rigid"):
        s.model = "rigid"
    with pytest.raises(danaus.ScenarioError, match="abdomen"):
        s.abdomen = "wobbly"
    with pytest.raises(danaus.ScenarioError, match="kinematics"):
        s.kinematics = "nowhere"


def test_toml_round_trip_and_pickle():
    s = danaus.Scenario.default()
    s.abdomen = "fixed"
    s.seconds = 0.3
    s.initial_thorax_pitch = 0.25
    s.base_dir = "/some/dir"
    back = danaus.Scenario.from_toml(s.to_toml(), base_dir="/some/dir")
    assert back == s
    for proto in range(2, pickle.HIGHEST_PROTOCOL + 1):
        p = pickle.loads(pickle.dumps(s, protocol=proto))
        assert p == s and p.base_dir is not None and str(p.base_dir) == "/some/dir"
    assert copy.deepcopy(s) == s
    assert s.copy() == s and s.copy() is not s


def test_load_names_the_file_and_line(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text('model = "prescribed-thorax"\n[initial]\nvelocty = [1.0, 0.0, 0.0]\n')
    with pytest.raises(danaus.ScenarioError) as e:
        danaus.Scenario.load(bad)
    msg = str(e.value)
    assert str(bad) in msg and "line 3" in msg and "velocty" in msg and "\n" not in msg
    with pytest.raises(danaus.ReadError, match="missing.toml"):
        danaus.Scenario.load(tmp_path / "missing.toml")
    # Every error class is a DanausError.
    assert issubclass(danaus.ScenarioError, danaus.DanausError)
    assert issubclass(danaus.DanausError, Exception)


def test_load_resolves_relative_paths(tmp_path):
    f = tmp_path / "s.toml"
    f.write_text('kinematics = { file = "k.toml" }\n[duration]\nwingbeats = 1\n')
    s = danaus.Scenario.load(f)
    assert s.kinematics == "file:k.toml" and str(s.base_dir) == str(tmp_path)
    # The missing kinematics file is named with its resolved path.
    with pytest.raises(danaus.ReadError, match=str(tmp_path / "k.toml")):
        s.simulate()
