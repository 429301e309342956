"""Two-iteration trainings of each learner on the CPU: checkpoints load and resume, the curriculum
state round-trips, bad checkpoints and configs are clear errors."""
import json

import pytest
import torch
from warp_hand.train.config import default_config, load_overrides
from warp_hand.train.curriculum import LESSONS, SLOTS, ShapeCurriculum
from warp_hand.train.policy_file import CheckpointError
from warp_hand.train.run import read_checkpoint, train


@pytest.fixture(scope="module")
def trained(tmp_path_factory):
    root = tmp_path_factory.mktemp("runs")
    out = {}
    out["reactive"] = train("reactive", str(root / "reactive"), num_envs=4, max_iterations=2, progress=False)
    out["proactive"] = train("proactive", str(root / "proactive"), num_envs=4, max_iterations=2, hand="skeleton",
                             curriculum_starts=(1, 2, 5), progress=False)
    out["timing"] = train("timing", str(root / "timing"), num_envs=4, max_iterations=2, hand="skeleton",
                          policies={"reactive": str(root / "reactive" / "policy.pt"),
                                    "proactive": str(root / "proactive" / "policy.pt")}, progress=False)
    return root, out


@pytest.mark.parametrize("learner", ["reactive", "proactive", "timing"])
def test_two_iterations_write_a_checkpoint_and_policy(trained, learner):
    root, out = trained
    d = root / learner
    assert (d / "latest.pt").exists() and (d / "policy.pt").exists() and not list(d.glob("*.part"))
    infos = read_checkpoint(str(d / "latest.pt"), learner)
    assert infos["meta"]["learner"] == learner
    summary = json.loads((d / "policy.json").read_text())
    assert summary["iterations"] == 2
    policy = torch.jit.load(str(d / "policy.pt"))
    assert policy(torch.zeros(3, summary["obs_dim"])).shape == (3, summary["num_actions"])
    assert list(d.glob("events.out.tfevents*"))  # TensorBoard log
    if learner == "timing":  # the frozen brains it trained beside
        assert {k: v["path"] for k, v in summary["frozen_policies"].items()} == {
            "reactive": str(root / "reactive" / "policy.pt"), "proactive": str(root / "proactive" / "policy.pt")}
    else:
        assert "frozen_policies" not in summary


def test_resume_continues_with_the_same_curriculum_lesson(trained):
    root, _ = trained
    ckpt = root / "proactive" / "latest.pt"
    state = read_checkpoint(str(ckpt), "proactive")["curriculum"]
    assert state["lesson"] == 2  # starts (1, 2, 5): after iteration 2 the capsule has joined
    summary = train("proactive", str(root / "proactive"), num_envs=4, max_iterations=1, resume=str(ckpt),
                    progress=False)
    assert summary["start_iteration"] == 2 and summary["iterations"] == 3
    assert summary["curriculum"]["lesson"] == 2 and summary["hand"] == "skeleton"


def test_curriculum_state_round_trips():
    c = ShapeCurriculum(starts=(3, 6, 9))
    assert c.shapes() == LESSONS[0]
    assert c.update(7) and c.lesson == 2
    c2 = ShapeCurriculum.from_state(json.loads(json.dumps(c.state_dict())))
    assert c2 == c and c2.shapes() == (0, 1, 2)


def test_by_success_shares_follow_the_running_success():
    c = ShapeCurriculum(starts=(0, 0, 0), by_success=True)
    c.update(0)
    assert c.shapes().count(0) == 6 and len(c.shapes()) == SLOTS  # nothing seen yet: every shape weighs 1
    c.observe([10, 10, 0, 4], [9, 5, 0, 4])  # held 90%, 50%, -, 100%: weights 0.1, 0.5, 1 (unseen), 0.1 (floor)
    assert c.success == [0.9, 0.5, None, 1.0]
    table = c.shapes()
    assert [table.count(s) for s in range(4)] == [2, 7, 13, 2] and len(table) == SLOTS
    c.observe([10, 0, 0, 0], [4, 0, 0, 0])  # running: 0.8 x 0.9 + 0.2 x 0.4 = 0.8; unseen shapes keep theirs
    assert c.success[0] == pytest.approx(0.8) and c.success[1:] == [0.5, None, 1.0]
    c2 = ShapeCurriculum.from_state(json.loads(json.dumps(c.state_dict())))
    assert c2 == c and c2.shapes() == c.shapes()
    old = ShapeCurriculum.from_state({"starts": [1, 2, 3], "lesson": 1})  # a checkpoint from before by_success
    assert not old.by_success and old.shapes() == (0, 1)
    assert ShapeCurriculum(starts=(0, 5, 9), lesson=0, by_success=True).shapes() == (0,)  # one shape: no table


