"""Which recorded hand-overs any finger controller can hold (issue 5): a cross-entropy search per hand-over.

    python tools/grasp_search.py BANK [--shape sphere] [--count 16] [--first 0] [--candidates 64] [--iters 8]
                                 [--blocks 5] [--policy POLICY] [--signed] [--thumb-x] [--std 0.5] [--sphere-radius R]
                                 [--shared [--write-policy OUT.pt]] [--held-weight 10]
                                 [--noise-copies 4 --noise-sigma 0.05] [--json OUT]

The proactive environment replays bank entries along their recorded wrist paths (as the held-out replays of
TRAINING.md do). For each of --count entries (of --shape, or of any shape, from the --first of them on) it keeps
--candidates envs replaying that entry and searches, by the cross-entropy method, for an open-loop sequence of
action offsets delta[t] (num_actions each): the envs act policy(obs) + delta[t] with --policy
(closed loop, the search starts from that brain: candidates 0 and 1 of the first round are the brain itself), or
delta[t] alone without one. The offsets are held for --blocks equal stretches of the episode (5: one offset per
5 decisions of the 25, 0.2 s). Each round every candidate plays one episode; the score is 10 (--held-weight) x
held at the end + the episode's return; the --elite best set the next mean and spread; the next round's candidate
0 is the best so far and candidate 1 the mean. An entry counts as holdable once any candidate held it.
--sphere-radius R replays the spheres with that radius [m] (objects.json: 0.035; the mass kept, as
tools/sphere_probe.py does): a control, where the brain holds some spheres. The JSON's held_by_start counts
what round 1's candidate 0 held (the brain, or no offsets without --policy), holdable what any candidate held.
--thumb-x gives the search the 18th action, the thumb's TMC.x (ProactiveConfig.thumb_x_action; without --policy,
whose brain has 17).

--shared (session 28) runs one search for all the entries together: candidate c plays the same offsets on every
entry, scored by the sum over the entries; with --blocks 1 its offset is one constant added to every action, which
--write-policy OUT.pt folds into the policy's last bias (a cross-entropy fine-tune of those 17 numbers, aimed at
the held count itself rather than PPO's reward). Check such a policy on hand-overs it was not searched on.

--noise-copies K --noise-sigma S (session 31) scores each candidate on K envs, each with fresh N(0, S) noise on
every action of every decision (as tools/noisy_replay.py plays them), by the mean of their scores: the search then
looks for holds that survive such noise (session 29: those the noiseless search finds are near a coin flip at S =
0.05). A candidate, the brain (held_by_start) and the best count as holding where at least half of the K held;
the JSON's brain_held_rate and best_held_rate give the shares.

What it answers: whether a hand-over the brain drops could be held at all by some finger motion, that is, whether
the proactive brain or the hand-over (the hand, its physics, what the reactive brain delivers) limits the
pipeline's figure. A hand-over the search does not hold may still be holdable (the search is a finite sample); one
it holds is, in this simulator, with the replayed wrist path.
"""
from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))  # the checkout, for train/

import numpy as np  # noqa: E402
import torch  # noqa: E402
import warp as wp  # noqa: E402

from warp_hand.evaluation import SHAPES  # noqa: E402

wp.config.log_level = wp.LOG_WARNING


def pick_entries(bank: dict, shape: str | None, first: int, count: int) -> np.ndarray:
    """Indices (in the file) of count entries of the shape (any with None; "cube,prism": count of each), from the
    first-th of them on."""
    if shape is not None and "," in shape:
        return np.concatenate([pick_entries(bank, s, first, count) for s in shape.split(",")])
    idx = np.arange(len(bank["shape"]))
    if shape is not None:
        idx = idx[bank["shape"] == SHAPES.index(shape)]
    idx = idx[first:first + count]
    if len(idx) == 0:
        raise SystemExit(f"the bank has no entries of {shape or 'any shape'} from the {first}-th on")
    return idx


def repeated_bank(bank: dict, idx: np.ndarray, times: int, path: str) -> None:
    """Write a bank of the entries idx, each repeated `times` times in a row (env e replays entry e // times)."""
    from warp_hand.envs import handover_bank

    rows = np.repeat(idx, times)
    arrays = {k: v[rows] for k, v in bank.items() if k != "path_dt" and np.ndim(v) >= 1}
    if "path_dt" in bank:
        arrays["path_dt"] = bank["path_dt"]
    handover_bank.save(path, arrays)


