"""How a proactive brain loses the objects it does not hold (issue 5): one round of one episode per env, and for
every episode its fate, from the object's path in the palm frame.

    python tools/why_dropped.py POLICY [--hand soft] [--envs 128] [--config FILE] [--device cpu] [--seed 1]
    python tools/why_dropped.py still ...   (no brain: every action 0, the fingers keep the reset's targets)

Fates (and, for the never-touched, how near the palm centre the object came and whether an outside sensor
touched): held (an inside sensor touches at the end); never_touched (no inside sensor touched at any decision);
lost (touched, then left the 24 cm sphere); loose_at_end (touched, within 24 cm at the end, no inside touch).
For the lost ones (and the never-touched ones that left), the side where the object left: along the palm normal
(back out of the hand, "bounced"), towards the fingertips, towards the wrist, or sideways (thumb / little
finger), from the palm-frame exit point
(the wrist frame: +y from the wrist to the fingers, +z the palm normal, x across the palm). Also the fates
by how far the palm faces up (the world-up component of the palm normal; the env turns the hand about x), by how
far the fingers point up (that of their direction), and by
the direction of the throw's velocity along the palm at the start (towards the fingertips, the wrist, sideways,
or head-on: less than 17 degrees off the palm normal).
"""
from __future__ import annotations

import argparse
import json

import numpy as np
import torch
import warp as wp
from scripted_grasp import by_fingers_up  # tools/ (the script's folder is on the path)

from warp_hand.asset_files import HAND_KINDS
from warp_hand.handover import arrival_direction
from warp_hand.output_dir import write_text_atomic

wp.config.log_level = wp.LOG_WARNING  # no banner or module-load lines on stdout

def exit_side(p: np.ndarray) -> str:
    """The dominant axis of a palm-frame exit offset (from the palm centre)."""
    k = int(np.argmax(np.abs(p)))
    if k == 2:
        return "normal (away from the palm)" if p[2] > 0 else "behind the palm"
    if k == 1:
        return "towards the fingertips" if p[1] > 0 else "towards the wrist"
    return "sideways"


