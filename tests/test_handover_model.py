"""warp_hand.handover_model: the fitted P(held | hand-over) and the reactive environment's bonus that pays by it."""
import math

import numpy as np
import pytest
import torch

from warp_hand import handover_model as hm
from warp_hand.envs.reactive import ReactiveConfig, ReactiveEnv


def synthetic_bank(n, seed, held_rule):
    """Bank-like arrays (the keys bank_features reads) with random wrist rotations and relative states."""
    rng = np.random.default_rng(seed)
    q = rng.normal(size=(n, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    bank = {"wrist_rot": q.astype(np.float32), "rel_pos": rng.normal(0, 0.1, (n, 3)).astype(np.float32),
            "rel_vel": rng.normal(0, 4, (n, 3)).astype(np.float32),
            "palm_vel": rng.normal(0, 1, (n, 3)).astype(np.float32), "shape": rng.integers(0, 4, n)}
    x, _ = hm.bank_features({**bank, "held": np.zeros(n, bool)})
    bank["held"] = held_rule(x)
    return bank


def test_a_fit_finds_a_rule_of_the_hand_frame_and_nothing_in_shuffled_labels():
    """held where the object moves towards the fingertips (hand-frame velocity y > 0): the fit ranks new entries
    nearly perfectly; the same entries with their labels shuffled rank new ones no better than chance."""
    rule = lambda x: (x[:, 4] > 0).numpy()  # noqa: E731  (features 3-5: the relative velocity in the hand frame)
    train, test = synthetic_bank(1500, 0, rule), synthetic_bank(1000, 1, rule)
    x, y = hm.bank_features(train)
    xt, yt = hm.bank_features(test)
    net = hm.fit(x, y, hidden=16, iterations=800)
    shuffled = hm.fit(x, y[torch.randperm(len(y), generator=torch.Generator().manual_seed(0))], hidden=16,
                      iterations=800)
    with torch.no_grad():
        assert hm.auc(net(xt)[:, 0], yt) > 0.95
        assert abs(hm.auc(shuffled(xt)[:, 0], yt) - 0.5) < 0.08


def test_auc_counts_ties_as_half():
    assert hm.auc(torch.tensor([0.0, 1.0, 2.0]), torch.tensor([0.0, 0.0, 1.0])) == 1.0
    assert hm.auc(torch.tensor([1.0, 1.0]), torch.tensor([0.0, 1.0])) == 0.5


def test_bad_model_files_give_a_clear_error(tmp_path):
    with pytest.raises(ValueError, match="not found"):
        hm.HandoverModel(str(tmp_path / "none.pt"))
    (tmp_path / "junk.pt").write_bytes(b"not a model")
    with pytest.raises(ValueError, match="cannot be read"):
        hm.HandoverModel(str(tmp_path / "junk.pt"))
    torch.save({"format": 99}, tmp_path / "other.pt")
    with pytest.raises(ValueError, match="format"):
        hm.HandoverModel(str(tmp_path / "other.pt"))


def test_the_command_fits_a_bank_and_names_a_missing_one(tmp_path, capsys):
    from warp_hand.envs import handover_bank

    bank = synthetic_bank(200, 2, lambda x: (x[:, 4] > 0).numpy())
    bank.pop("palm_vel")  # a bank without the wrist's path: no palm velocity recorded
    for k in ("obj_rot", "obj_omega"):
        bank[k] = np.zeros((200, 4 if k == "obj_rot" else 3), np.float32)
    bank["obj_rot"][:, 3] = 1.0
    handover_bank.save(str(tmp_path / "b.npz"), bank)
    assert hm.main([str(tmp_path / "b.npz"), str(tmp_path / "m.pt"), "--hidden", "8"]) == 0
    assert hm.HandoverModel(str(tmp_path / "m.pt")).info["entries"] == 200
    assert hm.main([str(tmp_path / "none.npz"), str(tmp_path / "m2.pt")]) == 2
    assert "none.npz" in capsys.readouterr().err and not (tmp_path / "m2.pt").exists()
    handover_bank.save(str(tmp_path / "few.npz"), {k: v[:5] for k, v in bank.items()})
    assert hm.main([str(tmp_path / "few.npz"), str(tmp_path / "m4.pt")]) == 2  # too few entries for a support
    assert "more than" in capsys.readouterr().err and not (tmp_path / "m4.pt").exists()
    with pytest.raises(SystemExit) as exit_info:
        hm.main([str(tmp_path / "b.npz"), str(tmp_path / "m3.pt"), "--hidden", "0"])
    assert exit_info.value.code == 2 and "--hidden" in capsys.readouterr().err


def test_the_reactive_bonus_pays_the_models_guess_once_at_the_hand_over(tmp_path):
    """An object flying head-on at the still palm (zero actions, no gravity) at 3 m/s, 27 cm out: the first step
    brings it to 22 cm, inside the 24 cm hand-over, and pays bonus x P(held) of the state there, the features
    written out by hand in the hand frame (22 cm out of the palm, 3 m/s into it, the palm still); later steps pay
    no more."""
    torch.manual_seed(3)
    net = hm.network(8)
    hm.save(net, 8, str(tmp_path / "m.pt"))

    def rewards(bonus):
        cfg = ReactiveConfig(seed=4, handover_model=str(tmp_path / "m.pt"), handover_model_bonus=bonus)
        env = ReactiveEnv(1, "cpu", cfg)
        env.g = torch.zeros(3)
        palm, normal = env._palm()
        env.obj_pos[:] = palm + normal * 0.27
        env.obj_vel[:] = -normal * 3.0
        out = [float(env.step(torch.zeros(1, 7))[1][0]) for _ in range(3)]
        return out, env

    with_bonus, env = rewards(10.0)
    without, _ = rewards(0.0)
    R = env._wrist_R
    dt = 1.0 / env.cfg.step_hz
    feat = torch.cat([torch.tensor([[0.0, 0.0, (0.27 - 3.0 * dt) * 10]]), torch.tensor([[0.0, 0.0, -3.0 / 5]]),
                      R[:, 1, :], torch.nn.functional.one_hot(env.shape, 4).float(), torch.zeros(1, 3)], dim=1)
    with torch.no_grad():
        p = float(torch.sigmoid(net(feat))[0, 0])
    assert 0.01 < p < 0.99
    assert with_bonus[0] - without[0] == pytest.approx(10.0 * p, abs=1e-4)
    assert with_bonus[1:] == pytest.approx(without[1:], abs=1e-6)
    assert math.isfinite(sum(with_bonus))


def test_a_bonus_without_a_model_is_an_error():
    with pytest.raises(ValueError, match="handover_model"):
        ReactiveEnv(1, "cpu", ReactiveConfig(handover_model_bonus=5.0))


def test_train_checks_the_model_before_it_writes_anything(tmp_path):
    from warp_hand.train.run import train

    cfg = tmp_path / "cfg.json"
    for env, message in (('{"handover_model_bonus": 5.0}', "needs handover_model"),
                         ('{"handover_model_bonus": 5.0, "handover_model": "none.pt"}', "'none.pt' not found")):
        cfg.write_text(f'{{"env": {env}}}')
        with pytest.raises(ValueError, match=message):
            train("reactive", str(tmp_path / "out"), num_envs=2, max_iterations=1, progress=False, config=str(cfg))
        assert not (tmp_path / "out").exists()


def test_the_support_weight_is_one_among_the_fitting_data_and_zero_far_outside_it(tmp_path):
    """Fitting entries of one shape with the hand-frame velocities bunched near the fingertip direction: an entry
    of a held-out draw from the same distribution weighs 1 nearly always; the same entries with the relative
    position moved 12 standard deviations out (a pose the data never saw) weigh 0, and P x weight is then 0 where P
    alone is not; asked for some rows, it weighs those alone. A model saved with its support keeps it; asking a
    format-1 file for one is a clear error."""
    rule = lambda x: (x[:, 4] > 0).numpy()  # noqa: E731
    x, y = hm.bank_features(synthetic_bank(600, 5, rule))
    xt, _ = hm.bank_features(synthetic_bank(300, 6, rule))
    s = hm.Support.of(x)
    assert s.radius > 0 and s.points.shape == x.shape
    assert float((s.weight(xt) == 1.0).float().mean()) > 0.85  # a radius at the 95% quantile, about 95% inside
    far = xt.clone()
    far[:, 0:3] += 12.0 * s.std[0:3]
    assert float(s.weight(far).max()) == 0.0
    net = hm.fit(x, y, hidden=8, iterations=50)
    hm.save(net, 8, str(tmp_path / "m.pt"), s)
    m, plain = hm.HandoverModel(str(tmp_path / "m.pt"), support=True), hm.HandoverModel(str(tmp_path / "m.pt"))
    assert m.support.radius == pytest.approx(s.radius)
    b = synthetic_bank(40, 7, rule)
    from warp_hand.envs.reactive import quat_matrix

    R = quat_matrix(torch.as_tensor(b["wrist_rot"]))
    rest = (torch.as_tensor(b["rel_vel"]), torch.as_tensor(b["palm_vel"]), R, torch.as_tensor(b["shape"]))
    near, out = torch.as_tensor(b["rel_pos"]), torch.as_tensor(b["rel_pos"]) + 5.0  # 5 m off in every axis
    assert torch.allclose(m(near, *rest), plain(near, *rest) * s.weight(hm.features(near, *rest)))
    assert float(m(near, *rest).mean()) > 0.8 * float(plain(near, *rest).mean())
    assert float(plain(out, *rest).min()) > 0.0 and float(m(out, *rest).max()) == 0.0
    rows = torch.arange(40) % 3 == 0  # the support searched for some rows alone: theirs as before, the rest 0
    some = m(near, *rest, rows=rows)
    assert torch.allclose(some[rows], m(near, *rest)[rows]) and float(some[~rows].abs().max()) == 0.0
    torch.save({"format": 1, "hidden": 8, "state_dict": net.state_dict()}, tmp_path / "old.pt")
    assert hm.HandoverModel(str(tmp_path / "old.pt")).support is None
    with pytest.raises(ValueError, match="no support"):
        hm.HandoverModel(str(tmp_path / "old.pt"), support=True)
    with pytest.raises(ValueError, match="no support"):
        ReactiveEnv(1, "cpu", ReactiveConfig(handover_model=str(tmp_path / "old.pt"), handover_model_bonus=5.0,
                                             handover_model_support=True))
    with pytest.raises(ValueError, match="more than"):
        hm.Support.of(x[:5])