def decision_blocks(steps: int, blocks: int) -> torch.Tensor:
    """Each of an episode's steps decisions -> its stretch of the episode (of blocks equal ones): the index that
    spreads offsets held per stretch over the decisions."""
    return torch.arange(steps) * blocks // steps


def write_policy_json(policy_path: str, out_path: str, key: str, note: dict) -> None:
    """The JSON beside policy_path (its training record; {} where there is none) with note added under key,
    written beside out_path (OUT.pt -> OUT.json)."""
    from warp_hand.output_dir import write_text_atomic

    meta = os.path.splitext(policy_path)[0] + ".json"
    info = json.load(open(meta)) if os.path.isfile(meta) else {}
    info[key] = note
    write_text_atomic(os.path.splitext(out_path)[0] + ".json", json.dumps(info, indent=1))


def report(out: dict, path: str | None) -> None:
    """out as one JSON line on stdout and, with path, indented into that file."""
    from warp_hand.output_dir import write_text_atomic

    print(json.dumps(out))
    if path:
        write_text_atomic(path, json.dumps(out, indent=1))


def replay_env(bank: dict, idx: np.ndarray, times: int, folder: str, hand: str, device: str, seed: int = 0,
               extra: dict | None = None):
    """The proactive environment (auto reset off) whose env e replays entry idx[e // times] of bank along its
    recorded wrist path, with the env settings extra on top; the repeated bank is written into folder."""
    from warp_hand.train.config import default_config
    from warp_hand.train.curriculum import ShapeCurriculum
    from warp_hand.train.run import make_env

    path = os.path.join(folder, "bank.npz")
    repeated_bank(bank, idx, times, path)
    cfg = {**default_config("proactive").env, "handover_bank": path, "handover_bank_order": "in_order",
           "handover_wrist": "path", **(extra or {})}
    env = make_env("proactive", len(idx) * times, device, seed, hand, ShapeCurriculum(starts=(0, 0, 0), lesson=3),
                   {}, cfg)
    env.auto_reset = False
    return env


def read_searches(paths: list[str]) -> dict:
    """The searches' entries, offsets and results, joined; all must share the bank, policy and blocks."""
    runs = [json.load(open(p)) for p in paths]
    for key in ("bank", "policy", "blocks"):
        values = {str(r.get(key)) for r in runs}
        if len(values) > 1:
            raise SystemExit(f"the searches differ in {key}: {sorted(values)}")
    for p, r in zip(paths, runs):
        if r.get("shared"):
            raise SystemExit(f"{p} is a --shared search: its offsets are one for all entries, not per hand-over")
        if "best_offsets" not in r:
            raise SystemExit(f"{p} has no best_offsets (written by grasp_search.py from session 28 on)")
        if r.get("sphere_radius") is not None:
            raise SystemExit(f"{p} searched with the sphere resized (--sphere-radius); its hand-overs differ")
        if not r.get("policy"):
            raise SystemExit(f"{p} searched without a --policy: there is no brain to fine-tune")
    entries = np.concatenate([np.asarray(r["entries"], dtype=int) for r in runs])
    if len(np.unique(entries)) != len(entries):
        raise SystemExit("an entry is in more than one search")
    return {"bank": runs[0]["bank"], "policy": runs[0]["policy"], "blocks": int(runs[0]["blocks"]),
            "entries": entries,
            "offsets": torch.tensor(np.concatenate([np.asarray(r["best_offsets"], dtype=np.float32) for r in runs])),
            "best_held": np.concatenate([np.asarray(r["best_held"], dtype=bool) for r in runs]),
            "brain_held": np.concatenate([np.asarray(r["brain_held"], dtype=bool) for r in runs])}


def check_action_count(env, offsets: torch.Tensor) -> None:
    """Stop with a message where the searches' offsets (entry, block, A) do not fit env's actions (another hand)."""
    if env.num_actions != offsets.shape[2]:
        raise SystemExit(f"the searches' offsets have {offsets.shape[2]} actions, the environment "
                         f"{env.num_actions} (searched with another --hand?)")


