"""The hand-over from the reactive to the proactive brain in the whole pipeline: where the object is, how
fast and from which direction it comes when the proactive brain starts.

The proactive brain is trained on objects thrown from 16-24 cm at the palm; in the pipeline it gets what the
reactive brain and the meta brain leave it. This measures that, per env, at the end of the tick in which the
proactive brain started, as its first decision saw it (the end of the tick before):
- dist_m: object-palm centre distance;
- rel_speed_m_s: object velocity minus the palm's (the palm's over the last 17 ms tick);
- approach_deg: angle between the object's velocity relative to the palm and the direction into the palm
  (minus the palm normal): 0 head-on, 90 along the palm plane, > 90 from behind the hand;
- palm_up: the world-up component of the palm normal (1 palm up, 0 vertical, -1 palm down); fingers_up: that
  of the fingers' direction (1 fingers up: gravity pulls along the palm towards the wrist);
- aim_offset_m: where the object's straight path relative to the palm (its velocity minus the palm's) crosses the
  palm's plane, that point's distance from the palm centre (NaN where it moves away from the plane); the
  proactive environment's aim_offset draws it;
- in_front: the object is on the palm side of the hand (palm-frame z > 0);
- along_palm: the direction of its relative velocity along the palm (arrival_direction: head-on, towards the
  fingertips, the wrist, or sideways), summarized as shares;
- held: the env's held_at_end at the end of the proactive phase; summarized overall, per shape of the throw
  (held_by_shape, with thrown_by_shape) and as the mean of the shares of the shapes thrown (held_shape_mean:
  issue 5's "averaged over shapes").

With --record FILE it also writes the hand-overs themselves (shape, wrist rotation, the object's state relative to
the palm centre, and the wrist's path over the proactive phase; warp_hand.envs.handover_bank), for the proactive
environment to train on (ProactiveConfig.handover_bank, handover_wrist).

    warp-hand handover [--throws 256] [--hand skeleton] [--policies DIR] [--meta heuristic] [--device D]
                       [--arm brain|still] [--record FILE.npz]
    (also python -m warp_hand.handover)
"""
from __future__ import annotations

import argparse
import json
import sys

import numpy as np
import torch
import warp as wp

from .aim_gain import add_aim_arguments, aim_arguments_error
from .asset_files import HAND_KINDS
from .envs import handover_bank
from .envs.reactive import path_offset
from .envs.timing import TimingEnv

FIELDS = ("dist_m", "rel_speed_m_s", "approach_deg", "palm_up", "fingers_up", "aim_offset_m", "in_front", "along_palm",
          "held")
MEASURED = FIELDS[:6]  # the real-valued fields, summarized by percentiles
BANK = {"shape": 1, "wrist_rot": 4, "rel_pos": 3, "rel_vel": 3, "obj_rot": 4, "obj_omega": 3, "palm_vel": 3}
"""The recorded state (handover_bank.KEYS less held, and palm_vel), kept by measure() as "bank_<name>" (env, size);
the wrist's path as "bank_wrist_path_pos" and "bank_wrist_path_rot" (env, T, 3 / 4), its tick as "bank_path_dt"."""


def arrival_direction(v: np.ndarray) -> np.ndarray:
    """The throw's velocity along the palm (v (env, 3) in the wrist frame: +y to the fingertips, +z the palm
    normal): towards the fingertips, the wrist or sideways by its larger component, or head-on when that part is
    under 0.3 of the speed (17 degrees)."""
    along = np.where(np.abs(v[:, 1]) >= np.abs(v[:, 0]), np.where(v[:, 1] > 0, "towards the fingertips",
                                                                  "towards the wrist"), "sideways")
    return np.where(np.hypot(v[:, 0], v[:, 1]) < 0.3 * np.linalg.norm(v, axis=1), "head-on (< 17 deg)", along)


