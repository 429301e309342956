"""On the CPU a policy step is captured once as a Warp graph (APIC) and replayed (with an observer, one graph a
substep); it gives the same states, bit for bit, as the launches one by one, with contact, with an odd number of
substeps (the last state copied back) and with a reset between steps."""
import numpy as np
import pytest

from warp_hand.model import HandBuilder
from warp_hand.rotations import quat_axis_angle
from warp_hand.scenarios import random_targets, random_throws, reset_all
from warp_hand.sim import HandSim


def rollout(use_graph: bool, hand: str, substeps: int, n: int = 8, steps: int = 8, seed: int = 5,
            observe: bool = False):
    model = HandBuilder(hand).finalize(n, "cpu")
    rng = np.random.default_rng(seed)
    model.set_object_shapes(rng.integers(0, 4, n))
    sim = HandSim(model, substeps=substeps, use_graph=use_graph)
    seen = []  # with an observer: what it is shown after every substep
    if observe:
        sim.observer = lambda state: seen.append([state.obj_pos.numpy().copy(), state.q.numpy().copy()]
                                                 + ([state.soft_pos.numpy().copy()] if model.num_points else []))
    wrist_pos = np.tile([0.0, 1.2, 0.0], (n, 1))
    wrist_rot = np.stack([quat_axis_angle(a, rng.uniform(0, np.pi)) for a in rng.normal(size=(n, 3))])
    throw = random_throws(model, rng, wrist_pos, wrist_rot)
    reset_all(sim, np.zeros(model.num_links), wrist_pos, wrist_rot, *throw)
    out, touched = [], 0
    for k in range(steps):
        if k == steps - 2:  # a reset between two replays of the graph
            reset_all(sim, np.zeros(model.num_links), wrist_pos, wrist_rot, *random_throws(model, rng, wrist_pos,
                                                                                          wrist_rot))
        sim.control.q_target.assign(random_targets(model, rng))
        sim.control.wrist_vel_cmd.assign(rng.normal(0.0, 0.2, (n, 3)).astype(np.float32))
        sim.step()
        touched += int(sim.derived.touch_seen.numpy().sum()) + int((sim.derived.contact_pen.numpy() > 0).sum())
        arrays = [sim.state.q, sim.state.qd, sim.state.obj_pos, sim.state.obj_vel, sim.state.wrist_pos]
        if model.num_points:
            arrays += [sim.state.soft_pos, sim.state.soft_vel]
        out.append([a.numpy().copy() for a in arrays])
    return out + seen, touched, sim


@pytest.mark.parametrize("hand,substeps", [("soft", 20), ("soft", 15), ("skeleton", 15)])
def test_cpu_graph_equals_launches(hand, substeps):
    a, touched, sim = rollout(True, hand, substeps)
    assert sim._graph is not None and sim._commands is None  # the graph ran, not the recorded commands
    b, _, sim = rollout(False, hand, substeps)
    assert sim._graph is None and sim._commands is not None
    assert touched > 0  # the throws reach the hand: contact is part of what is compared
    assert len(a) == len(b)
    for step_a, step_b in zip(a, b):
        for x, y in zip(step_a, step_b):
            assert np.array_equal(x, y)


@pytest.mark.parametrize("hand", ["soft", "skeleton"])
def test_cpu_substep_graphs_with_an_observer_equal_launches(hand):
    """With an observer (warp-hand catch samples its frames so) every substep is its own CPU graph."""
    a, touched, sim = rollout(True, hand, 15, observe=True)
    assert sim._substep_graphs is not None and sim._commands is None and sim._graph is None
    b, _, sim = rollout(False, hand, 15, observe=True)
    assert sim._commands is not None and sim._substep_graphs is None
    assert touched > 0 and len(a) == len(b) == 8 + 8 * 15  # the steps' states, then every substep's
    for step_a, step_b in zip(a, b):
        for x, y in zip(step_a, step_b):
            assert np.array_equal(x, y)


def test_a_changed_substep_count_is_captured_again():
    """substeps set after the first step: the graph is made again (it keeps the count it was captured with)."""
    runs = []
    for use_graph in (True, False):
        model = HandBuilder("soft").finalize(2, "cpu")
        rng = np.random.default_rng(3)
        sim = HandSim(model, substeps=10, use_graph=use_graph)
        for substeps in (10, 10, 5, 5, 7):
            sim.substeps = substeps
            sim.control.q_target.assign(random_targets(model, rng))
            sim.step()
        runs.append([a.numpy().copy() for a in (sim.state.q, sim.state.qd, sim.state.soft_pos)])
    for x, y in zip(*runs):
        assert np.array_equal(x, y)
