"""CPU and CUDA give the same result; the CUDA graph replays the eager substeps exactly.

Skipped where Warp finds no CUDA device (CI has none); run on the GPU machine and reported in
BENCHMARKS.md.
"""
import numpy as np
import pytest
import warp as wp

from warp_hand.model import HandBuilder
from warp_hand.rotations import quat_axis_angle
from warp_hand.scenarios import random_targets, random_throws, reset_all
from warp_hand.sim import HandSim

needs_cuda = pytest.mark.skipif(wp.get_cuda_device_count() == 0, reason="no CUDA device: Warp runs on the CPU here")


def run(device, use_graph, steps, throws=True, n=64, seed=5, hand="soft"):
    model = HandBuilder(hand).finalize(n, device)
    rng = np.random.default_rng(seed)
    model.set_object_shapes(rng.integers(0, 4, n))
    sim = HandSim(model, substeps=20, use_graph=use_graph)
    wrist_pos = np.tile([0.0, 1.2, 0.0], (n, 1))
    wrist_rot = np.stack([quat_axis_angle(a, rng.uniform(0, np.pi)) for a in rng.normal(size=(n, 3))])
    obj = random_throws(model, rng, wrist_pos, wrist_rot)
    if not throws:
        obj = (obj[0] + [0.0, 50.0, 0.0],) + obj[1:]
    reset_all(sim, np.zeros(model.num_links), wrist_pos, wrist_rot, obj[0], obj[1], obj[2], obj[3])
    out = []
    for _ in range(steps):
        sim.control.q_target.assign(random_targets(model, rng))
        sim.control.wrist_vel_cmd.assign(rng.normal(0.0, 0.2, (n, 3)).astype(np.float32))
        sim.step()
        out.append((sim.state.q.numpy().copy(), sim.state.obj_pos.numpy().copy()))
    return out


HANDS = pytest.mark.parametrize("hand", ["skeleton", "soft"])


@needs_cuda
@HANDS
def test_cuda_graph_equals_eager_cuda(hand):
    a = run("cuda:0", True, 5, hand=hand)
    b = run("cuda:0", False, 5, hand=hand)
    for (qa, pa), (qb, pb) in zip(a, b):
        assert np.array_equal(qa, qb) and np.array_equal(pa, pb)


@needs_cuda
@HANDS
def test_cpu_and_cuda_agree_without_contact(hand):
    cpu = run("cpu", False, 10, throws=False, hand=hand)
    gpu = run("cuda:0", True, 10, throws=False, hand=hand)
    dq = max(np.abs(c[0] - g[0]).max() for c, g in zip(cpu, gpu))
    print(f"{hand}: max joint difference cpu vs cuda, 200 ms, no contact: {dq:.2e} rad")
    assert dq < 1e-4


@needs_cuda
@HANDS
def test_cpu_and_cuda_agree_with_contact(hand):
    """Contacts amplify float rounding differences (FMA, sqrt); most envs still agree closely."""
    cpu = run("cpu", False, 10, hand=hand)
    gpu = run("cuda:0", True, 10, hand=hand)
    dq = np.stack([np.abs(c[0] - g[0]).max(1) for c, g in zip(cpu, gpu)]).max(0)  # per env
    dp = np.stack([np.linalg.norm(c[1] - g[1], axis=1) for c, g in zip(cpu, gpu)]).max(0)
    print(f"{hand}, with contact, 200 ms: joint diff median {np.median(dq):.2e} max {dq.max():.2e} rad; "
          f"object diff median {np.median(dp):.2e} max {dp.max():.2e} m")
    assert np.median(dq) < 1e-3 and np.median(dp) < 1e-4
    assert np.quantile(dp, 0.9) < 5e-3
