"""Random search over a linear policy on danaus.gym: the loop of a learning experiment,
nothing heavy.

The policy is ``u = -K o`` (``K`` 6 x 9, ``o`` the observation) on a batch of (62)
Monarch flights about the forward trim, each from a seeded perturbed start. Basic random
search (Mania, Guy & Recht 2018, "Simple random search provides a competitive approach
to reinforcement learning", its version V1): at each iteration draw ``--directions``
directions ``delta``, fly the batch with ``K + nu delta`` and ``K - nu delta`` on the same
starts, and step ``K`` along each ``delta`` in proportion to the difference of its two
mean returns (normalised by the spread of all of them). It starts from ``K = 0``, no
control, whose open-loop orbit is unstable; the mean return of the learnt ``K`` and of
``K = 0`` on the same starts are printed.

    python examples/python/gym_random_search.py [--iterations 8] [--envs 8] \\
        [--wingbeats 15] [--directions 4] [--seed 0]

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
    parser.add_argument("--iterations", type=int, default=8)
    parser.add_argument("--envs", type=int, default=8)
    parser.add_argument("--wingbeats", type=int, default=15)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--directions", type=int, default=4, help="directions per iteration")
    parser.add_argument("--step", type=float, default=0.002, help="step size alpha")
    parser.add_argument("--noise", type=float, default=0.01, help="exploration nu")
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
        deltas = rng.standard_normal((args.directions, n_act, n_obs))
        plus = np.array([mean_return(env, gain + args.noise * d, seeds, args.wingbeats)
                         for d in deltas])
        minus = np.array([mean_return(env, gain - args.noise * d, seeds, args.wingbeats)
                          for d in deltas])
        spread = np.concatenate([plus, minus]).std() or 1.0
        gain += args.step / (args.directions * spread) * np.tensordot(plus - minus, deltas, 1)
        print(f"iteration {k + 1}: best direction {max(plus.max(), minus.max()):.4g}")
    learnt = mean_return(env, gain, seeds, args.wingbeats)
    print(f"mean return over {args.wingbeats} wingbeats: no control {none:.4g}, "
          f"random search {learnt:.4g}")
    return {"no_control": none, "random_search": learnt}


if __name__ == "__main__":
    main()
