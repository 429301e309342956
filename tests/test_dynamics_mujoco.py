"""Finger-chain dynamics against MuJoCo (an independent simulator).

Same chains (masses, inertias, axes, PD gains, gravity), hanging on a base that translates and
spins; a sequence of PD target steps. MuJoCo's realised base velocity drives warp-hand's wrist.
"""
import dataclasses

import mujoco
import numpy as np
import warp as wp
from mujoco_hand import base_force, hand_mjcf

from warp_hand.model import HandBuilder
from warp_hand.rotations import quat_axis_angle, quat_mul
from warp_hand.sim import HandSim

BASE_POS = np.array([0.1, 1.2, 0.3])
BASE_QUAT = quat_mul(quat_axis_angle([1, 0, 0], 0.7), quat_axis_angle([0, 1, 0], -0.4))
SPIN_AXIS = np.array([0.3, 0.2, 0.93]) / np.linalg.norm([0.3, 0.2, 0.93])


def target_schedule(spec, rng, phases):
    lo, hi = spec.link_qmin, spec.link_qmax
    out = []
    for _ in range(phases):
        t = lo + (hi - lo) * rng.uniform(0.2, 0.8, size=lo.shape)
        coupled = spec.link_coupled_to >= 0
        t[coupled] = spec.link_coupling_ratio[coupled] * t[spec.link_coupled_to[coupled]]
        out.append(t)
    return out


def base_motion(t):
    """Prescribed base acceleration [m/s^2] and spin acceleration [rad/s^2] at time t."""
    acc = np.array([2.0 * np.sin(7.0 * t), 3.0 * np.cos(5.0 * t), -1.5 * np.sin(11.0 * t)])
    alpha = 20.0 * np.sin(6.0 * t)
    return acc, alpha


def run_pair(pd_mode, dt_warp, dt_mj, duration, integrator="implicitfast", seed=0):
    builder = HandBuilder("skeleton")
    builder.params = dataclasses.replace(builder.params, pd_mode=pd_mode, dt=dt_warp)
    spec = builder.spec
    schedule = target_schedule(spec, np.random.default_rng(seed), 3)
    # MuJoCo's joints are unlimited here: the comparison is about the dynamics, so lift the limits
    # (the short CMC ranges of 5 degrees are crossed in the transients)
    builder.spec = dataclasses.replace(spec, link_qmin=spec.link_qmin - 10.0, link_qmax=spec.link_qmax + 10.0)
    model = builder.finalize(1, "cpu")
    g = np.array(model.params.gravity)
    mj = mujoco.MjModel.from_xml_string(hand_mjcf(spec, BASE_POS, BASE_QUAT, SPIN_AXIS, dt_mj, g, integrator))
    data = mujoco.MjData(mj)
    sim = HandSim(model, substeps=1)
    nl = spec.num_links
    q0 = np.zeros((1, nl), np.float32)
    sim.reset(wp.array([1], dtype=int), wp.array(q0), wp.array([BASE_POS], dtype=wp.vec3),
              wp.array([BASE_QUAT], dtype=wp.quat), wp.array([[0, 50.0, 0]], dtype=wp.vec3),
              wp.array([[0, 0, 0, 1.0]], dtype=wp.quat), wp.zeros(1, dtype=wp.vec3), wp.zeros(1, dtype=wp.vec3))
    phases = len(schedule)
    ratio = round(dt_warp / dt_mj)
    steps = round(duration / dt_warp)
    q_w, q_m = [], []
    for i in range(steps):
        phase = min(i * phases // steps, phases - 1)
        target = schedule[phase]
        data.ctrl[:] = target
        sim.control.q_target.assign(target[None].astype(np.float32))
        acc, alpha = base_motion(i * dt_warp)  # held over the warp step in both simulators
        data.qfrc_applied[:4] = base_force(mj, acc, alpha)
        for _ in range(ratio):
            mujoco.mj_step(mj, data)
        v_base = data.qvel[:3].copy()
        w_base = SPIN_AXIS * data.qvel[3]
        sim.control.wrist_vel_cmd.assign(v_base[None].astype(np.float32))
        sim.control.wrist_omega_cmd.assign(w_base[None].astype(np.float32))
        sim.step()
        q_w.append(sim.state.q.numpy()[0].copy())
        q_m.append(data.qpos[4:].copy())
    # the base trajectories agree too (to the h^2 a / 2 per step that a finer MuJoCo step integrates)
    base_rot = quat_mul(quat_axis_angle(SPIN_AXIS, data.qpos[3]), BASE_QUAT)
    tol = 1e-5 if ratio == 1 else 2e-3
    assert np.allclose(sim.state.wrist_pos.numpy()[0], BASE_POS + data.qpos[:3], atol=tol)
    assert abs(abs(np.dot(sim.state.wrist_rot.numpy()[0], base_rot)) - 1.0) < tol
    return np.array(q_w), np.array(q_m), schedule


def test_same_scheme_as_mujoco_implicitfast_at_1ms():
    """pd_mode implicit_damping is MuJoCo's implicitfast: the trajectories must agree to float32 noise."""
    q_w, q_m, schedule = run_pair("implicit_damping", 1e-3, 1e-3, 0.45)
    err = np.abs(q_w - q_m).max()
    travel = np.abs(np.diff(np.array(schedule), axis=0)).max()
    assert travel > 0.3  # the targets really move the joints
    assert np.abs(q_m[-1] - schedule[-1]).max() < 0.05  # and the joints reach them
    assert err < 5e-6, f"max joint difference to MuJoCo {err:.2e} rad"


def test_stable_pd_converges_to_fine_mujoco_reference():
    """The default scheme (stiffness and damping implicit) against MuJoCo at 0.05 ms.

    The difference is warp-hand's time-discretisation error: measured 0.013 rad at 1 ms during
    target steps of up to 1 rad (joints settle in about 20 ms), 0.0019 rad at 0.1 ms. It must be
    small at 1 ms and shrink at least 4x for a 10x smaller step (first-order convergence)."""
    q_w, q_m, _ = run_pair("implicit", 1e-3, 5e-5, 0.45)
    err_1ms = np.abs(q_w - q_m).max()
    assert err_1ms < 0.02, f"max joint difference to MuJoCo at 1 ms {err_1ms:.3f} rad"
    q_w, q_m, _ = run_pair("implicit", 1e-4, 5e-5, 0.45)
    err_01ms = np.abs(q_w - q_m).max()
    assert err_01ms < 0.25 * err_1ms, f"no convergence: {err_1ms:.2e} at 1 ms, {err_01ms:.2e} at 0.1 ms"


def test_explicit_pd_diverges_at_1ms():
    """The reason for the implicit schemes: explicit PD with the thesis gains blows up at 1 ms."""
    builder = HandBuilder("skeleton")
    builder.params = dataclasses.replace(builder.params, pd_mode="explicit")
    model = builder.finalize(1, "cpu")
    sim = HandSim(model, substeps=10)
    tgt = (0.5 * (model.spec.link_qmin + model.spec.link_qmax))[None].astype(np.float32)
    sim.control.q_target.assign(tgt)
    for _ in range(5):
        sim.step()
    q = sim.state.q.numpy()
    assert not np.all(np.isfinite(q)) or np.abs(q).max() > 100.0
