"""Metrics of the thesis's experiments (Chapter 6) for a proactive brain in its environment.

Per episode (one per env and round, the same throws for every brain at a given seed):
- success: an inside sensor touches the object at the episode's end (held_at_end);
- held_s: time with an inside sensor active; first_contact_s: first decision with any sensor active;
- slip_mm: how far the object moves in the palm frame between consecutive decisions while it is held;
- jerk: mean |third difference| of the finger joint angles over decisions [rad/s^3];
- tremble_per_s: sign changes of the finger joint rates per joint and second;
- penetration_mm: deepest overlap of two finger bones of different fingers (exact capsule-capsule distance;
  the simulation has no finger-finger collision, as in the thesis).
Decisions are 40 ms apart (25 Hz), so jerk and trembling are measured at that rate.
Where the arm moves (the whole pipeline, the reactive brain): arm_jitter_per_s (arm_jitter), direction
reversals of the arm's joints per joint and second, at the arm's 60 Hz ticks.
"""
from __future__ import annotations

import math
import warnings

import numpy as np

from .rotations import quat_to_matrix
from .scenarios import PALM_CENTRE

SHAPES = ("sphere", "cube", "capsule", "prism")
METRICS = ("success", "held_s", "first_contact_s", "slip_mm", "jerk", "tremble_per_s", "penetration_mm",
           "arm_jitter_per_s")
ARM_STILL_RAD = math.radians(0.1)
"""An arm joint that moves less than this in a tick counts as still for arm_jitter (neither direction)."""


def _chain_of_bone(spec) -> np.ndarray:
    chain = np.full(spec.num_bones, -1)
    for c, (start, n) in enumerate(zip(spec.chain_start, spec.chain_len)):
        for link in range(start, start + n):
            if spec.link_body[link] >= 0:
                chain[spec.link_body[link]] = c
    return chain


def _segment_distance(p1, d1, p2, d2) -> np.ndarray:
    """Closest distance between segments p1 + s d1 and p2 + t d2, s, t in [0, 1] (arrays (..., 3));
    Ericson, Real-Time Collision Detection, 5.1.9."""
    r = p1 - p2
    a, e = (d1 * d1).sum(-1), (d2 * d2).sum(-1)
    b, c, f = (d1 * d2).sum(-1), (d1 * r).sum(-1), (d2 * r).sum(-1)
    den = a * e - b * b
    s = np.where(den > 1e-12, np.clip((b * f - c * e) / np.where(den > 1e-12, den, 1.0), 0.0, 1.0), 0.0)
    t = (b * s + f) / np.maximum(e, 1e-12)
    a_ = np.maximum(a, 1e-12)
    s = np.where(t < 0, np.clip(-c / a_, 0.0, 1.0), np.where(t > 1, np.clip((b - c) / a_, 0.0, 1.0), s))
    t = np.clip(t, 0.0, 1.0)
    return np.linalg.norm(p1 + d1 * s[..., None] - p2 - d2 * t[..., None], axis=-1)


def _penetration(P, R, spec, pairs) -> np.ndarray:
    """Deepest capsule overlap [m] between the bone pairs, per env. P (env, bones, 3), R (env, bones, 3, 3)."""
    seg = R[..., :, 1] * spec.body_length[None, :, None]  # bone frames: the capsule segment runs along local +y
    a, b = pairs[:, 0], pairs[:, 1]
    d = _segment_distance(P[:, a], seg[:, a], P[:, b], seg[:, b])
    depth = spec.body_radius[a] + spec.body_radius[b] - d
    return np.clip(depth, 0.0, None).max(axis=1)


def _jerk(q: np.ndarray, dt: float) -> np.ndarray:
    """Mean |third difference| / dt^3 of joint angles q (steps, env, dofs), NaN after an episode's end; NaN
    for an env with fewer than 4 steps."""
    if len(q) < 4:
        return np.full(q.shape[1], np.nan)
    with np.errstate(invalid="ignore"), warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # envs whose episode is shorter than 4 decisions
        return np.nanmean(np.abs(np.diff(q, n=3, axis=0)) / dt**3, axis=(0, 2))


def _tremble(q: np.ndarray, qd: np.ndarray, dt: float) -> np.ndarray:
    """Sign changes of the joint rates qd (steps, env, dofs) per joint and second of episode (the steps where
    q is finite)."""
    with np.errstate(invalid="ignore"):
        flips = (np.sign(qd[1:]) * np.sign(qd[:-1]) < 0).sum(0).sum(1)
    steps = np.isfinite(q[:, :, 0]).sum(0)
    return flips / np.maximum(steps * dt, dt) / q.shape[2]


