"""The reactive environment (Sections 5.2 and 6.1): throws, actions, rewards and the VecEnv contract."""
import math

import torch

from warp_hand.envs.reactive import TERMS, ReactiveConfig, ReactiveEnv


def test_contract_and_double_buffering():
    env = ReactiveEnv(8)
    obs = env.get_observations()["policy"]
    assert obs.shape == (8, env.obs_dim) and env.num_actions == 7 and torch.isfinite(obs).all()
    kept = obs.clone()
    obs2, rew, done, extras = env.step(torch.rand(8, 7) * 2 - 1)
    assert torch.equal(obs, kept) and obs2["policy"].data_ptr() != obs.data_ptr()
    assert rew.shape == (8,) and extras["time_outs"].dtype == torch.bool
    assert set(extras["log"]) >= {f"/reward/{t}" for t in TERMS}


def test_throws_are_catchable_lobs_from_2_to_3_m():
    env = ReactiveEnv(256, cfg=ReactiveConfig(seed=3))
    c = env.cfg
    start, vel = env.obj_pos.clone(), env.obj_vel.clone()
    flat = start - env.head
    flat[:, 1] = 0
    assert flat.norm(dim=1).min() >= c.throw_distance[0] - 1e-5 and flat.norm(dim=1).max() <= c.throw_distance[1] + 1e-5
    assert torch.allclose(vel[:, [0, 2]].norm(dim=1), torch.full((256,), c.horizontal_speed), atol=1e-4)
    # each path passes through its target point, in reach, in front and not at the character's bottom left
    flat_t = env.target - start
    flat_t[:, 1] = 0
    t = (flat_t.norm(dim=1) / c.horizontal_speed)[:, None]
    assert torch.allclose(start + vel * t + 0.5 * env.g * t**2, env.target, atol=1e-4)
    r = (env.target - env.shoulder).norm(dim=1)
    assert (r <= c.reach * 0.9 + 1e-5).all() and (r >= c.min_reach - 1e-5).all()
    assert (env.target[:, 2] > env.shoulder[2]).all()
    bottom_left = (env.target[:, 0] > env.head[0]) & (env.target[:, 1] < env.shoulder[1])
    assert not bottom_left.any()
    assert (env.target[:, 0] > env.head[0]).any() and (env.target[:, 1] < env.shoulder[1]).any()  # both occur


def test_edge_share_aims_that_share_of_the_throws_at_the_workspace_edges():
    """Session 52: edge_share of the targets lie across the body or high (at_workspace_edge), the rest as before and
    still in reach and catchable; at 0 the draws are the default's, throw for throw."""
    from warp_hand.envs.reactive import at_workspace_edge

    n = 512
    base = ReactiveEnv(n, cfg=ReactiveConfig(seed=3))
    same = ReactiveEnv(n, cfg=ReactiveConfig(seed=3, edge_share=0.0))
    assert torch.equal(base.target, same.target) and torch.equal(base.obj_vel, same.obj_vel)
    share = {}
    for edge in (0.0, 0.5, 1.0):
        env = ReactiveEnv(n, cfg=ReactiveConfig(seed=3, edge_share=edge))
        rel = env.target - env.shoulder
        share[edge] = at_workspace_edge(rel).float().mean().item()
        r = rel.norm(dim=1)
        assert (r <= env.cfg.max_target_reach + 1e-5).all() and (r >= env.cfg.min_reach - 1e-5).all()
        assert not ((env.target[:, 0] > env.head[0]) & (env.target[:, 1] < env.shoulder[1])).any()
    assert share[1.0] == 1.0
    assert 0.1 < share[0.0] < 0.45  # the edges by themselves, at the default spread
    assert abs(share[0.5] - (0.5 + 0.5 * share[0.0])) < 0.08  # half aimed there, the other half as drawn


def test_edge_targets_are_drawn_in_few_rounds(monkeypatch):
    """Session 53: a reset with edge_share on draws EDGE_DRAWS candidates a target at once; one candidate a round took
    7-31 rounds (each a host sync on the GPU) for 4-256 targets, the likely cause of the edges arena's half rate."""
    from warp_hand.envs import reactive

    env = ReactiveEnv(256, cfg=ReactiveConfig(seed=3, edge_share=1.0))
    rounds = []
    check = reactive.at_workspace_edge
    monkeypatch.setattr(reactive, "at_workspace_edge", lambda x: rounds.append(len(x)) or check(x))
    env._reset(torch.ones(256, dtype=torch.bool))
    assert len(rounds) <= 2 and rounds[0] == 256 * reactive.EDGE_DRAWS
    assert check(env.target - env.shoulder).all()


