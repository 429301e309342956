"""The proactive environment (Section 5.3): VecEnv contract, Table 5.1 actions, rewards, resets."""
import math

import numpy as np
import torch

from warp_hand.envs.proactive import TERMS, ProactiveConfig, ProactiveEnv


def make(n=6, **kw):
    return ProactiveEnv(n, "cpu", ProactiveConfig(**kw))


def test_shapes_contract_and_double_buffered_observations():
    env = make(hand="skeleton")
    obs = env.get_observations()["policy"]
    assert obs.shape == (6, env.obs_dim) and env.num_actions == 17 and env.max_episode_length == 25
    assert torch.isfinite(obs).all()
    kept = obs.clone()
    obs2, rew, done, extras = env.step(torch.rand(6, 17) * 2 - 1)
    assert torch.equal(obs, kept)  # the previous step's tensor is untouched (rsl-rl still holds it)
    assert obs2["policy"].data_ptr() != obs.data_ptr()
    assert rew.shape == (6,) and done.shape == (6,) and extras["time_outs"].dtype == torch.bool
    assert set(extras["log"]) >= {f"/reward/{t}" for t in TERMS}


def test_actions_follow_table_5_1():
    env = make(n=2, hand="skeleton")
    spec = env.model.spec
    q0 = env.sim.control.q_target.numpy().copy()
    a = torch.zeros(2, 17)
    a[0] = -0.5  # negative: add_abs DOFs still close, the others open
    a[1] = 5.0  # clamped to 1
    env.step(a)
    q = env.sim.control.q_target.numpy()
    step = math.radians(60.0)
    for k, act in enumerate(spec.actions):
        link = spec.link_index(act["dof"])
        lo = math.radians(act["clamp"][0])
        if act["dof"] == "TMC.y":
            z = spec.link_index("TMC.z")
            hi0, hi1 = q[0, z] + math.radians(20), q[1, z] + math.radians(20)
        else:
            hi0 = hi1 = math.radians(act["clamp"][1])
        d0 = 0.5 * step if act["add_abs"] else -0.5 * step
        assert math.isclose(q[0, link], min(max(q0[0, link] + d0, lo), hi0), abs_tol=1e-5), act["dof"]
        assert math.isclose(q[1, link], min(max(q0[1, link] + step, lo), hi1), abs_tol=1e-5), act["dof"]


def test_signed_actions_open_the_add_absolute_dofs_too():
    """ProactiveConfig.signed_actions: a negative action opens every DOF (Table 5.1's add-absolute ones as well),
    within the same clamps; a positive one moves them as the default does."""
    plain, env = make(n=2, hand="skeleton"), make(n=2, hand="skeleton", signed_actions=True)
    spec = env.model.spec
    a = torch.full((2, 17), 0.5)
    for e in (plain, env):
        e.step(a)  # both close by 30 degrees
    assert np.allclose(plain.sim.control.q_target.numpy(), env.sim.control.q_target.numpy())
    q0 = env.sim.control.q_target.numpy().copy()
    for e in (plain, env):
        e.step(torch.full((2, 17), -0.25))  # open (signed) by 15 degrees
    q, q_plain = env.sim.control.q_target.numpy(), plain.sim.control.q_target.numpy()
    closing = [act for act in spec.actions if act["add_abs"] and act["dof"] != "TMC.y"]
    flexions = [spec.link_index(act["dof"]) for act in closing]
    assert flexions and np.all(q[:, flexions] < q0[:, flexions])  # opened
    assert np.all(q_plain[:, flexions] >= q0[:, flexions]) and np.any(q_plain[:, flexions] > q0[:, flexions])
    lo = np.radians([act["clamp"][0] for act in closing])
    assert np.allclose(q[:, flexions], np.maximum(q0[:, flexions] - math.radians(15.0), lo), atol=1e-5)


