"""The reactive brain's arena in the whole pipeline (warp_hand.envs.pipeline_arm): a learner that acts as the
shipped reactive brain reproduces the pipeline's own episodes, and is paid for its catches."""
import numpy as np
import pytest
import torch
from warp_hand.train.run import train

from warp_hand.catching import catching_config
from warp_hand.envs.pipeline_arm import PipelineArmConfig, PipelineArmEnv
from warp_hand.envs.timing import TimingEnv
from warp_hand.policies import load_brains


def test_acting_as_the_reactive_brain_replays_the_pipeline_and_pays_the_catch():
    """The same throws (seed), the shipped brains, skeleton hand: the arena's learner given the shipped reactive
    brain's actions on the arena's observations makes the episodes that the timing environment makes with that
    brain inside it (object path and outcome), so what the learner sees is what the pipeline's reactive brain
    sees; each held object pays catch_bonus where its episode has ended, and only there (seed 6: session 43's
    reactive brain catches 2 of these 6 throws with the skeleton hand; at seed 2 it catches none)."""
    n, bonus = 6, 77.0
    reactive, proactive, meta = load_brains(None, "skeleton", "trained", "trained")
    ref = TimingEnv(n, reactive, proactive, "cpu", catching_config(meta, hand="skeleton", seed=6, rewards=True))
    env = PipelineArmEnv(n, proactive, meta, "cpu", PipelineArmConfig(hand="skeleton", seed=6, catch_bonus=bonus))
    ref.auto_reset = env.auto_reset = False
    obs_ref = ref.get_observations()["policy"]
    obs = env.get_observations()["policy"]
    done_ref, done = np.zeros(n, bool), np.zeros(n, bool)
    held_ref, held = np.zeros(n, bool), np.zeros(n, bool)
    for _ in range(ref.max_episode_length):
        with torch.no_grad():
            out_ref, _, d_ref, _ = ref.step(meta(obs_ref))
            out, _, d, extras = env.step(reactive(obs))
        obs_ref, obs = out_ref["policy"], out["policy"]
        ended = d.numpy().copy()  # with auto_reset off an env stays done, and held, until the loop ends
        d_ref, d = d_ref.numpy() & ~done_ref, d.numpy() & ~done
        held_ref |= d_ref & ref.last_flags["held_at_end"].numpy()
        held |= d & env.last_flags["held_at_end"].numpy()
        np.testing.assert_allclose(env.pipeline.sim.state.obj_pos.numpy(), ref.sim.state.obj_pos.numpy(), atol=1e-6)
        catch = extras["log"]["/reward/catch"].item() * n  # the catch term, summed over the envs
        # paid where the episode has ended held: once in training (auto_reset), each step here after the end
        np.testing.assert_allclose(catch, bonus * (ended & env.last_flags["held_at_end"].numpy()).sum(), rtol=1e-6)
        done_ref |= d_ref
        done |= d
        if done.all():
            break
    assert done.all() and (done == done_ref).all()
    np.testing.assert_array_equal(held, held_ref)
    assert held.any() and not held.all()  # the check saw both outcomes


def test_throw_min_reach_moves_the_arena_throws_out():
    """Session 48: PipelineArmConfig.throw_min_reach reaches the pipeline's throws (their targets are drawn from it to
    0.9 of the reach, 0.675 m); the default keeps ReactiveConfig's 0.3 m; a value at or beyond 0.675 is refused."""
    _, proactive, meta = load_brains(None, "skeleton", "trained", "trained")
    n = 64
    dist = {}
    for far in (0.3, 0.55):
        env = PipelineArmEnv(n, proactive, meta, "cpu", PipelineArmConfig(hand="skeleton", seed=3, throw_min_reach=far))
        re = env.pipeline.reactive_env
        dist[far] = (re.target - re.shoulder).norm(dim=1)
    assert dist[0.3].min() >= 0.3 - 1e-6 and dist[0.3].min() < 0.4  # the default spread reaches in close
    assert dist[0.55].min() >= 0.55 - 1e-6 and dist[0.55].max() <= 0.675 + 1e-6
    with pytest.raises(ValueError, match="throw_min_reach"):
        PipelineArmEnv(2, proactive, meta, "cpu", PipelineArmConfig(hand="skeleton", throw_min_reach=0.7))