def test_by_success_training_keeps_its_running_success_in_the_checkpoint(tmp_path):
    cfg = tmp_path / "cfg.json"
    cfg.write_text('{"shape_sampling": "by_success", "num_steps_per_env": 26}')  # > one 25-step episode per env
    out = tmp_path / "p"
    summary = train("proactive", str(out), num_envs=8, max_iterations=2, hand="skeleton", config=str(cfg),
                    curriculum_starts=(0, 0, 0), progress=False)
    state = summary["curriculum"]
    assert state["by_success"] and state["lesson"] == 3
    seen = [x for x in state["success"] if x is not None]
    assert seen and all(0.0 <= x <= 1.0 for x in seen)
    assert read_checkpoint(str(out / "latest.pt"), "proactive")["curriculum"] == state


def test_bad_checkpoints_and_configs_are_clear_errors(trained, tmp_path):
    root, _ = trained
    broken = tmp_path / "broken.pt"
    broken.write_bytes((root / "reactive" / "latest.pt").read_bytes()[:100])
    with pytest.raises(CheckpointError, match="cannot be read"):
        read_checkpoint(str(broken), "reactive")
    with pytest.raises(CheckpointError, match="of the reactive learner"):
        read_checkpoint(str(root / "reactive" / "latest.pt"), "proactive")
    with pytest.raises(CheckpointError, match="not found"):
        read_checkpoint(str(tmp_path / "missing.pt"), "reactive")
    cfg = tmp_path / "cfg.json"
    cfg.write_text('{"learning_rate": 1e-3, "hidden": 16, "desired_kl": 0.05}')
    c = load_overrides(default_config("reactive"), str(cfg))
    assert c.learning_rate == 1e-3 and c.hidden == 16 and c.entropy_coef == 0.001
    assert c.rsl_rl()["algorithm"]["desired_kl"] == 0.05
    for text, learner, message in (('{"learnig_rate": 1e-3}', "reactive", "unknown setting 'learnig_rate'"),
                                   ('{"hidden": "big"}', "reactive", "hidden must be int"),
                                   ('{"schedule": "cosine"}', "proactive", "schedule must be fixed or adaptive"),
                                   ('{"desired_kl": 0}', "proactive", "desired_kl must be > 0"),
                                   ('{"shape_sampling": "by_luck"}', "proactive",
                                    "shape_sampling must be one of uniform, by_success")):
        cfg.write_text(text)
        with pytest.raises(ValueError, match=message):
            load_overrides(default_config(learner), str(cfg))
    with pytest.raises(ValueError, match="needs --reactive-policy"):
        train("timing", str(tmp_path / "t"), num_envs=2, max_iterations=1, progress=False)


def test_table_6_1_defaults():
    for learner, hidden, beta in (("proactive", 256, 0.01), ("reactive", 64, 0.001), ("timing", 32, 0.01)):
        c = default_config(learner)
        assert (c.hidden, c.entropy_coef, c.gamma, c.lam, c.clip_param, c.learning_rate, c.num_learning_epochs,
                c.num_layers, c.obs_normalization) == (hidden, beta, 0.9, 0.95, 0.2, 5e-4, 3, 2, True)


def test_max_minutes_stops_early_and_still_exports(tmp_path):
    summary = train("reactive", str(tmp_path / "r"), num_envs=2, max_iterations=500, progress=False, max_minutes=1e-9)
    assert summary["iterations"] == 1 and summary["env_steps"] == 2 * 24
    assert (tmp_path / "r" / "policy.pt").is_file() and (tmp_path / "r" / "model_0.pt").is_file()


