"""Behaviour cloning from the grasp search (issue 5): fine-tune a proactive policy towards the motions
tools/grasp_search.py found.

    python tools/clone_offsets.py GRASP.json [GRASP.json ...] --out OUT.pt [--epochs 200] [--lr 1e-4]
                                  [--anchor 1.0] [--device cpu] [--json REPORT]

Each GRASP.json is a per-entry search (not --shared) around a --policy, with its best offsets (sessions 28 on).
Every searched hand-over is replayed once, one env each, along its recorded wrist path, with the search's best
offsets added to the policy's actions (closed loop, as in the search); each decision's observation and played
action is recorded. The hand-overs held this way are the demonstrations; on the others the policy's own actions
are the targets (the anchor: keep the brain where the search found nothing better). The policy's weights are then
fitted by Adam to
    mean over demonstration decisions |policy(obs) - action|^2 + anchor x mean over the others' |policy(obs) - own|^2
(both targets clamped to [-1, 1], as the environment clamps its actions; an action past the bound its target sits
at counts as on target) and written as a TorchScript policy, the JSON beside the start policy copied beside it (a
"cloned" note added). The replay is checked against the search: an entry the search's best held but the replay
does not (or the other way round) is reported (`replay_mismatch`) and is no demonstration. Such flips happen: the
policy's matrix products round differently at another batch size, and a contact-rich episode amplifies that.
Last, the clone alone replays the same hand-overs (`held_by_clone`): what it learnt of the demonstrations
themselves.

Check the result on hand-overs it was not fitted on (the held-out replay of TRAINING.md): the demonstrations are
closed-loop episodes of offsets that hold one hand-over each, and the question is whether a network learns from
them what the brain lacks in general.
"""
from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))  # tools/, for grasp_search
sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))  # the checkout, for train/

import grasp_search  # noqa: E402
import numpy as np  # noqa: E402
import torch  # noqa: E402


def stack(record: list) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
    """grasp_search.episode's record as (env, T, obs), (env, T, A) and the live mask (env, T)."""
    obs, act, live = zip(*record)
    return torch.stack(obs, 1), torch.stack(act, 1), torch.stack(live, 1)


