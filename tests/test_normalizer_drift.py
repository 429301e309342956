"""tools/normalizer_drift.py: the shift and ratio it reports are the ones put into two normalizers by hand, it reads
checkpoints and TorchScript policies alike, and it refuses brains of different learners."""
import pytest
import torch
from conftest import load_tool


def _checkpoint(path, mean, std, count):
    state = {"obs_normalizer._mean": torch.tensor([mean]), "obs_normalizer._var": torch.tensor([std]) ** 2,
             "obs_normalizer._std": torch.tensor([std]), "obs_normalizer.count": torch.tensor(count),
             "mlp.0.weight": torch.zeros(2, len(mean))}
    torch.save({"actor_state_dict": state, "iter": 0}, path)
    return str(path)


def test_the_drift_is_the_one_put_in_by_hand(tmp_path):
    tool = load_tool("normalizer_drift")
    # four dims: the first mean moves by half a std (std 2: +1.0), the second's std doubles, the third stays, the
    # fourth is constant before (std 0) and so is left out however far it moves
    a = _checkpoint(tmp_path / "a.pt", [0.0, 1.0, 5.0, 3.0], [2.0, 1.0, 1.0, 0.0], 100)
    b = _checkpoint(tmp_path / "b.pt", [1.0, 1.0, 5.0, 9.0], [2.0, 2.0, 1.0, 1.0], 250)
    res = tool.drift(tool.normalizer(a), tool.normalizer(b))
    assert (res["count_before"], res["count_after"], res["dims"], res["dims_varying"]) == (100, 250, 4, 3)
    assert res["mean_shift_in_std"]["max"] == pytest.approx(0.5)
    assert res["mean_shift_in_std"]["median"] == pytest.approx(0.0)
    assert res["mean_shift_in_std"]["dims_over_0.1"] == 1
    assert (res["std_ratio"]["min"], res["std_ratio"]["max"]) == (pytest.approx(1.0), pytest.approx(2.0))
    c = _checkpoint(tmp_path / "c.pt", [0.0, 1.0], [1.0, 1.0], 10)
    with pytest.raises(SystemExit, match="not the same learner"):
        tool.drift(tool.normalizer(a), tool.normalizer(c))


def test_a_shipped_policy_has_not_drifted_from_itself(tmp_path):
    tool = load_tool("normalizer_drift")
    pol = "assets/policies/reactive.pt"  # TorchScript, as training exports it
    res = tool.drift(tool.normalizer(pol), tool.normalizer(pol))
    assert res["dims"] == 50 and res["mean_shift_in_std"]["max"] == 0.0
    assert res["std_ratio"]["min"] == res["std_ratio"]["max"] == 1.0
    torch.save({"iter": 0}, tmp_path / "none.pt")
    with pytest.raises(SystemExit, match="no actor observation normalizer"):
        tool.normalizer(str(tmp_path / "none.pt"))
