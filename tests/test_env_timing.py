"""The timing environment (Section 5.4) over frozen reactive and proactive brains."""
import math

import pytest
import torch

from warp_hand.envs.timing import TERMS, TimingConfig, TimingEnv
from warp_hand.heuristics import MetaHeuristic, RandomProactive


def still_arm(obs):
    return torch.zeros(obs.shape[0], 7)


def make(n=4, **kw):
    return TimingEnv(n, still_arm, RandomProactive(), "cpu", TimingConfig(hand="skeleton", **kw))


def test_contract_and_observations():
    env = make()
    obs = env.get_observations()["policy"]
    assert obs.shape == (4, 12) and env.num_actions == 2 and torch.isfinite(obs).all()
    kept = obs.clone()
    obs2, rew, done, extras = env.step(torch.full((4, 2), -1.0))
    assert torch.equal(obs, kept) and obs2["policy"].data_ptr() != obs.data_ptr()
    assert set(extras["log"]) >= {f"/reward/{t}" for t in TERMS}
    assert torch.allclose(obs2["policy"][:, 1], obs2["policy"][:, 2:5].norm(dim=1), atol=1e-5)  # distance


def test_policies_of_the_wrong_size_are_refused():
    with pytest.raises(ValueError, match="reactive policy"):
        TimingEnv(2, lambda o: torch.zeros(o.shape[0], 5), RandomProactive(), "cpu", TimingConfig(hand="skeleton"))
    with pytest.raises(ValueError, match="proactive policy"):
        TimingEnv(2, still_arm, lambda o: torch.zeros(o.shape[0], 3), "cpu", TimingConfig(hand="skeleton"))


def test_starting_the_proactive_brain_far_away_is_penalised():
    env = make()
    _, rew, done, extras = env.step(torch.tensor([[1.0, 1.0]] * 4))  # the object is still 2-3 m away
    assert done.all() and not extras["time_outs"].any()
    assert extras["log"]["/reward/protime"] == -1.0
    # the catching animation's setting: paid, but the throw goes on
    env = make(protime_ends_episode=False)
    _, rew, done, extras = env.step(torch.tensor([[1.0, 1.0]] * 4))
    assert not done.any() and extras["log"]["/reward/protime"] == -1.0 and bool(env.pro_on.all())
    # window_penalty 0 (paid for the catch alone): the far start costs nothing, and the throw goes on
    env = make(protime_ends_episode=False, window_penalty=0.0)
    _, rew, done, extras = env.step(torch.tensor([[1.0, 1.0]] * 4))
    assert not done.any() and extras["log"]["/reward/protime"] == 0.0 and bool(env.pro_on.all())
    env = make(window_penalty=0.5)
    _, rew, done, extras = env.step(torch.tensor([[1.0, 1.0]] * 4))
    assert done.all() and extras["log"]["/reward/protime"] == -0.5


def test_a_hit_before_the_proactive_brain_started_costs_the_late_start_penalty():
    """A throw from the env's own start straight at the still arm's palm, the proactive brain never started: the
    episode ends on the palm hit with r_protime -late_start_penalty (the thesis's -1 by default)."""
    for penalty in (1.0, 2.5):
        env = make(n=1, late_start_penalty=penalty, seed=3)
        palm, _ = env.reactive_env._palm()
        env.set_throws(torch.tensor([1]), env.reactive_env.obj_pos.clone(), palm.clone(), 4.0)
        for _ in range(60):
            _, rew, done, extras = env.step(torch.tensor([[-1.0, -1.0]]))
            if done.any():
                break
        assert bool(done.all()) and not bool(env.pro_on.any())
        assert extras["log"]["/reward/protime"] == -penalty and float(rew[0]) == -penalty


def test_meta_heuristic_runs_the_whole_pipeline():
    env = make(n=6)
    meta = MetaHeuristic()
    obs = env.get_observations()["policy"]
    ended, started = 0, False
    for _ in range(150):
        td, rew, done, extras = env.step(meta(obs))
        obs = td["policy"]
        assert torch.isfinite(obs).all() and torch.isfinite(rew).all()
        started |= bool(env.pro_on.any())
        ended += int(done.sum())
    assert ended > 0 and started


