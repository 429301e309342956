"""PPO's exploration noise: rsl-rl's Gaussian, drawn without waiting for the GPU, and optionally with AR(1) noise
across a rollout's decisions.

Every training run uses this class (PPOConfig._distribution), correlated or not. rsl-rl's GaussianDistribution
samples through torch.distributions.Normal.sample, i.e. torch.normal(mean, std), which checks std >= 0 on the host
and so waits for the device at every decision (torch.cuda.set_sync_debug_mode flags it; session 38 on an H100: the
rollout's host could not run ahead of the physics, and a training iteration at 8,192 envs took 1.18 s, 1.12 s with
this sampler; BENCHMARKS.md). mean + std * randn draws the same Gaussian without the check.

rsl-rl draws each decision's action noise afresh. At 25 Hz behind PD joints much of that white noise may average
out before a finger moves far (the hypothesis; session 30 found no gain at CPU scale, TRAINING.md), while session
29's grasp search found its holds with offsets held for 0.2 s at a time. Here
the noise of env i follows eps_t = rho * eps_{t-1} + sqrt(1 - rho^2) * z_t, z_t ~ N(0, 1): every decision's
noise is still N(0, 1), so the action is still N(mean, std) and rsl-rl's log-probabilities, entropy and KL are
those of the same diagonal Gaussian; only consecutive decisions are correlated (over about (1 + rho) / (1 - rho)
decisions). PPO's ratio then treats correlated draws as independent, as pink-noise exploration does (Eberhard et
al., ICLR 2023). rho = 0 is rsl-rl's Gaussian exactly.

The noise state is kept per env between calls of sample() and not reset at episode ends (the AR(1) process is
stationary, so a new episode's first noise is still N(0, 1)). It is kept per batch shape: PPO's update also
samples (its mini-batches, drawn and discarded), and those draws must not break the rollout's chain.
The state dict (std_param) is the Gaussian's, so checkpoints load either way.
"""
from __future__ import annotations

import math

import torch
from rsl_rl.modules.distribution import GaussianDistribution


class CorrelatedGaussianDistribution(GaussianDistribution):
    def __init__(self, output_dim: int, rho: float = 0.0, **kwargs) -> None:
        if not 0.0 <= rho < 1.0:
            raise ValueError(f"noise correlation rho must lie in [0, 1), got {rho}")
        super().__init__(output_dim, **kwargs)
        self.rho = float(rho)
        self._eps: dict[tuple, torch.Tensor] = {}

    def sample(self) -> torch.Tensor:
        mean, std = self._distribution.mean, self._distribution.stddev
        z = torch.randn_like(mean)
        if self.rho > 0.0:  # the chain of this batch shape goes on (rho 0: white noise, no state)
            key = (tuple(z.shape), z.device)
            if key in self._eps:
                z = self.rho * self._eps[key] + math.sqrt(1.0 - self.rho * self.rho) * z
            self._eps[key] = z
        return mean + std * z
