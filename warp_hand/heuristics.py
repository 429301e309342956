"""The thesis's hard-coded brains, as policies with the trained ones' call signature obs -> actions.

- RandomProactive (Section 6.3): a random action in [-1, 1] per DOF at every decision, processed as
  Table 5.1 says (so the add_abs DOFs still only close).
- MetaHeuristic (Section 6.6): for the timing environment, start the reactive brain at once and the
  proactive brain when the object comes within 24 cm of the palm.
"""
from __future__ import annotations

import torch


class RandomProactive:
    """Uniform random proactive actions; seeded, on the observations' device."""

    def __init__(self, num_actions: int = 17, seed: int = 0):
        self.num_actions = num_actions
        self.seed = seed
        self._gen: torch.Generator | None = None

    def __call__(self, obs: torch.Tensor) -> torch.Tensor:
        if self._gen is None or self._gen.device != obs.device:
            self._gen = torch.Generator(device=obs.device).manual_seed(self.seed)
        return torch.rand(obs.shape[0], self.num_actions, generator=self._gen, device=obs.device) * 2.0 - 1.0


class MetaHeuristic:
    """Timing actions from the timing environment's observations (column 1 is the object-palm distance)."""

    def __init__(self, start_distance: float = 0.24):
        self.start_distance = start_distance

    def __call__(self, obs: torch.Tensor) -> torch.Tensor:
        near = obs[:, 1] <= self.start_distance
        return torch.stack([torch.ones_like(obs[:, 1]), torch.where(near, 1.0, -1.0)], dim=1)