def test_evaluate_noise_is_seeded_gaussian_around_the_mean_action(capsys):
    """--noise-std S: the policy's action plus N(0, S) noise, the same for the same seed; a negative S is an
    error (exit 2)."""
    from warp_hand.train.evaluate import _noisy
    from warp_hand.train.evaluate import main as evaluate_main

    def mean(obs):
        return torch.full((obs.shape[0], 17), 0.25)

    obs = torch.zeros(4000, 3)
    a, b = _noisy(mean, 0.1, seed=5)(obs), _noisy(mean, 0.1, seed=5)(obs)
    assert torch.equal(a, b) and not torch.equal(a, _noisy(mean, 0.1, seed=6)(obs))
    assert (a - 0.25).mean().abs() < 0.002 and (a - 0.25).std().item() == pytest.approx(0.1, rel=0.01)
    with pytest.raises(SystemExit) as e:
        evaluate_main(["proactive", "x.pt", "--noise-std", "-0.1"])
    assert e.value.code == 2 and "--noise-std must be >= 0" in capsys.readouterr().err


def test_evaluate_noise_from_a_checkpoint_has_its_learned_std_per_action(trained, tmp_path, capsys):
    """--noise-from CKPT: the noise of the checkpoint's own std_param, action by action (per-action spread as
    asked, from an independent draw's statistics), reported in the result; with --noise-std too it is an error."""
    from warp_hand.train.evaluate import _noisy, learned_std
    from warp_hand.train.evaluate import main as evaluate_main

    root, _ = trained
    ckpt = str(root / "proactive" / "latest.pt")
    d = torch.load(ckpt, weights_only=False, map_location="cpu")
    want = torch.linspace(0.05, 0.8, 17)  # a spread like a learned std's, written into the checkpoint
    d["actor_state_dict"]["distribution.std_param"] = want.clone()
    edited = tmp_path / "spread.pt"
    torch.save(d, edited)
    std = learned_std(str(edited), "proactive")
    assert torch.equal(std, want)
    a = _noisy(lambda obs: torch.zeros(obs.shape[0], 17), std, seed=3)(torch.zeros(20000, 1))
    assert torch.allclose(a.std(0), want, rtol=0.03)
    assert evaluate_main(["proactive", str(root / "proactive" / "policy.pt"), "--hand", "skeleton", "--episodes", "4",
                          "--num-envs", "4", "--noise-from", str(edited)]) == 0
    res = json.loads(capsys.readouterr().out)
    assert res["noise_std"] == pytest.approx(want.tolist())
    with pytest.raises(SystemExit) as e:
        evaluate_main(["proactive", "x.pt", "--noise-std", "0.1", "--noise-from", str(edited)])
    assert e.value.code == 2 and "not both" in capsys.readouterr().err


def test_evaluate_plays_one_episode_per_env_and_round(trained):
    """Success per shape counts each env's first episode of a round; against an independent count of palm
    hits from the same envs and seed stepped by hand."""
    from warp_hand.train.evaluate import evaluate
    from warp_hand.train.policy_file import load_policy

    from warp_hand.envs.reactive import ReactiveConfig, ReactiveEnv

    root, _ = trained
    policy = str(root / "reactive" / "policy.pt")
    res = evaluate("reactive", policy, num_envs=16, episodes=16, seed=3)
    assert res["episodes"] == 16 and sum(v["episodes"] for v in res["per_shape"].values()) == 16
    env = ReactiveEnv(16, "cpu", ReactiveConfig(seed=3))
    act = load_policy(policy, env.obs_dim, 7, "reactive")
    env.auto_reset = False
    obs = env.reset()["policy"]
    hit, ended = torch.zeros(16, dtype=torch.bool), torch.zeros(16, dtype=torch.bool)
    for _ in range(env.max_episode_length + 1):
        o, _, done, _ = env.step(act(obs))
        obs = o["policy"]
        hit |= done & ~ended & env._palm_hit()
        ended |= done
    assert ended.all()
    assert res["success"] == pytest.approx(hit.float().mean().item())