def test_with_no_brain_started_only_the_terminal_terms_pay():
    """Hand-computed case: with both start signals off no brain runs, so r_step = 0; an episode ends with
    r_repos = -1 (the throw passes out of reach) or a time-out with reward 0."""
    env = make(n=6)
    ended = 0
    for _ in range(250):
        _, rew, done, extras = env.step(torch.full((6, 2), -1.0))
        assert torch.all(rew[~done] == 0.0)
        tout = extras["time_outs"]
        assert torch.all(rew[done & ~tout] == -1.0) and torch.all(rew[tout] == 0.0)
        ended += int(done.sum())
    assert ended >= 6


def test_the_reactive_brain_sees_each_tick():
    """The frozen reactive policy gets the reactive env's observation of the current tick: the object's
    position in it (columns 16-18, relative to the shoulder) follows the simulated object."""
    seen = []

    def recording_arm(obs):
        seen.append(obs.clone())
        return torch.zeros(obs.shape[0], 7)

    env = TimingEnv(2, recording_arm, RandomProactive(), "cpu", TimingConfig(hand="skeleton"))
    seen.clear()
    for _ in range(3):
        env.step(torch.tensor([[1.0, -1.0], [1.0, -1.0]]))
        obj = env.reactive_env.obj_pos - env.reactive_env.shoulder
        assert torch.allclose(seen[-1][:, 16:19], obj, atol=0.15)  # one 17 ms tick of flight at most
    assert not torch.allclose(seen[0][:, 16:19], seen[-1][:, 16:19])


def test_catching_shortcuts_change_nothing_but_the_rewards():
    """rewards=False (the catching animation) and skipping the proactive brain on ticks where no env decides
    give the same trajectory, dones and flags as the full computation; only the step rewards are 0."""
    import numpy as np

    runs = []
    for rewards, skip in ((True, False), (False, True)):
        # a stateless brain (obs -> actions; the random heuristic would draw its numbers on other ticks)
        env = TimingEnv(3, still_arm, lambda o: torch.sin(7.0 * o[:, 10:27]), "cpu",
                        TimingConfig(hand="skeleton", seed=6, rewards=rewards))
        env._skip_idle_proactive = skip
        env.auto_reset = False
        meta = MetaHeuristic(0.6)  # start the proactive brain early: many ticks with decisions and without
        obs = env.get_observations()["policy"]
        trace = []
        for _ in range(90):
            out, rew, done, _ = env.step(meta(obs))
            obs = out["policy"]
            trace.append((env.sim.state.q.numpy().copy(), env.sim.state.obj_pos.numpy().copy(), done.numpy().copy(),
                          env.last_flags["held_at_end"].numpy().copy(), rew.numpy().copy()))
        assert bool(env.pro_on.any())  # the proactive brain ran (and decided on some ticks only)
        runs.append(trace)
    for (qa, pa, da, ha, ra), (qb, pb, db, hb, rb) in zip(*runs):
        assert np.array_equal(qa, qb) and np.array_equal(pa, pb) and np.array_equal(da, db) and np.array_equal(ha, hb)
    assert any(np.abs(t[4]).sum() > 0 for t in runs[0])  # the full run pays step rewards