def test_throw_edge_share_reaches_the_arena_throws():
    """Session 52: PipelineArmConfig.throw_edge_share aims that share of the pipeline's throws at the workspace's edges
    (across the body or high, ReactiveConfig.edge_share)."""
    from warp_hand.envs.reactive import at_workspace_edge

    _, proactive, meta = load_brains(None, "skeleton", "trained", "trained")
    env = PipelineArmEnv(64, proactive, meta, "cpu", PipelineArmConfig(hand="skeleton", seed=3, throw_edge_share=1.0))
    re = env.pipeline.reactive_env
    assert at_workspace_edge(re.target - re.shoulder).all()


def test_the_aim_term_pays_for_the_palm_near_the_remaining_path():
    """Session 49: aim_weight adds w exp(-(d / aim_scale)^2) a tick once the arm brain has started, d the distance of
    aim_point (palm frame) to the object's remaining path (ReactiveEnv.path_distance, checked against the analytic
    closest approach in test_env_reactive), with aim_before_hit only until the first palm hit; it changes only the
    reward: the same throws and actions make the same episodes."""
    reactive, proactive, meta = load_brains(None, "skeleton", "trained", "trained")
    n, w, scale, point = 4, 0.8, 0.06, (0.03, -0.02)
    cfgs = [PipelineArmConfig(hand="skeleton", seed=6),
            PipelineArmConfig(hand="skeleton", seed=6, aim_weight=w, aim_scale=scale),
            PipelineArmConfig(hand="skeleton", seed=6, aim_weight=w, aim_scale=scale, aim_point=point,
                              aim_before_hit=True)]
    envs = [PipelineArmEnv(n, proactive, meta, "cpu", c) for c in cfgs]
    for e in envs:
        e.auto_reset = False
    obs = [e.get_observations()["policy"] for e in envs]
    aims, before_start, after_hit = {1: [], 2: []}, [], []
    for _ in range(60):
        with torch.no_grad():
            out = [e.step(reactive(o)) for e, o in zip(envs, obs)]
        obs = [o["policy"] for o, _, _, _ in out]
        for k in (1, 2):
            p = envs[k].pipeline
            re = p.reactive_env
            np.testing.assert_allclose(p.sim.state.obj_pos.numpy(), envs[0].pipeline.sim.state.obj_pos.numpy(),
                                       atol=1e-6)
            palm, _ = re._palm()
            offset = torch.tensor([*cfgs[k].aim_point, 0.0])
            on = p.re_on & ~p.palm_hit if cfgs[k].aim_before_hit else p.re_on
            aim = w * torch.exp(-(re.path_distance(palm + re._wrist_R @ offset) / scale) ** 2) * on
            np.testing.assert_allclose((out[k][1] - out[0][1]).numpy(), aim.numpy(), atol=1e-5)
            np.testing.assert_allclose(out[k][3]["log"]["/reward/aim"].item(), aim.mean().item(), rtol=1e-4, atol=1e-7)
            aims[k].append(aim)
        before_start.append(~envs[1].pipeline.re_on)
        after_hit.append(envs[2].pipeline.palm_hit.clone())
    before_start, after_hit = torch.stack(before_start), torch.stack(after_hit)
    a1, a2 = torch.stack(aims[1]), torch.stack(aims[2])
    assert before_start.any() and (a1[before_start] == 0).all()  # nothing before the arm brain starts
    assert a1.max() > 0.3 * w  # the shipped arm brings the palm near the path
    assert after_hit.any() and (a2[after_hit] == 0).all() and (a1[after_hit] > 0).any()  # aim_before_hit stops it
    assert not torch.allclose(a1[~after_hit], a2[~after_hit])  # the aim point moves it