def episode(env, policy, delta: torch.Tensor, record: list | None = None,
            noise: torch.Tensor | None = None) -> tuple[np.ndarray, np.ndarray]:
    """One episode in every env with actions policy(obs) + delta[:, t] (delta (env, T, A)), plus noise[:, t] where
    given (its shape); held at the end and the return (rewards summed until each env's episode ended). With record,
    (obs, action meant, live) of every decision is appended to it (on the CPU; the action without the noise; live:
    the env's episode had not ended before it)."""
    n = env.num_envs
    obs = env.reset()["policy"]
    ended = torch.zeros(n, dtype=torch.bool)
    held = torch.zeros(n, dtype=torch.bool)
    ret = torch.zeros(n)
    t = 0
    delta = delta.to(env.device)
    zero = torch.zeros(n, env.num_actions, device=env.device)
    while not ended.all():
        base = policy(obs) if policy is not None else zero
        k = min(t, delta.shape[1] - 1)
        action = base + delta[:, k]
        live = ~ended
        if record is not None:
            record.append((obs.cpu().clone(), action.cpu().clone(), live.clone()))
        if noise is not None:
            action = action + noise[:, min(t, noise.shape[1] - 1)].to(env.device)
        with torch.inference_mode():
            out, reward, _, _ = env.step(action)
        obs = out["policy"]
        ret += torch.where(live, reward.cpu(), torch.zeros(n))
        done = env.last_done.cpu() & live
        held |= env.last_flags["held_at_end"].cpu() & done
        ended |= done
        t += 1
    return held.numpy(), ret.numpy()


def search(env, policy, entries: int, candidates: int, iters: int, elite: int, std: float, blocks: int, seed: int,
           log=print, shared: bool = False, held_weight: float = 10.0, copies: int = 1, noise: float = 0.0) -> dict:
    """The cross-entropy search of the module's docstring over env (entries x candidates x copies envs, entry-major,
    then candidate-major): one search per entry, or with shared one offset sequence for all entries at once
    (candidate c plays the same offsets on every entry; its score is the sum over the entries). Each candidate is
    played by copies envs, each with fresh N(0, noise) on every action of every decision; its score is the mean
    over them, and it counts as holding where at least half of them held (held_rate: the share)."""
    gen = torch.Generator().manual_seed(seed)
    steps, a = env.max_episode_length, env.num_actions
    block_of = decision_blocks(steps, blocks)
    groups = 1 if shared else entries  # searches run side by side
    group = np.zeros(entries, dtype=int) if shared else np.arange(entries)  # each entry's search
    mean = torch.zeros(groups, blocks, a)
    spread = torch.full((groups, blocks, a), std)
    best_delta = torch.zeros(groups, blocks, a)
    best = torch.full((groups,), -float("inf"))
    best_held = np.zeros(entries, dtype=bool)  # each entry under its group's best offsets so far
    best_rate = np.zeros(entries)
    first_held = np.full(entries, -1)
    brain_held = brain_rate = replay_agrees = None
    for it in range(iters):
        delta = (mean[:, None] + torch.randn(groups, candidates, blocks, a, generator=gen) * spread[:, None])
        delta = delta.clamp(-2.0, 2.0)
        delta[:, 0], delta[:, 1] = best_delta, mean
        played = delta[group][:, :, block_of].repeat_interleave(copies, 1).reshape(entries * candidates * copies,
                                                                                   steps, a)
        if noise > 0.0:
            played = played + noise * torch.randn(played.shape, generator=gen)
        held, ret = episode(env, policy, played)
        rate = held.reshape(entries, candidates, copies).mean(2)
        held = rate >= 0.5
        score = torch.as_tensor(held_weight * rate + ret.reshape(entries, candidates, copies).mean(2),
                                dtype=torch.float32)
        if it == 0:  # candidates 0 and 1 both play the start (the brain, or no offsets): a replay is deterministic
            brain_held, brain_rate = held[:, 0].copy(), rate[:, 0].copy()
            replay_agrees = (bool((held[:, 0] == held[:, 1]).all() and torch.equal(score[:, 0], score[:, 1]))
                             if noise == 0.0 else None)  # with noise the two play different draws
        first_held[(first_held < 0) & held.any(1)] = it
        if shared:
            score = score.sum(0, keepdim=True)
        top = score.topk(elite, dim=1).indices  # (groups, elite)
        chosen = torch.gather(delta, 1, top[:, :, None, None].expand(-1, -1, blocks, a))
        mean = chosen.mean(1)
        spread = (0.5 * spread + 0.5 * chosen.std(1)).clamp(min=0.05)
        round_best = score.max(1).values
        better = round_best > best
        best = torch.where(better, round_best, best)
        best_delta[better] = chosen[better, 0]
        pick = (np.arange(entries), top[:, 0].numpy()[group])  # each search's best of this round
        best_held = np.where(better.numpy()[group], held[pick], best_held)
        best_rate = np.where(better.numpy()[group], rate[pick], best_rate)
        log(f"round {it + 1}/{iters}: holdable {int((first_held >= 0).sum())}/{entries}, "
            f"held this round {int(held.any(1).sum())}, by the best so far {int(best_held.sum())}")
    return {"brain_held": brain_held, "first_held_round": first_held, "replay_agrees": replay_agrees,
            "best_delta": best_delta, "best_held": best_held, "brain_rate": brain_rate, "best_rate": best_rate}


