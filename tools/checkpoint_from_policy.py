"""A training checkpoint for `warp-hand train --init` from an exported policy (policy.pt, TorchScript), whose run's
checkpoints are gone: the shipped brains are exported policies only.

The actor (observation normalizer and MLP) is the policy's; the exploration std is --std for every action; the
critic and the run's infos (format, meta, curriculum) come from a donor checkpoint of the same learner and
observation size (its optimizer state is dropped: it is the donor's networks', so --init starts Adam afresh).
With --donor-std the std is the donor's, action by action.

    python tools/checkpoint_from_policy.py assets/policies/proactive_soft.pt --donor runs/X/latest.pt \
        --std 0.1 --out runs/proactive_soft_init.pt
    python tools/checkpoint_from_policy.py assets/policies/reactive.pt --learner reactive --donor runs/R/latest.pt \
        --donor-std --out runs/reactive_init.pt
"""
from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

import torch

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))


def convert(policy: str, donor: str, std: float | None, learner: str = "proactive") -> dict:
    """The checkpoint; std None: the donor's std, action by action."""
    from train.run import load_checkpoint

    d = load_checkpoint(donor, learner)
    infos = d["infos"]
    actor = {k: v.clone() for k, v in torch.jit.load(policy, map_location="cpu").state_dict().items()}
    want = {k for k in d["actor_state_dict"] if k != "distribution.std_param"}
    if set(actor) != want:
        raise ValueError(f"{policy!r} holds {sorted(actor)}, the donor's actor {sorted(want)}")
    for k in want:
        if actor[k].shape != d["actor_state_dict"][k].shape:
            raise ValueError(f"{policy!r}: {k} is {tuple(actor[k].shape)}, the donor's "
                             f"{tuple(d['actor_state_dict'][k].shape)} (another observation or action size)")
    donor_std = d["actor_state_dict"]["distribution.std_param"]
    actor["distribution.std_param"] = donor_std.clone() if std is None else torch.full_like(donor_std, std)
    return {"actor_state_dict": actor, "critic_state_dict": d["critic_state_dict"], "iter": 0, "infos": infos}


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("policy")
    p.add_argument("--learner", default="proactive", choices=("reactive", "proactive", "timing"))
    p.add_argument("--donor", required=True,
                   help="a checkpoint of the same learner and observation size (critic, infos)")
    p.add_argument("--std", type=float, default=0.1)
    p.add_argument("--donor-std", action="store_true", help="the donor's std, action by action, instead of --std")
    p.add_argument("--out", required=True)
    a = p.parse_args(argv)
    if a.std <= 0:
        p.error("--std must be positive")
    try:
        ckpt = convert(a.policy, a.donor, None if a.donor_std else a.std, a.learner)
    except (ValueError, RuntimeError, OSError) as exc:
        p.error(str(exc))
    torch.save(ckpt, a.out + ".part")
    os.replace(a.out + ".part", a.out)
    print(f"wrote {a.out}: actor of {a.policy}, std {'of the donor' if a.donor_std else a.std}, critic of {a.donor}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