def test_thumb_x_action_is_an_18th_action_on_tmc_x_within_its_range():
    """ProactiveConfig.thumb_x_action: the first 17 actions move what Table 5.1 says, the 18th adds a x 60
    degrees (signed) to TMC.x's target, clamped to [0, 60] degrees; without it TMC.x's target stays at the
    reset's 0."""
    plain, env = make(n=2, hand="skeleton"), make(n=2, hand="skeleton", thumb_x_action=True)
    assert (plain.num_actions, env.num_actions) == (17, 18)
    x = env.model.spec.link_index("TMC.x")
    a = torch.zeros(2, 18)
    a[0, 17], a[1, 17] = 0.25, 1.0
    a[:, :17] = 0.3
    env.step(a)
    plain.step(a[:, :17])
    q, q_plain = env.sim.control.q_target.numpy(), plain.sim.control.q_target.numpy()
    assert np.allclose(np.delete(q, x, axis=1), np.delete(q_plain, x, axis=1))
    assert np.allclose(q[:, x], np.radians([15.0, 60.0]), atol=1e-5) and np.all(q_plain[:, x] == 0.0)
    env.step(a)  # the clamp: 60 degrees at most
    assert np.allclose(env.sim.control.q_target.numpy()[:, x], np.radians([30.0, 60.0]), atol=1e-5)
    a[:, 17] = -0.375
    env.step(a)  # opens again, down to 0
    assert np.allclose(env.sim.control.q_target.numpy()[:, x], np.radians([7.5, 37.5]), atol=1e-5)
    env.step(a)
    assert np.allclose(env.sim.control.q_target.numpy()[:, x], np.radians([0.0, 15.0]), atol=1e-5)


def test_rewards_match_the_formulas_and_time_outs_are_apart():
    env = make(n=8, hand="soft", episode_s=0.12)  # 3 decisions
    assert env.max_episode_length == 3
    seen_timeout = False
    for _ in range(9):
        obs, rew, done, extras = env.step(torch.zeros(8, 17))
        terms = torch.stack([extras["log"][f"/reward/{t}"] for t in TERMS])
        assert torch.isfinite(terms).all() and torch.isfinite(rew).all()
        t = env._terms.numpy()
        w = env.cfg.weights
        assert np.allclose(rew.numpy(), w[0] * t[:, 0] + w[1] * t[:, 1] + w[2] * t[:, 2] + t[:, 3] + t[:, 4], atol=1e-6)
        tout = extras["time_outs"].numpy()
        assert np.all(done.numpy()[tout])  # a time-out ends the episode
        assert np.all(t[tout, 4] != 0.0) and np.all(t[~tout, 4] == 0.0)  # r_steady only at the end
        assert np.all((t[:, 3] == -1.0) == (done.numpy() & ~tout))  # r_distance only on termination
        seen_timeout |= bool(tout.any())
    assert seen_timeout
    assert env.episode_length_buf.max() <= env.max_episode_length


def test_step_reward_terms_from_sensor_counts():
    """The kernel's terms for crafted sensor counts: r_inside = (e^(3n) - 1) / (e^3 - 1) with
    n = clamp(inside / 14, 0, 1); r_thumb = (thumb - 2) / 2; r_outside = outside / 7."""
    import warp as wp
    from warp_hand.kernels.proactive import proactive_rewards

    from warp_hand.scenarios import PALM_CENTRE

    counts = np.array([[0, 0, 0], [5, 2, 1], [10, 4, 7], [20, 4, 3]], dtype=np.int32)  # inside, thumb, outside
    n = len(counts)
    outs = [wp.zeros((n, 5), dtype=float), wp.zeros(n, dtype=float), wp.zeros(n, dtype=int), wp.zeros(n, dtype=int),
            wp.zeros(n, dtype=int)]
    def launch(obj_pos):
        wp.launch(proactive_rewards, dim=n,
                  inputs=[wp.vec3(*PALM_CENTRE), 0.24, 25, 4.0, 0.7, 0.3, -1.0, wp.zeros(n, dtype=wp.vec3),
                          wp.array(np.tile([0, 0, 0, 1.0], (n, 1)), dtype=wp.quat), wp.array(obj_pos, dtype=wp.vec3),
                          wp.array(counts), wp.array(np.full(n, 3), dtype=int), wp.ones(n, dtype=int)],
                  outputs=outs, device="cpu")

    launch(np.zeros((n, 3)))
    terms = outs[0].numpy()
    inside = counts[:, 0] + counts[:, 1]
    norm = np.clip(inside / 14.0, 0, 1)
    assert np.allclose(terms[:, 0], (np.exp(3 * norm) - 1) / (np.exp(3) - 1), atol=1e-6)
    assert np.allclose(terms[:, 1], (counts[:, 1] - 2) / 2.0)
    assert np.allclose(terms[:, 2], counts[:, 2] / 7.0)
    assert np.all(terms[:, 3:] == 0.0)  # object at the wrist origin: within 24 cm; not the last step
    assert np.allclose(outs[1].numpy(), 0.7 * terms[:, 0] + 0.3 * terms[:, 1] - terms[:, 2])
    launch(np.tile([0.0, 0.5, 0.0], (n, 1)))  # 50 cm from the wrist: dropped
    assert np.all(outs[0].numpy()[:, 3] == -4.0) and np.all(outs[2].numpy() == 1)


