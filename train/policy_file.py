"""Policy files (TorchScript, obs -> actions, with the JSON `warp-hand train` writes beside them): loading and
checking them. Apart from train.run so that the commands that only run brains (catch, eval) need torch but not
rsl-rl (several seconds of imports on a small machine)."""
from __future__ import annotations

import json
import os
from pathlib import Path

import torch


class CheckpointError(ValueError):
    pass


def load_policy(path: str, obs_dim: int, num_actions: int, name: str):
    """A TorchScript policy file, checked to map (obs_dim,) to (num_actions,)."""
    if not os.path.isfile(path):
        raise CheckpointError(f"{name} policy {path!r} not found")
    try:
        policy = torch.jit.load(path, map_location="cpu")
    except Exception as exc:
        raise CheckpointError(f"{name} policy {path!r} cannot be loaded ({type(exc).__name__})") from None
    policy.eval()
    with torch.no_grad():
        try:
            out = policy(torch.zeros(1, obs_dim))
        except Exception:
            raise CheckpointError(f"{name} policy {path!r} does not take {obs_dim} observations") from None
    if tuple(out.shape) != (1, num_actions):
        raise CheckpointError(f"{name} policy {path!r} gives {tuple(out.shape[1:])} actions, not ({num_actions},)")

    def act(obs: torch.Tensor) -> torch.Tensor:  # runs where the observations are
        param = next(policy.parameters(), None)  # (None: a policy without weights, e.g. a fixed action)
        if param is not None and param.device != obs.device:
            policy.to(obs.device)
        with torch.no_grad():
            return policy(obs)

    act.env_overrides = trained_env(path)
    return act


def load_proactive_policy(path: str, obs_dim: int):
    """A proactive policy file, checked against its training env's action count (17, or 18 with
    ProactiveConfig.thumb_x_action, from the JSON beside it)."""
    from warp_hand.envs.proactive import num_actions

    return load_policy(path, obs_dim, num_actions(trained_env(path)), "proactive")


def trained_env(path: str) -> dict:
    """The env overrides a policy file was trained with: the "env" of the JSON `warp-hand train` wrote beside it
    (policy.pt -> policy.json, shipped NAME.pt -> NAME.json); {} where there is none, and for a brain whose last
    training was in another arena than its own environment (PPOConfig.arena "pipeline": those are the pipeline
    arena's settings, not its environment's, which it then meets with the defaults)."""
    meta = Path(path).with_suffix(".json")
    try:
        ppo = json.loads(meta.read_text())["ppo"]
        if ppo.get("arena", "own") != "own":
            return {}
        return dict(ppo.get("env") or {})
    except (OSError, ValueError, KeyError, TypeError, AttributeError):
        return {}