def test_torchrun_data_parallel_path_on_the_cpu(tmp_path):
    """The distributed path (issue 5 item 5) as a CPU dry run: two processes under torchrun with gloo,
    rsl-rl's parameter broadcast and gradient all-reduce, one checkpoint and policy from rank 0."""
    import subprocess
    import sys

    out = tmp_path / "dist"
    cmd = [sys.executable, "-m", "torch.distributed.run", "--nproc-per-node", "2", "--master-port", "29533",
           "-m", "warp_hand.train", "reactive", "--num-envs", "4", "--max-iterations", "3", "--out", str(out),
           "--no-progress"]
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr[-2000:]
    assert r.stdout.count("trained reactive for 3 iterations") == 1  # rank 0 reports
    meta = json.loads((out / "policy.json").read_text())
    assert meta["world_size"] == 2 and meta["env_steps"] == 2 * 3 * 24 * 4
    assert read_checkpoint(str(out / "latest.pt"), "reactive")["meta"]["world_size"] == 2


def test_init_starts_a_new_run_from_another_runs_networks(trained, tmp_path):
    """--init: iteration 0, the curriculum from --curriculum, the networks of the given run (a skeleton-hand run
    for the soft hand here: the observation sizes agree). One iteration of PPO moves the weights a little;
    a run from scratch with another seed has other weights altogether."""
    root, _ = trained
    ckpt = root / "proactive" / "latest.pt"
    src = torch.load(str(ckpt), weights_only=False)["actor_state_dict"]
    summary = train("proactive", str(tmp_path / "soft"), num_envs=2, max_iterations=1, hand="soft", init=str(ckpt),
                    curriculum_starts=(0, 0, 0), progress=False)
    assert summary["start_iteration"] == 0 and summary["iterations"] == 1 and summary["hand"] == "soft"
    assert summary["init"]["hand"] == "skeleton" and summary["curriculum"]["lesson"] == 3
    assert summary["init"]["optimizer"] == "fresh"  # another hand: its Adam state is not carried
    new = torch.load(str(tmp_path / "soft" / "latest.pt"), weights_only=False)["actor_state_dict"]
    fresh = train("proactive", str(tmp_path / "fresh"), num_envs=2, max_iterations=1, hand="skeleton", seed=1,
                  progress=False)  # (seed 0 would draw the source run's initial weights again)
    other = torch.load(str(tmp_path / "fresh" / "latest.pt"), weights_only=False)["actor_state_dict"]
    weights = [k for k in src if k.endswith("weight") and src[k].dim() == 2]
    assert weights
    for k in weights:
        assert (new[k] - src[k]).abs().max() < 0.05 < (other[k] - src[k]).abs().max()
    assert fresh["start_iteration"] == 0
    with pytest.raises(ValueError, match="not both"):
        train("proactive", str(tmp_path / "x"), num_envs=2, max_iterations=1, resume=str(ckpt), init=str(ckpt),
              progress=False)
    with pytest.raises(CheckpointError, match="reactive learner"):
        train("proactive", str(tmp_path / "y"), num_envs=2, max_iterations=1, hand="skeleton",
              init=str(root / "reactive" / "latest.pt"), progress=False)



