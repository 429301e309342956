"""The object solve's lanes (kernels.object_body): an env's contacts shared among a block's threads and summed
by tile reductions give the one-lane (serial) solve to float32 rounding, write every touching point's force and
no other, and repeat bit for bit (issue 8). The CPU runs the lanes as cooperative fibers
(wp.config.enable_cpu_blocks)."""
import numpy as np
import pytest
import warp as wp
from warp_hand.kernels.object_body import nth_bit

from warp_hand.model import HandBuilder
from warp_hand.rotations import quat_axis_angle
from warp_hand.scenarios import random_throws, reset_all
from warp_hand.sim import HandSim

CUDA = pytest.mark.skipif(not wp.is_cuda_available(), reason="needs a CUDA device")


def _pressed(device):
    """A soft-hand sim one substep into hard contact: objects thrown at the palms from 5-7 cm at 2.5-3 m/s."""
    n = 6
    model = HandBuilder("soft").finalize(n, device)
    rng = np.random.default_rng(2)
    model.set_object_shapes(np.arange(n) % 4)
    sim = HandSim(model, substeps=1, use_graph=False)
    wrist_pos = rng.uniform(-0.2, 0.2, (n, 3)) + [0, 1.2, 0]
    wrist_rot = np.stack([quat_axis_angle(a, rng.uniform(0, np.pi)) for a in rng.normal(size=(n, 3))])
    throw = random_throws(model, rng, wrist_pos, wrist_rot, dist=(0.05, 0.07), speed=(2.5, 3.0))
    reset_all(sim, np.zeros(model.num_links), wrist_pos, wrist_rot, *throw)
    for _ in range(60):
        sim.step()
        count = sim.derived.soft_count.numpy()
        if (count >= 5).sum() >= 3 and count.max() >= 30:
            break
    return sim


@pytest.fixture(scope="module", params=["cpu", pytest.param("cuda", marks=CUDA)])
def pressed(request):
    return _pressed(request.param)


def _solve(sim, lanes):
    d, s0, s1 = sim.derived, sim.state, sim._next
    d.soft_force.fill_(float("nan"))
    d.contact_force.fill_(float("nan"))
    sim.object_lanes = lanes
    sim.object_solve(s0, s1)
    return {k: getattr(s1, k).numpy().copy() for k in ("obj_pos", "obj_rot", "obj_vel", "obj_omega")} | {
        "soft_force": d.soft_force.numpy().copy(), "contact_force": d.contact_force.numpy().copy()}


@pytest.mark.parametrize("lanes", [4, 32, 64])
def test_lanes_give_the_serial_solve(pressed, lanes):
    sim = pressed
    sim.substep(sim.state, sim._next)  # fills this substep's contacts (one lane)
    count = sim.derived.soft_count.numpy()
    assert count.max() >= 30 and (count >= 5).sum() >= 3, f"too little contact to test: {count}"
    pen = sim.derived.soft_pen.numpy()
    wp.config.enable_cpu_blocks = True
    try:
        ref = _solve(sim, 1)
        out = _solve(sim, lanes)
        again = _solve(sim, lanes)
    finally:
        wp.config.enable_cpu_blocks = False
        sim.object_lanes = 1
    touching = pen > 0.0
    assert np.isfinite(ref["soft_force"][touching]).all() and np.isnan(ref["soft_force"][~touching]).all()
    assert np.isfinite(out["soft_force"][touching]).all(), "a touching point's force was not written"
    assert np.isnan(out["soft_force"][~touching]).all(), "a force was written for a point that does not touch"
    for k in ref:
        r, o, o2 = (run[k][touching] if k == "soft_force" else run[k] for run in (ref, out, again))
        assert np.array_equal(o, o2), f"{k} did not repeat"
        scale = np.abs(r).max()
        assert np.abs(o - r).max() <= 1e-5 * scale + 1e-7, f"{k}: {np.abs(o - r).max()} of {scale}"
    assert not np.array_equal(out["obj_vel"], ref["obj_vel"])  # the sums really ran in another order


def test_lanes_walking_every_point_take_the_same_ranks(pressed):
    """With 32 lanes, building each word from the points' depths (soft_bits_walk 0) hands every lane the same
    touching points, in the same order, as soft_predict's bits: the same solve, bit for bit."""
    sim = pressed
    sim.substep(sim.state, sim._next)
    wp.config.enable_cpu_blocks = True
    try:
        bits = _solve(sim, 32)
        sim.soft_bits_walk = 0
        walk = _solve(sim, 32)
    finally:
        wp.config.enable_cpu_blocks = False
        sim.soft_bits_walk, sim.object_lanes = 1, 1
    for k in bits:
        assert np.array_equal(bits[k], walk[k], equal_nan=True), k


def test_the_cpu_runs_one_lane_without_cpu_blocks():
    """wp.launch_tiled gives the CPU one lane unless enable_cpu_blocks: a setting of 32 lanes is the serial
    solve, bit for bit."""
    sim = _pressed("cpu")
    sim.substep(sim.state, sim._next)
    ref = _solve(sim, 1)
    out = _solve(sim, 32)
    sim.object_lanes = 1
    for k in ref:
        assert np.array_equal(ref[k], out[k], equal_nan=True), k


@pytest.mark.parametrize("text", ["0", "24", "2048", "many"])
def test_a_bad_lane_count_is_refused_by_name(text):
    from warp_hand.sim import object_lanes

    with pytest.raises(ValueError, match="WARP_HAND_OBJECT_LANES must be a power of two"):
        object_lanes(text)
    assert object_lanes("64") == 64


@wp.kernel
def _nth_bits(words: wp.array(dtype=wp.uint32), out: wp.array2d(dtype=int)):
    k, n = wp.tid()
    if n < wp.bit_count(words[k]):
        out[k, n] = nth_bit(words[k], n)


def test_nth_bit_finds_each_set_bit_in_order():
    """The rank walk's bit search (next_touching) against numpy: every set bit of random words, lowest first."""
    rng = np.random.default_rng(5)
    words = np.concatenate([rng.integers(0, 2**32, 60, dtype=np.uint64), [0, 1, 2**31, 2**32 - 1]]).astype(np.uint32)
    words[:20] &= rng.integers(0, 2**32, 20, dtype=np.uint64).astype(np.uint32)  # sparser words too
    out = wp.full((len(words), 32), -1, dtype=int, device="cpu")
    wp.launch(_nth_bits, (len(words), 32), inputs=[wp.array(words, dtype=wp.uint32, device="cpu")], outputs=[out],
              device="cpu")
    got = out.numpy()
    for k, w in enumerate(words):
        want = [j for j in range(32) if (int(w) >> j) & 1]
        assert got[k, :len(want)].tolist() == want and (got[k, len(want):] == -1).all(), hex(w)
