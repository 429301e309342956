"""Behaviour cloning from the grasp search (issue 5): fine-tune a proactive policy towards the motions
tools/grasp_search.py found.

    python tools/clone_offsets.py GRASP.json [GRASP.json ...] --out OUT.pt [--epochs 200] [--lr 1e-4]
                                  [--anchor 1.0] [--anchor-entries 256] [--noise-copies 8 --noise-sigma 0.05]
                                  [--device cpu] [--json REPORT]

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

--noise-copies K --noise-sigma S (session 31; DART, Laskey et al. 2017): each hand-over is replayed K times, the
first as above and the others with fresh N(0, S) noise added to every played action; the recorded action is the
one meant (the brain's plus the offset, without the noise). Every copy that held, of a hand-over whose noiseless
replay held, is a demonstration: the network then also sees states off the demonstrated course, each with the
action that the closed loop took there. All copies of the other hand-overs are anchors. The check against the
search and `held_by_clone` read the noiseless first copies.

--anchor-entries N (session 31) adds the brain replaying N more of the bank's hand-overs (the first N not
searched), its own actions the targets at weight --anchor: the fit is then held to the brain over states the
searched hand-overs do not reach (a fit to 24 hand-overs alone lost a third of the held-out holds, session 31).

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


def broad_anchor(bank: dict, searched: np.ndarray, count: int, brain, anchor: float, folder: str, hand: str,
                 device: str, seed: int):
    """(obs, the brain's own action, weight anchor) at every live decision of the brain replaying the first count
    of the bank's hand-overs that were not searched: a hold on the fit's other rows, over states the demonstrations
    do not reach."""
    others = np.setdiff1d(np.arange(len(bank["shape"])), searched)[:count]
    if len(others) < count:
        raise SystemExit(f"--anchor-entries {count}: the bank has only {len(others)} hand-overs besides the searched")
    os.makedirs(folder, exist_ok=True)
    env = grasp_search.replay_env(bank, others, 1, folder, hand, device, seed)
    record: list = []
    grasp_search.episode(env, brain, torch.zeros(len(others), 1, env.num_actions), record)
    obs, act, live = stack(record)
    keep = live.reshape(-1)
    print(f"anchored on {len(others)} more hand-overs ({int(keep.sum())} decisions)", file=sys.stderr, flush=True)
    return (obs.reshape(-1, obs.shape[-1])[keep], act.reshape(-1, act.shape[-1])[keep].clamp(-1.0, 1.0),
            torch.full((int(keep.sum()),), anchor))


def main(argv=None) -> int:
    from warp_hand.train.policy_file import load_proactive_policy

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
    p.add_argument("--anchor-entries", type=int, default=0, metavar="N",
                   help="also anchor the brain's own actions on N more of the bank's hand-overs (not searched ones)")
    p.add_argument("--noise-copies", type=int, default=1,
                   help="replays per hand-over: the first without noise, the others with --noise-sigma (DART)")
    p.add_argument("--noise-sigma", type=float, default=0.0)
    p.add_argument("--json", default=None)
    a = p.parse_args(argv)
    if a.epochs < 1 or a.lr <= 0 or a.anchor < 0:
        raise SystemExit("--epochs must be at least 1, --lr positive and --anchor not negative")
    if a.anchor_entries < 0:
        raise SystemExit("--anchor-entries must not be negative")
    if a.noise_copies < 1 or a.noise_sigma < 0.0 or (a.noise_copies > 1) != (a.noise_sigma > 0.0):
        raise SystemExit("--noise-copies above 1 and --noise-sigma above 0 go together")
    s = grasp_search.read_searches(a.searches)
    bank = handover_bank.load(s["bank"])
    idx, n, k = s["entries"], len(s["entries"]), a.noise_copies
    t0 = time.time()
    with tempfile.TemporaryDirectory() as tmp:
        env = grasp_search.replay_env(bank, idx, k, tmp, a.hand, a.device, a.seed)
        brain = load_proactive_policy(s["policy"], env.obs_dim)
        grasp_search.check_action_count(env, s["offsets"])
        block_of = grasp_search.decision_blocks(env.max_episode_length, s["blocks"])
        record: list = []
        delta = s["offsets"][:, block_of].repeat_interleave(k, 0)
        gen = torch.Generator().manual_seed(a.seed)
        noise = a.noise_sigma * torch.randn(delta.shape, generator=gen)
        noise.view(n, k, *delta.shape[1:])[:, 0] = 0.0  # each hand-over's first copy: the offsets alone
        copies, _ = grasp_search.episode(env, brain, delta, record, noise if k > 1 else None)
        obs, act, live = stack(record)
        copies = copies.astype(bool).reshape(n, k)
        held = copies[:, 0]
        mismatch = np.flatnonzero(held != s["best_held"])
        demo = held & s["best_held"]
        # the demonstrations: every copy of those that held (the noisy ones show how to come back on course)
        demo_rows = torch.as_tensor((copies & demo[:, None]).reshape(-1))
        anchor_rows = torch.as_tensor(np.repeat(~demo, k))
        own = brain(obs.reshape(-1, obs.shape[-1])).reshape(act.shape)
        target = torch.where(demo_rows[:, None, None], act, own).clamp(-1.0, 1.0)
        weight = (demo_rows.float() + a.anchor * anchor_rows.float())[:, None] * live
        keep = weight.reshape(-1) > 0
        print(f"{n} hand-overs replayed: {int(held.sum())} held with the offsets (the search: "
              f"{int(s['best_held'].sum())}, the brain alone: {int(s['brain_held'].sum())}), {int(demo.sum())} "
              f"demonstrations ({int(demo_rows.sum())} episodes), {len(mismatch)} replays unlike the search",
              file=sys.stderr, flush=True)
        rows = (obs.reshape(-1, obs.shape[-1])[keep], target.reshape(-1, act.shape[-1])[keep], weight.reshape(-1)[keep])
        if a.anchor_entries:
            more = broad_anchor(bank, idx, a.anchor_entries, brain, a.anchor, os.path.join(tmp, "anchor"), a.hand,
                                a.device, a.seed)
            rows = [torch.cat(pair) for pair in zip(rows, more)]
        policy = torch.jit.load(s["policy"], map_location="cpu")  # in eval mode: the normalizer stays as trained
        losses = fit(policy, *rows, a.epochs, a.lr, seed=a.seed, log=lambda m: print(m, file=sys.stderr, flush=True))
        torch.jit.save(policy, a.out)
        clone = load_proactive_policy(a.out, env.obs_dim)  # the clone alone on the hand-overs it was fitted on
        held_by_clone, _ = grasp_search.episode(env, clone, torch.zeros(n * k, 1, env.num_actions))
        held_by_clone = held_by_clone.astype(bool).reshape(n, k)[:, 0]
        print(f"the clone alone holds {int(held_by_clone.sum())} of them (of the demonstrations: "
              f"{int(held_by_clone[demo].sum())} of {int(demo.sum())})", file=sys.stderr, flush=True)
    note = {"by": "tools/clone_offsets.py", "searches": a.searches, "bank": s["bank"], "entries": idx.tolist(),
            "demonstrations": int(demo.sum()), "demonstration_episodes": int(demo_rows.sum()),
            "noise_copies": k, "noise_sigma": a.noise_sigma, "anchor": a.anchor, "anchor_entries": a.anchor_entries,
            "epochs": a.epochs, "lr": a.lr, "seed": a.seed}
    grasp_search.write_policy_json(s["policy"], a.out, "cloned", note)
    out = {**note, "held_replayed": int(held.sum()), "held_by_search": int(s["best_held"].sum()),
           "held_by_clone": int(held_by_clone.sum()), "held_by_clone_of_demonstrations": int(held_by_clone[demo].sum()),
           "brain_held": int(s["brain_held"].sum()), "replay_mismatch": idx[mismatch].tolist(),
           "decisions": int(keep.sum()), "rows_fitted": len(rows[0]), "loss_first": losses[0], "loss_last": losses[-1],
           "wall_s": round(time.time() - t0, 1)}
    grasp_search.report(out, a.json)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