def test_an_object_farther_than_max_distance_is_dropped_only_after_it_came_within_it():
    """The drop rule's memory (near): 50 cm away before the object ever came within 24 cm is no drop; within 24 cm
    sets near; 50 cm after that is a drop (r_distance -4, terminated)."""
    import warp as wp
    from warp_hand.kernels.proactive import proactive_rewards

    near = wp.zeros(1, dtype=int)
    outs = [wp.zeros((1, 5), dtype=float), wp.zeros(1, dtype=float), wp.zeros(1, dtype=int), wp.zeros(1, dtype=int),
            wp.zeros(1, dtype=int)]

    def launch(y):
        wp.launch(proactive_rewards, dim=1,
                  inputs=[wp.vec3(0.0, 0.0, 0.0), 0.24, 25, 4.0, 0.7, 0.3, -1.0, wp.zeros(1, dtype=wp.vec3),
                          wp.array([[0, 0, 0, 1.0]], dtype=wp.quat), wp.array([[0.0, y, 0.0]], dtype=wp.vec3),
                          wp.zeros((1, 3), dtype=int), wp.array([3], dtype=int), near],
                  outputs=outs, device="cpu")
        return outs[0].numpy()[0, 3], outs[2].numpy()[0], near.numpy()[0]

    assert launch(0.5) == (0.0, 0, 0)  # on its way in
    assert launch(0.1) == (0.0, 0, 1)  # arrived
    assert launch(0.5) == (-4.0, 1, 1)  # left again: dropped


def test_throws_from_beyond_max_distance_are_not_ended_on_their_way_in():
    """distance 50 cm, max_distance 24 cm: after the first decision (40 ms at 5 m/s, 30 cm away) no env has ended;
    (before session 15 every one was ended as dropped at its first step)."""
    env = make(n=8, hand="skeleton", distance=(0.5, 0.5), speed=(5.0, 5.0))
    _, _, dones, _ = env.step(torch.zeros(8, 17))
    assert not dones.any()
    assert not env.last_flags["dropped"].any()


def test_curriculum_shapes_and_resets_only_of_finished_envs():
    env = make(n=16, hand="skeleton", shapes=(0,))
    assert set(env.model.obj_shape.numpy()) == {0}
    env.set_shapes((2, 3))
    ep_before = env._episode.numpy().copy()
    shapes_before = env.model.obj_shape.numpy().copy()
    for _ in range(30):
        _, _, done, _ = env.step(torch.zeros(16, 17))
    ep = env._episode.numpy()
    restarted = ep > ep_before
    assert restarted.any()
    assert set(env.model.obj_shape.numpy()[restarted]) <= {2, 3}
    assert np.array_equal(env.model.obj_shape.numpy()[~restarted], shapes_before[~restarted])
    try:
        env.set_shapes((7,))
        raise AssertionError("an unknown shape id was accepted")
    except ValueError:
        pass