def measure(env: TimingEnv, meta) -> dict[str, np.ndarray]:
    """Runs one episode per env (no auto-reset) with the meta brain `meta` (obs -> 2 actions) and returns the
    fields above, (env,) each; NaN (False for the flags) where the proactive brain never started."""
    n, re = env.num_envs, env.reactive_env
    env.auto_reset = False
    out = {k: np.full(n, np.nan) for k in MEASURED}
    out["in_front"] = np.zeros(n, bool)
    out["along_palm"] = np.full(n, "", dtype=object)
    out["held"] = np.zeros(n, bool)
    out["shape"] = re.shape.cpu().numpy().astype(np.int64)  # each env's throw (one episode per env)
    for k, size in BANK.items():
        out[f"bank_{k}"] = np.full((n, size), np.nan)
    # the wrist's path after the hand-over: its pose at the end of each tick of the proactive phase (hold_s), NaN
    # until recorded; padded with the last pose below
    T = int(np.ceil(env.cfg.hold_s / env.tick - 1e-9)) + 1
    path_pos, path_rot = np.full((n, T, 3), np.nan), np.full((n, T, 4), np.nan)
    wrist0 = torch.zeros(n, 3, device=env.device)
    since = np.full(n, -1)  # ticks recorded since the hand-over; -1 before it
    started = torch.zeros(n, dtype=torch.bool, device=env.device)
    # a bank's object velocity is the one the hand meets: relative to the moving palm, or, where the arm stops when the
    # proactive brain starts (arm_in_proactive "still"), the object's own
    still = env.cfg.arm_in_proactive == "still"
    ended = torch.zeros(n, dtype=torch.bool, device=env.device)
    obs = env.get_observations()["policy"]
    env._sync_object_to_reactive()
    palm_before, _ = re._palm()
    for _ in range(env.max_episode_length):
        # the state the meta brain and a starting proactive brain see: the end of the last tick
        env._sync_object_to_reactive()
        palm, _ = re._palm()
        rel = re.obj_pos - palm
        palm_vel = (palm - palm_before) / env.tick
        vrel = re.obj_vel - palm_vel
        R = re._wrist_R.clone()  # the hand's axes of the same instant (the tick below moves the arm)
        local = (rel[:, None] @ R)[:, 0]
        vlocal = (vrel[:, None] @ R)[:, 0]
        st = env.sim.state
        state = {"shape": re.shape[:, None].float(), "wrist_rot": wp.to_torch(st.wrist_rot), "rel_pos": rel,
                 "rel_vel": re.obj_vel if still else vrel, "obj_rot": wp.to_torch(st.obj_rot),
                 "obj_omega": wp.to_torch(st.obj_omega),
                 "palm_vel": torch.zeros_like(palm_vel) if still else palm_vel}
        wrist_before = wp.to_torch(st.wrist_pos).clone()
        state = {k: v.clone() for k, v in state.items()}  # before the tick moves them (the Warp arrays in place)
        obs, _, done, _ = env.step(meta(obs))
        obs = obs["policy"]
        new = (env.pro_on & ~started).cpu().numpy()
        if new.any():
            into = -vlocal[:, 2] / vlocal.norm(dim=1).clamp(min=1e-9)
            out["dist_m"][new] = rel.norm(dim=1).cpu().numpy()[new]
            out["rel_speed_m_s"][new] = vrel.norm(dim=1).cpu().numpy()[new]
            out["approach_deg"][new] = torch.rad2deg(torch.acos(into.clamp(-1, 1))).cpu().numpy()[new]
            out["palm_up"][new] = R[:, 1, 2].cpu().numpy()[new]  # world y of the hand's z axis
            out["fingers_up"][new] = R[:, 1, 1].cpu().numpy()[new]
            out["aim_offset_m"][new] = path_offset(local, vlocal).cpu().numpy()[new]
            out["in_front"][new] = (local[:, 2] > 0).cpu().numpy()[new]
            out["along_palm"][new] = arrival_direction(vlocal.cpu().numpy())[new]
            for k, v in state.items():
                out[f"bank_{k}"][new] = v.cpu().numpy()[new]
            newt = torch.as_tensor(new, device=env.device)
            wrist0[newt] = wrist_before[newt]
            since[new] = 0
        palm_before = palm
        rec = (since >= 0) & (since < T) & ~ended.cpu().numpy()  # this tick moved the wrist of a running phase
        if rec.any():
            e = np.flatnonzero(rec)
            path_pos[e, since[e]] = (wp.to_torch(st.wrist_pos) - wrist0).cpu().numpy()[e]
            path_rot[e, since[e]] = wp.to_torch(st.wrist_rot).cpu().numpy()[e]
            since[e] += 1
        started |= env.pro_on
        finished = done.bool() & ~ended
        out["held"][finished.cpu().numpy()] = env.last_flags["held_at_end"][finished].cpu().numpy()
        ended |= done.bool()
        if bool(ended.all()):
            break
    for e in np.flatnonzero(since > 0):  # after the phase ended: its last pose
        path_pos[e, since[e]:], path_rot[e, since[e]:] = path_pos[e, since[e] - 1], path_rot[e, since[e] - 1]
    for e in np.flatnonzero(since == 0):  # ended on the hand-over's tick itself: never in practice; stand still
        path_pos[e], path_rot[e] = 0.0, out["bank_wrist_rot"][e]
    out["bank_wrist_path_pos"], out["bank_wrist_path_rot"], out["bank_path_dt"] = path_pos, path_rot, env.tick
    return out


