"""Ready-made set-ups on a HandSim: hand poses, drops and throws at the palm (host side).

Used by the tests, `warp-hand throw` and `warp-hand bench`. Angles in degrees where named so.
"""
from __future__ import annotations

import math

import numpy as np
import warp as wp

from .model import HandModel
from .rotations import quat_axis_angle, quat_mul, quat_to_matrix
from .sim import HandSim

# palm centre in the wrist frame [m]: between the metacarpals, on the palm surface
PALM_CENTRE = np.array([0.0, 0.045, 0.011])
PALM_NORMAL = np.array([0.0, 0.0, 1.0])

# a loose cup: fingers half bent, thumb raised in front of the palm (degrees)
OPEN_POSE = {"IndexMCP.x": 50, "MiddleMCP.x": 50, "RingMCP.x": 50, "LittleMCP.x": 50, "IndexPIP.x": 40,
             "MiddlePIP.x": 40, "RingPIP.x": 40, "LittlePIP.x": 40, "TMC.x": 40, "TMC.z": 20}
# a closed grasp around a 7 cm ball in the open pose's cup (found by a batched search of targets)
GRASP_POSE = {"IndexMCP.x": 61, "MiddleMCP.x": 61, "RingMCP.x": 61, "LittleMCP.x": 61, "IndexPIP.x": 42,
              "MiddlePIP.x": 42, "RingPIP.x": 42, "LittlePIP.x": 42, "TMC.x": 41, "TMC.z": 14, "TMC.y": 46,
              "ThumbMCP.x": 43, "ThumbIP.x": 66}


def pose_vector(model: HandModel, pose_deg: dict[str, float]) -> np.ndarray:
    """Joint vector [rad] (links,) from {dof name: degrees}; DIPs follow their PIP (Eq. 4.1)."""
    spec = model.spec
    q = np.zeros(spec.num_links)
    for name, deg in pose_deg.items():
        q[spec.link_index(name)] = math.radians(deg)
    c = spec.link_coupled_to >= 0
    q[c] = spec.link_coupling_ratio[c] * q[spec.link_coupled_to[c]]
    return np.clip(q, spec.link_qmin, spec.link_qmax)


def palm_up_rotation(tilt_fingers_deg: float = 20.0, tilt_thumb_deg: float = 15.0) -> np.ndarray:
    """Wrist rotation (quat) with the palm facing up, fingers along world -z, tilted down by the angles."""
    return quat_mul(quat_axis_angle([0, 0, 1], math.radians(-tilt_thumb_deg)),
                    quat_axis_angle([1, 0, 0], math.radians(-90.0 - tilt_fingers_deg)))