def test_shape_tallies_count_each_ended_episode_under_its_shape():
    env = make(n=8, hand="skeleton", shapes=(1, 3))
    ended_envs = held_envs = 0
    for _ in range(27):  # past the 25-decision episode: every env ends at least once
        _, _, done, _ = env.step(torch.zeros(8, 17))
        ended_envs += int(done.sum())
        held_envs += int((done & env.last_flags["held_at_end"]).sum())
    ended, held = env.take_shape_tallies()
    assert sum(ended) == ended_envs >= 8 and sum(held) == held_envs
    assert ended[0] == ended[2] == 0 and ended[1] + ended[3] == ended_envs  # only cubes and prisms were thrown
    assert all(h <= e for h, e in zip(held, ended))
    assert env.take_shape_tallies() == ([0.0] * 4, [0.0] * 4)  # taken: the tallies start again


def test_random_heuristic_brain_drives_the_environment():
    from warp_hand.heuristics import RandomProactive

    env = make(n=4, hand="soft")
    brain = RandomProactive(seed=1)
    obs = env.get_observations()["policy"]
    a = brain(obs)
    assert a.shape == (4, 17) and a.min() >= -1 and a.max() <= 1
    assert torch.equal(RandomProactive(seed=1)(obs), a)  # seeded
    for _ in range(30):
        obs = env.step(brain(obs))[0]["policy"]
    assert torch.isfinite(obs).all()


def test_a_nan_env_is_detected_reset_and_kept_out_of_the_batch():
    env = make(n=4, hand="soft")
    env.step(torch.zeros(4, 17))
    q = env.sim.state.q.numpy()
    q[2, 5] = float("nan")
    env.sim.state.q.assign(q)
    obs, rew, done, extras = env.step(torch.zeros(4, 17))
    assert done[2] and not extras["time_outs"][2]
    assert torch.isfinite(rew).all() and rew[2] == 0.0
    assert extras["log"]["/episode/nonfinite_resets"] == 1.0
    assert torch.isfinite(obs["policy"]).all()  # env 2 was reset to a fresh episode
    assert np.isfinite(env.sim.state.q.numpy()).all() and np.isfinite(env.sim.state.soft_pos.numpy()).all()


def test_approach_cone_throws_fly_to_the_palm_from_inside_the_cone():
    """approach_deg > 0: start directions fill the cone about the unrotated palm normal (+z) and no more, and
    each ballistic path reaches the palm centre at t = distance / speed (analytic, no simulation)."""
    from warp_hand.scenarios import PALM_CENTRE

    n, cone = 512, 50.0
    env = make(n=n, hand="skeleton", approach_deg=cone, speed=(4.0, 6.0))
    c = env.cfg
    palm = np.asarray(c.base_pos) + np.asarray(PALM_CENTRE)
    start, vel = env._obj[0].numpy().astype(float), env._obj[2].numpy().astype(float)
    rel = start - palm
    d = np.linalg.norm(rel, axis=1)
    angle = np.degrees(np.arccos(rel[:, 2] / d))
    assert angle.max() <= cone + 1e-3 and angle.max() > cone - 5.0  # fills the cone, up to its rim
    assert np.percentile(angle, 50) > 25.0  # uniform over the solid angle: the median is ~36 degrees at 50
    assert np.all((d > c.distance[0] - 1e-5) & (d < c.distance[1] + 1e-5))
    g = np.array([0.0, -9.81, 0.0])
    # t = d / speed with speed in [4, 6]: the path is at the palm centre at one such t
    ts = np.linspace(d / 6.0, d / 4.0, 400).T  # (n, 400)
    pos = start[:, None] + vel[:, None] * ts[..., None] + 0.5 * g * ts[..., None] ** 2
    assert np.linalg.norm(pos - palm, axis=2).min(axis=1).max() < 2e-3
    default = make(n=n, hand="skeleton")._obj[0].numpy() - palm  # approach 0: on the normal
    assert np.abs(default[:, :2]).max() < 1e-5