def fit(policy, obs: torch.Tensor, target: torch.Tensor, weight: torch.Tensor, epochs: int, lr: float,
        batch: int = 64, seed: int = 0, log=print) -> list[float]:
    """Adam on the weighted mean squared error of policy(obs) against target (rows (N, obs), (N, A), (N,)), an
    action past the bound of [-1, 1] its target sits at counting as on target; the loss of each epoch."""
    params = [p for p in policy.parameters()]
    for p in params:
        p.requires_grad_(True)
    opt = torch.optim.Adam(params, lr=lr)
    gen = torch.Generator().manual_seed(seed)
    losses = []
    for ep in range(epochs):
        order = torch.randperm(len(obs), generator=gen)
        total = 0.0
        for start in range(0, len(obs), batch):
            rows = order[start:start + batch]
            pred, want = policy(obs[rows]), target[rows]
            # the environment clamps actions to [-1, 1]: beyond a bound the target sits at, any value is as good
            past = ((want >= 1.0) & (pred >= 1.0)) | ((want <= -1.0) & (pred <= -1.0))
            err = torch.where(past, torch.zeros_like(pred), pred - want).pow(2).mean(1)
            loss = (weight[rows] * err).sum() / weight.sum() * (len(obs) / len(rows))
            opt.zero_grad()
            loss.backward()
            opt.step()
            total += float(loss.detach()) * len(rows) / len(obs)
        losses.append(total)
        if ep == 0 or (ep + 1) % max(1, epochs // 5) == 0:
            log(f"epoch {ep + 1}/{epochs}: loss {total:.5f}")
    for p in params:
        p.requires_grad_(False)
    return losses


def main(argv=None) -> int:
    from warp_hand.train.run import load_proactive_policy

    from warp_hand.envs import handover_bank

    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("searches", nargs="+", help="grasp_search.py --json files (per-entry searches around a policy)")
    p.add_argument("--out", required=True, metavar="OUT.pt")
    p.add_argument("--epochs", type=int, default=200)
    p.add_argument("--lr", type=float, default=1e-4)
    p.add_argument("--anchor", type=float, default=1.0, help="weight of the brain's own actions where no offset held")
    p.add_argument("--hand", default="soft")
    p.add_argument("--device", default="cpu")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--json", default=None)
    a = p.parse_args(argv)
    if a.epochs < 1 or a.lr <= 0 or a.anchor < 0:
        raise SystemExit("--epochs must be at least 1, --lr positive and --anchor not negative")
    s = grasp_search.read_searches(a.searches)
    bank = handover_bank.load(s["bank"])
    idx, n = s["entries"], len(s["entries"])
    t0 = time.time()
    with tempfile.TemporaryDirectory() as tmp:
        env = grasp_search.replay_env(bank, idx, 1, tmp, a.hand, a.device, a.seed)
        brain = load_proactive_policy(s["policy"], env.obs_dim)
        grasp_search.check_action_count(env, s["offsets"])
        block_of = grasp_search.decision_blocks(env.max_episode_length, s["blocks"])
        record: list = []
        held, _ = grasp_search.episode(env, brain, s["offsets"][:, block_of], record)
        obs, act, live = stack(record)
        held = held.astype(bool)
        mismatch = np.flatnonzero(held != s["best_held"])
        demo = held & s["best_held"]
        own = brain(obs.reshape(-1, obs.shape[-1])).reshape(act.shape)
        target = torch.where(torch.as_tensor(demo)[:, None, None], act, own).clamp(-1.0, 1.0)
        weight = torch.where(torch.as_tensor(demo)[:, None], 1.0, a.anchor) * live
        keep = weight.reshape(-1) > 0
        print(f"{n} hand-overs replayed: {int(held.sum())} held with the offsets (the search: "
              f"{int(s['best_held'].sum())}, the brain alone: {int(s['brain_held'].sum())}), {int(demo.sum())} "
              f"demonstrations, {len(mismatch)} replays unlike the search", file=sys.stderr, flush=True)
        policy = torch.jit.load(s["policy"], map_location="cpu")  # in eval mode: the normalizer stays as trained
        losses = fit(policy, obs.reshape(-1, obs.shape[-1])[keep], target.reshape(-1, act.shape[-1])[keep],
                     weight.reshape(-1)[keep], a.epochs, a.lr, seed=a.seed,
                     log=lambda m: print(m, file=sys.stderr, flush=True))
        torch.jit.save(policy, a.out)
        clone = load_proactive_policy(a.out, env.obs_dim)  # the clone alone on the hand-overs it was fitted on
        held_by_clone, _ = grasp_search.episode(env, clone, torch.zeros(n, 1, env.num_actions))
        print(f"the clone alone holds {int(held_by_clone.sum())} of them (of the demonstrations: "
              f"{int(held_by_clone[demo].sum())} of {int(demo.sum())})", file=sys.stderr, flush=True)
    note = {"by": "tools/clone_offsets.py", "searches": a.searches, "bank": s["bank"], "entries": idx.tolist(),
            "demonstrations": int(demo.sum()), "anchor": a.anchor, "epochs": a.epochs, "lr": a.lr, "seed": a.seed}
    grasp_search.write_policy_json(s["policy"], a.out, "cloned", note)
    out = {**note, "held_replayed": int(held.sum()), "held_by_search": int(s["best_held"].sum()),
           "held_by_clone": int(held_by_clone.sum()), "held_by_clone_of_demonstrations": int(held_by_clone[demo].sum()),
           "brain_held": int(s["brain_held"].sum()), "replay_mismatch": idx[mismatch].tolist(),
           "decisions": int(keep.sum()), "loss_first": losses[0], "loss_last": losses[-1],
           "wall_s": round(time.time() - t0, 1)}
    grasp_search.report(out, a.json)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
