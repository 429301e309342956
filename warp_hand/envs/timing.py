"""The timing environment (thesis Section 5.4): a meta brain decides when to start the reactive
(arm) brain and when to start the proactive (finger) brain, both frozen.

Objects are thrown from 2-3 m (the reactive environment's throws) at the physical hand of the
proactive environment, whose wrist follows the kinematic arm. Batched over envs whose phases differ,
so physics runs at 1 kHz for every env all the time (the thesis switched one env between 60 Hz and
1 kHz to save CPU time; on a GPU the batch costs the same). One step of this environment is one arm
tick of 17 substeps (58.8 Hz, the nearest whole number of milliseconds to the thesis's 60 Hz). A
running proactive brain decides at the first tick at least its decision period after its last decision
(TimingConfig.proactive_period_s; by default the period it was trained at: at 25 Hz every 34 or 51 ms, 40 ms on
average); in between its targets stand, as in the proactive environment.

Actions (2): a value > 0 starts the reactive / the proactive brain (once; it then keeps running); with
proactive_start "distance" the second names the distance at which the proactive brain starts.
Observations (12, Section 5.4): shape id, object-palm distance, object minus palm (wrist frame, 3),
object velocity (3), reactive success (palm hit so far), proactive success (an inside sensor active),
hand touch (distance < 15 cm), hand inside touch (distance < 5 cm).
Rewards: r_step = 0.5 r_reactive + 0.5 r_proactive (each brain's step reward while it runs; step_weights);
terminal r_repos (-1: out of reach or behind the shoulder), r_protime (-1: the proactive brain
started outside 16-24 cm of the palm, or the object hit the palm before it started) and r_prosteady
(+1 if an inside sensor is active at the end of the proactive phase, else -1; the phase ends after
hold_s or when the object is more than 24 cm away).
"""
from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import ClassVar

import numpy as np
import torch
import warp as wp

from warp_hand.kernels.proactive import proactive_rewards

from ..aim_gain import AIM_DEADBAND_RANGE, AIM_GAIN_RANGE
from ..model import HandBuilder
from ..scenarios import PALM_CENTRE
from ..sim import HandSim
from .aim_assist import AimAssist
from .common import BatchedVecEnv
from .proactive import ActionTable, ProactiveConfig, ProactiveEnv
from .proactive import observe as observe_proactive
from .reactive import ReactiveConfig, ReactiveEnv
from .settings import HANDS, NON_NEGATIVE, POSITIVE, RANGE, SHARE, Limit

TERMS = ("reactive", "proactive", "repos", "protime", "prosteady")
Policy = Callable[[torch.Tensor], torch.Tensor]
BRAIN_SETTINGS = ("touch_latch", "thumb_x_action", "signed_actions", "action_strength_deg", "decision_hz")
"""The proactive environment's settings that say what a proactive brain observes and how its actions act, taken
over from its training (its env_overrides) when the pipeline runs it."""