def test_the_aim_correction_inside_the_arena_moves_the_arm_on_top_of_the_learner():
    """Session 50: with aim_gain the arena's pipeline runs the scripted aim correction (TimingConfig.aim_gain), so the
    learner's actions are a residual: with zero actions the arm moves by the correction alone, one action unit
    (ReactiveConfig.action_deg) per unit of it, once the arm brain has started and until the first palm hit."""
    import math

    _, proactive, meta = load_brains(None, "skeleton", "trained", "trained")
    n = 4
    env = PipelineArmEnv(n, proactive, meta, "cpu", PipelineArmConfig(hand="skeleton", seed=6, aim_gain=0.5))
    env.auto_reset = False
    p = env.pipeline
    re = p.reactive_env
    assert p._aim is not None and p._aim.gain == 0.5 and p._aim.deadband == 0.0
    moved_steps = 0
    for _ in range(40):
        p._sync_object_to_reactive()
        expected = p._aim.correction(~p.palm_hit).clamp(-1, 1)
        q0 = re.q.clone()
        env.step(torch.zeros(n, 7))
        want = torch.minimum(torch.maximum(q0 + expected * math.radians(re.cfg.action_deg) * p.re_on[:, None],
                                           re.qmin), re.qmax)
        np.testing.assert_allclose(re.q.numpy(), want.numpy(), atol=1e-6)
        moved_steps += int(((re.q - q0).abs().sum(1) > 1e-6).sum())
    assert moved_steps > 10  # the correction does move the arm
    plain = PipelineArmEnv(n, proactive, meta, "cpu", PipelineArmConfig(hand="skeleton", seed=6))
    assert plain.pipeline._aim is None


def test_training_in_the_pipeline_arena_starts_from_a_reactive_checkpoint(tmp_path):
    """--init from a reactive run trains the reactive learner in the pipeline arena (the shipped proactive and
    timing brains, skeleton hand); its checkpoint resumes; the arena is for the reactive learner only."""
    base = train("reactive", str(tmp_path / "base"), num_envs=4, max_iterations=1, hand="skeleton", progress=False)
    assert base["ppo"]["arena"] == "own"
    cfg = tmp_path / "arena.json"
    cfg.write_text('{"arena": "pipeline", "gamma": 0.98, "env": {"catch_bonus": 50.0}}')
    out = tmp_path / "arm"
    s = train("reactive", str(out), num_envs=3, max_iterations=2, config=str(cfg), hand="skeleton",
              init=str(tmp_path / "base" / "latest.pt"), progress=False)
    assert s["ppo"]["arena"] == "pipeline" and s["init"]["optimizer"] == "carried" and s["iterations"] == 2
    import hashlib

    from warp_hand.policies import policy_file
    shipped = policy_file(None, "proactive_skeleton")  # the frozen brains it trained beside, by path and content
    assert s["frozen_policies"]["proactive"] == {"path": str(shipped),
                                                "sha256": hashlib.sha256(shipped.read_bytes()).hexdigest()[:16]}
    assert set(s["frozen_policies"]) == {"proactive", "timing"}
    policy = torch.jit.load(str(out / "policy.pt"))
    assert policy(torch.zeros(2, s["obs_dim"])).shape == (2, 7)
    r = train("reactive", str(out), num_envs=3, max_iterations=1, config=str(cfg), hand="skeleton",
              resume=str(out / "latest.pt"), progress=False)
    assert (r["start_iteration"], r["iterations"]) == (2, 3)
    assert r["resumed_from"] == str(out / "latest.pt") and r["init"] == s["init"]  # the --init survives a resume
    bad = tmp_path / "bad.json"
    bad.write_text('{"arena": "pipeline", "env": {"route_max": 0.5}}')  # a reactive env setting, not the arena's
    with pytest.raises(ValueError, match="route_max"):
        train("reactive", str(tmp_path / "bad"), num_envs=2, max_iterations=1, config=str(bad), progress=False)
    with pytest.raises(ValueError, match="reactive learner"):
        cfg.write_text('{"arena": "pipeline"}')
        train("proactive", str(tmp_path / "bad2"), num_envs=2, max_iterations=1, config=str(cfg), progress=False)
