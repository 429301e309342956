"""`warp-hand throw`: one simulated throw at the open palm with a scripted grasp, reported in text.

The stand-in main job until `warp-hand catch` exists: the object starts 20 cm along the palm
normal flying at the palm; the fingers close toward a grasp (over 0.15 s) at the first contact;
after `duration` seconds the object counts as held if it is within 7 cm of the palm centre and
moving with the hand.
"""
from __future__ import annotations

import time

import numpy as np

from .model import HandBuilder
from .scenarios import GRASP_POSE, OPEN_POSE, palm_frame, palm_up_rotation, pose_vector, reset_all
from .sim import HandSim


def run_throw(shape: str = "sphere", speed: float = 2.0, distance: float = 0.20, offset=(0.0, 0.0, 0.0),
              duration: float = 1.0, device: str = "cpu", close_time: float = 0.15, hand: str = "soft") -> dict:
    builder = HandBuilder(hand)
    model = builder.finalize(1, device)
    obj = builder.objects.by_name(shape)
    model.set_object_shapes([obj.id])
    sim = HandSim(model, substeps=10)  # 10 ms per step
    wrist = np.array([0.0, 1.0, 0.0])
    rot = palm_up_rotation()
    centre, normal = palm_frame(wrist, rot)
    start = centre + normal * distance + np.asarray(offset, float)
    vel = (centre - start) / np.linalg.norm(centre - start) * speed
    q_open = pose_vector(model, OPEN_POSE)
    q_grasp = pose_vector(model, GRASP_POSE)
    reset_all(sim, q_open, wrist, rot, start, vel)
    first_contact = None
    max_pen = 0.0
    contacts_over_time = []
    steps = round(duration / (sim.substeps * sim.dt))
    t0 = time.perf_counter()
    for i in range(steps):
        t = i * sim.substeps * sim.dt
        if first_contact is not None:
            a = min(1.0, (t - first_contact) / close_time)
            sim.control.q_target.assign((q_open + (q_grasp - q_open) * a)[None].astype(np.float32))
        sim.step()
        pen = sim.derived.contact_pen.numpy()[0]
        n_contacts = int((pen > 0).sum()) + (int(sim.derived.soft_count.numpy()[0]) if model.num_points else 0)
        contacts_over_time.append(n_contacts)
        max_pen = max(max_pen, float(pen.max()))
        if first_contact is None and n_contacts > 0:
            first_contact = t + sim.substeps * sim.dt
    wall = time.perf_counter() - t0
    p = sim.state.obj_pos.numpy()[0]
    v = sim.state.obj_vel.numpy()[0]
    dist = float(np.linalg.norm(p - centre))
    held = bool(dist < 0.07 and np.linalg.norm(v) < 0.2 and contacts_over_time[-1] > 0)
    return {"hand": hand, "shape": shape, "speed": speed, "start": start.tolist(), "first_contact_s": first_contact,
            "max_penetration_mm": max_pen * 1e3, "final_contacts": contacts_over_time[-1],
            "final_distance_to_palm_cm": dist * 100, "final_speed": float(np.linalg.norm(v)), "held": held,
            "simulated_s": duration, "wall_s": wall, "real_time_factor": duration / wall,
            "finite": bool(np.isfinite(p).all() and np.isfinite(sim.state.q.numpy()).all())}


def describe(r: dict) -> str:
    lines = [f"threw a {r['shape']} at {r['speed']:.1f} m/s from 20 cm in front of the open palm ({r['hand']} hand)"]
    if r["first_contact_s"] is None:
        lines.append("it never touched the hand")
    else:
        lines.append(f"first contact after {r['first_contact_s'] * 1e3:.0f} ms; the fingers closed over 150 ms")
    lines.append(f"after {r['simulated_s']:.1f} s: {'HELD' if r['held'] else 'not held'} - "
                 f"{r['final_distance_to_palm_cm']:.1f} cm from the palm centre, "
                 f"{r['final_contacts']} bones and soft points touching,"
                 f" moving at {r['final_speed']:.2f} m/s")
    lines.append(f"largest penetration {r['max_penetration_mm']:.2f} mm; simulated {r['simulated_s']:.1f} s in "
                 f"{r['wall_s']:.2f} s ({r['real_time_factor']:.1f}x real time, 1 kHz physics)")
    return "\n".join(lines)


def main_throw(args) -> int:
    r = run_throw(shape=args.shape, speed=args.speed, duration=args.duration, device=args.device, hand=args.hand)
    print(describe(r))
    if not r["finite"]:
        print("warp-hand throw: the simulation produced NaN", flush=True)
        return 1
    return 0
