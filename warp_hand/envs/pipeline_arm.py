"""The reactive (arm) brain's environment inside the whole pipeline: the arm learns from the catch itself.

The reactive environment ends at the palm hit and pays for a hit that looks catchable (aim, speed, a learned
guess of the proactive brain's outcome). Paid on a guess, the arm learned to game it (TRAINING.md sessions 25-26);
and the shipped soft proactive brain is fitted to the hand-overs of one reactive brain, so a reactive brain trained
apart from it loses catches even where it hits the palm as often (session 41). Here the arm acts in the timing
environment, as `warp-hand catch` runs it (the frozen meta brain starts both brains; the frozen proactive brain
closes the fingers; the arm goes on moving in the proactive phase), and is paid for the outcome:

- while it runs, the reactive environment's step terms (r_disp, r_route, r_forward, weighted as there);
- at its first palm hit, the reactive environment's flat hit reward: palm_hit_reward + hit_forward_bonus x
  r_forward;
- aim_weight x exp(-(d / aim_scale)^2) a tick once the arm brain has started (session 49; 0 by default), d the
  distance of aim_point (in the palm's frame; the palm centre by default) to the object's remaining ballistic
  path (ReactiveEnv.path_distance); with aim_before_hit, only until the first palm hit. r_route's range is 60 cm
  and a path 10 cm off the palm still earns 0.59 of it, while the drops that never touch a sensor pass 9-14 cm
  from the palm centre (TRAINING.md session 48); the recorded hand-overs are held most where their path
  crosses the palm about 3 cm from the centre towards the fingers and along +x (TRAINING.md session 49);
- -1 when the object goes out of reach before the proactive brain started (r_pos);
- catch_bonus when an inside sensor touches the object at the end of the proactive phase (the pipeline's
  "held"; the phase ends after hold_s, or when the object is more than 24 cm from the palm once it came near).

One step is one 58.8 Hz arm tick with 17 physics substeps for every env, the soft hand's layer included, so a
step costs as much as a tick of the whole pipeline. The bonus comes about a second (60 ticks) after the hand-over:
with Table 6.1's gamma 0.9 it is worth 0.002 of itself there, so this environment wants a gamma near 0.98
(0.3 after 60 ticks; the config file's "gamma").

With aim_gain (session 50) the pipeline runs the scripted aim correction (envs.aim_assist) on top of the learner, as
`catch` runs the shipped arm: the learner is then a residual on it.

Observations and actions are the reactive environment's (ReactiveEnv.obs_size(), 7), so a reactive checkpoint
(--init) and the exported policy.pt fit both environments.
"""
from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import ClassVar

import torch

from ..aim_gain import AIM_DEADBAND_RANGE, AIM_GAIN_RANGE
from .common import BatchedVecEnv, step_extras
from .reactive import ReactiveConfig, ReactiveEnv
from .settings import HANDS, NON_NEGATIVE, POSITIVE, SHARE, Limit
from .timing import TimingEnv

TERMS = ("step", "hit", "aim", "repos", "catch")
Policy = Callable[[torch.Tensor], torch.Tensor]


@dataclass
class PipelineArmConfig:
    hand: str = "soft"
    shapes: tuple[int, ...] = (0, 1, 2, 3)
    catch_bonus: float = 100.0
    """Paid when the pipeline holds the object at the end of the proactive phase (an inside sensor touches)."""
    palm_hit_reward: float = ReactiveConfig.palm_hit_reward
    hit_forward_bonus: float = ReactiveConfig.hit_forward_bonus
    """The first palm hit pays palm_hit_reward + hit_forward_bonus x r_forward, as in the reactive environment
    (without its aim, speed and guess bonuses, which stood in for the catch that is paid here)."""
    aim_weight: float = 0.0
    """The aim term's most a tick (session 49; 0: off, as sessions 42-48 trained)."""
    aim_scale: float = 0.05
    """The aim term's length [m]: a path aim_scale from the aim point earns 0.37 of aim_weight, 2 aim_scale 0.02."""
    aim_point: tuple[float, float] = (0.0, 0.0)
    """The aim term's point in the palm's plane (x, y along the fingers) [m] from the palm centre."""
    aim_before_hit: bool = False
    """Pay the aim term only until the object first touches the palm (after it the catch bonus decides)."""
    aim_gain: float = 0.0
    """Session 50: the scripted aim correction inside the arena (TimingConfig.aim_gain, envs.aim_assist; 0: off, as
    sessions 42-49 trained): the learner's actions are then a residual on top of it, as `catch` runs the arm."""
    aim_deadband: float = 0.0
    """Session 50: TimingConfig.aim_deadband [m] for the correction above."""
    hold_s: float = 1.0
    """The proactive phase (TimingConfig.hold_s)."""
    seed: int = 0
    throw_min_reach: float = ReactiveConfig.min_reach
    """The nearest throw target to the shoulder [m] (TimingConfig.throw_min_reach; session 48: 0.55 trains the arm on
    the far targets, where it misses most; session 49: level, TRAINING.md)."""
    throw_edge_share: float = 0.0
    """The share of throws aimed at the workspace's edges, across the body or high (TimingConfig.throw_edge_share;
    session 52: the pipeline held 45-52% of those, 86% in the middle)."""
    LIMITS: ClassVar[dict[str, Limit]] = {
        "hand": HANDS, "catch_bonus": NON_NEGATIVE, "palm_hit_reward": NON_NEGATIVE,
        "hit_forward_bonus": NON_NEGATIVE, "aim_weight": NON_NEGATIVE, "aim_scale": POSITIVE,
        "aim_point": Limit(lo=-0.1, hi=0.1), "aim_gain": Limit(*AIM_GAIN_RANGE),
        "aim_deadband": Limit(*AIM_DEADBAND_RANGE), "hold_s": POSITIVE,
        "seed": NON_NEGATIVE, "throw_min_reach": NON_NEGATIVE, "throw_edge_share": SHARE}
    """Allowed values of the settings a config file may give (warp_hand.envs.settings)."""