def segment_distance(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """(n,) distance from the origin to each segment a[i] -> b[i] (n, 3)."""
    d = b - a
    t = np.clip(-(a * d).sum(1) / np.maximum((d * d).sum(1), 1e-12), 0.0, 1.0)
    return np.linalg.norm(a + t[:, None] * d, axis=1)


def main(argv=None) -> int:
    from warp_hand.train.config import default_config, load_overrides
    from warp_hand.train.curriculum import ShapeCurriculum
    from warp_hand.train.evaluate import SHAPES
    from warp_hand.train.policy_file import load_policy
    from warp_hand.train.run import make_env

    from warp_hand.rotations import quat_to_matrix
    from warp_hand.scenarios import PALM_CENTRE

    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("policy", help='a proactive policy file, or "still": every action 0 (the reset pose held)')
    p.add_argument("--hand", default="soft", choices=HAND_KINDS)
    p.add_argument("--envs", type=int, default=128)
    p.add_argument("--config", default=None)
    p.add_argument("--device", default="cpu")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--json", default=None)
    a = p.parse_args(argv)
    cfg = load_overrides(default_config("proactive"), a.config)
    env = make_env("proactive", a.envs, a.device, a.seed, a.hand, ShapeCurriculum(starts=(0, 0, 0), lesson=3), {},
                   cfg.env)
    if a.policy == "still":  # the fingers held where the reset put them: what the hand-over alone does
        def act(obs):
            return torch.zeros(obs.shape[0], env.num_actions, device=obs.device)
    else:
        act = load_policy(a.policy, env.obs_dim, env.num_actions, "proactive")
    env.auto_reset = False
    obs = env.reset()["policy"]
    n = a.envs
    touched = np.zeros(n, bool)
    first_touch = np.full(n, -1)
    ended = np.zeros(n, bool)
    fate = np.array([""] * n, dtype=object)
    side = np.array([""] * n, dtype=object)
    lost_at = np.full(n, -1)
    closest = np.full(n, np.inf)  # the object's closest approach to the palm centre [m], along the straight
    # segments between decisions (an object at 5 m/s moves 20 cm a decision: the samples alone miss the approach)
    outside = np.zeros(n, bool)  # an outside sensor (the back of the hand) touched
    rots = [quat_to_matrix(q) for q in env.sim.state.wrist_rot.numpy()]
    up = np.array([R[1, 2] for R in rots])  # palm normal's world up
    fingers_up = np.array([R[1, 1] for R in rots])
    v0 = np.stack([R.T @ v for R, v in zip(rots, env.sim.state.obj_vel.numpy())])
    along = arrival_direction(v0)

    def object_in_palm() -> np.ndarray:  # (n, 3) the object centre relative to the palm centre, in the wrist frame
        s = env.sim.state
        wpos, wrot, opos = s.wrist_pos.numpy(), s.wrist_rot.numpy(), s.obj_pos.numpy()
        return np.stack([quat_to_matrix(wrot[e]).T @ (opos[e] - wpos[e]) - PALM_CENTRE for e in range(n)])

    rel = object_in_palm()
    step = 0
    while not ended.all():
        with torch.inference_mode():
            obs = env.step(act(obs))[0]["policy"]
        step += 1
        counts = env.sim.derived.touch_count.numpy()
        inside = counts[:, :2].sum(1) > 0
        prev, rel = rel, object_in_palm()
        live = ~ended
        closest[live] = np.minimum(closest[live], segment_distance(prev[live], rel[live]))
        outside |= live & (counts[:, 2] > 0)
        new_touch = live & inside & ~touched
        first_touch[new_touch] = step
        touched |= live & inside
        done = env.last_done.cpu().numpy() & live
        held = env.last_flags["held_at_end"].cpu().numpy() & done
        dropped = env.last_flags["dropped"].cpu().numpy() & done
        for e in np.flatnonzero(done):
            if held[e]:
                fate[e] = "held"
            elif not touched[e]:
                fate[e] = "never_touched"
                side[e] = exit_side(rel[e]) if dropped[e] else ""
            elif dropped[e]:
                fate[e] = "lost"
                side[e] = exit_side(rel[e])
                lost_at[e] = step
            else:
                fate[e] = "loose_at_end"
        ended |= done
    shapes = wp.to_torch(env.model.obj_shape).cpu().numpy()
    res = {"policy": a.policy, "hand": a.hand, "envs": n, "config": a.config, "fates": {},
           "first_inside_touch_decision_median": float(np.median(first_touch[first_touch > 0]))
           if (first_touch > 0).any() else None,
           "lost_decision_quartiles": [float(x) for x in np.percentile(lost_at[lost_at > 0], [25, 50, 75])]
           if (lost_at > 0).any() else None, "decision_s": 1.0 / env.cfg.decision_hz}
    for f in ("held", "never_touched", "lost", "loose_at_end"):
        per = {SHAPES[k]: float((fate[shapes == k] == f).mean()) for k in range(4) if (shapes == k).any()}
        res["fates"][f] = {"all": float((fate == f).mean()), **per}
    res["by_palm_normal_up"] = {}  # the hand is turned about x by up to rot_x_deg: palm up, level or down
    for lo, hi in ((-1.0, -0.3), (-0.3, 0.3), (0.3, 1.0)):
        sel = (up >= lo) & (up < hi)
        if sel.any():
            res["by_palm_normal_up"][f"{lo:+.1f}..{hi:+.1f}"] = {
                "episodes": int(sel.sum()), "held": float((fate[sel] == "held").mean()),
                "lost": float((fate[sel] == "lost").mean())}
    res["by_fingers_up"] = by_fingers_up(fingers_up, fate == "held")  # the fingers' world up at the start
    res["by_arrival_direction"] = {}  # the throw's velocity along the palm, in the wrist frame, at the start
    for d in sorted(set(along)):
        sel = along == d
        res["by_arrival_direction"][d] = {"episodes": int(sel.sum()), "held": float((fate[sel] == "held").mean()),
                                          "lost": float((fate[sel] == "lost").mean())}
    for f in ("lost", "never_touched"):
        key = "lost_exit" if f == "lost" else "never_touched_exit"
        res[key] = {sd or "did not leave": float((side[fate == f] == sd).mean()) for sd in sorted(set(side[fate == f]))}
    nt = fate == "never_touched"  # how near the palm those came: the hand-over's aim, not the fingers'
    res["never_touched_closest_cm_quartiles"] = [float(x) for x in np.percentile(100 * closest[nt], [25, 50, 75])] \
        if nt.any() else None
    res["never_touched_outside_touch"] = float(outside[nt].mean()) if nt.any() else None
    res["touched_closest_cm_median"] = float(np.median(100 * closest[~nt])) if (~nt).any() else None
    res["fate_by_env"] = [str(f) for f in fate]  # runs with the same --envs line up
    if hasattr(env, "bank_entry"):  # each env's hand-over (its index in the bank's file): with "in_order" and the
        # reset after make_env's own, env e replays entry (e + envs) mod N (session 48), not entry e
        res["bank_entry_by_env"] = [int(i) for i in env.bank_entry.cpu()]
    print(json.dumps({k: v for k, v in res.items() if k not in ("fate_by_env", "bank_entry_by_env")}, indent=1))
    if a.json:
        write_text_atomic(a.json, json.dumps(res, indent=1))  # through a rename: never half a file
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
