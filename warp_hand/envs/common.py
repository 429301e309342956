"""What the three environments share: the extras of a step in rsl-rl's form."""
from __future__ import annotations

import torch

EPISODE_WINDOW = 1000
"""The /episode/<name> rates are shares of about this many of the most recently finished episodes."""


def step_extras(terms: torch.Tensor, names: tuple[str, ...], done: torch.Tensor, time_out: torch.Tensor,
                episode_counts: dict[str, torch.Tensor], tallies: dict[str, torch.Tensor]) -> dict:
    """extras with "time_outs" and a "log" of every reward term (mean over envs, /reward/<name>) and, for
    each boolean in episode_counts (true where an episode that ended this step had it), its share of the
    last EPISODE_WINDOW or so finished episodes (/episode/<name>).

    tallies holds, per name, (count, episodes) decayed by (1 - 1/EPISODE_WINDOW) per finished episode and
    is updated in place. A per-step share would be noisy, and rsl-rl's mean over the steps of an iteration
    would count steps where no episode ended as zeros."""
    finished = done.float().sum()
    decay = (1.0 - 1.0 / EPISODE_WINDOW) ** finished
    log = {f"/reward/{name}": terms[:, k].mean() for k, name in enumerate(names)}
    for name, flags in episode_counts.items():
        t = tallies.setdefault(name, torch.zeros(2, device=done.device))
        t.mul_(decay)
        t[0] += (flags & done).float().sum()
        t[1] += finished
        log[f"/episode/{name}"] = t[0] / t[1].clamp(min=1e-9)
    return {"time_outs": time_out.clone(), "log": log}


class BatchedVecEnv:
    """The rsl-rl VecEnv bookkeeping of the three environments.

    A subclass sets num_envs, device, max_episode_length, _steps_t (decisions in the current episode, (env,)
    integer tensor) and _obs (two observation tensors, written alternately: the tensor returned by one step
    is not overwritten by the next, as rsl-rl holds it until it has stored the transition), and defines
    _reset(mask) for the envs of a boolean mask and _observe() into _obs[_which]."""

    _which = 0
    auto_reset = True
    """Finished envs start a new episode within step() (rsl-rl's contract); warp_hand.catching turns it off."""

    @property
    def episode_length_buf(self) -> torch.Tensor:
        return self._steps_t

    @episode_length_buf.setter
    def episode_length_buf(self, value: torch.Tensor) -> None:  # rsl-rl assigns it (init_at_random_ep_len)
        self._steps_t.copy_(value.to(self._steps_t.dtype))

    def get_observations(self):
        from tensordict import TensorDict

        return TensorDict({"policy": self._obs[self._which]}, batch_size=[self.num_envs], device=self.device)

    def reset(self):
        """Start a new episode in every env."""
        self._reset(torch.ones(self.num_envs, dtype=torch.bool, device=self.device))
        self._observe()
        return self.get_observations()

    def _finish_step(self, reward: torch.Tensor, terms: torch.Tensor, names: tuple[str, ...],
                     terminated: torch.Tensor, episode_counts: dict[str, torch.Tensor], extra_log: dict | None = None):
        """Time-outs (the episode's last decision, unless terminated), the extras, resets of the finished envs
        and the next observations, in the order rsl-rl's step() returns them."""
        time_out = (self._steps_t >= self.max_episode_length) & ~terminated
        done = terminated | time_out
        if not hasattr(self, "_tallies"):
            self._tallies = {}
        extras = step_extras(terms, names, done, time_out, episode_counts, self._tallies)
        self.last_done = done.clone()  # per env, for evaluation (train/evaluate.py)
        self.last_flags = {k: (v & done).clone() for k, v in episode_counts.items()}
        extras["log"].update(extra_log or {})
        if self.auto_reset:
            self._reset(done)
        self._which = 1 - self._which
        self._observe()
        return self.get_observations(), reward, done.clone(), extras