def fold_output_bias(policy_path: str, bias, out_path: str, note: dict) -> None:
    """policy_path's TorchScript policy with bias (num_actions,) added to its last layer's bias (the offset the
    shared search found, played at every decision, is then the policy's own output), written to out_path, and the
    JSON beside the policy copied beside it with note added as "output_bias"."""
    policy = torch.jit.load(policy_path, map_location="cpu")
    last = [p for n, p in policy.named_parameters() if n.endswith("bias")][-1]
    bias = torch.as_tensor(bias, dtype=last.dtype)
    if last.shape != bias.shape:
        raise SystemExit(f"the policy's last bias has shape {tuple(last.shape)}, the offsets {tuple(bias.shape)}")
    with torch.no_grad():
        last += bias
    torch.jit.save(policy, out_path)
    write_policy_json(policy_path, out_path, "output_bias", {**note, "bias": [round(float(b), 6) for b in bias]})


def main(argv=None) -> int:
    from warp_hand.train.policy_file import load_proactive_policy

    from warp_hand.envs import handover_bank
    from warp_hand.envs.proactive import num_actions

    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("bank")
    p.add_argument("--shape", default=None, help=f"one of {', '.join(SHAPES)}, or several with commas")
    p.add_argument("--first", type=int, default=0)
    p.add_argument("--count", type=int, default=16)
    p.add_argument("--candidates", type=int, default=64)
    p.add_argument("--elite", type=int, default=8)
    p.add_argument("--iters", type=int, default=8)
    p.add_argument("--std", type=float, default=0.5, help="the first round's spread of the offsets")
    p.add_argument("--blocks", type=int, default=5, help="stretches of the episode with one offset each")
    p.add_argument("--policy", default=None, help="a proactive policy.pt to search offsets around")
    p.add_argument("--signed", action="store_true", help="signed actions (ProactiveConfig.signed_actions)")
    p.add_argument("--thumb-x", action="store_true", help="the 18th action (ProactiveConfig.thumb_x_action)")
    p.add_argument("--hand", default="soft")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--device", default="cpu")
    p.add_argument("--sphere-radius", type=float, default=None)
    p.add_argument("--held-weight", type=float, default=10.0, help="the score's weight of held at the end")
    p.add_argument("--noise-copies", type=int, default=1,
                   help="envs per candidate, each with fresh action noise (--noise-sigma); scored by their mean")
    p.add_argument("--noise-sigma", type=float, default=0.0, help="std of the noise on every action and decision")
    p.add_argument("--shared", action="store_true", help="one offset sequence for all the entries (module docstring)")
    p.add_argument("--write-policy", default=None, metavar="OUT.pt",
                   help="with --shared, --blocks 1 and --policy: the policy with the best offset in its output bias")
    p.add_argument("--json", default=None)
    a = p.parse_args(argv)
    if a.sphere_radius is not None:
        from sphere_probe import patch_sphere  # tools/ (the script's folder is on the path)

        patch_sphere(a.sphere_radius, 1.0)
    if a.elite < 2 or a.elite > a.candidates:
        raise SystemExit("--elite must be between 2 and --candidates")
    if a.thumb_x and a.policy:
        raise SystemExit("--thumb-x searches without a --policy (the shipped brains have 17 actions)")
    if a.blocks < 1:
        raise SystemExit("--blocks must be at least 1")
    if a.noise_copies < 1 or a.noise_sigma < 0.0:
        raise SystemExit("--noise-copies must be at least 1 and --noise-sigma not negative")
    if a.noise_copies > 1 and a.noise_sigma == 0.0:
        raise SystemExit("--noise-copies above 1 needs a --noise-sigma above 0 (the copies would play alike)")
    if a.write_policy and not (a.shared and a.blocks == 1 and a.policy):
        raise SystemExit("--write-policy needs --shared, --blocks 1 and a --policy (one offset for every decision)")
    for name in a.shape.split(",") if a.shape else ():
        if name not in SHAPES:
            raise SystemExit(f"--shape {name!r} is not one of {', '.join(SHAPES)}")
    bank = handover_bank.load(a.bank)
    if "palm_vel" not in bank:
        raise SystemExit(f"{a.bank!r} has no wrist path (format 2, `warp-hand handover --record`)")
    idx = pick_entries(bank, a.shape, a.first, a.count)
    t0 = time.time()
    with tempfile.TemporaryDirectory() as tmp:
        extra = {"signed_actions": True} if a.signed else {}
        if a.thumb_x:
            extra["thumb_x_action"] = True
        per_entry = a.candidates * a.noise_copies
        env = replay_env(bank, idx, per_entry, tmp, a.hand, a.device, a.seed, extra)
        policy = load_proactive_policy(a.policy, env.obs_dim) if a.policy else None
        if policy is not None and env.num_actions != num_actions(policy.env_overrides):
            raise SystemExit("the policy's action count does not match the environment's")
        env.reset()
        order = env.bank_entry.cpu().numpy()  # which repeated row each env replays: must be entry-major
        if not (order // per_entry == np.arange(env.num_envs) // per_entry).all():
            raise SystemExit("the environment does not replay the entries in the order written")
        res = search(env, policy, len(idx), a.candidates, a.iters, a.elite, a.std, a.blocks, a.seed,
                     log=lambda s: print(s, file=sys.stderr, flush=True), shared=a.shared,
                     held_weight=a.held_weight, copies=a.noise_copies, noise=a.noise_sigma)
    shapes = bank["shape"][idx]
    held_by_bank = bank["held"][idx].astype(bool)
    holdable = res["first_held_round"] >= 0
    out = {"bank": a.bank, "entries": idx.tolist(), "shape": a.shape, "candidates": a.candidates, "iters": a.iters,
           "elite": a.elite, "std": a.std, "blocks": a.blocks, "held_weight": a.held_weight, "policy": a.policy,
           "signed": a.signed, "thumb_x": a.thumb_x, "seed": a.seed, "sphere_radius": a.sphere_radius,
           "wall_s": round(time.time() - t0, 1),
           "replay_agrees": res["replay_agrees"], "held_when_recorded": int(held_by_bank.sum()),
           "held_by_start": int(res["brain_held"].sum()), "holdable": int(holdable.sum()), "count": len(idx),
           "per_shape": {}, "first_held_round": res["first_held_round"].tolist(),
           "brain_held": res["brain_held"].astype(int).tolist(), "shared": a.shared,
           "best_held": res["best_held"].astype(int).tolist(), "noise_copies": a.noise_copies,
           "noise_sigma": a.noise_sigma, "brain_held_rate": np.round(res["brain_rate"], 4).tolist(),
           "best_held_rate": np.round(res["best_rate"], 4).tolist(),
           "best_offsets": np.round(res["best_delta"].numpy(), 5).tolist()}
    for k, name in enumerate(SHAPES):
        sel = shapes == k
        if sel.any():
            out["per_shape"][name] = {"count": int(sel.sum()), "held_by_start": int(res["brain_held"][sel].sum()),
                                      "holdable": int(holdable[sel].sum()),
                                      "held_by_best": int(res["best_held"][sel].sum())}
    if a.write_policy:
        fold_output_bias(a.policy, res["best_delta"][0, 0], a.write_policy,
                         {"by": "tools/grasp_search.py --shared --blocks 1", "bank": a.bank, "entries": idx.tolist(),
                          "candidates": a.candidates, "iters": a.iters, "elite": a.elite, "std": a.std, "seed": a.seed,
                          "held_weight": a.held_weight,
                          "held_by_start": int(res["brain_held"].sum()), "held_by_best": int(res["best_held"].sum())})
    report(out, a.json)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