@dataclass
class TimingConfig:
    hand: str = "soft"
    shapes: tuple[int, ...] = (0, 1, 2, 3)
    substeps_per_tick: int = 17
    proactive_period_s: float = 0.0
    """The proactive brain's decision period [s]; 0: the one it was trained at (1 / its env's decision_hz: 40 ms
    for Table 6.1's 25 Hz, and for any brain whose policy carries no env settings)."""
    start_window: tuple[float, float] = (0.16, 0.24)
    hold_s: float = 1.0
    max_s: float = 3.0
    seed: int = 0
    rewards: bool = True
    """False (the catching animation): only the terms that end an episode are computed (palm hit, out of
    reach, the proactive phase's end); the step rewards of both brains are left at 0."""
    proactive_start: str = "now"
    """How action 1 starts the proactive brain. "now" (the thesis): a value > 0 starts it on this tick.
    "distance" (ours, for exploration): the action names a start distance, start_window's middle +
    clamp(action, -1, 1) x start_range [m] (8-32 cm by default), and the brain starts on the first tick the
    object is nearer than the distance named on that tick. With "now", a brain that has learned not to start far
    away starts inside the window only by chance: at the median 5.7 m/s the object crosses the 8 cm window in
    14 ms, less than one 17 ms tick, so the start must fall on one particular tick; a trained timing brain
    never found it (TRAINING.md). A distance is found by the gradient."""
    start_range: float = 0.12
    step_weights: tuple[float, float] = (0.5, 0.5)
    """r_step = w_0 r_reactive + w_1 r_proactive (the thesis: 0.5 and 0.5). With a proactive brain that seldom
    gets the thumb onto the object, r_proactive is mostly its thumb penalty (0.3 x -1 a decision), so starting
    the brain at all costs more than letting the object hit the palm (r_protime -1): w_1 = 0 leaves the timing
    learner the terminal terms to choose a start by."""
    late_start_penalty: float = 1.0
    """r_protime when the object hits the palm before the proactive brain started (the thesis: -1, as for a start
    outside the window). With a proactive brain that holds a few percent, starting pays about -0.9 on average
    (r_prosteady) against -1 for never starting, too little for the timing learner to start on every throw; a
    larger penalty makes a late start cost more than a start that fails."""
    window_penalty: float = 1.0
    """r_protime for a start outside start_window (the thesis: -1). With protime_ends_episode False, 0 pays the
    timing learner for the catch alone (r_prosteady) and the late start: session 45's learner, trained on from the
    shipped brain with the thesis's -1, moved its starts into 16-24 cm and the pipeline caught less, as it does
    with the heuristic's 28 cm against 24 (TRAINING.md sessions 37 and 45)."""
    protime_ends_episode: bool = True
    """r_protime is terminal, as in the thesis's timing learner. False (the catching animation, `warp-hand
    catch`): it is still paid and logged, but the throw goes on, so a proactive brain started at 15 cm or
    after the object touched the palm may still catch it, and a proactive phase started beyond 24 cm ends on
    distance only once the object has come within 24 cm and left."""
    throw_min_reach: float = ReactiveConfig.min_reach
    """The nearest throw target to the shoulder [m] (ReactiveConfig.min_reach; targets are drawn uniformly from there
    to 0.9 of the reach, 0.675 m). Session 48: the shipped arm misses most at 0.55 m and beyond, so an arena run may
    train on the far targets alone (e.g. 0.55); `warp-hand catch` and the evaluations keep 0.3."""
    throw_edge_share: float = 0.0
    """The share of throws aimed at the workspace's edges (ReactiveConfig.edge_share; session 52: the pipeline loses
    most there); `warp-hand catch` and the evaluations keep 0."""
    aim_gain: float = 0.0
    """Session 49: the share of the aim error the scripted correction (envs.aim_assist) removes a tick on top of the
    reactive brain's actions, until the first palm hit; 0: off (the brains were all trained so)."""
    aim_deadband: float = 0.0
    """Session 49: the correction acts only on the part of the aim error beyond this [m] (AimAssist.deadband)."""
    arm_in_proactive: str = "brain"
    """What the arm does once the proactive brain has started. "brain" (ours since session 2): the reactive brain
    goes on moving it. "still": it stops where it is (the thesis's timing chart has the reactive process complete
    when the proactive one starts)."""
    LIMITS: ClassVar[dict[str, Limit]] = {
        "hand": HANDS, "substeps_per_tick": Limit(1.0), "proactive_period_s": NON_NEGATIVE, "start_window": RANGE,
        "hold_s": POSITIVE, "max_s": POSITIVE, "seed": NON_NEGATIVE, "start_range": NON_NEGATIVE,
        "late_start_penalty": NON_NEGATIVE, "window_penalty": NON_NEGATIVE, "throw_min_reach": NON_NEGATIVE,
        "throw_edge_share": SHARE,
        "aim_gain": Limit(*AIM_GAIN_RANGE), "aim_deadband": Limit(*AIM_DEADBAND_RANGE),
        "proactive_start": Limit(choices=("now", "distance")),
        "arm_in_proactive": Limit(choices=("brain", "still"))}
    """Allowed values of the settings a config file may give (warp_hand.envs.settings)."""