def test_actions_move_at_most_3_degrees_within_the_limits():
    env = ReactiveEnv(4)
    q0 = env.q.clone()
    env.step(torch.full((4, 7), 10.0))
    step = math.radians(3.0)
    assert torch.allclose(env.q, torch.minimum(q0 + step, env.qmax), atol=1e-6)
    for _ in range(100):
        env.step(torch.full((4, 7), -1.0))
    assert (env.q >= env.qmin - 1e-6).all()


def test_reward_terms():
    env = ReactiveEnv(2)
    palm, normal = env._palm()
    moved = torch.zeros(2, 7)
    # object flying straight into the palm, its path through the palm: forward = 1, route = 1, no displacement
    env.obj_pos[:] = palm + normal * 0.5
    env.obj_vel[:] = -normal * 2.0 + 0.0
    env.g = torch.zeros(3)  # a straight path for this check
    terms = env._rewards(moved, palm, normal)
    assert torch.allclose(terms[:, 2], torch.ones(2), atol=1e-3)  # r_forward
    assert torch.allclose(terms[:, 1], torch.ones(2), atol=1e-3)  # r_route
    assert torch.all(terms[:, 0] == 0)
    # flying away along the palm normal: forward = 0
    env.obj_vel[:] = normal * 2.0
    env.obj_pos[:] = palm + normal * 0.5
    terms = env._rewards(moved, palm, normal)
    assert torch.allclose(terms[:, 2], torch.zeros(2), atol=1e-4)
    # a path that passes beyond route_max from the palm earns no route reward; at half of it, the formula
    side = torch.nn.functional.normalize(torch.cross(normal, torch.tensor([0.0, 1.0, 0.0]).expand(2, 3), dim=1), dim=1)
    R = env.cfg.route_max
    env.obj_pos[:] = palm + side * (R + 0.05) + normal * 0.5
    env.obj_vel[:] = -normal * 2.0
    assert torch.all(env._rewards(moved, palm, normal)[:, 1] == 0.0)
    env.obj_pos[:] = palm + side * (R / 2) + normal * 0.5
    half = (math.exp(1.5) - 1) / (math.exp(3) - 1)
    assert torch.allclose(env._rewards(moved, palm, normal)[:, 1], torch.full((2,), half), atol=1e-3)
    # displacement is penalised more as the object comes closer
    moved[:, 0] = 0.05
    env.obj_pos[:] = palm + normal * 0.1
    near = env._rewards(moved, palm, normal)[:, 0]
    env.obj_pos[:] = palm + normal * 1.0
    far = env._rewards(moved, palm, normal)[:, 0]
    assert (near > far).all() and (far > 0).all()
    # in the palm: +1 and the episode ends
    env.obj_pos[:] = palm
    terms = env._rewards(torch.zeros(2, 7), palm, normal)
    assert torch.all(terms[:, 3] == 1.0) and torch.all(terms[:, 4] == 0.0)


def test_reset_of_a_subset_keeps_the_other_throws():
    env = ReactiveEnv(32, cfg=ReactiveConfig(seed=5))
    for _ in range(200):
        target = env.target.clone()
        _, _, done, _ = env.step(torch.zeros(32, 7))
        assert torch.equal(env.target[~done], target[~done])
        if done.any() and (~done).any():
            assert not torch.equal(env.target[done], target[done])
            return
    raise AssertionError("no step ended some envs but not others")


def test_no_throw_is_out_of_reach_at_its_start():
    """Every throw passes through a point in reach, so none ends on the first step (a lob rising toward the
    character moves away from the shoulder at first; that is not out of reach)."""
    env = ReactiveEnv(256, "cpu", ReactiveConfig(seed=5))
    _, _, done, _ = env.step(torch.zeros(256, 7))
    assert not bool(done.any()), f"{int(done.sum())} of 256 throws ended on their first step"


