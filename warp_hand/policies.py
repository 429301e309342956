"""The brains `warp-hand catch` runs: shipped (assets/policies/) or given policy files, and the heuristics.

A policy folder holds TorchScript files written by `warp-hand train` (policy.pt, renamed):
reactive.pt, proactive_soft.pt, proactive_skeleton.pt and timing.pt, each with the policy.json that
training wrote beside it renamed to <name>.json.
"""
from __future__ import annotations

from importlib import resources
from pathlib import Path

from .heuristics import MetaHeuristic, RandomProactive


class PolicyError(ValueError):
    pass


def shipped_dir() -> Path:
    return Path(str(resources.files("warp_hand.assets") / "policies"))


def _path(folder: str | Path | None, name: str) -> Path:
    return (Path(folder) if folder is not None else shipped_dir()) / f"{name}.pt"


def policy_file(folder: str | Path | None, name: str) -> Path:
    path = _path(folder, name)
    folder = path.parent
    if not path.is_file():
        where = "the shipped policies (assets/policies/)" if folder == shipped_dir() else f"--policies {folder}"
        raise PolicyError(f"no {name} policy in {where}: {path} is missing; train it (`warp-hand train "
                          f"{name.split('_')[0]}`, see TRAINING.md) or use the heuristic brain where one exists "
                          f"(--proactive heuristic, --meta heuristic)")
    return path


def has_policy(folder: str | Path | None, name: str) -> bool:
    return _path(folder, name).is_file()


def load_brains(folder, hand: str, proactive: str, meta: str, seed: int = 0, start_distance: float | None = None):
    """(reactive, proactive, meta) callables obs -> actions. proactive/meta are 'trained' or 'heuristic'. The
    heuristic meta brain starts the proactive brain at start_distance [m]; None: at the far end of the start
    distances the trained proactive brain was trained from (its policy.json's env "distance"; the thesis's 24 cm
    for a brain trained on the default 16-24 cm, a bank or the random brain)."""
    from .envs.proactive import ProactiveConfig, ProactiveEnv
    from .envs.reactive import ReactiveEnv
    from .model import HandBuilder
    from .train.policy_file import CheckpointError, load_policy, load_proactive_policy

    reactive_obs = ReactiveEnv.obs_size()
    proactive_obs = ProactiveEnv.obs_size(HandBuilder(hand).finalize(1, "cpu"))

    try:
        reactive = load_policy(str(policy_file(folder, "reactive")), reactive_obs, 7, "reactive")
        if proactive == "trained":
            pro = load_proactive_policy(str(policy_file(folder, f"proactive_{hand}")), proactive_obs)
        else:
            pro = RandomProactive(seed=seed)
        if meta == "trained":
            timing = load_policy(str(policy_file(folder, "timing")), 12, 2, "timing")
        else:
            if start_distance is None:
                trained = getattr(pro, "env_overrides", {}).get("distance", ProactiveConfig.distance)
                start_distance = float(trained[1])
            timing = MetaHeuristic(start_distance)
    except CheckpointError as exc:
        raise PolicyError(str(exc)) from None
    return reactive, pro, timing