class TimingEnv(BatchedVecEnv):
    """Meta-brain environment over frozen reactive and proactive policies (any callables obs -> actions
    with the right sizes, e.g. untrained networks or the heuristics)."""

    def __init__(self, num_envs: int, reactive: Policy, proactive: Policy, device: str = "cpu",
                 cfg: TimingConfig | None = None):
        self.cfg = c = cfg if cfg is not None else TimingConfig()
        if c.proactive_start not in ("now", "distance"):
            raise ValueError(f"proactive_start must be 'now' or 'distance', not {c.proactive_start!r}")
        self.num_envs = n = num_envs
        self.num_actions = 2
        throws = ReactiveConfig(shapes=c.shapes, seed=c.seed, min_reach=c.throw_min_reach,
                                edge_share=c.throw_edge_share)
        if not 0.0 <= c.throw_min_reach < throws.max_target_reach:
            raise ValueError(f"throw_min_reach must be at least 0 and below {throws.max_target_reach:.3f} m (0.9 of "
                             f"the arm's reach), not {c.throw_min_reach}")
        self.reactive_env = ReactiveEnv(n, device, throws)
        self.model = HandBuilder(c.hand).finalize(n, device)
        self.sim = HandSim(self.model, substeps=c.substeps_per_tick)
        self.device = self.reactive_env.device
        self.tick = c.substeps_per_tick * self.model.params.dt
        self.max_episode_length = int(round(c.max_s / self.tick))
        self.reactive, self.proactive = reactive, proactive
        # the proactive environment's action table and observations, on this env's sim: the proactive brain sees
        # its sensors and moves its DOFs as it was trained to (BRAIN_SETTINGS; a policy loaded by
        # train.run.load_policy carries the env settings of its training); the reward settings stay the defaults
        trained = getattr(proactive, "env_overrides", {})
        self._pro_cfg = pc = ProactiveConfig(**{k: trained[k] for k in BRAIN_SETTINGS if k in trained})
        self._pro_actions = ActionTable(self.model, pc.thumb_x_action, pc.signed_actions)
        self.pro_period = c.proactive_period_s or 1.0 / pc.decision_hz
        pro_actions = self._pro_actions.num_actions
        self._skip_idle_proactive = self.model.device.is_cpu
        self._aim = AimAssist(self.reactive_env, c.aim_gain, deadband=c.aim_deadband) if c.aim_gain > 0 else None
        self.aim_point: torch.Tensor | None = None
        """Session 49: a point in the palm's frame (3,) [m] (0: the palm centre); each step then also leaves
        last_path_distance, its distance to the object's remaining path (ReactiveEnv.path_distance), and
        last_arm_on / last_palm_hit, for envs.pipeline_arm's aim term; None: not computed."""
        self.pro_obs_dim = ProactiveEnv.obs_size(self.model)
        self._check_policy(reactive, self.reactive_env.obs_dim, 7, "reactive")
        self._check_policy(proactive, self.pro_obs_dim, pro_actions, "proactive")
        z = lambda dtype=torch.float32: torch.zeros(n, dtype=dtype, device=self.device)  # noqa: E731
        self.re_on, self.pro_on = z(torch.bool), z(torch.bool)
        self.pro_timer, self.pro_time, self.start_dist = z(), z(), z()
        self.palm_hit, self.held, self.came_near = z(torch.bool), z(torch.bool), z(torch.bool)
        self._steps_t = z(torch.long)
        d = self.model.device
        self._pro_obs = wp.zeros((n, self.pro_obs_dim), dtype=float, device=d)
        self._pro_act = wp.zeros((n, pro_actions), dtype=float, device=d)
        self._pro_terms = [wp.zeros((n, 5), dtype=float, device=d), wp.zeros(n, dtype=float, device=d),
                           wp.zeros(n, dtype=int, device=d), wp.zeros(n, dtype=int, device=d),
                           wp.zeros(n, dtype=int, device=d)]
        # the reward kernel's step counts (0: never the episode's last step) and drop memory (1: always near; with
        # max_distance 1e9 nothing is dropped), kept so that a tick allocates nothing
        self._pro_steps, self._pro_near = wp.zeros(n, dtype=int, device=d), wp.ones(n, dtype=int, device=d)
        self.obs_dim = 12
        self._obs = [torch.zeros(n, 12, device=self.device) for _ in range(2)]
        self._reset(torch.ones(n, dtype=torch.bool, device=self.device))
        self._observe()

    @staticmethod
    def _check_policy(policy, obs_dim, act_dim, name):
        out = policy(torch.zeros(2, obs_dim))
        if tuple(out.shape) != (2, act_dim):
            raise ValueError(f"the {name} policy maps ({obs_dim},) observations to {tuple(out.shape[1:])} actions; "
                             f"it must give ({act_dim},)")

    # --- one tick --------------------------------------------------------------------------------
    def step(self, actions: torch.Tensor):
        c, re, sim = self.cfg, self.reactive_env, self.sim
        if actions.shape != (self.num_envs, 2):
            raise ValueError(f"actions must have shape ({self.num_envs}, 2), not {tuple(actions.shape)}")
        self._sync_object_to_reactive()
        palm, _ = re._palm()
        dist = (re.obj_pos - palm).norm(dim=1)
        if c.proactive_start == "distance":
            named = 0.5 * (c.start_window[0] + c.start_window[1]) + actions[:, 1].clamp(-1, 1) * c.start_range
            starting = (dist < named) & ~self.pro_on
        else:
            starting = (actions[:, 1] > 0) & ~self.pro_on
        r_protime = torch.where(starting & ((dist < c.start_window[0]) | (dist > c.start_window[1])),
                                -c.window_penalty, 0.0)
        self.re_on |= actions[:, 0] > 0
        self.pro_on |= starting
        self.start_dist = torch.where(starting, dist, self.start_dist)
        self.pro_timer = torch.where(starting, torch.full_like(self.pro_timer, self.pro_period), self.pro_timer)
        # reactive brain: 3 degrees per tick on the arm, the wrist follows over the tick
        re._observe()  # the reactive brain sees this tick's arm and object
        with torch.no_grad():
            arm_on = self.re_on & ~self.pro_on if c.arm_in_proactive == "still" else self.re_on
            re_act = self.reactive(re.get_observations()["policy"])
            if self._aim is not None:  # session 49: the scripted aim correction, until the first palm hit
                re_act = re_act + self._aim.correction(~self.palm_hit)
            re_act = re_act.clamp(-1, 1) * arm_on[:, None]
        q_old = re.q.clone()
        re.q.copy_(torch.minimum(torch.maximum(re.q + re_act * np.radians(re.cfg.action_deg), re.qmin), re.qmax))
        moved = (re.q - q_old).abs()
        pos, rot = re.fk(re._q_wp)
        sim.set_wrist_target(pos, rot, self.tick)
        # proactive brain: decides when its period (40 ms at 25 Hz) is up
        decide = self.pro_on & (self.pro_timer >= self.pro_period - 1e-9)
        # on the CPU a tick where no env decides skips the proactive brain (zero actions leave the targets as
        # they are: within the clamps since the last decision); on CUDA the check would be a host sync. (A
        # brain with its own random state, like the random heuristic, then draws on other ticks.)
        if not self._skip_idle_proactive or bool(decide.any()):
            self._pro_observe()
            with torch.no_grad():
                pa = self.proactive(wp.to_torch(self._pro_obs)).clamp(-1, 1) * decide[:, None]
            wp.to_torch(self._pro_act).copy_(pa)
            self._pro_actions.apply(self._pro_act, sim.control.q_target, self._pro_cfg.action_strength_deg)
            wp.to_torch(sim.derived.touch_seen).mul_((~decide)[:, None])  # the latch restarts where a brain decided
        # the time past the decision instant carries over (reset to 0 it would decide every third 17 ms tick, 51 ms:
        # 19.6 Hz, not the 25 Hz the brain was trained at; so it was until session 14)
        self.pro_timer = torch.where(decide, self.pro_timer - self.pro_period, self.pro_timer) + self.tick
        self.pro_time += self.tick * self.pro_on
        sim.step()
        self._steps_t += 1
        # rewards
        self._sync_object_to_reactive()
        palm, normal = re._palm()
        if c.rewards:
            re_terms = re._rewards(moved, palm, normal)
            w = re.cfg.weights
            r_re = (w[0] * re_terms[:, 0] + w[1] * re_terms[:, 1] + w[2] * re_terms[:, 2]) * self.re_on
            pro_terms = self._pro_rewards()
            pw = self._pro_cfg.weights
            r_pro = (pw[0] * pro_terms[:, 0] + pw[1] * pro_terms[:, 1] + pw[2] * pro_terms[:, 2]) * self.pro_on
        else:
            r_hit, r_pos = re._terminal(re.reachable_ahead())
            re_terms = torch.zeros(self.num_envs, 5, device=self.device)
            re_terms[:, 3], re_terms[:, 4] = r_hit, r_pos
            r_re = r_pro = torch.zeros_like(r_hit)
        hit = re_terms[:, 3] > 0
        first_hit = hit & ~self.palm_hit
        self.palm_hit |= hit
        r_protime = torch.where(hit & ~self.pro_on, -c.late_start_penalty, r_protime)
        r_repos = torch.where(self.pro_on, torch.zeros_like(r_re), re_terms[:, 4])
        inside = wp.to_torch(sim.derived.touch_count)[:, :2].sum(1) > 0
        self.held = inside
        dist = (re.obj_pos - palm).norm(dim=1)
        self.came_near |= self.pro_on & (dist <= c.start_window[1])
        gone = dist > c.start_window[1]
        if not c.protime_ends_episode:  # a brain started early waits for the object to come and go
            gone &= self.came_near
        pro_end = self.pro_on & ((self.pro_time >= c.hold_s) | gone)
        r_steady = torch.where(pro_end, torch.where(inside, 1.0, -1.0), 0.0)
        terms = torch.stack([r_re, r_pro, r_repos, r_protime, r_steady], 1)
        reward = c.step_weights[0] * r_re + c.step_weights[1] * r_pro + r_repos + r_protime + r_steady
        terminated = (r_repos != 0) | pro_end
        if c.protime_ends_episode:
            terminated |= r_protime != 0
        in_window = self.pro_on & (self.start_dist >= c.start_window[0]) & (self.start_dist <= c.start_window[1])
        # this tick's terms, the episode's first palm contact and r_forward, for an env that pays its own rewards
        # over the pipeline (envs.pipeline_arm); r_forward is 0 without rewards
        self.last_terms, self.last_first_hit, self.last_forward = terms, first_hit, re_terms[:, 2]
        if self.aim_point is not None:  # for envs.pipeline_arm's aim term, before _finish_step resets the ended envs
            self.last_arm_on, self.last_palm_hit = self.re_on.clone(), self.palm_hit.clone()
            self.last_path_distance = re.path_distance(palm + re._wrist_R @ self.aim_point)
        return self._finish_step(reward, terms, TERMS, terminated, {"held_at_end": pro_end & inside,
                                                                    "started_in_window": in_window,
                                                                    "palm_hit": self.palm_hit})

    # --- internals -------------------------------------------------------------------------------
    def _sync_object_to_reactive(self) -> None:
        self.reactive_env.obj_pos.copy_(wp.to_torch(self.sim.state.obj_pos))
        self.reactive_env.obj_vel.copy_(wp.to_torch(self.sim.state.obj_vel))

    def _pro_observe(self) -> None:
        observe_proactive(self.sim, self._pro_obs, self._pro_cfg.touch_latch)

    def _pro_rewards(self) -> torch.Tensor:
        s, dv, pc = self.sim.state, self.sim.derived, self._pro_cfg
        wp.launch(proactive_rewards, dim=self.num_envs,
                  inputs=[wp.vec3(*PALM_CENTRE), 1e9, 1 << 30, pc.drop_penalty, *pc.weights, s.wrist_pos, s.wrist_rot,
                          s.obj_pos, dv.touch_count, self._pro_steps, self._pro_near],
                  outputs=self._pro_terms, device=self.model.device)
        return wp.to_torch(self._pro_terms[0])

    def _reset(self, mask: torch.Tensor) -> None:
        if not bool(mask.any()):
            return
        self.reactive_env._reset(mask)  # arm start pose and a new throw
        self._place(mask)

    def set_throws(self, shape: torch.Tensor, start: torch.Tensor, target: torch.Tensor,
                   horizontal_speed: float) -> None:
        """Restart every env with the arm in its start pose and the given throws (shape (env,), start and
        target (env, 3) [m], horizontal speed [m/s]; see ReactiveEnv.set_throws)."""
        mask = torch.ones(self.num_envs, dtype=torch.bool, device=self.device)
        self.reactive_env._reset(mask)
        self.reactive_env.set_throws(mask, shape.to(self.device), start.to(self.device), target.to(self.device),
                                     horizontal_speed)
        self._place(mask)
        self._observe()

    def _place(self, mask: torch.Tensor) -> None:
        """The hand at the arm's wrist and the reactive env's throw in the physical sim, for the masked envs."""
        re, m = self.reactive_env, self.model
        shapes = re.shape.to(torch.int32)
        table = m.objects.shapes
        ids = wp.to_torch(m.obj_shape)
        ids[mask] = shapes[mask]
        for name, values in (("obj_size", [s.size for s in table]), ("obj_mass", [s.mass for s in table]),
                             ("obj_inertia", [s.inertia for s in table])):
            t = torch.as_tensor(np.asarray(values, dtype=np.float32), device=self.device)[re.shape]
            wp.to_torch(getattr(m, name))[mask] = t[mask]
        pos, rot = re.fk(re._q_wp)
        n = self.num_envs
        self.sim.reset(wp.from_torch(mask.to(torch.int32)), wp.zeros((n, m.num_links), dtype=float, device=m.device),
                       pos, rot, wp.from_torch(re.obj_pos.contiguous(), dtype=wp.vec3),
                       wp.array(np.tile([0, 0, 0, 1.0], (n, 1)).astype(np.float32), dtype=wp.quat, device=m.device),
                       wp.from_torch(re.obj_vel.contiguous(), dtype=wp.vec3),
                       wp.zeros(n, dtype=wp.vec3, device=m.device))
        for t in (self.re_on, self.pro_on, self.palm_hit, self.held, self.came_near):
            t[mask] = False
        self.pro_timer[mask] = 0.0
        self.pro_time[mask] = 0.0
        self._steps_t[mask] = 0

    def _observe(self) -> None:
        re = self.reactive_env
        self._sync_object_to_reactive()
        palm, _ = re._palm()
        rel = re.obj_pos - palm
        dist = rel.norm(dim=1, keepdim=True)
        local = (rel[:, None] @ re._wrist_R)[:, 0]
        o = self._obs[self._which]
        torch.cat([re.shape[:, None].float(), dist, local, re.obj_vel, self.palm_hit[:, None].float(),
                   self.held[:, None].float(), (dist < 0.15).float(), (dist < 0.05).float()], dim=1, out=o)