def arm_jitter(q: np.ndarray, dt: float) -> np.ndarray:
    """Direction reversals of the arm joints per joint and second of episode, per env: q (ticks + 1, env,
    joints) [rad] at dt apart, NaN after the env's episode ended. A joint reverses when it moves (at least
    ARM_STILL_RAD in a tick) against its last move; still ticks in between do not reset the direction."""
    dq = np.diff(q, axis=0)
    with np.errstate(invalid="ignore"):
        step = np.where(np.abs(dq) >= ARM_STILL_RAD, np.sign(dq), 0.0)
    last = np.zeros(q.shape[1:])
    flips = np.zeros(q.shape[1:])
    for cur in step:
        moving = cur != 0
        flips += moving & (last != 0) & (cur != last)
        last = np.where(moving, cur, last)
    ticks = np.isfinite(dq[:, :, 0]).sum(0)
    return flips.sum(1) / np.maximum(ticks * dt, dt) / q.shape[2]


def play_rounds(env, act, episodes: int, max_steps: int = 100_000):
    """Rounds of one episode per env until at least `episodes`: the env does not reset finished envs, so no
    round favours short episodes. Yields one generator per round, which resets the env and then yields, after
    each step, (live, new): numpy masks of the envs still in their episode before the step, and of those whose
    episode ended in it. Consume each round before the next (they share the env)."""
    env.auto_reset = False
    for _ in range(-(-episodes // env.num_envs)):
        yield _round(env, act, max_steps)


def _round(env, act, max_steps: int):
    obs = env.reset()["policy"]
    ended = np.zeros(env.num_envs, bool)
    for _ in range(max_steps):
        obs = env.step(act(obs))[0]["policy"]
        new = env.last_done.cpu().numpy() & ~ended
        yield ~ended, new
        ended |= new
        if ended.all():
            return


def proactive_metrics(env, policy, episodes: int) -> dict:
    """Run `policy` (obs -> actions) in a ProactiveEnv for rounds of one episode per env until `episodes`;
    returns {shape: {metric: mean}, "all": {...}} over the finished episodes."""
    spec = env.model.spec
    chain = _chain_of_bone(spec)
    pairs = np.array([(i, j) for i in range(spec.num_bones) for j in range(i + 1, spec.num_bones)
                      if chain[i] >= 0 and chain[j] >= 0 and chain[i] != chain[j]])
    fingers = np.array([spec.link_coupled_to[k] < 0 for k in range(spec.num_links)])  # driven DOFs
    dt = 1.0 / env.cfg.decision_hz
    rows = []
    n = env.num_envs
    for steps in play_rounds(env, policy, episodes, max_steps=env.max_episode_length + 1):
        ok = np.zeros(n, bool)
        held_steps = np.zeros(n)
        first = np.full(n, np.nan)
        slip = np.zeros(n)
        pen = np.zeros(n)
        qs, qds = [], []
        prev_local = None
        prev_held = np.zeros(n, bool)
        for k, (live, d) in enumerate(steps):
            s, dv = env.sim.state, env.sim.derived
            counts = dv.touch_count.numpy()
            inside = counts[:, :2].sum(1) > 0
            anyt = counts.sum(1) > 0
            first = np.where(live & anyt & np.isnan(first), (k + 1) * dt, first)
            held_steps += live & inside
            wpos, wrot = s.wrist_pos.numpy(), s.wrist_rot.numpy()
            Rw = np.stack([quat_to_matrix(q) for q in wrot])
            local = np.einsum("eji,ej->ei", Rw, s.obj_pos.numpy() - wpos) - PALM_CENTRE
            if prev_local is not None:
                both = live & inside & prev_held
                slip += np.where(both, np.linalg.norm(local - prev_local, axis=1), 0.0)
            prev_local, prev_held = local, inside
            env.sim.kinematics(s)
            P = dv.body_pos.numpy()
            R = np.stack([[quat_to_matrix(q) for q in e] for e in dv.body_rot.numpy()])
            pen = np.maximum(pen, np.where(live, _penetration(P, R, spec, pairs), 0.0))
            qs.append(np.where(live[:, None], s.q.numpy()[:, fingers], np.nan))
            qds.append(np.where(live[:, None], s.qd.numpy()[:, fingers], np.nan))
            ok |= d & env.last_flags["held_at_end"].cpu().numpy()
        shape = env.model.obj_shape.numpy()  # the round's throws (no auto-reset within a round)
        q, qd = np.array(qs), np.array(qds)  # (steps, env, dofs), NaN after the episode's end
        jerk, tremble = _jerk(q, dt), _tremble(q, qd, dt)
        for e in range(n):
            rows.append({"shape": SHAPES[shape[e]], "success": float(ok[e]), "held_s": held_steps[e] * dt,
                         "first_contact_s": first[e], "slip_mm": slip[e] * 1e3, "jerk": jerk[e],
                         "tremble_per_s": tremble[e], "penetration_mm": pen[e] * 1e3,
                         "arm_jitter_per_s": float("nan")})
    return summarize(rows)


def summarize(rows: list[dict]) -> dict:
    out = {}
    for name in (*SHAPES, "all"):
        sel = [r for r in rows if name == "all" or r["shape"] == name]
        if not sel:
            continue
        out[name] = {"episodes": len(sel)}
        for m in METRICS:
            v = np.array([r.get(m, np.nan) for r in sel], float)
            out[name][m] = float(np.nanmean(v)) if np.isfinite(v).any() else None
    return out
