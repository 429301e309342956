"""How much a scripted finger controller holds in the proactive environment (issue 5): a probe of what the hand
and its physics allow, against which a trained brain's figures can be read.

    python tools/scripted_grasp.py [--hand soft] [--envs 256] [--config FILE] [--seed 1] [--json OUT]
                                   [--cup NAME=DEG,...] [--close NAME=DEG,...] [--close-after N] [--close-steps K]

The controller needs the environment's signed actions (`"signed_actions": true` in the config's "env"): each
action moves its DOF's target by a x 60 degrees. At the first decision it sets the targets of --cup (degrees from
the start pose; one decision moves at most 60); once an inside sensor has touched (or from decision
--close-after, if given) it moves the targets of --close by DEG / K a decision for K decisions. Every DOF named
must be one of Table 5.1's 17 action DOFs. Prints the held rate overall, per shape and by the fingers' tilt at
the start (the world-up component of their direction) and by the throw's direction along the palm
(deterministic).
"""
from __future__ import annotations

import argparse
import json

import numpy as np
import torch
import warp as wp

wp.config.log_level = wp.LOG_WARNING


def parse_pose(text: str | None) -> dict[str, float]:
    """'IndexMCP.x=40,TMC.y=30' -> {name: degrees}."""
    if not text:
        return {}
    out = {}
    for item in text.split(","):
        name, _, deg = item.partition("=")
        if not deg:
            raise SystemExit(f"--cup/--close: expected NAME=DEG, got {item!r}")
        out[name.strip()] = float(deg)
    return out


def action_vector(names: list[str], pose: dict[str, float], strength_deg: float) -> np.ndarray:
    """The signed action (num_actions,) that moves each named DOF's target by its degrees."""
    a = np.zeros(len(names), np.float32)
    for name, deg in pose.items():
        if name not in names:
            raise SystemExit(f"{name!r} is not an action DOF; the actions move {', '.join(names)}")
        a[names.index(name)] = deg / strength_deg
    if np.abs(a).max(initial=0.0) > 1.0:
        raise SystemExit(f"one decision moves a target by at most {strength_deg:g} degrees")
    return a


def run(hand: str, envs: int, config: str | None, seed: int, cup: dict, close: dict, close_after: int | None,
        close_steps: int, device: str = "cpu") -> dict:
    from warp_hand.train.config import default_config, load_overrides
    from warp_hand.train.curriculum import ShapeCurriculum
    from warp_hand.train.evaluate import SHAPES
    from warp_hand.train.run import make_env

    from warp_hand.handover import arrival_direction
    from warp_hand.rotations import quat_to_matrix

    cfg = load_overrides(default_config("proactive"), config)
    if not cfg.env.get("signed_actions", False):
        raise SystemExit("the scripted controller needs signed actions: give a config with \"signed_actions\": true")
    env = make_env("proactive", envs, device, seed, hand, ShapeCurriculum(starts=(0, 0, 0), lesson=3), {}, cfg.env)
    names = [a["dof"] for a in env.model.spec.actions][: env.num_actions]
    strength = env.cfg.action_strength_deg
    a_cup = torch.as_tensor(action_vector(names, cup, strength))
    a_close = torch.as_tensor(action_vector(names, {k: v / close_steps for k, v in close.items()}, strength))
    env.auto_reset = False
    env.reset()
    n = envs
    rots = np.stack([quat_to_matrix(q) for q in env.sim.state.wrist_rot.numpy()])
    fingers_up = rots[:, 1, 1]
    along = arrival_direction(np.einsum("eji,ej->ei", rots, env.sim.state.obj_vel.numpy()))  # wrist frame
    touched_at = np.full(n, -1)
    ended = np.zeros(n, bool)
    held = np.zeros(n, bool)
    step = 0
    while not ended.all():
        act = torch.zeros(n, env.num_actions)
        if step == 0:
            act[:] = a_cup
        start = touched_at if close_after is None else np.full(n, close_after)
        closing = (start >= 0) & (step >= start) & (step < start + close_steps)
        act[torch.as_tensor(closing)] += a_close
        with torch.inference_mode():
            env.step(act.to(env.device))
        step += 1
        inside = env.sim.derived.touch_count.numpy()[:, :2].sum(1) > 0
        touched_at[(touched_at < 0) & inside & ~ended] = step
        done = env.last_done.cpu().numpy() & ~ended
        held |= env.last_flags["held_at_end"].cpu().numpy() & done
        ended |= done
    shapes = wp.to_torch(env.model.obj_shape).cpu().numpy()
    return {"held": float(held.mean()), "never_touched": float((touched_at < 0).mean()),
            **{SHAPES[k]: float(held[shapes == k].mean()) for k in range(4) if (shapes == k).any()},
            "by_fingers_up": by_fingers_up(fingers_up, held),
            "by_arrival_direction": {d: {"episodes": int((along == d).sum()), "held": float(held[along == d].mean())}
                                     for d in sorted(set(along))}}


FINGER_BINS = ((-1.0, -0.4), (-0.4, -0.15), (-0.15, 0.15), (0.15, 0.4), (0.4, 1.01))
"""Bins of the world-up component of the fingers' direction at the start (1: fingertips straight up)."""


def by_fingers_up(up: np.ndarray, held: np.ndarray) -> dict:
    """Held share and episode count per FINGER_BINS bin."""
    out = {}
    for lo, hi in FINGER_BINS:
        sel = (up >= lo) & (up < hi)
        if sel.any():
            out[f"{lo:+.2f}..{min(hi, 1.0):+.2f}"] = {"episodes": int(sel.sum()), "held": float(held[sel].mean())}
    return out


def main(argv=None) -> int:
    from warp_hand.asset_files import HAND_KINDS
    from warp_hand.output_dir import write_text_atomic

    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--hand", default="soft", choices=HAND_KINDS)
    p.add_argument("--envs", type=int, default=256)
    p.add_argument("--config", default="train/configs/proactive_pipeline_palm_up_signed.json")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--cup", default=None)
    p.add_argument("--close", default=None)
    p.add_argument("--close-after", type=int, default=None)
    p.add_argument("--close-steps", type=int, default=3)
    p.add_argument("--device", default="cpu")
    p.add_argument("--json", default=None)
    a = p.parse_args(argv)
    res = run(a.hand, a.envs, a.config, a.seed, parse_pose(a.cup), parse_pose(a.close), a.close_after,
              a.close_steps, a.device)
    res.update(cup=a.cup, close=a.close, close_after=a.close_after, close_steps=a.close_steps, config=a.config,
               hand=a.hand, envs=a.envs, seed=a.seed)
    print(json.dumps(res))
    if a.json:
        write_text_atomic(a.json, json.dumps(res, indent=1))  # through a rename: never half a file
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
