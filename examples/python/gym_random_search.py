"""Random search over a linear policy on danaus.gym: the loop of a learning experiment,
nothing heavy.

The policy is ``u = -K o`` (``K`` 6 x 9, ``o`` the observation) on a batch of (62)
Monarch flights about the forward trim, each from a seeded perturbed start. Basic random
search (Mania, Guy & Recht 2018, "Simple random search provides a competitive approach
to reinforcement learning", its version V1): at each iteration draw a direction
``delta``, fly the batch with ``K + nu delta`` and ``K - nu delta`` on the same starts, and
step ``K`` along ``delta`` in proportion to the difference of the two mean returns
(normalised by their spread). It starts from ``K = 0``, no control, whose open-loop orbit
is unstable; the mean return of the learnt ``K`` and of ``K = 0`` on the same starts are
printed.

    python examples/python/gym_random_search.py [--iterations 20] [--envs 16] \\
        [--wingbeats 20] [--seed 0]

Needs ``gymnasium`` (``pip install 'danaus[gym]'``).
"""

from __future__ import annotations

import argparse
from typing import Dict, List, Optional

import numpy as np

import danaus
import danaus.gym


def mean_return(env: danaus.gym.WingbeatVectorEnv, gain: np.ndarray, seeds: List[int],
                wingbeats: int) -> float:
    """The mean over the batch of the return of ``u = -K o`` over ``wingbeats`` wingbeats
    (a flight that ends early keeps its return so far)."""
    low, high = env.batch.action_bounds
    obs, _ = env.reset(seed=seeds)
    total = np.zeros(env.num_envs)
    alive = np.ones(env.num_envs, dtype=bool)
    for _ in range(wingbeats):
        actions = np.clip(-obs @ gain.T, low, high)
        obs, reward, terminated, truncated, _ = env.step(actions)
        total += np.where(alive, reward, 0.0)
        alive &= ~(terminated | truncated)
    return float(total.mean())


def main(argv: Optional[List[str]] = None) -> Dict[str, float]:
    parser = argparse.ArgumentParser(description="random search of a linear policy")
    parser.add_argument("--iterations", type=int, default=20)
    parser.add_argument("--envs", type=int, default=16)
    parser.add_argument("--wingbeats", type=int, default=20)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--step", type=float, default=0.02, help="step size alpha")
    parser.add_argument("--noise", type=float, default=0.05, help="exploration nu")
    args = parser.parse_args(argv)

    trim = danaus.control.trim(model="thorax")
    env = danaus.gym.WingbeatVectorEnv(
        trim, num_envs=args.envs, max_wingbeats=args.wingbeats, sensors="exact"
    )
    rng = np.random.default_rng(args.seed)
    seeds = [args.seed * 1000 + i for i in range(args.envs)]
    n_act = len(env.controls)
    n_obs = env.batch.observation_size
    gain = np.zeros((n_act, n_obs))
    none = mean_return(env, gain, seeds, args.wingbeats)
    for k in range(args.iterations):
        delta = rng.standard_normal((n_act, n_obs))
        plus = mean_return(env, gain + args.noise * delta, seeds, args.wingbeats)
        minus = mean_return(env, gain - args.noise * delta, seeds, args.wingbeats)
        spread = np.std([plus, minus]) or 1.0
        gain += args.step / spread * (plus - minus) / 2.0 * delta
        print(f"iteration {k + 1}: returns {plus:.4g} / {minus:.4g}")
    learnt = mean_return(env, gain, seeds, args.wingbeats)
    print(f"mean return over {args.wingbeats} wingbeats: no control {none:.4g}, "
          f"random search {learnt:.4g}")
    return {"no_control": none, "random_search": learnt}


if __name__ == "__main__":
    main()
