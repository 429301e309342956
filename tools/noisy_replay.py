"""How robust the grasp search's holds are (issue 5): replay its hand-overs with noise on the actions.

    python tools/noisy_replay.py GRASP.json [GRASP.json ...] [--sigma 0.02 0.05] [--copies 8] [--json OUT]

For each GRASP.json of tools/grasp_search.py (per-entry searches around a --policy, sessions 28 on), every searched
hand-over is replayed --copies times along its recorded wrist path, twice over: with the search's best offsets
added to the policy's actions, and with the policy alone; each decision's every action gets fresh N(0, sigma)
noise on top (sigma 0.02 is about 1 degree a decision, 0.05 about 3: the actions move their DOFs by a x 60 degrees).
Reported per sigma: how many of the copies held, split by what held without noise (the search's best, the brain,
both, neither; as the search recorded them). A hold that survives such noise leaves a policy some room to reach
it; one that does not is the search finding a narrow path through a contact-rich, chaotic episode.
"""
from __future__ import annotations

import argparse
import os
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))  # tools/
sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))  # the checkout, for train/

import grasp_search  # noqa: E402
import numpy as np  # noqa: E402
import torch  # noqa: E402


def tally(held: np.ndarray, search_held: np.ndarray, brain_held: np.ndarray) -> dict:
    """held (entry, copy) as counts of held copies per group of entries (by what held without noise)."""
    groups = {"both": search_held & brain_held, "search_only": search_held & ~brain_held,
              "brain_only": ~search_held & brain_held, "neither": ~search_held & ~brain_held}
    per = held.sum(1)
    return {g: {"entries": int(sel.sum()), "held": int(per[sel].sum()), "of": int(sel.sum()) * held.shape[1]}
            for g, sel in groups.items()}


def line(groups: dict) -> str:
    return ", ".join(f"{g} {v['held']}/{v['of']}" for g, v in groups.items())


def main(argv=None) -> int:
    from warp_hand.train.policy_file import load_proactive_policy

    from warp_hand.envs import handover_bank

    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("searches", nargs="+")
    p.add_argument("--sigma", type=float, nargs="+", default=[0.02, 0.05])
    p.add_argument("--copies", type=int, default=8)
    p.add_argument("--hand", default="soft")
    p.add_argument("--device", default="cpu")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--json", default=None)
    a = p.parse_args(argv)
    if a.copies < 1 or any(s < 0 for s in a.sigma):
        raise SystemExit("--copies must be at least 1 and every --sigma not negative")
    s = grasp_search.read_searches(a.searches)
    bank = handover_bank.load(s["bank"])
    idx, n, k = s["entries"], len(s["entries"]), a.copies
    gen = torch.Generator().manual_seed(a.seed)
    out = {"searches": a.searches, "copies": k, "seed": a.seed, "results": []}
    with tempfile.TemporaryDirectory() as tmp:
        env = grasp_search.replay_env(bank, idx, k, tmp, a.hand, a.device)
        grasp_search.check_action_count(env, s["offsets"])
        brain = load_proactive_policy(s["policy"], env.obs_dim)
        block_of = grasp_search.decision_blocks(env.max_episode_length, s["blocks"])
        for sigma in a.sigma:
            row = {"sigma": sigma}
            for name, offsets in (("search", s["offsets"]), ("brain", torch.zeros_like(s["offsets"]))):
                delta = offsets[:, block_of].repeat_interleave(k, 0)
                delta = delta + sigma * torch.randn(delta.shape, generator=gen)
                held, _ = grasp_search.episode(env, brain, delta)
                row[name] = tally(held.reshape(n, k).astype(bool), s["best_held"], s["brain_held"])
            out["results"].append(row)
            print(f"sigma {sigma}: " + "; ".join(f"{name} {line(row[name])}" for name in ("search", "brain")),
                  file=sys.stderr, flush=True)
    grasp_search.report(out, a.json)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
