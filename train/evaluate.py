"""Deterministic evaluation of a trained policy in its environment: success per shape over finished episodes.

Success is the learner's episode flag: palm_hit (reactive), held_at_end (proactive, timing). The policy
file is the TorchScript policy.pt that training exports (the mean action, no exploration noise)."""
from __future__ import annotations

import torch

from .curriculum import ShapeCurriculum
from .run import load_policy, make_env

SUCCESS = {"reactive": "palm_hit", "proactive": "held_at_end", "timing": "held_at_end"}
SHAPES = ("sphere", "cube", "capsule", "prism")


def _shapes(env, learner: str) -> torch.Tensor:
    import warp as wp

    if learner == "reactive":
        return env.shape.clone()
    if learner == "timing":
        return env.reactive_env.shape.clone()
    return wp.to_torch(env.model.obj_shape).long().clone()


def evaluate(learner: str, policy_path: str, num_envs: int = 256, episodes: int = 1024, device: str = "cpu",
             hand: str = "soft", seed: int = 1, env_overrides: dict | None = None, policies: dict | None = None,
             max_steps: int = 100_000) -> dict:
    """{"success": overall share, "episodes": n, "per_shape": {shape: {"episodes", "success"}}} over the first
    `episodes` finished episodes (all four shapes thrown; seed differs from training's default 0)."""
    env = make_env(learner, num_envs, device, seed, hand, ShapeCurriculum(starts=(0, 0, 0), lesson=3), policies or {},
                   env_overrides)
    act = load_policy(policy_path, env.obs_dim, env.num_actions, learner)
    flag = SUCCESS[learner]
    count = torch.zeros(4, dtype=torch.long)
    wins = torch.zeros(4, dtype=torch.long)
    obs = env.reset()["policy"]
    for _ in range(max_steps):
        shapes = _shapes(env, learner).cpu()
        obs_td, _, _, _ = env.step(act(obs))
        obs = obs_td["policy"]
        done, ok = env.last_done.cpu(), env.last_flags[flag].cpu()
        count += torch.bincount(shapes[done], minlength=4)
        wins += torch.bincount(shapes[done & ok], minlength=4)
        if int(count.sum()) >= episodes:
            break
    per = {SHAPES[k]: {"episodes": int(count[k]), "success": float(wins[k]) / max(int(count[k]), 1)}
           for k in range(4) if count[k] > 0}
    return {"learner": learner, "policy": policy_path, "episodes": int(count.sum()),
            "success": float(wins.sum()) / max(int(count.sum()), 1), "per_shape": per}