def test_palm_follows_every_change_of_the_arm_angles():
    """_palm caches per version of q: every in-place write (step, reset, the timing env's copy_) gives the
    palm of the new angles, equal to a fresh environment's at the same angles."""
    env = ReactiveEnv(3, "cpu", ReactiveConfig(seed=2))
    p0, _ = env._palm()
    env.step(torch.ones(3, 7))
    p1, n1 = env._palm()
    assert (p1 - p0).norm(dim=1).min() > 1e-3
    env.q.copy_(env.q * 0.5)
    p2, n2 = env._palm()
    fresh = ReactiveEnv(3, "cpu", ReactiveConfig(seed=2))
    fresh.q.copy_(env.q)
    fresh._palm_cache = None
    pf, nf = fresh._palm()
    assert torch.allclose(p2, pf) and torch.allclose(n2, nf) and not torch.allclose(p2, p1)


def test_a_palm_hit_pays_more_head_on():
    """The step's reward at a hit: the weighted step terms + palm_hit_reward + hit_forward_bonus * r_forward,
    r_forward = (e^(3 angle / 180) - 1) / (e^3 - 1) of the object's velocity against the palm normal."""
    rewards = {}
    for name, tilt in (("head-on", 0.0), ("side", 90.0)):
        env = ReactiveEnv(1, "cpu", ReactiveConfig(seed=4))
        env.g = torch.zeros(3)
        palm, normal = env._palm()
        side = torch.nn.functional.normalize(torch.cross(normal, torch.tensor([[0.0, 1.0, 0.0]]), dim=1), dim=1)
        t = math.radians(tilt)
        direction = -(normal * math.cos(t) + side * math.sin(t))  # the velocity's direction
        env.obj_pos[:] = palm - direction * 0.02  # 2 cm before the palm centre: a hit after one step
        env.obj_vel[:] = direction * 0.5
        _, reward, done, extras = env.step(torch.zeros(1, 7))
        assert bool(done[0]) and bool(env.last_flags["palm_hit"][0])
        angle = 180.0 - tilt
        forward = (math.exp(3 * angle / 180) - 1) / (math.exp(3) - 1)
        c = env.cfg
        log = extras["log"]
        got = float(log["/reward/forward"])
        assert abs(got - forward) < 2e-3
        steps = c.weights[0] * log["/reward/disp"] + c.weights[1] * log["/reward/route"] + c.weights[2] * got
        assert abs(float(reward[0]) - (steps + c.palm_hit_reward + c.hit_forward_bonus * got)) < 1e-4
        rewards[name] = float(reward[0])
    assert rewards["head-on"] > rewards["side"] + 15.0


def test_hit_centre_bonus_pays_for_hits_near_the_palm_centre():
    """hit_centre_bonus: the hit's reward grows by bonus x max(0, 1 - offset / 8 cm), offset the object centre's
    distance from the palm centre in the palm's plane; a head-on hit at the centre and one 4 cm off it, same
    speed: the difference is bonus x 0.5 (the step terms differ only by the palm-forward term, equal here)."""
    got = {}
    for off in (0.0, 0.04):
        env = ReactiveEnv(1, "cpu", ReactiveConfig(seed=4, hit_centre_bonus=10.0))
        env.g = torch.zeros(3)
        palm, normal = env._palm()
        side = torch.nn.functional.normalize(torch.cross(normal, env._wrist_R[:, :, 0], dim=1), dim=1)
        aim = palm + side * off  # in the palm's plane (side is perpendicular to the normal)
        env.obj_pos[:] = aim + normal * 0.02
        env.obj_vel[:] = -normal * 0.5  # along the normal: the offset stays as it is until the hit
        assert abs(float(env.hit_offset()[0]) - off) < 1e-5
        _, reward, done, extras = env.step(torch.zeros(1, 7))
        assert bool(env.last_flags["palm_hit"][0])
        log = extras["log"]
        got[off] = float(reward[0]) - 0.65 * float(log["/reward/forward"]) - 0.35 * float(log["/reward/route"])
    assert abs((got[0.0] - got[0.04]) - 10.0 * 0.5) < 1e-3