def test_init_carries_the_optimizer_state_of_a_full_checkpoint(trained, tmp_path):
    """--init from a checkpoint with its optimizer (a run's latest.pt): Adam's moments and step counts come along,
    with this run's learning rate; --fresh-optimizer, or a checkpoint without that state, starts Adam afresh (its
    step counts are this run's alone). --resume keeps the state, and takes a rate that its config file names."""
    root, _ = trained
    ckpt = root / "reactive" / "latest.pt"
    src = torch.load(str(ckpt), weights_only=False)

    def adam_steps(path):
        state = torch.load(str(path), weights_only=False)["optimizer_state_dict"]
        return {int(v["step"]) for v in state["state"].values()}, state["param_groups"][0]["lr"]

    before, lr_before = adam_steps(ckpt)
    cfg = tmp_path / "lr.json"
    cfg.write_text(json.dumps({"learning_rate": 2e-4}))
    assert len(before) == 1 and lr_before != 2e-4
    runs = {}
    for name, kwargs in {"carried": {}, "fresh": {"fresh_optimizer": True}}.items():
        runs[name] = train("reactive", str(tmp_path / name), num_envs=4, max_iterations=1, init=str(ckpt),
                           config=str(cfg), progress=False, **kwargs)
        assert runs[name]["init"]["optimizer"] == name and runs[name]["start_iteration"] == 0
    (fresh,), lr_fresh = adam_steps(tmp_path / "fresh" / "latest.pt")
    (carried,), lr_carried = adam_steps(tmp_path / "carried" / "latest.pt")
    assert carried == before.pop() + fresh and lr_carried == lr_fresh == 2e-4
    # --resume: the run's own rate goes on, unless the config file names another (fixed schedule)
    latest = str(tmp_path / "carried" / "latest.pt")
    train("reactive", str(tmp_path / "carried"), num_envs=4, max_iterations=1, resume=latest, progress=False)
    assert adam_steps(latest) == ({carried + fresh}, 2e-4)
    cfg.write_text(json.dumps({"learning_rate": 3e-4}))
    train("reactive", str(tmp_path / "carried"), num_envs=4, max_iterations=1, resume=latest, config=str(cfg),
          progress=False)
    assert adam_steps(latest) == ({carried + 2 * fresh}, 3e-4)
    stripped = tmp_path / "stripped.pt"
    torch.save({k: v for k, v in src.items() if k != "optimizer_state_dict"}, str(stripped))
    summary = train("reactive", str(tmp_path / "from_stripped"), num_envs=4, max_iterations=1, init=str(stripped),
                    progress=False)
    assert summary["init"]["optimizer"] == "fresh"
    assert adam_steps(tmp_path / "from_stripped" / "latest.pt")[0] == {fresh}


def test_init_with_the_default_curriculum_says_that_it_starts_with_spheres(trained, tmp_path, capsys):
    """--init restarts the curriculum at lesson 0 (spheres only until iteration 100): said on stderr, and not
    when --curriculum 0,0,0 throws every shape from the start."""
    ckpt = str(trained[0] / "proactive" / "latest.pt")
    summary = train("proactive", str(tmp_path / "a"), num_envs=2, max_iterations=1, hand="skeleton", init=ckpt,
                    progress=False)
    assert summary["curriculum"]["lesson"] == 0
    assert "shapes [0] until iteration 100; --curriculum 0,0,0" in capsys.readouterr().err
    train("proactive", str(tmp_path / "b"), num_envs=2, max_iterations=1, hand="skeleton", init=ckpt,
          curriculum_starts=(0, 0, 0), progress=False)
    assert "curriculum afresh" not in capsys.readouterr().err

def test_init_gives_a_table_5_1_brain_the_thumb_x_action(trained, tmp_path):
    """--init from a 17-action brain into the thumb_x_action env: the actor gets an 18th output with zero weights
    and bias and the initial noise, the other outputs as they were; the exported policy has 18 actions and the
    timing env runs it with its 18-action table. A checkpoint with more actions than the env's (the 18-action run
    into the Table 5.1 env) stays an error."""
    from warp_hand.train.policy_file import load_policy
    from warp_hand.train.run import _widen_actor

    from warp_hand.envs.reactive import ReactiveEnv
    from warp_hand.envs.timing import TimingEnv

    root, _ = trained
    ckpt = str(root / "proactive" / "latest.pt")
    src = torch.load(ckpt, weights_only=False)
    wide = _widen_actor(src, 18, 0.3)["actor_state_dict"]
    old = src["actor_state_dict"]
    assert wide["mlp.4.weight"].shape == (18, 256) and torch.equal(wide["mlp.4.weight"][:17], old["mlp.4.weight"])
    assert not wide["mlp.4.weight"][17].any() and wide["mlp.4.bias"][17] == 0
    assert torch.equal(wide["distribution.std_param"], torch.cat([old["distribution.std_param"], torch.tensor([0.3])]))
    cfg = tmp_path / "thumb.json"
    cfg.write_text(json.dumps({"env": {"thumb_x_action": True}}))
    summary = train("proactive", str(tmp_path / "thumb"), num_envs=2, max_iterations=1, hand="skeleton", init=ckpt,
                    config=str(cfg), curriculum_starts=(0, 0, 0), progress=False)
    assert summary["num_actions"] == 18 and summary["init"]["num_actions"] == 17
    assert summary["init"]["optimizer"] == "fresh"  # a widened actor's Adam state would not fit
    path = str(tmp_path / "thumb" / "policy.pt")
    policy = load_policy(path, summary["obs_dim"], 18, "proactive")
    assert policy.env_overrides == {"thumb_x_action": True}
    reactive = load_policy(str(root / "reactive" / "policy.pt"), ReactiveEnv.obs_size(), 7, "reactive")
    env = TimingEnv(2, reactive, policy, "cpu")
    assert env._pro_actions.num_actions == 18
    env.step(torch.ones(2, 2))
    with pytest.raises(CheckpointError, match="18 actions; this env has 305 and 17"):
        train("proactive", str(tmp_path / "z"), num_envs=2, max_iterations=1, hand="skeleton",
              init=str(tmp_path / "thumb" / "latest.pt"), progress=False)


