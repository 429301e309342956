"""An MJCF of the warp-hand finger chains, for comparing joint trajectories with MuJoCo.

The hand hangs on a heavy base (slides x, y, z and one hinge about `spin_axis`), whose motion
the test prescribes through qfrc_applied; the realised base velocity is then fed to warp-hand's
kinematic wrist so that both simulators see the same base trajectory.
"""
import numpy as np

BASE_MASS = 1.0e6


def _wxyz(q):
    return f"{q[3]:.12g} {q[0]:.12g} {q[1]:.12g} {q[2]:.12g}"


def _vec(v):
    return " ".join(f"{x:.12g}" for x in v)


def hand_mjcf(spec, base_pos, base_quat, spin_axis, dt, gravity, integrator="implicitfast"):
    """MJCF text: palm welded to the base with orientation base_quat (xyzw); one body per bone."""
    out = [f'<mujoco><option timestep="{dt}" gravity="{_vec(gravity)}" integrator="{integrator}">',
           '<flag contact="disable"/></option>',
           '<worldbody>',
           f'<body name="base" pos="{_vec(base_pos)}" gravcomp="1">',
           f'<inertial pos="0 0 0" mass="{BASE_MASS}" diaginertia="{BASE_MASS} {BASE_MASS} {BASE_MASS}"/>',
           '<joint name="bx" type="slide" axis="1 0 0"/><joint name="by" type="slide" axis="0 1 0"/>',
           '<joint name="bz" type="slide" axis="0 0 1"/>',
           f'<joint name="bspin" type="hinge" axis="{_vec(spin_axis)}"/>',
           f'<body name="palm" quat="{_wxyz(base_quat)}">']
    closers = []
    for c, (start, n, root) in enumerate(zip(spec.chain_start, spec.chain_len, spec.chain_root_body)):
        depth = 0
        if root >= 0:
            out.append(f'<body name="{spec.bone_names[root]}" pos="{_vec(spec.body_fixed_pos[root])}" '
                       f'quat="{_wxyz(spec.body_fixed_rot[root])}">')
            depth += 1
        link = start
        while link < start + n:
            b = spec.link_body[link]
            first = link
            while spec.link_body[link] < 0:
                link += 1
            b = spec.link_body[link]
            out.append(f'<body name="{spec.bone_names[b]}" pos="{_vec(spec.link_offset[first])}" '
                       f'quat="{_wxyz(spec.link_rest_rot[first])}">')
            out.append(f'<inertial pos="{_vec(spec.body_com[b])}" mass="{spec.body_mass[b]:.12g}" '
                       f'diaginertia="{_vec(spec.body_inertia[b])}"/>')
            for k in range(first, link + 1):
                out.append(f'<joint name="{spec.link_names[k]}" type="hinge" axis="{_vec(spec.link_axis[k])}" '
                           f'limited="false"/>')
            depth += 1
            link += 1
        out.append("</body>" * depth)
    out.append("</body></body></worldbody><actuator>")
    for k, name in enumerate(spec.link_names):
        out.append(f'<position joint="{name}" kp="{spec.link_kp[k]:.12g}" kv="{spec.link_kd[k]:.12g}"/>')
    out.append("</actuator></mujoco>")
    del closers
    return "\n".join(out)


def base_force(model, accel, alpha):
    """qfrc for the 4 base dofs that gives (approximately) the wanted base accelerations."""
    return np.array([BASE_MASS * accel[0], BASE_MASS * accel[1], BASE_MASS * accel[2], BASE_MASS * alpha])
