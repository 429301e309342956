"""Arm forward kinematics (Table 4.2) against MuJoCo's kinematics of the same chain."""
import mujoco
import numpy as np
import warp as wp

from warp_hand.arm import ArmFK, ArmSpec


def arm_mjcf(spec: ArmSpec) -> str:
    def v(x):
        return " ".join(f"{c:.12g}" for c in x)

    def wxyz(q):
        return f"{q[3]:.12g} {q[0]:.12g} {q[1]:.12g} {q[2]:.12g}"

    parts = ["<mujoco><worldbody>", f'<body name="root" pos="{v(spec.shoulder_pos)}">']
    for k in range(7):
        parts.append(f'<body name="d{k}" pos="{v(spec.dof_offset[k])}" quat="{wxyz(spec.dof_pre_rot[k])}">')
        parts.append('<inertial pos="0 0 0" mass="1" diaginertia="1 1 1"/>')
        parts.append(f'<joint name="{spec.names[k]}" type="hinge" axis="{v(spec.dof_axis[k])}"/>')
    parts.append("</body>" * 8 + "</worldbody></mujoco>")
    return "".join(parts)


def test_arm_fk_matches_mujoco():
    spec = ArmSpec.load()
    assert spec.lengths == {"shoulder": 0.35, "elbow": 0.25, "wrist": 0.20}
    mj = mujoco.MjModel.from_xml_string(arm_mjcf(spec))
    data = mujoco.MjData(mj)
    rng = np.random.default_rng(3)
    n = 16
    qs = spec.qmin + (spec.qmax - spec.qmin) * rng.uniform(size=(n, 7))
    fk = ArmFK(spec, n, "cpu")
    pos, rot = fk(wp.array(qs.astype(np.float32), dtype=float))
    pos, rot = pos.numpy(), rot.numpy()
    for e in range(n):
        data.qpos[:] = qs[e]
        mujoco.mj_kinematics(mj, data)
        p_ref = data.xpos[-1]
        q_ref = data.xquat[-1]  # w x y z
        assert np.allclose(pos[e], p_ref, atol=1e-5)
        dot = abs(np.dot(rot[e], [q_ref[1], q_ref[2], q_ref[3], q_ref[0]]))
        assert dot > 1 - 1e-5
        p_host, _r_host = spec.fk(qs[e])
        assert np.allclose(p_host, p_ref, atol=1e-9)


def test_t_pose_reach_and_palm_down():
    """At zero angles the arm is the T-pose: wrist 60 cm to the character's right, palm down, thumb forward."""
    spec = ArmSpec.load()
    p, r = spec.fk(np.zeros(7))
    assert np.allclose(p, spec.shoulder_pos + [-0.60, 0, 0], atol=1e-12)
    from warp_hand.rotations import quat_to_matrix

    R = quat_to_matrix(r)
    assert np.allclose(R[:, 1], [-1, 0, 0], atol=1e-9)  # fingers along the arm
    assert np.allclose(R[:, 2], [0, -1, 0], atol=1e-9)  # palm normal down
    assert np.allclose(R[:, 0], [0, 0, 1], atol=1e-9)  # thumb forward
    # elbow flexion (negative elbow_y) swings the forearm forward (+z)
    q = np.zeros(7)
    q[spec.names.index("elbow_y")] = np.radians(-90)
    p2, _ = spec.fk(q)
    assert np.allclose(p2, spec.shoulder_pos + [-0.35, 0, 0.25], atol=1e-9)


def test_hand_wrist_follows_the_arm():
    """Arm angles -> ArmFK -> the hand's kinematic wrist reaches that pose after one policy step."""
    from warp_hand.model import HandBuilder
    from warp_hand.scenarios import reset_all
    from warp_hand.sim import HandSim

    spec = ArmSpec.load()
    n = 3
    model = HandBuilder("skeleton").finalize(n, "cpu")
    sim = HandSim(model, substeps=16)  # 60 Hz arm step at 1 kHz physics (16 ms)
    fk = ArmFK(spec, n, "cpu")
    rng = np.random.default_rng(11)
    q0 = spec.qmin + (spec.qmax - spec.qmin) * rng.uniform(0.3, 0.7, size=(n, 7))
    p0, r0 = fk(wp.array(q0.astype(np.float32), dtype=float))
    reset_all(sim, np.zeros(model.num_links), p0.numpy(), r0.numpy(), [0, 50.0, 0], [0, 0, 0])
    q1 = q0 + np.radians(3.0) * rng.choice([-1.0, 1.0], size=(n, 7))  # one reactive action: 3 degrees per DOF
    p1, r1 = fk(wp.array(q1.astype(np.float32), dtype=float))
    sim.set_wrist_target(p1, r1)
    sim.step()
    assert np.allclose(sim.state.wrist_pos.numpy(), p1.numpy(), atol=1e-5)
    dots = np.abs(np.sum(sim.state.wrist_rot.numpy() * r1.numpy(), axis=1))
    assert np.all(dots > 1 - 1e-6)
    assert np.linalg.norm(sim.state.wrist_vel.numpy(), axis=1).min() > 0.01  # it really moved
