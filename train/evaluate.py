"""Deterministic evaluation of a trained policy in its environment: success per shape over finished episodes.

Success is the learner's episode flag: palm_hit (reactive), held_at_end (proactive, timing). The policy
file is the TorchScript policy.pt that training exports (the mean action, no exploration noise). With
--noise-std S the actions get Gaussian noise of std S (seeded), as in training's rollouts with the std capped
at S: what the learner's own episodes look like. With --noise-from CHECKPOINT the noise has that training
checkpoint's learned std, action by action (its cap, max_noise_std, applied): the rollouts of the run it came
from. A learned std is far from uniform (session 38: the shipped soft brain's is 0.02-0.14 on four actions and about
1.2 on eleven), so no one --noise-std stands for it."""
from __future__ import annotations

import numpy as np
import torch

from warp_hand.asset_files import HAND_KINDS
from warp_hand.evaluation import SHAPES, arm_jitter, play_rounds

from .curriculum import ShapeCurriculum
from .policy_file import load_policy
from .run import make_env

SUCCESS = {"reactive": "palm_hit", "proactive": "held_at_end", "timing": "held_at_end"}


def _shapes(env, learner: str) -> torch.Tensor:
    import warp as wp

    if learner == "reactive":
        return env.shape.clone()
    if learner == "timing":
        return env.reactive_env.shape.clone()
    return wp.to_torch(env.model.obj_shape).long().clone()


def _noisy(act, std: float | torch.Tensor, seed: int):
    gen = torch.Generator().manual_seed(seed)

    def noisy(obs):
        a = act(obs)
        return a + (std * torch.randn(a.shape, generator=gen)).to(a.device)  # std: a float, or one per action
    return noisy


def learned_std(path: str, learner: str) -> torch.Tensor:
    """A training checkpoint's exploration std, one per action: its actor's std_param within the range rsl-rl
    clamps it to (at least 1e-6, at most the run's max_noise_std where that is set)."""
    from .run import load_checkpoint

    ckpt = load_checkpoint(path, learner)
    infos, actor = ckpt["infos"], ckpt["actor_state_dict"]
    if "distribution.std_param" not in actor:
        raise ValueError(f"checkpoint {path!r} has no learned std (distribution.std_param)")
    cap = float(infos["meta"].get("ppo", {}).get("max_noise_std", 0.0))
    return actor["distribution.std_param"].detach().float().clamp(1e-6, cap if cap > 0.0 else None)


def evaluate(learner: str, policy_path: str, num_envs: int = 256, episodes: int = 1024, device: str = "cpu",
             hand: str = "soft", seed: int = 1, env_overrides: dict | None = None, policies: dict | None = None,
             max_steps: int = 100_000, noise_std: float | torch.Tensor = 0.0) -> dict:
    """{"success": overall share, "episodes": n, "per_shape": {shape: {"episodes", "success"}}} over rounds of
    num_envs episodes, one per env, until at least `episodes` (all four shapes thrown; the seed differs from
    training's default 0, so the throws are new). noise_std: one std for every action, or one per action."""
    env = make_env(learner, num_envs, device, seed, hand, ShapeCurriculum(starts=(0, 0, 0), lesson=3), policies or {},
                   env_overrides)
    act = load_policy(policy_path, env.obs_dim, env.num_actions, learner)
    std = torch.as_tensor(noise_std, dtype=torch.float32)
    if std.ndim and std.shape != (env.num_actions,):
        raise ValueError(f"noise std for {tuple(std.shape)} actions; the {learner} policy has {env.num_actions}")
    noisy = bool((std > 0.0).any())
    if noisy:
        act = _noisy(act, std, seed)
    flag = SUCCESS[learner]
    count = np.zeros(4, dtype=int)
    wins = np.zeros(4, dtype=int)
    angles, speeds, jitters = [], [], []
    bank = getattr(env, "bank", None)
    pairs = np.zeros((2, 2), dtype=int)  # [held in the pipeline, held here] over the bank's replayed entries
    for steps in play_rounds(env, act, episodes, max_steps):
        ok = np.zeros(num_envs, bool)
        angle = np.full(num_envs, np.nan)
        speed = np.full(num_envs, np.nan)
        if learner == "reactive":  # every episode starts in the start pose
            arm_q = [np.tile(np.radians(env.cfg.start_pose_deg), (num_envs, 1))]
        for live, new in steps:
            hit = new & env.last_flags[flag].cpu().numpy()
            ok |= hit
            if learner == "reactive":  # off head-on at the palm hit [deg] (Section 6.7), the arm's jitter
                angle = np.where(hit, 180.0 - env.last_angle.cpu().numpy(), angle)
                speed = np.where(hit, env.hit_rel_speed.cpu().numpy(), speed)
                arm_q.append(np.where(live[:, None], env.q.cpu().numpy(), np.nan))
        if learner == "reactive":
            jitters.append(arm_jitter(np.array(arm_q), env.dt))
        shapes = _shapes(env, learner).cpu().numpy()  # the round's throws (no auto-reset within a round)
        if bank is not None:
            np.add.at(pairs, (bank.held_in_file[env.bank_entry].cpu().numpy().astype(int), ok.astype(int)), 1)
        angles.append(angle[ok])
        speeds.append(speed[ok])
        count += np.bincount(shapes, minlength=4)
        wins += np.bincount(shapes[ok], minlength=4)
    per = {SHAPES[k]: {"episodes": int(count[k]), "success": float(wins[k]) / max(int(count[k]), 1)}
           for k in range(4) if count[k] > 0}
    res = {"learner": learner, "policy": policy_path, "episodes": int(count.sum()),
           "success": float(wins.sum()) / max(int(count.sum()), 1), "per_shape": per}
    if noisy:
        res["noise_std"] = std.tolist()
    if bank is not None:  # a recorded hand-over bank: here against the pipeline that recorded it, throw by throw
        res["bank"] = {"file": bank.path, "entries": bank.size, "held_here_and_in_pipeline": int(pairs[1, 1]),
                       "held_here_only": int(pairs[0, 1]), "held_in_pipeline_only": int(pairs[1, 0]),
                       "held_in_neither": int(pairs[0, 0]), "pipeline_held": float(pairs[1].sum() / pairs.sum())}
    if learner == "reactive":
        a = np.concatenate(angles)
        res["arm_jitter_per_s"] = float(np.concatenate(jitters).mean())
        res["hit_angle_off_head_on_deg"] = _mean_median(a)
        res["hit_rel_speed_m_s"] = _mean_median(np.concatenate(speeds))  # the object's, relative to the palm
    return res