def test_a_latched_proactive_brain_sees_the_touches_between_its_decisions():
    """A proactive brain trained with touch_latch (its env_overrides, as train.run.load_policy attaches them)
    observes every touch since its last decision; the same throws seen by a brain without: only the touches at
    the decision instant. The shipped arm brain brings the hand to the throws; both finger brains hold the
    fingers still, so the two runs move alike."""
    from warp_hand.train.policy_file import load_policy

    from warp_hand.envs.reactive import ReactiveEnv
    from warp_hand.policies import policy_file

    arm = load_policy(str(policy_file(None, "reactive")), ReactiveEnv.obs_size(), 7, "reactive")
    seen = {}
    for latch in (False, True):
        calls = []

        def still_fingers(obs, calls=calls):
            calls.append(obs.clone())
            return torch.zeros(obs.shape[0], 17)

        still_fingers.env_overrides = {"touch_latch": latch}
        env = TimingEnv(6, arm, still_fingers, "cpu", TimingConfig(hand="skeleton", seed=2,
                                                                    protime_ends_episode=False))
        assert env._pro_cfg.touch_latch is latch
        meta = MetaHeuristic()
        obs = env.get_observations()["policy"]
        for _ in range(90):
            obs = env.step(meta(obs))[0]["policy"]
        k = 4 + 13 * env.model.num_bones
        seen[latch] = [c[:, k:k + env.model.num_sensors] for c in calls[2:]]  # the two probes of _check_policy
    assert len(seen[True]) == len(seen[False]) > 0
    assert all(torch.all(a >= b) for a, b in zip(seen[True], seen[False]))
    assert sum(int((a > b).sum()) for a, b in zip(seen[True], seen[False])) > 0


def test_a_start_distance_action_starts_the_proactive_brain_where_it_names():
    """proactive_start "distance": action 1 names a start distance (the window's middle + a x start_range);
    the brain starts on the first tick whose object-palm distance (observation 1) is below it, and not before."""
    from warp_hand.train.policy_file import load_policy

    from warp_hand.envs.reactive import ReactiveEnv
    from warp_hand.policies import policy_file

    arm = load_policy(str(policy_file(None, "reactive")), ReactiveEnv.obs_size(), 7, "reactive")
    env = TimingEnv(6, arm, RandomProactive(), "cpu", TimingConfig(hand="skeleton", seed=1,
                                                                    proactive_start="distance"))
    a = torch.tensor([[1.0, -0.5], [1.0, 0.0], [1.0, 0.5], [1.0, 0.25], [1.0, 1.0], [1.0, -1.0]])
    named = 0.20 + a[:, 1] * 0.12
    obs = env.get_observations()["policy"]
    started_at = torch.full((6,), float("nan"))
    first = torch.ones(6, dtype=torch.bool)  # still in its first episode
    for _ in range(120):
        before = env.pro_on.clone()
        d = obs[:, 1].clone()
        td, _, done, _ = env.step(a)
        obs = td["policy"]
        started = (d < named) & ~before & first  # what the rule says; the env starts exactly these
        started_at = torch.where(started, d, started_at)
        assert torch.equal(env.pro_on[first & ~done], (before | started)[first & ~done])
        first &= ~done
    ok = ~started_at.isnan()
    assert ok.sum() >= 2 and torch.all(started_at[ok] < named[ok])
    with pytest.raises(ValueError, match="proactive_start"):
        make(proactive_start="soon")


def test_a_trained_meta_brain_brings_its_action_settings_to_the_catch():
    from warp_hand.catching import catching_config

    def meta(obs):
        return torch.zeros(obs.shape[0], 2)

    meta.env_overrides = {"proactive_start": "distance", "start_range": 0.1, "hold_s": 5.0}
    c = catching_config(meta, hand="skeleton")
    assert c.proactive_start == "distance" and c.start_range == 0.1 and c.hold_s == 1.0  # only the action's
    assert catching_config(MetaHeuristic(), hand="skeleton").proactive_start == "now"


def test_step_weights_weigh_the_two_brains_step_rewards():
    """reward = w0 r_reactive + w1 r_proactive + the terminal terms, per env (checked on the mean over envs)."""
    for w in ((0.5, 0.5), (0.5, 0.0)):
        env = make(n=4, step_weights=w, protime_ends_episode=False)
        for _ in range(3):
            _, rew, _, extras = env.step(torch.tensor([[1.0, 1.0]] * 4))  # both brains run from the first tick
            log = extras["log"]
            want = (w[0] * log["/reward/reactive"] + w[1] * log["/reward/proactive"] + log["/reward/repos"]
                    + log["/reward/protime"] + log["/reward/prosteady"])
            assert torch.isclose(rew.mean(), torch.as_tensor(want), atol=1e-6)
        assert float(log["/reward/proactive"]) != 0.0  # the weight is tested on a term that pays