def test_hit_slow_bonus_pays_for_slow_hits():
    """hit_slow_bonus: the hit's reward grows by bonus x max(0, 1 - v_rel / hit_slow_speed); the arm still (zero
    actions, no gravity), a head-on hit at 1.5 and at 3 m/s: with the bonus minus without it is bonus x (1 - v / 6)
    at each speed (the object's speed is its speed relative to the resting palm), and nothing at 7 m/s."""
    for speed in (1.5, 3.0, 7.0):
        rewards = []
        for bonus in (0.0, 10.0):
            env = ReactiveEnv(1, "cpu", ReactiveConfig(seed=4, hit_slow_bonus=bonus))
            env.g = torch.zeros(3)
            palm, normal = env._palm()
            env.obj_pos[:] = palm + normal * (0.02 + speed / env.cfg.step_hz)
            env.obj_vel[:] = -normal * speed
            _, reward, done, _ = env.step(torch.zeros(1, 7))
            assert bool(env.last_flags["palm_hit"][0])
            assert abs(float(env.hit_rel_speed[0]) - speed) < 1e-4
            rewards.append(float(reward[0]))
        assert abs((rewards[1] - rewards[0]) - 10.0 * max(0.0, 1.0 - speed / 6.0)) < 1e-4


def test_hit_fingers_down_bonus_pays_for_fingertips_below_the_wrist():
    """hit_fingers_down_bonus: a head-on hit (r_forward 1) pays bonus x clamp((0.3 - fingers_up) / 0.3, 0, 1) more.
    In the start pose (upper arm down, forearm forward, wrist straight) the fingers point along the forearm,
    level: fingers_up 0 and the whole bonus; the elbow bent further (forearm raised) lifts the fingertips and pays
    nothing, bent less (forearm lowered) drops them below the wrist and pays the whole bonus too."""
    def hit_reward(bonus, elbow_deg):
        env = ReactiveEnv(1, "cpu", ReactiveConfig(seed=4, hit_fingers_down_bonus=bonus))
        env.g = torch.zeros(3)
        env.q[0, 3] = math.radians(elbow_deg)
        palm, normal = env._palm()
        up = float(env.fingers_up()[0])  # zero actions: the arm stays; the step's end resets the env
        env.obj_pos[:] = palm + normal * (0.02 + 1.0 / env.cfg.step_hz)
        env.obj_vel[:] = -normal
        _, reward, _, _ = env.step(torch.zeros(1, 7))
        assert bool(env.last_flags["palm_hit"][0])
        return float(reward[0]), up

    start = ReactiveConfig().start_pose_deg[3]
    ups = {}
    for elbow in (start, start - 40.0, start + 40.0):
        (plain, up), (paid, _) = hit_reward(0.0, elbow), hit_reward(10.0, elbow)
        ups[elbow] = up
        assert abs((paid - plain) - 10.0 * min(max((0.3 - up) / 0.3, 0.0), 1.0)) < 1e-2  # r_forward 0.9994
    assert abs(ups[start]) < 1e-3
    assert ups[start - 40.0] > 0.5 and ups[start + 40.0] < -0.3
    side_on = []  # the object flying along the palm's plane (r_forward (e^1.5 - 1) / (e^3 - 1)) gets a sixth
    for bonus in (0.0, 10.0):
        env = ReactiveEnv(1, "cpu", ReactiveConfig(seed=4, hit_fingers_down_bonus=bonus))
        env.g = torch.zeros(3)
        palm, normal = env._palm()
        along = torch.nn.functional.normalize(torch.linalg.cross(normal, torch.tensor([[0.0, 1.0, 0.0]])), dim=1)
        env.obj_pos[:] = palm + along * 0.02
        env.obj_vel[:] = -along
        side_on.append(float(env.step(torch.zeros(1, 7))[1][0]))
        assert bool(env.last_flags["palm_hit"][0])
    assert abs((side_on[1] - side_on[0]) - 10.0 * (math.exp(1.5) - 1) / (math.exp(3) - 1)) < 0.05


def test_hit_aim_bonus_pays_for_a_path_through_the_palm_centre():
    """hit_aim_bonus: a hit pays bonus x r_forward x max(0, 1 - offset / 5 cm) more, offset where the object's path
    crosses the palm's plane. Head-on (r_forward 0.9994) at the centre: the whole bonus; head-on 3 cm off it
    (along the palm's x axis): 0.4 of it; 6 cm off: nothing."""
    def hit_reward(bonus, off):
        env = ReactiveEnv(1, "cpu", ReactiveConfig(seed=4, hit_aim_bonus=bonus))
        env.g = torch.zeros(3)
        palm, normal = env._palm()
        across = env._wrist_R[:, :, 0]
        env.obj_pos[:] = palm + across * off + normal * (0.02 + 1.0 / env.cfg.step_hz)
        env.obj_vel[:] = -normal
        _, reward, _, _ = env.step(torch.zeros(1, 7))
        assert bool(env.last_flags["palm_hit"][0])
        return float(reward[0])

    for off, share in ((0.0, 1.0), (0.03, 0.4), (0.06, 0.0)):
        assert abs((hit_reward(10.0, off) - hit_reward(0.0, off)) - 10.0 * share) < 1e-2