def palm_frame(wrist_pos: np.ndarray, wrist_rot: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """World palm centre and palm normal for one wrist pose."""
    R = quat_to_matrix(wrist_rot)
    return wrist_pos + R @ PALM_CENTRE, R @ PALM_NORMAL


def reset_all(sim: HandSim, q: np.ndarray, wrist_pos, wrist_rot, obj_pos, obj_vel, obj_rot=None, obj_omega=None,
              mask=None) -> None:
    """Reset envs (all, or where mask is nonzero) from host arrays; single vectors are broadcast."""
    n = sim.model.num_envs
    d = sim.model.device

    def rows(x, width):
        x = np.asarray(x, dtype=np.float32)
        return np.broadcast_to(x, (n, width)).copy()

    mask = np.ones(n, np.int32) if mask is None else np.asarray(mask, np.int32)
    obj_rot = [0.0, 0.0, 0.0, 1.0] if obj_rot is None else obj_rot
    obj_omega = [0.0, 0.0, 0.0] if obj_omega is None else obj_omega
    sim.reset(wp.array(mask, dtype=int, device=d), wp.array(rows(q, sim.model.num_links), dtype=float, device=d),
              wp.array(rows(wrist_pos, 3), dtype=wp.vec3, device=d),
              wp.array(rows(wrist_rot, 4), dtype=wp.quat, device=d),
              wp.array(rows(obj_pos, 3), dtype=wp.vec3, device=d),
              wp.array(rows(obj_rot, 4), dtype=wp.quat, device=d),
              wp.array(rows(obj_vel, 3), dtype=wp.vec3, device=d),
              wp.array(rows(obj_omega, 3), dtype=wp.vec3, device=d))


def random_throws(model: HandModel, rng: np.random.Generator, wrist_pos: np.ndarray, wrist_rot: np.ndarray,
                  dist=(0.16, 0.24), speed=(1.0, 3.0), spread=0.02):
    """Objects 16-24 cm in front of each palm, flying at it (with a random offset and spin).

    Returns obj_pos, obj_vel, obj_rot, obj_omega as (env, .) arrays."""
    n = model.num_envs
    pos = np.zeros((n, 3))
    vel = np.zeros((n, 3))
    for e in range(n):
        c, nrm = palm_frame(wrist_pos[e], wrist_rot[e])
        start = c + nrm * rng.uniform(*dist) + rng.normal(0.0, spread, 3)
        aim = c + rng.normal(0.0, spread, 3)
        direction = (aim - start) / np.linalg.norm(aim - start)
        pos[e] = start
        vel[e] = direction * rng.uniform(*speed)
    axes = rng.normal(size=(n, 3))
    rot = np.stack([quat_axis_angle(a, rng.uniform(0, 2 * math.pi)) for a in axes])
    omega = rng.normal(0.0, 3.0, (n, 3))
    return pos, vel, rot, omega


def random_targets(model: HandModel, rng: np.random.Generator) -> np.ndarray:
    """Uniform random PD targets within the joint limits, (env, links) [rad]."""
    lo, hi = model.spec.link_qmin, model.spec.link_qmax
    return (lo + (hi - lo) * rng.uniform(size=(model.num_envs, len(lo)))).astype(np.float32)


PALM_UP_FLAT = np.array([-0.7071067811865476, 0.0, 0.0, 0.7071067811865476])  # palm facing +y, fingers along -z
PRESS_SPOT = np.array([-0.004, 0.052, 0.0])  # on the middle and ring lumbricales, in the wrist frame [m]


def settle_hand(sim: HandSim, wrist_pos=(0.0, 1.0, 0.0), wrist_rot=PALM_UP_FLAT, steps: int = 20) -> np.ndarray:
    """Open flat hand, object far away; run until the soft points hang still. Returns their positions (env 0)."""
    reset_all(sim, np.zeros(sim.model.num_links), wrist_pos, wrist_rot, [5.0, 5.0, 5.0], [0.0, 0.0, 0.0])
    for _ in range(steps):
        sim.step()
    return sim.state.soft_pos.numpy()[0].copy()


def press_start(sim: HandSim, settled: np.ndarray | None, wrist_pos=(0.0, 1.0, 0.0), wrist_rot=PALM_UP_FLAT,
                spot=PRESS_SPOT, gap: float = 1e-4) -> np.ndarray:
    """Place env 0's object (its current shape, aligned with the hand) just above the palm at `spot`,
    touching nothing yet. Returns the object's start position."""
    model = sim.model
    R = quat_to_matrix(np.asarray(wrist_rot))
    n = R[:, 2]
    shape = model.objects.shapes[int(model.obj_shape.numpy()[0])]
    centre = np.asarray(wrist_pos) + R @ spot
    # height of the object's lowest point over `spot` when its centre is at height z
    pts = [settled] if settled is not None and len(settled) else []
    sim.kinematics(sim.state)
    if pts:
        top = ((pts[0] - centre) @ n).max() + model.params.point_radius
    else:
        top = 0.0
    bones_top = ((sim.derived.body_pos.numpy()[0] - centre) @ n + model.spec.body_radius).max()
    half = shape.size[0] if shape.name == "sphere" else shape.size[2] if shape.name != "capsule" else shape.size[0]
    c0 = centre + n * (max(top, bones_top) + half + gap)
    reset_all(sim, np.zeros(model.num_links), wrist_pos, wrist_rot, c0, [0.0, 0.0, 0.0], obj_rot=wrist_rot)
    if pts:
        sim.state.soft_pos.assign(pts[0][None].astype(np.float32))
    return c0


def tilted_palm_track(sim: HandSim, tilt_deg: float, seconds: float = 1.0, every: int = 10,
                      wrist_pos=(0.0, 1.0, 0.0)) -> list[float]:
    """env 0's object set on the open palm-up hand (press_start) turned about its x axis so that the fingers
    rise by tilt_deg (gravity along the palm towards the wrist at sin(tilt) g), then left alone. Returns the
    object's palm-frame y [m] (from the wrist towards the fingers) after every `every` steps; below about 0 it
    has gone over the heel of the hand."""
    rot = quat_mul(quat_axis_angle([1.0, 0.0, 0.0], math.radians(tilt_deg)), PALM_UP_FLAT)
    settled = settle_hand(sim, wrist_pos=wrist_pos, wrist_rot=rot)
    press_start(sim, settled if sim.model.num_points else None, wrist_pos=wrist_pos, wrist_rot=rot)
    R = quat_to_matrix(rot)
    ys = []
    for k in range(int(round(seconds / (sim.substeps * sim.model.params.dt)))):
        sim.step()
        if k % every == every - 1:
            ys.append(float((R.T @ (sim.state.obj_pos.numpy()[0] - np.asarray(wrist_pos)))[1]))
    return ys