def test_the_proactive_brain_decides_at_25_hz_on_17_ms_ticks():
    """One env, the proactive brain started at once: on the CPU it is called only on ticks where it decides, so
    its calls are its decisions. Every 40 ms on average: 34 or 51 ms apart (2 or 3 ticks), 25 in the first second
    (decisions at 0, 51, 85, ... ms: the k-th at the first tick at or after 40 k ms)."""
    calls, made = [], {}

    def brain(obs):
        if "env" in made:  # (the env calls it once as it is built, to check its sizes)
            calls.append(made["env"]._steps_t[0].item())
        return torch.zeros(obs.shape[0], 17)

    env = made["env"] = TimingEnv(1, still_arm, brain, "cpu", TimingConfig(hand="skeleton", seed=6, rewards=False,
                                                                           hold_s=5.0, protime_ends_episode=False))
    env.auto_reset = False
    for _ in range(59):  # 59 ticks: 1.003 s
        env.step(torch.tensor([[-1.0, 1.0]]))
    ticks = torch.tensor(calls)
    want = torch.tensor([math.ceil(40 * k / 17 - 1e-9) for k in range(25)])
    assert torch.equal(ticks - ticks[0], want)
    assert set(torch.diff(ticks).tolist()) == {2, 3}


def test_a_brain_trained_at_50_hz_decides_at_50_hz_with_its_own_action_strength():
    """A proactive brain whose training env named decision_hz 50 and action_strength_deg 30 (its policy's
    env_overrides) decides every 20 ms in the pipeline (the k-th decision at the first 17 ms tick at or after
    20 k ms), and one decision of +1 on every action moves the targets half as far as a 25 Hz brain's (60 deg)."""
    def run(overrides, ticks):
        calls, made = [], {}

        def brain(obs):
            if "env" in made:
                calls.append(made["env"]._steps_t[0].item())
            return torch.ones(obs.shape[0], 17)

        brain.env_overrides = overrides
        env = made["env"] = TimingEnv(1, still_arm, brain, "cpu", TimingConfig(
            hand="skeleton", seed=6, rewards=False, hold_s=5.0, protime_ends_episode=False))
        env.auto_reset = False
        q0 = env.sim.control.q_target.numpy().copy()
        env.step(torch.tensor([[-1.0, 1.0]]))  # the proactive brain starts and decides on this tick
        moved = abs(env.sim.control.q_target.numpy() - q0).max()
        for _ in range(ticks - 1):
            env.step(torch.tensor([[-1.0, 1.0]]))
        return torch.tensor(calls), moved

    fast, fast_moved = run({"decision_hz": 50.0, "action_strength_deg": 30.0}, 59)
    want = torch.tensor([math.ceil(20 * k / 17 - 1e-9) for k in range(50)])
    assert torch.equal(fast - fast[0], want)
    slow, slow_moved = run({}, 3)
    assert fast_moved > 0.1 and math.isclose(fast_moved, slow_moved / 2, rel_tol=1e-5)


def test_a_still_arm_stops_when_the_proactive_brain_starts():
    """arm_in_proactive "still": the arm's angles stop changing on the tick the proactive brain starts; "brain":
    the reactive brain goes on moving them."""
    def pushing_arm(obs):
        return torch.ones(obs.shape[0], 7) * 0.5

    moved = {}
    for mode in ("brain", "still"):
        env = TimingEnv(1, pushing_arm, RandomProactive(), "cpu",
                        TimingConfig(hand="skeleton", seed=6, rewards=False, protime_ends_episode=False, hold_s=5.0,
                                     arm_in_proactive=mode))
        env.auto_reset = False
        for _ in range(3):  # the reactive brain alone
            env.step(torch.tensor([[1.0, -1.0]]))
        q0 = env.reactive_env.q.clone()
        env.step(torch.tensor([[1.0, 1.0]]))  # the proactive brain starts on this tick
        for _ in range(3):
            env.step(torch.tensor([[1.0, -1.0]]))
        moved[mode] = (env.reactive_env.q - q0).abs().max().item()
    assert moved["still"] == 0.0 and moved["brain"] > 0.01
