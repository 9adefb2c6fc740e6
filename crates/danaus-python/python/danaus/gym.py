"""Gymnasium environments on the wingbeat map of model (62) (Gymnasium is an optional
extra: ``pip install 'danaus[gym]'``).

One step is one wingbeat of the free-thorax Monarch about a trim, integrated in Rust
(danaus-control's ``WingbeatEnvironments``) with the GIL released:

- **action**: the deviation of the six control parameters of ``danaus fly`` (symmetric
  stroke amplitude, mean stroke, pitch offset and their left-right differences) from the
  trimmed ones, held over the wingbeat and clamped to the trim's bounds; the action box is
  those bounds minus the trimmed parameters;
- **observation**: the sensors' reading of the wingbeat-start error (velocity m/s, body
  rates rad/s with the gyro's bias, attitude rad), with seeded noise
  (``sensors="default"``) or exact (``sensors="exact"``);
- **reward**: ``-(e^T e + u^T u)``, the stage cost of the per-wingbeat LQR with
  ``Q = I``, ``R = I`` (``e`` the true error after the wingbeat, ``u`` the applied
  action), so the LQR law is the optimal policy of the linearised map;
- **terminated**: the velocity error above 5 m/s or the attitude error above 90 deg (or a
  failed integration, reward ``WingbeatBatch.failure_reward``); **truncated** after
  ``max_wingbeats``.

:class:`WingbeatEnv` is one flight (``gymnasium.Env``); :class:`WingbeatVectorEnv` a
batch stepped in parallel (``gymnasium.vector.VectorEnv``, resetting a finished flight
on the next step, Gymnasium's default)::

    import numpy as np
    import danaus, danaus.gym
    env = danaus.gym.WingbeatEnv(danaus.control.trim(model="thorax"))
    obs, info = env.reset(seed=1)
    obs, reward, terminated, truncated, info = env.step(np.zeros(6))
"""

from __future__ import annotations

from typing import Any, Dict, Optional, Tuple

import numpy as np

from ._danaus import TrimResult, WingbeatBatch

try:
    import gymnasium
    from gymnasium import spaces
    from gymnasium.vector.utils import batch_space
except ImportError as e:  # pragma: no cover - the message is the point
    raise ImportError(
        "danaus.gym needs Gymnasium (an optional extra): pip install 'danaus[gym]'"
    ) from e

__all__ = ["WingbeatBatch", "WingbeatEnv", "WingbeatVectorEnv"]

_SEED_RANGE = 2**63


def _batch(
    trim: Optional[TrimResult], num_envs: int, max_wingbeats: int, perturb: Any, sensors: str
) -> WingbeatBatch:
    """The engine of ``num_envs`` flights about ``trim`` (default: the embedded Monarch's
    forward trim of (62))."""
    if trim is None:
        from .control import trim as _trim

        trim = _trim(model="thorax")
    return WingbeatBatch(
        trim,
        num_envs=num_envs,
        max_wingbeats=max_wingbeats,
        perturb=perturb,
        sensors=sensors,
    )


def _spaces(batch: WingbeatBatch) -> Tuple[spaces.Box, spaces.Box]:
    low, high = batch.action_bounds
    action = spaces.Box(low=low, high=high, dtype=np.float64)
    n = batch.observation_size
    observation = spaces.Box(low=-np.inf, high=np.inf, shape=(n,), dtype=np.float64)
    return action, observation


class WingbeatEnv(gymnasium.Env):
    """One flight of model (62) about ``trim`` (default: the embedded Monarch's forward
    trim of (62)), a wingbeat per step (module documentation).

    ``info`` carries ``"error"``, the true wingbeat-start error the reward weighs."""

    metadata: Dict[str, Any] = {"render_modes": []}

    def __init__(
        self,
        trim: Optional[TrimResult] = None,
        *,
        max_wingbeats: int = 50,
        perturb: Any = None,
        sensors: str = "default",
    ) -> None:
        self.batch = _batch(trim, 1, max_wingbeats, perturb, sensors)
        self.action_space, self.observation_space = _spaces(self.batch)
        self.controls = self.batch.controls

    def reset(
        self, *, seed: Optional[int] = None, options: Optional[Dict[str, Any]] = None
    ) -> Tuple[np.ndarray, Dict[str, Any]]:
        super().reset(seed=seed)
        s = int(self.np_random.integers(0, _SEED_RANGE))
        obs = self.batch.reset(0, s)
        return obs, {"error": self.batch.error(0)}

    def step(
        self, action: Any
    ) -> Tuple[np.ndarray, float, bool, bool, Dict[str, Any]]:
        a = np.asarray(action, dtype=np.float64).reshape(1, -1)
        obs, reward, terminated, truncated = self.batch.step(a)
        info = {"error": self.batch.error(0)}
        return obs[0], float(reward[0]), bool(terminated[0]), bool(truncated[0]), info


class WingbeatVectorEnv(gymnasium.vector.VectorEnv):
    """``num_envs`` flights about ``trim`` stepped together in Rust, in parallel and
    without the GIL; a flight that terminated or was truncated is reset on the next step
    (its action then ignored, its reward 0), as Gymnasium's vector environments do by
    default."""

    metadata: Dict[str, Any] = {"render_modes": [], "autoreset_mode": None}

    def __init__(
        self,
        trim: Optional[TrimResult] = None,
        *,
        num_envs: int = 64,
        max_wingbeats: int = 50,
        perturb: Any = None,
        sensors: str = "default",
    ) -> None:
        self.batch = _batch(trim, num_envs, max_wingbeats, perturb, sensors)
        mode = getattr(gymnasium.vector, "AutoresetMode", None)
        self.metadata = dict(self.metadata)
        self.metadata["autoreset_mode"] = mode.NEXT_STEP if mode is not None else None
        self.num_envs = num_envs
        self.single_action_space, self.single_observation_space = _spaces(self.batch)
        self.action_space = batch_space(self.single_action_space, num_envs)
        self.observation_space = batch_space(self.single_observation_space, num_envs)
        self.controls = self.batch.controls
        self._finished = np.zeros(num_envs, dtype=bool)
        self._rng = np.random.default_rng()

    def _seed(self) -> int:
        return int(self._rng.integers(0, _SEED_RANGE))

    def reset(
        self, *, seed: Any = None, options: Optional[Dict[str, Any]] = None
    ) -> Tuple[np.ndarray, Dict[str, Any]]:
        """Resets every flight: ``seed`` an int (flight ``i`` then draws from a stream
        seeded by it), a list of one int per flight, or None (fresh entropy)."""
        if isinstance(seed, (list, tuple)):
            if len(seed) != self.num_envs:
                raise ValueError(f"seed: {len(seed)} seeds for {self.num_envs} flights")
            seeds = [int(s) for s in seed]
            self._rng = np.random.default_rng(seeds[0])
        else:
            self._rng = np.random.default_rng(seed)
            seeds = [self._seed() for _ in range(self.num_envs)]
        obs = np.stack([self.batch.reset(i, s) for i, s in enumerate(seeds)])
        self._finished[:] = False
        return obs, {}

    def step(
        self, actions: Any
    ) -> Tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, Dict[str, Any]]:
        a = np.asarray(actions, dtype=np.float64).reshape(self.num_envs, -1)
        a = np.where(self._finished[:, None], 0.0, a)
        obs, reward, terminated, truncated = self.batch.step(a)
        for i in np.flatnonzero(self._finished):
            obs[i] = self.batch.reset(int(i), self._seed())
            reward[i] = 0.0
            terminated[i] = False
            truncated[i] = False
        self._finished = terminated | truncated
        return obs, reward, terminated, truncated, {}
