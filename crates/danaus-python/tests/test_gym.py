"""danaus.gym: the Gymnasium environments pass Gymnasium's own checker, the exact
sensors observe the true error, a batch steps each flight as a single environment does,
a finished flight is reset on the next step, and bad input is a typed error."""

import importlib.util
import pathlib
import sys

import numpy as np
import pytest

import danaus
import danaus.gym
from gymnasium.utils.env_checker import check_env

EXAMPLE = pathlib.Path(__file__).resolve().parents[3] / "examples" / "python" / "gym_random_search.py"


@pytest.fixture(scope="module")
def trimmed():
    return danaus.control.trim(model="thorax")


def test_the_single_environment_passes_gymnasiums_checker(trimmed):
    env = danaus.gym.WingbeatEnv(trimmed, max_wingbeats=3)
    check_env(env, skip_render_check=True)
    assert env.action_space.shape == (6,)
    assert env.observation_space.shape == (9,)
    assert env.controls[0] == "stroke_amplitude"


def test_exact_sensors_observe_the_error_the_reward_weighs(trimmed):
    env = danaus.gym.WingbeatEnv(trimmed, sensors="exact", max_wingbeats=2)
    obs, info = env.reset(seed=5)
    np.testing.assert_allclose(obs, info["error"], atol=1e-12)
    u = np.array([0.01, 0.0, -0.01, 0.0, 0.002, 0.0])
    obs, reward, terminated, truncated, info = env.step(u)
    e = info["error"]
    np.testing.assert_allclose(obs, e, atol=1e-12)
    assert reward == pytest.approx(-(e @ e + u @ u), rel=1e-12)
    assert not terminated and not truncated
    obs, reward, terminated, truncated, info = env.step(np.zeros(6))
    assert truncated and not terminated


def test_a_batch_steps_each_flight_as_one_environment_and_resets_on_the_next_step(trimmed):
    seeds = [11, 12, 13]
    vec = danaus.gym.WingbeatVectorEnv(trimmed, num_envs=3, max_wingbeats=2)
    obs, _ = vec.reset(seed=seeds)
    assert obs.shape == (3, 9)
    actions = np.array([[0.01, 0, 0, 0, 0, 0], [0, 0.01, 0, 0, 0, 0], [0, 0, 0.01, 0, 0, 0]])
    singles = []
    for i, s in enumerate(seeds):
        b = danaus.gym.WingbeatBatch(trimmed, max_wingbeats=2)
        np.testing.assert_array_equal(b.reset(0, s), obs[i])
        singles.append(b.step(actions[i : i + 1]))
    o1, r1, term, trunc, _ = vec.step(actions)
    for i, (o, r, _, _) in enumerate(singles):
        np.testing.assert_array_equal(o[0], o1[i])
        assert r[0] == r1[i]
    o2, r2, term, trunc, _ = vec.step(np.zeros((3, 6)))
    assert trunc.all() and not term.any()
    # The next step resets the truncated flights: reward 0, a fresh start.
    o3, r3, term, trunc, _ = vec.step(np.zeros((3, 6)))
    assert (r3 == 0).all() and not (term | trunc).any()
    assert not np.array_equal(o3, o2)


def test_bad_input_is_a_typed_error(trimmed):
    with pytest.raises(ValueError, match="sensors"):
        danaus.gym.WingbeatBatch(trimmed, sensors="perfect")
    with pytest.raises(danaus.InvalidInputError, match="num_envs"):
        danaus.gym.WingbeatBatch(trimmed, num_envs=0)
    b = danaus.gym.WingbeatBatch(trimmed, num_envs=2)
    with pytest.raises(danaus.InvalidInputError, match="shape"):
        b.step(np.zeros((1, 6)))
    bad = np.zeros((2, 6))
    bad[1, 2] = np.nan
    with pytest.raises(danaus.InvalidInputError, match="not finite"):
        b.step(bad)
    position = danaus.control.trim(model="position")
    with pytest.raises(danaus.InvalidInputError, match="free-thorax"):
        danaus.gym.WingbeatBatch(position)


def test_the_random_search_example_runs():
    spec = importlib.util.spec_from_file_location("gym_random_search", EXAMPLE)
    module = importlib.util.module_from_spec(spec)
    sys.modules["gym_random_search"] = module
    spec.loader.exec_module(module)
    out = module.main(["--iterations", "1", "--envs", "2", "--wingbeats", "3"])
    assert np.isfinite(out["no_control"]) and np.isfinite(out["random_search"])