def test_a_missing_init_or_resume_checkpoint_is_an_error_before_anything_is_written(tmp_path, capsys):
    from warp_hand.cli import main

    for flag in ("--init", "--resume"):
        out = tmp_path / flag.strip("-")
        with pytest.raises(SystemExit) as e:
            main(["train", "proactive", "--hand", "skeleton", flag, str(tmp_path / "nope.pt"), "--out", str(out),
                  "--no-progress"])
        assert e.value.code == 2 and "not found" in capsys.readouterr().err
        assert not out.exists()
    with pytest.raises(SystemExit) as e:
        main(["train", "reactive", "--fresh-optimizer", "--out", str(tmp_path / "f"), "--no-progress"])
    assert e.value.code == 2 and "--fresh-optimizer goes with --init" in capsys.readouterr().err


def test_max_noise_std_caps_the_exploration_noise_of_an_init_run(trained, tmp_path, monkeypatch):
    """A checkpoint whose learned std grew to 2 (as the soft proactive GPU run's did, to 1.4-1.9), continued
    with max_noise_std 0.05: the actions the environment gets in the first rollout lie within a few 0.05 of
    the source network's mean action (without the cap they scatter by about 2)."""
    from warp_hand.envs.proactive import ProactiveEnv

    root, _ = trained
    ck = torch.load(str(root / "proactive" / "latest.pt"), weights_only=False)
    ck["actor_state_dict"]["distribution.std_param"].fill_(2.0)
    src = tmp_path / "wide.pt"
    torch.save(ck, str(src))
    mean_policy = torch.jit.load(str(root / "proactive" / "policy.pt"))
    seen = []
    step = ProactiveEnv.step

    def recording_step(self, actions):
        seen.append((self.get_observations()["policy"].clone(), actions.clone()))
        return step(self, actions)

    monkeypatch.setattr(ProactiveEnv, "step", recording_step)
    residual = {}
    for cap in (0.05, 0.0):
        cfg = tmp_path / f"cap{cap}.json"
        cfg.write_text(json.dumps({"max_noise_std": cap}))
        seen.clear()
        train("proactive", str(tmp_path / f"run{cap}"), num_envs=4, max_iterations=1, hand="skeleton", init=str(src),
              config=str(cfg), curriculum_starts=(0, 0, 0), progress=False)
        obs, act = map(torch.cat, zip(*seen[:24]))  # the first rollout, before any update
        with torch.no_grad():
            residual[cap] = float((act - mean_policy(obs)).std())
    assert residual[0.05] < 0.15 and residual[0.0] > 1.0, residual
    with pytest.raises(ValueError, match="max_noise_std"):
        bad = tmp_path / "bad.json"
        bad.write_text(json.dumps({"max_noise_std": -1.0}))
        load_overrides(default_config("proactive"), str(bad))


