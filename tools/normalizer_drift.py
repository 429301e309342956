"""How far the actor's observation normalizer moved between two brains (session 44).

    python tools/normalizer_drift.py BEFORE AFTER [--json OUT]

BEFORE and AFTER are training checkpoints (OUT/model_N.pt, latest.pt: "actor_state_dict") or exported
TorchScript policies (policy.pt, assets/policies/NAME.pt). rsl-rl's EmpiricalNormalization averages every
rollout observation into its mean and variance with no end, and the actions are a function of the normalized
observation: a brain carried into another arena can lose what it could do by this alone (TRAINING.md session 43:
at learning rate 0 the pipeline arena took the arm from 60% to 27% held). This reads the two normalizers and
prints the sample counts and, over the observation dimensions that vary (BEFORE's std above 1e-6), how far each
mean moved in units of BEFORE's std and the ratio of the stds: a move of a tenth of a std or more on many
dimensions is worth `"freeze_obs_normalizer": true` (train/config.py) for the next run from AFTER's start.
"""
from __future__ import annotations

import argparse
import json
import sys
import warnings

import torch

PREFIX = "obs_normalizer."


def normalizer(path: str) -> dict:
    """The actor's normalizer buffers (_mean, _std, count) of a checkpoint or a TorchScript policy."""
    with warnings.catch_warnings():  # torch warns of TorchScript archives and of jit.load itself
        warnings.simplefilter("ignore")
        try:
            policy = torch.jit.load(path, map_location="cpu")
        except RuntimeError:  # not TorchScript: a training checkpoint
            state = torch.load(path, map_location="cpu", weights_only=False).get("actor_state_dict", {})
        else:
            norm = getattr(policy, "obs_normalizer", None)
            state = {PREFIX + k: v for k, v in norm.named_buffers()} if norm is not None else {}
    found = {k[len(PREFIX):]: v for k, v in state.items() if k.startswith(PREFIX)}
    if not {"_mean", "_std"} <= set(found):
        raise SystemExit(f"{path}: no actor observation normalizer (was it trained with obs_normalization?)")
    return found


def drift(before: dict, after: dict) -> dict:
    """Counts, and the mean shift (in BEFORE's stds) and std ratio over the dimensions where BEFORE varies."""
    mean0, std0 = before["_mean"].reshape(-1).double(), before["_std"].reshape(-1).double()
    mean1, std1 = after["_mean"].reshape(-1).double(), after["_std"].reshape(-1).double()
    if mean0.shape != mean1.shape:
        raise SystemExit(f"the brains observe {mean0.numel()} and {mean1.numel()} values: not the same learner")
    varies = std0 > 1e-6
    shift = ((mean1 - mean0).abs() / std0)[varies]
    ratio = (std1 / std0)[varies]

    def count(n):
        return float(n["count"]) if "count" in n else None

    return {"count_before": count(before), "count_after": count(after), "dims": int(mean0.numel()),
            "dims_varying": int(varies.sum()),
            "mean_shift_in_std": {"median": float(shift.median()), "max": float(shift.max()),
                                  "dims_over_0.1": int((shift > 0.1).sum())},
            "std_ratio": {"min": float(ratio.min()), "max": float(ratio.max())}}


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("before")
    p.add_argument("after")
    p.add_argument("--json", default=None)
    a = p.parse_args(argv)
    res = drift(normalizer(a.before), normalizer(a.after))
    text = json.dumps(res, indent=1)
    print(text)
    if a.json:
        with open(a.json, "w") as f:
            f.write(text + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