def test_hit_tips_bonus_pays_for_an_object_sliding_towards_the_fingertips():
    """hit_tips_bonus: a hit pays bonus x r_forward x clamp((u + 0.3) / 0.6, 0, 1) more, u the share of the
    relative velocity along the fingers. Head-on (u 0): half of bonus x r_forward (r_forward 0.9994); 30 degrees off
    head-on towards the fingertips (u 0.5): all of bonus x r_forward(150 deg) = (e^2.5 - 1) / (e^3 - 1); the same
    towards the wrist (u -0.5): nothing."""
    def hit_reward(bonus, along):
        env = ReactiveEnv(1, "cpu", ReactiveConfig(seed=4, hit_tips_bonus=bonus))
        env.g = torch.zeros(3)
        palm, normal = env._palm()
        v = -normal * math.cos(math.radians(30.0)) * abs(along) + env._wrist_R[:, :, 1] * 0.5 * along
        v = v if along else -normal
        env.obj_pos[:] = palm + normal * 0.03 - v / env.cfg.step_hz
        env.obj_vel[:] = v
        _, reward, _, _ = env.step(torch.zeros(1, 7))
        assert bool(env.last_flags["palm_hit"][0])
        return float(reward[0])

    r150 = (math.exp(2.5) - 1) / (math.exp(3) - 1)
    for along, want in ((0, 0.5), (1, r150), (-1, 0.0)):
        assert abs((hit_reward(10.0, along) - hit_reward(0.0, along)) - 10.0 * want) < 2e-2


def test_path_distance_is_the_closest_approach_of_the_ballistic_path():
    """Session 49: ReactiveEnv.path_distance (the palm's distance to the object's next 2 s of flight, for the arena's
    aim term) against the analytic closest approach: the roots of the cubic d/dt |p + v t + g t^2 / 2 - q|^2 in
    [0, 2] s and its ends. Points near the path are where route()'s 25 ms points are off (up to 6 cm at 5 m/s)."""
    import numpy as np

    env = ReactiveEnv(64, cfg=ReactiveConfig(seed=5))
    g = env.g.numpy().astype(np.float64)
    p0, v = env.obj_pos.numpy().astype(np.float64), env.obj_vel.numpy().astype(np.float64)
    gen = np.random.default_rng(0)
    # palms on each path at a random time, moved off it by 0-15 cm, and the shipped env's own palms
    t_on = gen.uniform(0.05, 1.0, (64, 1))
    on = p0 + v * t_on + 0.5 * g * t_on ** 2
    palms = {"near": on + gen.normal(size=(64, 3)) * gen.uniform(0.0, 0.15, (64, 1)) / np.sqrt(3),
             "env": env._palm()[0].numpy().astype(np.float64)}
    for name, q in palms.items():
        got = env.path_distance(torch.tensor(q, dtype=torch.float32)).numpy()
        ref = np.empty(64)
        for i in range(64):
            d0 = p0[i] - q[i]  # |d0 + v t + a t^2|^2 with a = g / 2: its derivative's coefficients, t^3 first
            a = 0.5 * g
            coeffs = [4 * a @ a, 6 * a @ v[i], 2 * v[i] @ v[i] + 4 * a @ d0, 2 * v[i] @ d0]
            ts = [0.0, 2.0] + [r.real for r in np.roots(coeffs) if abs(r.imag) < 1e-9 and 0 <= r.real <= 2]
            ref[i] = min(np.linalg.norm(d0 + v[i] * t + a * t * t) for t in ts)
        np.testing.assert_allclose(got, ref, atol=2e-3, err_msg=name)  # the chords' sag and float32
        if name == "near":
            _, points = env.route(torch.tensor(q, dtype=torch.float32))
            assert (points.numpy() - ref).max() > 0.02  # route()'s points miss what the segments find