def _mean_median(a: np.ndarray) -> dict:
    if not len(a):
        return {"mean": None, "median": None}
    return {"mean": float(a.mean()), "median": float(np.sort(a)[(len(a) - 1) // 2])}


def main(argv=None) -> int:
    import argparse
    import json

    p = argparse.ArgumentParser(prog="python -m warp_hand.train.evaluate", description=__doc__)
    p.add_argument("learner", choices=tuple(SUCCESS))
    p.add_argument("policy", help="policy.pt")
    p.add_argument("--episodes", type=int, default=1024)
    p.add_argument("--num-envs", type=int, default=256)
    p.add_argument("--device", default="cpu")
    p.add_argument("--hand", default="soft", choices=HAND_KINDS)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--env", default=None, metavar="JSON", help='environment overrides, e.g. \'{"route_max": 0.6}\'')
    p.add_argument("--reactive-policy", default=None)
    p.add_argument("--proactive-policy", default=None)
    p.add_argument("--noise-std", type=float, default=0.0,
                   help="Gaussian noise of this std on every action (training's rollouts); default 0: the mean")
    p.add_argument("--noise-from", default=None, metavar="CHECKPOINT",
                   help="noise of this training checkpoint's learned std, action by action (its run's rollouts)")
    a = p.parse_args(argv)
    if a.episodes < 1 or a.num_envs < 1:
        p.error("--episodes and --num-envs must be at least 1")
    if not a.noise_std >= 0.0:
        p.error(f"--noise-std must be >= 0, not {a.noise_std}")
    if a.noise_from and a.noise_std > 0.0:
        p.error("give --noise-std or --noise-from, not both")
    try:
        env = json.loads(a.env) if a.env else None
    except json.JSONDecodeError as exc:
        p.error(f"--env is not valid JSON: {exc}")
    if env is not None and not isinstance(env, dict):
        p.error("--env must be a JSON object of settings")
    import warp as wp

    from warp_hand.cli import _device_ok

    from .policy_file import CheckpointError

    err = _device_ok(a.device)
    if err:
        p.error(err)
    wp.config.log_level = wp.LOG_WARNING  # no banner or module-load lines
    try:
        noise = learned_std(a.noise_from, a.learner) if a.noise_from else a.noise_std
        res = evaluate(a.learner, a.policy, a.num_envs, a.episodes, a.device, a.hand, a.seed, env,
                       {"reactive": a.reactive_policy, "proactive": a.proactive_policy}, noise_std=noise)
    except (ValueError, CheckpointError) as exc:
        p.error(str(exc))
    print(json.dumps(res, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