class PipelineArmEnv(BatchedVecEnv):
    """num_envs whole pipelines whose arm is the learner's: step(actions (env, 7)) moves the arm by them; the
    frozen meta brain `meta` (12 observations -> 2 actions) and proactive brain `proactive` do the rest."""

    def __init__(self, num_envs: int, proactive: Policy, meta: Policy, device: str = "cpu",
                 cfg: PipelineArmConfig | None = None):
        from ..catching import catching_config

        self.cfg = c = cfg if cfg is not None else PipelineArmConfig()
        self.num_envs = n = num_envs
        self.num_actions = 7
        self.obs_dim = ReactiveEnv.obs_size()
        self._act: torch.Tensor | None = None
        # the pipeline as `catch` runs it (a start outside the window does not end the throw), with the step
        # rewards computed: its r_reactive is this env's step term
        timing = catching_config(meta, hand=c.hand, shapes=c.shapes, seed=c.seed, hold_s=c.hold_s, rewards=True,
                                 throw_min_reach=c.throw_min_reach, throw_edge_share=c.throw_edge_share,
                                 aim_gain=c.aim_gain, aim_deadband=c.aim_deadband)
        self.pipeline = p = TimingEnv(n, self._arm, proactive, device, timing)
        if c.aim_weight > 0:
            p.aim_point = torch.tensor([*c.aim_point, 0.0], device=p.device)
        self.meta = meta
        self.device = p.device
        self.max_episode_length = p.max_episode_length
        self._steps_t = p._steps_t  # the pipeline's tick counter: rsl-rl's episode_length_buf writes into it
        self._obs = [torch.zeros(n, self.obs_dim, device=self.device) for _ in range(2)]
        self._tallies = {}
        self._observe()

    def _arm(self, obs: torch.Tensor) -> torch.Tensor:
        """The reactive brain the pipeline calls on its tick's observations: the learner's actions of this step
        (the pipeline's observations are this env's last ones). TimingEnv's size check calls it first with 2."""
        if self._act is None or obs.shape[0] != self.num_envs:
            return torch.zeros(obs.shape[0], 7, device=obs.device)
        return self._act

    @property
    def auto_reset(self) -> bool:
        return self.pipeline.auto_reset

    @auto_reset.setter
    def auto_reset(self, value: bool) -> None:
        self.pipeline.auto_reset = value

    def set_shapes(self, shapes) -> None:
        self.pipeline.reactive_env.set_shapes(shapes)

    def step(self, actions: torch.Tensor):
        c, p = self.cfg, self.pipeline
        if actions.shape != (self.num_envs, 7):
            raise ValueError(f"actions must have shape ({self.num_envs}, 7), not {tuple(actions.shape)}")
        with torch.no_grad():
            meta_act = self.meta(p.get_observations()["policy"])
        self._act = actions
        try:
            _, _, done, extras = p.step(meta_act)
        finally:
            self._act = None
        r_step = p.last_terms[:, 0]  # the reactive step terms, weighted, while the arm brain runs
        r_hit = torch.where(p.last_first_hit, c.palm_hit_reward + c.hit_forward_bonus * p.last_forward, 0.0)
        if c.aim_weight > 0:
            on = p.last_arm_on & ~p.last_palm_hit if c.aim_before_hit else p.last_arm_on
            r_aim = c.aim_weight * torch.exp(-(p.last_path_distance / c.aim_scale) ** 2) * on
        else:
            r_aim = torch.zeros_like(r_step)
        r_repos = p.last_terms[:, 2]
        held = p.last_flags["held_at_end"]
        r_catch = c.catch_bonus * held.float()
        terms = torch.stack([r_step, r_hit, r_aim, r_repos, r_catch], 1)
        reward = r_step + r_hit + r_aim + r_repos + r_catch
        # the pipeline's flags of this step, its own tensors (new each step): shared, not copied
        self.last_flags = {"held_at_end": held, "palm_hit": p.last_flags["palm_hit"]}
        out = step_extras(terms, TERMS, done, extras["time_outs"], self.last_flags, self._tallies)
        self.last_done = p.last_done
        self._which = 1 - self._which
        self._observe()
        return self.get_observations(), reward, done, out

    def _reset(self, mask: torch.Tensor) -> None:
        self.pipeline._reset(mask)

    def _observe(self) -> None:
        """The reactive brain's view of the pipeline's arm and object, as the pipeline's next tick shows it."""
        p = self.pipeline
        p._sync_object_to_reactive()
        p.reactive_env._observe()
        self._obs[self._which].copy_(p.reactive_env.get_observations()["policy"])