def summarize(m: dict[str, np.ndarray]) -> dict:
    """Percentiles (10, 25, 50, 75, 90) of the measured fields over the envs whose proactive brain started,
    the shares in front, within 45 and 60 degrees, and the held share: of all envs, of each shape's envs
    (held_by_shape, the shapes thrown) and the mean of those (held_shape_mean)."""
    from .evaluation import SHAPES

    ok = ~np.isnan(m["dist_m"])
    s = {"envs": int(len(ok)), "proactive_started": int(ok.sum()), "held": float(m["held"].mean())}
    if "shape" in m:
        thrown = {name: m["shape"] == k for k, name in enumerate(SHAPES) if (m["shape"] == k).any()}
        s["held_by_shape"] = {name: float(m["held"][sel].mean()) for name, sel in thrown.items()}
        s["held_shape_mean"] = float(np.mean(list(s["held_by_shape"].values())))
        s["thrown_by_shape"] = {name: int(sel.sum()) for name, sel in thrown.items()}
    for k in MEASURED:
        v = m[k][ok & ~np.isnan(m[k])]
        if len(v):
            s[k] = [round(float(x), 3) for x in np.percentile(v, [10, 25, 50, 75, 90])]
    if ok.any():
        s["in_front"] = float(m["in_front"][ok].mean())
        s["within_45_deg"] = float((m["approach_deg"][ok] < 45).mean())
        s["within_60_deg"] = float((m["approach_deg"][ok] < 60).mean())
        along = m["along_palm"][ok]
        s["along_palm"] = {d: float((along == d).mean()) for d in sorted(set(along))}
    return s


def main(argv=None) -> int:
    from .catching import catching_config
    from .policies import load_brains

    p = argparse.ArgumentParser(prog="warp-hand handover", description=__doc__.split("\n\n")[0])
    p.add_argument("--throws", type=int, default=256)
    p.add_argument("--hand", choices=HAND_KINDS, default="skeleton")
    p.add_argument("--policies", default=None, help="folder of reactive.pt and proactive_<hand>.pt (default: shipped)")
    p.add_argument("--meta", choices=("heuristic", "trained"), default="heuristic")
    p.add_argument("--proactive", choices=("heuristic", "trained"), default="trained")
    p.add_argument("--device", default="cpu")
    p.add_argument("--seed", type=int, default=5)
    p.add_argument("--arm", choices=("brain", "still"), default="brain",
                   help="the arm once the proactive brain starts: moved by the reactive brain, or stopped")
    p.add_argument("--start-distance", type=float, default=None, metavar="M",
                   help="the heuristic meta brain starts the proactive brain at this object-palm distance [m] "
                        "(default: the far end of the distances the proactive brain was trained from, 0.24 for "
                        "the shipped ones)")
    add_aim_arguments(p)
    p.add_argument("--record", default=None, metavar="FILE.npz",
                   help="write the hand-overs (the throws whose proactive brain started) for "
                        "ProactiveConfig.handover_bank")
    a = p.parse_args(argv)
    if a.throws < 1:
        p.error(f"--throws must be at least 1, not {a.throws}")
    if why := aim_arguments_error(a):
        p.error(why)
    if a.start_distance is not None and not 0.05 <= a.start_distance <= 2.0:
        p.error(f"--start-distance must be within 0.05 to 2 m, not {a.start_distance}")
    from .cli import _device_ok
    from .policies import PolicyError

    err = _device_ok(a.device)
    if err:
        p.error(err)
    if a.record:
        from .output_dir import check_writable_file

        err = check_writable_file(a.record)
        if err:
            p.error(f"--record: {err}")
    try:
        reactive, proactive, meta = load_brains(a.policies, a.hand, a.proactive, a.meta, a.seed, a.start_distance)
    except PolicyError as exc:
        p.error(str(exc))
    env = TimingEnv(a.throws, reactive, proactive, a.device, catching_config(meta, hand=a.hand, seed=a.seed,
                                                                               arm_in_proactive=a.arm,
                                                                               aim_gain=a.aim_gain,
                                                                               aim_deadband=a.aim_deadband))
    m = measure(env, meta)
    print(json.dumps(summarize(m) | {"aim_gain": a.aim_gain, "aim_deadband_m": a.aim_deadband}))
    if a.record:
        entries = bank_entries(m)
        if not len(entries["shape"]):
            print(f"no proactive brain started: {a.record} not written", file=sys.stderr)
            return 1
        handover_bank.save(a.record, entries)
        print(f"{len(entries['shape'])} hand-overs written to {a.record}", file=sys.stderr)  # stdout: one JSON
    return 0


def bank_entries(m: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """The hand-overs of measure()'s envs whose proactive brain started, as handover_bank.save takes them."""
    ok = ~np.isnan(m["dist_m"])
    entries = {k: m[f"bank_{k}"][ok] for k in (*BANK, "wrist_path_pos", "wrist_path_rot")}
    entries["shape"] = entries["shape"][:, 0].astype(np.int64)
    entries["held"] = m["held"][ok]
    entries["path_dt"] = m["bank_path_dt"]
    return entries


if __name__ == "__main__":
    raise SystemExit(main())
