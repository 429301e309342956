"""The hand-written palm aim (warp_hand.palm_aim): its steps move the palm onto a straight path without turning it."""
import numpy as np
import torch

from warp_hand.arm import ArmSpec
from warp_hand.envs.reactive import ReactiveConfig, ReactiveEnv, path_offset
from warp_hand.palm_aim import PalmAim, combined_step

N, TICK = 32, 0.017


def _env_with_paths(offsets_m: torch.Tensor, distance_m: float = 0.3) -> ReactiveEnv:
    """Objects distance_m in front of the palm, offset within the palm's plane, flying along -normal at 5 m/s,
    gravity off, so each path's miss of the palm centre is the offset."""
    e = ReactiveEnv(N, "cpu", ReactiveConfig(seed=3))
    palm, normal = e._palm()
    R = e._wrist_R
    e.obj_pos.copy_(palm + normal * distance_m + R[:, :, 0] * offsets_m[:, :1] + R[:, :, 1] * offsets_m[:, 1:])
    e.obj_vel.copy_(-normal * 5.0)
    e.g.zero_()
    return e


def _miss(e: ReactiveEnv) -> torch.Tensor:
    e._palm()
    return path_offset(e._obj_in_palm(), (e.obj_vel[:, None] @ e._wrist_R)[:, 0])


def _aim_ticks(e: ReactiveEnv, aim: PalmAim, ticks: int) -> None:
    for _ in range(ticks):
        palm, _ = e._palm()
        dq = combined_step(torch.zeros(N, 7), aim.step(e.q.clone(), palm.clone(), TICK), e.cfg.action_deg)
        assert dq.abs().max() <= np.radians(e.cfg.action_deg) + 1e-6  # within the arm's speed limit
        e.q.copy_(torch.minimum(torch.maximum(e.q + dq, e.qmin), e.qmax))
        e.obj_pos += e.obj_vel * TICK


def test_aim_brings_the_path_onto_the_palm_centre_without_turning_the_palm():
    off = (torch.rand(N, 2, generator=torch.Generator().manual_seed(0)) - 0.5) * 0.12
    e = _env_with_paths(off)
    before = _miss(e)
    normal0 = e._palm()[1].clone()
    _aim_ticks(e, PalmAim(e, distance=0.5), 3)
    after = _miss(e)
    assert before.median() > 0.03
    assert after.median() < 0.005 and (after < 0.01).float().mean() > 0.8  # 3 ticks of 3 degrees a DOF
    assert (after <= before + 1e-4).all()
    # the palm is turned by well under a degree, so the approach angle the brain chose is kept
    turn = torch.rad2deg(torch.acos((e._palm()[1] * normal0).sum(1).clamp(-1, 1)))
    assert turn.max() < 1.0


def test_aim_jacobian_matches_the_host_kinematics():
    """The finite-difference palm Jacobian's position rows against the host arm model (ArmSpec.fk, numpy)."""
    from warp_hand.rotations import quat_to_matrix
    from warp_hand.scenarios import PALM_CENTRE

    e = _env_with_paths(torch.zeros(N, 2))
    aim = PalmAim(e)
    palm, _ = aim._palm_poses(e.q)
    spec = ArmSpec.load()

    def host_palm(q):
        p, r = spec.fk(q)
        return p + quat_to_matrix(r) @ np.asarray(PALM_CENTRE)

    q0 = e.q[0].double().numpy()
    np.testing.assert_allclose(palm[0, 0].numpy(), host_palm(q0), atol=1e-5)
    for j in range(7):
        dq = np.zeros(7)
        dq[j] = 1e-4
        host = (host_palm(q0 + dq) - host_palm(q0 - dq)) / 2e-4
        np.testing.assert_allclose(((palm[1 + j, 0] - palm[0, 0]) / aim.eps).numpy(), host, atol=2e-2)


def test_aim_leaves_far_objects_and_objects_flying_away_alone():
    off = torch.full((N, 2), 0.04)
    far = _env_with_paths(off, distance_m=0.8)
    assert PalmAim(far, distance=0.4).step(far.q.clone(), far._palm()[0].clone(), TICK).abs().max() == 0
    away = _env_with_paths(off)
    away.obj_vel.neg_()
    assert PalmAim(away, distance=0.4).step(away.q.clone(), away._palm()[0].clone(), TICK).abs().max() == 0