def test_palm_up_pose_turns_the_hand_and_the_throw_together():
    """pose "palm_up": the palm normal points up within the 40 degree x turn (world y >= cos 40), the object starts
    straight above the palm centre and falls onto it; "fingers_up" (the default) keeps the palm normal within 40
    degrees of the horizontal and the throws on world +z. (Both aim at the palm centre: the cone test checks the
    ballistic paths.)"""
    from warp_hand.rotations import quat_to_matrix
    from warp_hand.scenarios import PALM_CENTRE

    n = 256
    for pose, up in (("palm_up", True), ("fingers_up", False)):
        env = make(n=n, hand="skeleton", pose=pose)
        palm = np.asarray(env.cfg.base_pos) + np.asarray(PALM_CENTRE)
        rots = np.stack([quat_to_matrix(q) for q in env._wrist_rot.numpy()])  # (x, y, z, w) quats
        normal = rots[:, :, 2]
        start = env._obj[0].numpy() - palm
        d = np.linalg.norm(start, axis=1)
        if up:
            assert normal[:, 1].min() >= np.cos(np.radians(40.0)) - 1e-5 and normal[:, 1].min() < 0.8
            assert np.allclose(start / d[:, None], [0.0, 1.0, 0.0], atol=1e-5)
        else:
            assert np.abs(normal[:, 1]).max() <= np.sin(np.radians(40.0)) + 1e-5
            assert np.allclose(start / d[:, None], [0.0, 0.0, 1.0], atol=1e-5)
        # the palm centre stays put whatever the turn
        wrist = env._wrist_pos.numpy()
        centre = wrist + rots @ np.asarray(PALM_CENTRE)
        assert np.allclose(centre, palm, atol=1e-5)


def test_rot_x_mid_centres_the_tilt_of_the_fingers():
    """rot_x_mid_deg: the turn about the hand's x axis is centred on it. Palm up with no z turn, the fingers'
    world-up component is sin(turn) (the fingers point along world -z in the flat palm-up pose and the turn is
    about the palm's x axis), so with mid -30 and a 10 degree spread it lies within sin(-40)..sin(-20)."""
    from warp_hand.rotations import quat_to_matrix

    env = make(n=128, hand="skeleton", pose="palm_up", rot_z_deg=0.0, rot_x_deg=10.0, rot_x_mid_deg=-30.0)
    up = np.stack([quat_to_matrix(q) for q in env._wrist_rot.numpy()])[:, 1, 1]
    assert up.min() >= np.sin(np.radians(-40.0)) - 1e-5 and up.max() <= np.sin(np.radians(-20.0)) + 1e-5
    assert up.max() - up.min() > 0.25  # spread over the range, not one value


def test_aim_offset_spreads_the_arrivals_over_a_disc_in_the_palm_plane():
    """aim_offset > 0: each ballistic path passes through a point of the palm's plane (the hand frame's x-y plane
    through the palm centre) at most aim_offset from the centre, filling the disc (uniform by area: the median
    radius is about 0.71 aim_offset); the start points are those of aim 0 (the same random draws first)."""
    from warp_hand.rotations import quat_to_matrix
    from warp_hand.scenarios import PALM_CENTRE

    n, aim = 512, 0.05
    env = make(n=n, hand="skeleton", approach_deg=40.0, speed=(4.0, 6.0), aim_offset=aim)
    ref = make(n=n, hand="skeleton", approach_deg=40.0, speed=(4.0, 6.0))
    c = env.cfg
    palm = np.asarray(c.base_pos) + np.asarray(PALM_CENTRE)
    start, vel = env._obj[0].numpy().astype(float), env._obj[2].numpy().astype(float)
    assert np.array_equal(start, ref._obj[0].numpy().astype(float))
    normal = np.array([quat_to_matrix(q)[:, 2] for q in env._wrist_rot.numpy()])  # palm normal, world
    g = np.array([0.0, -9.81, 0.0])
    ts = np.linspace(0.0, 0.1, 4001)  # the first crossing of the palm plane, on the ballistic path
    pos = start[:, None] + vel[:, None] * ts[None, :, None] + 0.5 * g * ts[None, :, None] ** 2
    height = ((pos - palm) * normal[:, None]).sum(-1)
    k = np.argmax(height <= 0.0, axis=1)
    assert np.all(height[np.arange(n), k] <= 0.0)
    r = np.linalg.norm(pos[np.arange(n), k] - palm, axis=1)
    assert r.max() < aim + 2e-3 and r.max() > 0.9 * aim
    assert 0.6 * aim < np.median(r) < 0.8 * aim


