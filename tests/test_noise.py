"""train/noise.py: AR(1)-correlated exploration keeps each decision's N(mean, std) and correlates consecutive
decisions by rho, in the distribution and in a real training rollout."""
import json

import pytest
import torch
from warp_hand.train.config import default_config, load_overrides
from warp_hand.train.noise import CorrelatedGaussianDistribution
from warp_hand.train.run import train


def _draws(rho, steps=400, envs=64, actions=3):
    torch.manual_seed(0)
    d = CorrelatedGaussianDistribution(actions, rho=rho, init_std=0.5)
    mean = torch.linspace(-1, 1, envs * actions).reshape(envs, actions)
    out = []
    for _ in range(steps):
        d.update(mean)
        out.append(((d.sample() - mean) / 0.5).detach())
    return torch.stack(out)  # steps, envs, actions


def _lag1(z):
    return float((z[1:] * z[:-1]).mean() / (z * z).mean())


@pytest.mark.parametrize("rho", [0.0, 0.8])
def test_each_draw_is_the_gaussian_and_neighbours_correlate_by_rho(rho):
    z = _draws(rho)
    assert abs(float(z.mean())) < 0.05 and abs(float(z.std()) - 1.0) < 0.05
    assert abs(_lag1(z) - rho) < 0.03, _lag1(z)


def test_a_batch_of_another_size_keeps_its_own_chain():
    d = CorrelatedGaussianDistribution(2, rho=0.99, init_std=1.0)
    d.update(torch.zeros(4, 2))
    first = d.sample().detach()
    d.update(torch.zeros(3, 2))
    assert d.sample().shape == (3, 2)
    d.update(torch.zeros(4, 2))
    assert float((d.sample().detach() - first).abs().max()) < 0.6  # rho 0.99: the 4-env chain moved by about 0.14


def test_training_with_noise_correlation_correlates_the_rollout(tmp_path, monkeypatch):
    seen = []
    sample = CorrelatedGaussianDistribution.sample

    def recording(self):
        a = sample(self)
        seen.append(((a - self._distribution.mean) / self._distribution.stddev).detach().clone())
        return a

    monkeypatch.setattr(CorrelatedGaussianDistribution, "sample", recording)
    cfg = tmp_path / "rho.json"
    cfg.write_text(json.dumps({"noise_correlation": 0.8}))
    train("proactive", str(tmp_path / "run"), num_envs=8, max_iterations=2, hand="skeleton", config=str(cfg),
          curriculum_starts=(0, 0, 0), progress=False)
    rollout = [z for z in seen if z.shape[0] == 8]  # PPO's update samples its mini-batches of 48 too
    assert len(rollout) == 48  # two rollouts, every decision through the correlated sampler
    z = torch.stack(rollout)
    assert _lag1(z) > 0.6
    assert float((z[24] * z[23]).mean()) > 0.5 * float((z[23] * z[23]).mean())  # the chain goes on across the update


def test_noise_correlation_outside_0_1_is_an_error(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps({"noise_correlation": 1.0}))
    with pytest.raises(ValueError, match="noise_correlation"):
        load_overrides(default_config("proactive"), str(bad))


def test_default_training_samples_through_this_distribution(tmp_path, monkeypatch):
    calls = []
    sample = CorrelatedGaussianDistribution.sample
    monkeypatch.setattr(CorrelatedGaussianDistribution, "sample", lambda self: calls.append(1) or sample(self))
    train("proactive", str(tmp_path / "run"), num_envs=8, max_iterations=1, hand="skeleton",
          curriculum_starts=(0, 0, 0), progress=False)
    assert len(calls) >= 24  # the rollout's 24 decisions (and the update's mini-batches) with the default config


@pytest.mark.skipif(not torch.cuda.is_available(), reason="needs CUDA: the device wait is a CUDA synchronization")
def test_sampling_does_not_wait_for_the_device():
    from rsl_rl.modules.distribution import GaussianDistribution
    mean = torch.zeros(4096, 17, device="cuda")
    ours, rsl = CorrelatedGaussianDistribution(17, init_std=0.3).cuda(), GaussianDistribution(17, init_std=0.3).cuda()
    torch.cuda.set_sync_debug_mode("error")
    try:
        ours.update(mean)
        ours.sample()
        rsl.update(mean)
        with pytest.raises(RuntimeError, match="synchroniz"):
            rsl.sample()  # torch.normal's check of std on the host: the wait this class avoids
    finally:
        torch.cuda.set_sync_debug_mode("default")
