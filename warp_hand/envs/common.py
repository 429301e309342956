"""What the three environments share: the extras of a step in rsl-rl's form."""
from __future__ import annotations

import torch


def step_extras(terms: torch.Tensor, names: tuple[str, ...], done: torch.Tensor, time_out: torch.Tensor,
                episode_counts: dict[str, torch.Tensor]) -> dict:
    """extras with "time_outs" and a "log" of every reward term (mean over envs, /reward/<name>) and, for
    each boolean in episode_counts, its share of the episodes that ended this step (/episode/<name>)."""
    finished = done.float().sum().clamp(min=1.0)
    log = {f"/reward/{name}": terms[:, k].mean() for k, name in enumerate(names)}
    for name, flags in episode_counts.items():
        log[f"/episode/{name}"] = flags.float().sum() / finished
    return {"time_outs": time_out.clone(), "log": log}