def test_touch_latch_observes_contacts_between_decisions():
    """With touch_latch the sensors read 1 for any touch during the 40 substeps before a decision; without
    it, only the touch at the decision instant. The same throws with the same actions: the latched readings
    contain the instantaneous ones, and catch touches the instant misses (the skeleton hand's bounces)."""
    envs = {latch: ProactiveEnv(8, "cpu", ProactiveConfig(hand="skeleton", seed=3, touch_latch=latch))
            for latch in (False, True)}
    m = envs[False].model
    k = 4 + 13 * m.num_bones
    more = 0
    for _ in range(12):
        obs = {}
        for latch, env in envs.items():
            o, _, done, _ = env.step(torch.zeros(8, env.num_actions))
            obs[latch] = o["policy"][:, k:k + m.num_sensors].clone()
        assert torch.all(obs[True] >= obs[False])
        more += int((obs[True] > obs[False]).sum())
    assert more > 0
    # a new episode starts with nothing latched from the last one (the object starts 16-24 cm away)
    env = envs[True]
    env.sim.derived.touch_seen.fill_(1.0)
    env.reset()
    assert float(env.get_observations()["policy"][:, k:k + m.num_sensors].sum()) == 0.0


def test_observed_velocities_are_relative_to_the_moving_wrist():
    """proactive_observe takes the wrist's own motion out of the bone and object velocities: a bone and an object
    carried rigidly by a wrist that moves (1, 0, 0.5) m/s and turns at 2 rad/s about a tilted axis read zero velocity
    and zero angular velocity; motion on top of that reads as itself in the wrist frame. (Before session 15 the
    world velocities were observed: a brain trained with a still wrist saw the arm's 2-3 m/s in the pipeline.)"""
    import warp as wp
    from warp_hand.kernels.proactive import proactive_observe

    q = np.array([math.sin(0.3), 0.0, 0.0, math.cos(0.3)])  # 0.6 rad about x
    wpos, wv, ww = np.array([0.1, 1.2, -0.3]), np.array([1.0, 0.0, 0.5]), np.array([0.0, 2.0 * 0.6, 2.0 * 0.8])
    bone, obj = np.array([0.12, 1.25, -0.28]), np.array([0.05, 1.4, -0.1])
    carried = lambda p: wv + np.cross(ww, p - wpos)  # noqa: E731
    extra_v, extra_w = np.array([0.0, -3.0, 0.0]), np.array([1.0, 0.0, 0.0])

    def obs(obj_vel, obj_omega):
        v3 = lambda a: wp.array([a], dtype=wp.vec3)  # noqa: E731
        out = wp.zeros((1, 36), dtype=float)
        wp.launch(proactive_observe, dim=1,
                  inputs=[1, 0, wp.vec3(0.0, 0.0, 0.0), 36, v3(wpos), wp.array([q], dtype=wp.quat), v3(wv), v3(ww),
                          wp.array([[bone]], dtype=wp.vec3), wp.array([[q]], dtype=wp.quat),
                          wp.array([[carried(bone)]], dtype=wp.vec3), wp.array([[ww]], dtype=wp.vec3),
                          wp.zeros((1, 0), dtype=float), wp.array([0], dtype=int), v3(obj),
                          wp.array([[0, 0, 0, 1.0]], dtype=wp.quat), v3(obj_vel), v3(obj_omega)],
                  outputs=[out], device="cpu")
        return out.numpy()[0]

    o = obs(carried(obj), ww)
    assert np.abs(o[4 + 7:4 + 13]).max() < 1e-5  # the bone's velocity and angular velocity
    assert np.abs(o[17 + 3:17 + 6]).max() < 1e-5 and np.abs(o[17 + 10:17 + 13]).max() < 1e-5  # the object's
    o = obs(carried(obj) + extra_v, ww + extra_w)
    R = np.array([[1, 0, 0], [0, math.cos(0.6), -math.sin(0.6)], [0, math.sin(0.6), math.cos(0.6)]])
    assert np.allclose(o[17 + 3:17 + 6], R.T @ extra_v, atol=1e-5)
    assert np.allclose(o[17 + 10:17 + 13], R.T @ extra_w, atol=1e-5)
