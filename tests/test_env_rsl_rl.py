"""The environments drive rsl-rl's own PPO runner (the VecEnv contract in practice): 2 iterations each."""
import copy

import pytest
import torch
from rsl_rl.runners import OnPolicyRunner

from warp_hand.envs.proactive import ProactiveConfig, ProactiveEnv
from warp_hand.envs.reactive import ReactiveEnv
from warp_hand.envs.timing import TimingConfig, TimingEnv
from warp_hand.heuristics import RandomProactive

CFG = {"num_steps_per_env": 4, "save_interval": 50, "obs_groups": {"actor": ["policy"], "critic": ["policy"]},
       "algorithm": {"class_name": "PPO", "num_learning_epochs": 3, "num_mini_batches": 2, "gamma": 0.9, "lam": 0.95,
                     "learning_rate": 5e-4, "entropy_coef": 0.01, "clip_param": 0.2},
       "actor": {"class_name": "MLPModel", "hidden_dims": [32, 32], "obs_normalization": True,
                 "distribution_cfg": {"class_name": "GaussianDistribution"}},
       "critic": {"class_name": "MLPModel", "hidden_dims": [32, 32], "obs_normalization": True}}


@pytest.mark.parametrize("make", [lambda: ProactiveEnv(4, "cpu", ProactiveConfig(hand="skeleton")),
                                  lambda: ReactiveEnv(4),
                                  lambda: TimingEnv(4, lambda o: torch.zeros(o.shape[0], 7), RandomProactive(), "cpu",
                                                    TimingConfig(hand="soft"))],
                         ids=["proactive", "reactive", "timing"])
def test_rsl_rl_ppo_runs_on_the_env(make):
    env = make()
    runner = OnPolicyRunner(env, copy.deepcopy(CFG), log_dir=None, device="cpu")
    before = [p.detach().clone() for p in runner.alg.actor.parameters()]
    runner.learn(2, init_at_random_ep_len=True)
    after = list(runner.alg.actor.parameters())
    assert any((a - b).abs().max() > 0 for a, b in zip(after, before, strict=True))  # PPO updated the actor
    assert int(env.episode_length_buf.max()) <= env.max_episode_length