def test_freeze_obs_normalizer_keeps_the_init_checkpoints_statistics(trained, tmp_path):
    """freeze_obs_normalizer: the actor's normalizer of an --init run (and of its --resume) is the checkpoint's,
    bit for bit, while the critic's goes on learning; without it the actor's moves too. Without a checkpoint to
    keep it is an error."""
    root, _ = trained
    ckpt = str(root / "reactive" / "latest.pt")
    src = torch.load(ckpt, weights_only=False)
    keys = [k for k in src["actor_state_dict"] if k.startswith("obs_normalizer.")]
    assert {"obs_normalizer._mean", "obs_normalizer._var", "obs_normalizer.count"} <= set(keys)
    changed = {}
    for freeze in (True, False):
        cfg = tmp_path / f"f{freeze}.json"
        cfg.write_text(json.dumps({"freeze_obs_normalizer": freeze}))
        out = tmp_path / f"run{freeze}"
        train("reactive", str(out), num_envs=4, max_iterations=2, init=ckpt, config=str(cfg), progress=False)
        if freeze:  # and resumed: still the checkpoint's
            train("reactive", str(out), num_envs=4, max_iterations=3, resume=str(out / "latest.pt"),
                  config=str(cfg), progress=False)
        new = torch.load(str(out / "latest.pt"), weights_only=False)
        changed[freeze] = [k for k in keys if not torch.equal(new["actor_state_dict"][k], src["actor_state_dict"][k])]
        critic = [k for k in keys if not torch.equal(new["critic_state_dict"][k], src["critic_state_dict"][k])]
        assert critic == keys
    assert changed == {True: [], False: keys}
    cfg = tmp_path / "fTrue.json"
    with pytest.raises(ValueError, match="--init or --resume"):
        train("reactive", str(tmp_path / "none"), num_envs=4, max_iterations=1, config=str(cfg), progress=False)
    assert not (tmp_path / "none").exists()


def test_an_exported_policy_becomes_an_init_checkpoint(trained, tmp_path):
    """tools/checkpoint_from_policy.py: the exported policy's actor (normalizer and MLP) comes back as the
    checkpoint's actor, the std as given, the critic the donor's; training then starts from it."""
    from conftest import load_tool

    cfp = load_tool("checkpoint_from_policy")
    root, _ = trained
    run = root / "proactive"
    ckpt = cfp.convert(str(run / "policy.pt"), str(run / "latest.pt"), 0.2)
    final = torch.load(str(run / "latest.pt"), weights_only=False)  # the networks the policy was exported from
    for k, v in final["actor_state_dict"].items():
        if k == "distribution.std_param":
            assert torch.equal(ckpt["actor_state_dict"][k], torch.full_like(v, 0.2))
        else:
            assert torch.equal(ckpt["actor_state_dict"][k], v), k
    assert all(torch.equal(ckpt["critic_state_dict"][k], v) for k, v in final["critic_state_dict"].items())
    out = tmp_path / "init.pt"
    assert cfp.main([str(run / "policy.pt"), "--donor", str(run / "latest.pt"), "--out", str(out)]) == 0
    summary = train("proactive", str(tmp_path / "next"), num_envs=2, max_iterations=1, hand="skeleton", init=str(out),
                    curriculum_starts=(0, 0, 0), progress=False)
    assert summary["iterations"] == 1
    with pytest.raises(SystemExit) as e:  # a policy of another learner: a clear error, exit 2
        cfp.main([str(root / "reactive" / "policy.pt"), "--donor", str(run / "latest.pt"),
                  "--out", str(tmp_path / "r")])
    assert e.value.code == 2 and not (tmp_path / "r").exists()
    reactive = root / "reactive"  # another learner, the donor's std action by action
    ckpt = cfp.convert(str(reactive / "policy.pt"), str(reactive / "latest.pt"), None, "reactive")
    donor = torch.load(str(reactive / "latest.pt"), weights_only=False)["actor_state_dict"]
    assert all(torch.equal(ckpt["actor_state_dict"][k], v) for k, v in donor.items())


def test_the_cli_reports_a_resumed_runs_own_iterations(tmp_path, capsys):
    """`warp-hand train --resume` says how many iterations it ran and from which on, not the checkpoint's total as
    if it had run them all."""
    from warp_hand.cli import main

    out = str(tmp_path / "r")
    base = ["train", "reactive", "--num-envs", "2", "--out", out, "--no-progress"]
    assert main([*base, "--max-iterations", "2"]) == 0
    assert "trained reactive for 2 iterations (" in capsys.readouterr().out
    assert main([*base, "--max-iterations", "1", "--resume", f"{out}/latest.pt"]) == 0
    assert "trained reactive for 1 iterations (iterations 2 to 3) (48 env-steps" in capsys.readouterr().out
