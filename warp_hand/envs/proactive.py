"""The proactive environment (thesis Sections 5.3 and 6.1): the fingers learn to catch.

1 kHz physics, 25 Hz decisions (40 substeps a step). At each reset an object of an allowed shape
(the curriculum sets which) starts 16-24 cm in front of the palm and flies at it; the hand's
orientation is turned about z by +-20 and about x by +-40 degrees from the catching pose (ProactiveConfig.pose).
17 actions (Table 5.1; 18 with ProactiveConfig.thumb_x_action); the
observations and rewards of Section 5.3 (see kernels.proactive). Implements rsl-rl's VecEnv
contract: TensorDict observations ("policy"), rewards, dones, extras with "time_outs" and a
"log" of every reward term. Observations are double-buffered: the tensor returned by one step is
not written by the next (rsl-rl keeps it until it has stored the transition).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import ClassVar

import numpy as np
import torch
import warp as wp

from warp_hand.kernels.proactive import (
    flag_nonfinite_hand,
    flag_nonfinite_points,
    proactive_actions,
    proactive_observe,
    proactive_rewards,
    proactive_sample,
)

from ..model import HandBuilder
from ..scenarios import PALM_CENTRE, PALM_UP_FLAT
from ..sim import HandSim
from .common import BatchedVecEnv
from .handover_bank import BankError, HandoverBank
from .reactive import quat_matrix
from .settings import HANDS, NON_NEGATIVE, POSITIVE, RANGE, Limit

TERMS = ("inside", "thumb", "outside", "distance", "steady")
POSE_ROT = {"fingers_up": (0.0, 0.0, 0.0, 1.0), "palm_up": tuple(PALM_UP_FLAT)}
"""ProactiveConfig.pose: the catching pose's wrist rotation (x, y, z, w) before the random turns."""
POSES = Limit(choices=tuple(POSE_ROT))


@dataclass
class ProactiveConfig:
    """Settings of the proactive environment (defaults from Sections 5.3 and 6.1)."""

    hand: str = "soft"
    """'soft' (the thesis's model), 'skeleton' or 'soft_heel' (the soft layer over the heel of the palm too)."""
    shapes: tuple[int, ...] = (0, 1, 2, 3)
    """Shape ids that may be thrown (0 sphere, 1 cube, 2 capsule, 3 prism); the curriculum narrows it."""
    decision_hz: float = 25.0
    episode_s: float = 1.0
    """Episode length [s]: the object arrives within 0.25 s; the rest tests the hold (r_steady at the end)."""
    distance: tuple[float, float] = (0.16, 0.24)
    """Start distance of the object from the palm centre [m]. Beyond max_distance is allowed (session 15: a start
    further off gives the brain decisions before the fast pipeline arrivals land): the drop rule waits until the
    object has come within max_distance."""
    speed: tuple[float, float] = (1.0, 2.0)
    """Throw speed [m/s] (our choice: the thesis does not give one; slower than the reactive 2 m/s since the
    object starts only 16-24 cm away, like the last 0.1 s of a 2-3 m throw after the hand has met it)."""
    pose: str = "fingers_up"
    """The catching pose the random turns start from. "fingers_up" (our reading since session 1): the palm
    faces the horizontal throw, the fingers point up, so gravity pulls along the palm towards the wrist.
    "palm_up": the thesis's words taken literally (Section 6.1: "the up vector of the object is aligned with
    the vector normal to the plane formed by the thumb and index finger", a plane that in the open hand is the
    palm's): the palm faces up, the fingers point along world -z, and the object comes from above. Figure 6.1,
    which would settle it, is not in the text we have."""
    rot_z_deg: float = 20.0
    rot_x_deg: float = 40.0
    rot_x_mid_deg: float = 0.0
    """0 (ours since session 1): the turn about the hand's x axis is U(-rot_x_deg, rot_x_deg); else it is centred
    on this angle. In the palm-up pose a negative angle lowers the fingertips below the wrist (fingers_up =
    sin(angle) for a turn about x alone; session 13: held rates depend on that tilt, TRAINING.md)."""
    approach_deg: float = 0.0
    """0: the object flies along the palm normal (the thesis: "facing the palm"); > 0: from a direction drawn
    uniformly from the cone of this half-angle about the normal (our addition, to train for the directions
    the reactive brain leaves in the whole pipeline)."""
    aim_offset: float = 0.0
    """0 (the thesis): every throw aims at the palm centre. > 0: at a point drawn uniformly from the disc of this
    radius [m] about it in the palm's plane. In the whole pipeline the objects cross the palm plane a median 5.0
    cm from the palm centre (10th-90th percentile 1.7-11.4 cm; session 6, 256 throws, shipped brains)."""
    handover_bank: str = ""
    """"" (the thesis's setting and ours): the throws above. A path: each new episode's hand rotation and object
    state (relative to the palm centre) are drawn from this bank of recorded pipeline hand-overs (`warp-hand
    handover --record FILE`; warp_hand.envs.handover_bank; several files joined by os.pathsep are one bank)
    among its entries of the shape the curriculum chose;
    pose, the turns, distance, speed, approach and aim are then unused. Our addition (session 14): the brain
    trains on what the reactive brain hands over, not on a parametric guess at it."""
    handover_bank_order: str = "by_shape"
    """How a bank's entries are drawn. "by_shape": at random among those of the shape the curriculum chose.
    "in_order" (evaluation): env e's k-th episode replays entry (e + (k - 1) num_envs) mod N with its own shape,
    so num_envs = N episodes replay every hand-over once (the curriculum's shapes are then unused). The construction
    starts episode 1, so after make_env and a reset() env e plays its 2nd: entry (e + num_envs) mod N (session 48:
    with fewer envs than entries that is not entry e; bank_entry names each env's)."""
    handover_wrist: str = "still"
    """What the wrist does in an episode from a bank. "still" (sessions 14-17): it stands at the hand-over's pose.
    "path" (session 18; a bank of format 2 with a path): it moves as the arm moved it in the pipeline after the
    hand-over (warp_hand.envs.handover_bank.PATH_KEYS), and the object flies with its own velocity (relative +
    the palm's). In the pipeline the arm's give after the hand-over makes more than half of the catches (session
    17: 82 of 184 throws held with the arm stopped there; TRAINING.md), which a still wrist leaves out."""
    touch_latch: bool = False
    """False (the thesis): the touch sensors are observed as they are at the decision instant. True: a sensor
    reads 1 if it touched the object at any substep since the last decision (an impact on the skeleton hand
    lasts a few ms and is often over by the next 40 ms decision). The rewards count the sensors at the decision
    instant either way."""
    action_strength_deg: float = 60.0
    """Table 5.1: clamped actions times 60 (degrees per decision)."""
    thumb_x_action: bool = False
    """False (the thesis, Table 5.1): 17 actions; the thumb's TMC.x (its flexion across the palm) keeps the
    target the reset gives it, 0. True: an 18th action adds a x action_strength_deg to TMC.x, clamped to its
    range [0, 60] degrees (Table 4.1), so the thumb can swing under an object that slides towards the heel of
    the hand (our addition; TRAINING.md, "Open problems"). Signed, unlike the finger flexions: with an
    add-absolute action the exploration noise alone (std 0.1: about 5 degrees a decision) would close the thumb
    across the palm within half an episode whatever the brain's mean says."""
    signed_actions: bool = False
    """False (the thesis, Table 5.1): 13 of the 17 actions add |a| x action_strength_deg, so they only close.
    True: every action adds a x action_strength_deg, signed (our addition, session 10): with add-absolute
    actions the exploration noise closes each of those DOFs by E|N(0, std)| x 60 degrees a decision whatever the
    mean says (std 0.1: about 5 degrees, 120 over an episode; the rollouts at std 0.1 of a brain that holds 73% of
    the spheres with its mean action held none, TRAINING.md); signed, the noise is a random walk about the mean."""
    max_distance: float = 0.24
    """The object is dropped (r_distance, the episode ends) once it is more than this from the palm centre [m]
    after it has been within it."""
    drop_penalty: float = 4.0
    """r_distance when the object leaves max_distance (thesis: 1). With 1, throwing the object away is
    cheaper than holding it without the thumb: r_thumb pays 0.3 * -1 per decision while fewer than 2 thumb
    sensors touch, about 0.3 / (1 - 0.9) = 3 over the rest of an episode at gamma 0.9, and a termination
    ends those penalties. 4 = 1 + 3 makes dropping the worse choice."""
    weights: tuple[float, float, float] = (0.7, 0.3, -1.0)
    """w_inside, w_thumb, w_outside."""
    seed: int = 0
    base_pos: tuple[float, float, float] = (0.0, 1.2, 0.0)
    extra: dict = field(default_factory=dict)
    LIMITS: ClassVar[dict[str, Limit]] = {
        "hand": HANDS, "pose": POSES, "decision_hz": Limit(0.0, 1000.0, lo_open=True), "episode_s": POSITIVE,
        "distance": RANGE,
        "speed": Limit(0.0, ordered=True), "rot_z_deg": Limit(0.0, 180.0), "rot_x_deg": Limit(0.0, 180.0),
        "rot_x_mid_deg": Limit(-90.0, 90.0),
        "approach_deg": Limit(0.0, 90.0), "aim_offset": Limit(0.0, 0.2), "action_strength_deg": POSITIVE,
        "max_distance": POSITIVE, "drop_penalty": NON_NEGATIVE, "seed": NON_NEGATIVE,
        "handover_bank_order": Limit(choices=("by_shape", "in_order")),
        "handover_wrist": Limit(choices=("still", "path"))}
    """Allowed values of the settings a config file may give (warp_hand.envs.settings)."""


THUMB_X_ACTION = {"dof": "TMC.x", "add_abs": False, "clamp": [0, 60]}
"""The 18th action of ProactiveConfig.thumb_x_action: closes the thumb across the palm, within Table 4.1's range."""


def num_actions(env_overrides: dict) -> int:
    """The proactive brain's action count for a policy trained with these env settings (its policy.json's "env")."""
    return 17 + bool(env_overrides.get("thumb_x_action", False))


class ActionTable:
    """Table 5.1 on the device: which DOF each of the 17 actions moves, add-absolute flags, clamps; with thumb_x
    an 18th, THUMB_X_ACTION; with signed no action is add-absolute (ProactiveConfig.signed_actions)."""

    def __init__(self, model, thumb_x: bool = False, signed: bool = False):
        spec = model.spec
        link, add_abs, lo, hi, hi_link, hi_off = [], [], [], [], [], []
        for a in [*spec.actions, *([THUMB_X_ACTION] if thumb_x else [])]:
            link.append(spec.link_index(a["dof"]))
            add_abs.append(int(a["add_abs"] and not signed))
            lo.append(math.radians(a["clamp"][0]))
            bound = a["clamp"][1]
            if isinstance(bound, str):  # "TMC.z+20": the upper bound follows another DOF
                name, off = bound.split("+")
                hi_link.append(spec.link_index(name))
                hi_off.append(math.radians(float(off)))
                hi.append(0.0)
            else:
                hi_link.append(-1)
                hi_off.append(0.0)
                hi.append(math.radians(bound))
        d = model.device
        self.num_actions = len(link)
        self.num_envs = model.num_envs
        self.device = d
        self.arrays = [wp.array(link, dtype=int, device=d), wp.array(add_abs, dtype=int, device=d),
                       wp.array(lo, dtype=float, device=d), wp.array(hi, dtype=float, device=d),
                       wp.array(hi_link, dtype=int, device=d), wp.array(hi_off, dtype=float, device=d)]

    def apply(self, actions: wp.array, q_target: wp.array, strength_deg: float) -> None:
        """q_target += processed actions (env, num_actions), in place."""
        wp.launch(proactive_actions, dim=self.num_envs,
                  inputs=[*self.arrays, self.num_actions, math.radians(strength_deg), actions],
                  outputs=[q_target], device=self.device)


class ProactiveEnv(BatchedVecEnv):
    """num_envs proactive environments on one Warp device; torch tensors share its memory."""

    def __init__(self, num_envs: int, device: str = "cpu", cfg: ProactiveConfig | None = None):
        self.cfg = cfg if cfg is not None else ProactiveConfig()
        c = self.cfg
        builder = HandBuilder(c.hand)
        self.model = builder.finalize(num_envs, device)
        m = self.model
        self.wp_device = m.device
        self.device = wp.device_to_torch(m.device)
        self.num_envs = num_envs
        substeps = int(round(1.0 / (c.decision_hz * m.params.dt)))
        self.sim = HandSim(m, substeps=substeps)
        self.max_episode_length = int(round(c.episode_s * c.decision_hz))
        self.actions_table = ActionTable(m, c.thumb_x_action, c.signed_actions)
        self.num_actions = self.actions_table.num_actions
        d = m.device
        table = m.objects.shapes
        self._shape_size = wp.array(np.stack([s.size for s in table]).astype(np.float32), dtype=wp.vec3, device=d)
        self._shape_mass = wp.array([s.mass for s in table], dtype=float, device=d)
        self._shape_inertia = wp.array(np.stack([s.inertia for s in table]).astype(np.float32), dtype=wp.vec3, device=d)
        self.bank = HandoverBank(c.handover_bank, len(table), self.device) if c.handover_bank else None
        self._path = c.handover_wrist == "path"
        if self._path and (self.bank is None or not self.bank.has_path):
            raise BankError(f"handover_wrist 'path' needs a handover_bank with the wrist's path (format 2, "
                            f"`warp-hand handover --record`); {c.handover_bank or 'no bank'!r} has none")
        self.set_shapes(c.shapes)
        n = num_envs
        self.obs_dim = self.obs_size(m)
        self._obs_wp = [wp.zeros((n, self.obs_dim), dtype=float, device=d) for _ in range(2)]
        self._obs = [wp.to_torch(o) for o in self._obs_wp]  # torch views of the kernels' output
        self._terms = wp.zeros((n, len(TERMS)), dtype=float, device=d)
        self._reward = wp.zeros(n, dtype=float, device=d)
        self._terminated = wp.zeros(n, dtype=int, device=d)
        self._time_out = wp.zeros(n, dtype=int, device=d)
        self._held = wp.zeros(n, dtype=int, device=d)
        self._done = wp.ones(n, dtype=int, device=d)
        self._bad = wp.zeros(n, dtype=int, device=d)
        self._steps = wp.zeros(n, dtype=int, device=d)
        self._near = wp.zeros(n, dtype=int, device=d)  # the object has been within max_distance this episode
        self._episode = wp.zeros(n, dtype=int, device=d)
        self._mask = wp.zeros(n, dtype=int, device=d)
        self._reset_q = wp.zeros((n, m.num_links), dtype=float, device=d)
        self._wrist_pos = wp.zeros(n, dtype=wp.vec3, device=d)
        self._wrist_rot = wp.zeros(n, dtype=wp.quat, device=d)
        if self._path:  # the wrist's targets along a bank's path
            self._path_target = [wp.zeros(n, dtype=wp.vec3, device=d), wp.zeros(n, dtype=wp.quat, device=d)]
        self._obj = [wp.zeros(n, dtype=wp.vec3, device=d), wp.zeros(n, dtype=wp.quat, device=d),
                     wp.zeros(n, dtype=wp.vec3, device=d), wp.zeros(n, dtype=wp.vec3, device=d)]
        self._steps_t = wp.to_torch(self._steps)
        self._actions = wp.zeros((n, self.num_actions), dtype=float, device=d)
        self._actions_t = wp.to_torch(self._actions)
        k = len(table)
        self._shape_ended = torch.zeros(k, device=self.device)  # episodes ended / held at the end, per shape id,
        self._shape_held = torch.zeros(k, device=self.device)  # since the last take_shape_tallies()
        # the palm centre in the hand frame and in the world (the throws keep it at base_pos + centre), for resets
        self._centre = torch.as_tensor(PALM_CENTRE, dtype=torch.float32, device=self.device)
        self._palm = torch.tensor(c.base_pos, dtype=torch.float32, device=self.device) + self._centre
        self._reset_done()
        self._observe()

    @staticmethod
    def obs_size(model) -> int:
        """Hand rotation (4), per bone position, rotation, velocity, angular velocity (13 each), the sensors,
        the object relative to the palm (13: position, velocity, rotation, angular velocity), its distance,
        shape id and one-hot shape (6)."""
        return 4 + 13 * model.num_bones + model.num_sensors + 13 + 6

    # --- curriculum ------------------------------------------------------------------------------
    def set_shapes(self, shapes) -> None:
        """Shapes thrown from the next resets on (the curriculum's lesson)."""
        shapes = tuple(int(s) for s in shapes)
        if not shapes or any(s not in range(len(self.model.objects.shapes)) for s in shapes):
            raise ValueError(f"shapes must be ids among {self.model.objects.describe()}, not {shapes}")
        if self.bank is not None and self.cfg.handover_bank_order == "by_shape":
            self.bank.check_shapes(shapes)
        self.cfg.shapes = shapes
        self._allowed = wp.array(shapes, dtype=int, device=self.model.device)

    def take_shape_tallies(self) -> tuple[list[float], list[float]]:
        """Episodes ended and held at the end per shape id since the last call (the curriculum's by-success
        shares read them once per iteration); the tallies start again from zero."""
        ended, held = self._shape_ended.tolist(), self._shape_held.tolist()
        self._shape_ended.zero_()
        self._shape_held.zero_()
        return ended, held

    # --- VecEnv contract -------------------------------------------------------------------------
    def step(self, actions: torch.Tensor):
        m, c = self.model, self.cfg
        if actions.shape != (self.num_envs, self.num_actions):
            raise ValueError(f"actions must have shape ({self.num_envs}, {self.num_actions}), "
                             f"not {tuple(actions.shape)}")
        self._actions_t.copy_(actions.detach())
        self.actions_table.apply(self._actions, self.sim.control.q_target, c.action_strength_deg)
        if self._path:
            self._follow_path()
        self.sim.step()
        self._steps_t += 1
        s, dv = self.sim.state, self.sim.derived
        wp.launch(proactive_rewards, dim=self.num_envs,
                  inputs=[wp.vec3(*PALM_CENTRE), c.max_distance, self.max_episode_length, c.drop_penalty, *c.weights,
                          s.wrist_pos, s.wrist_rot, s.obj_pos, dv.touch_count, self._steps, self._near],
                  outputs=[self._terms, self._reward, self._terminated, self._time_out, self._held], device=m.device)
        bad = self._check_finite()
        terms = torch.nan_to_num(wp.to_torch(self._terms), nan=0.0, posinf=0.0, neginf=0.0)
        reward = torch.where(bad, torch.zeros_like(terms[:, 0]), wp.to_torch(self._reward))
        reward = torch.nan_to_num(reward, nan=0.0, posinf=0.0, neginf=0.0)
        terminated = wp.to_torch(self._terminated).bool() | bad
        shape = wp.to_torch(m.obj_shape).long()  # this episode's shapes (the resets below draw new ones)
        out = self._finish_step(reward, terms, TERMS, terminated,
                                {"held_at_end": wp.to_torch(self._held).bool(), "dropped": terminated},
                                {"/episode/nonfinite_resets": bad.float().sum()})
        self._shape_ended.scatter_add_(0, shape, self.last_done.float())
        self._shape_held.scatter_add_(0, shape, self.last_flags["held_at_end"].float())
        return out

    # --- internals -------------------------------------------------------------------------------
    def _reset(self, mask: torch.Tensor) -> None:
        wp.to_torch(self._done).copy_(mask.int())
        self._reset_done()

    def _check_finite(self) -> torch.Tensor:
        """Envs whose state holds NaN or inf (detected on the device); they are ended and reset, and their
        reward is zeroed, so that they poison neither the batch nor the PPO update."""
        m, s = self.model, self.sim.state
        self._bad.zero_()
        wp.launch(flag_nonfinite_hand, dim=(self.num_envs, m.num_links), inputs=[s.q, s.qd, s.obj_pos, s.obj_vel],
                  outputs=[self._bad], device=m.device)
        if m.num_points:
            wp.launch(flag_nonfinite_points, dim=(self.num_envs, m.num_points), inputs=[s.soft_pos, s.soft_vel],
                      outputs=[self._bad], device=m.device)
        return wp.to_torch(self._bad).bool()

    def _reset_done(self) -> None:
        m, c = self.model, self.cfg
        wp.launch(proactive_sample, dim=self.num_envs,
                  inputs=[c.seed, self._episode, self._done, self._allowed, len(c.shapes), self._shape_size,
                          self._shape_mass, self._shape_inertia, wp.vec3(*c.base_pos), wp.vec3(*PALM_CENTRE),
                          c.distance[0], c.distance[1], c.speed[0], c.speed[1], wp.quat(*POSE_ROT[c.pose]),
                          math.radians(c.rot_z_deg),
                          math.radians(c.rot_x_deg), math.radians(c.rot_x_mid_deg), math.radians(c.approach_deg),
                          c.aim_offset, m.gravity],
                  outputs=[self._mask, self._wrist_pos, self._wrist_rot, *self._obj, m.obj_shape, m.obj_size,
                           m.obj_mass, m.obj_inertia], device=m.device)
        if self.bank is not None:
            self._from_bank()
        self.sim.reset(self._mask, self._reset_q, self._wrist_pos, self._wrist_rot, *self._obj)
        new = wp.to_torch(self._mask).bool()
        self._steps_t.mul_(~new)
        near = (wp.to_torch(self._obj[0]) - self._palm).norm(dim=1) <= c.max_distance
        t = wp.to_torch(self._near)
        t.copy_(torch.where(new, near.to(t.dtype), t))

    def _from_bank(self) -> None:
        """The hand's rotation and the object's state of the new episodes from bank entries of their shapes (the
        kernel above drew the shapes, sizes and the episode counters), the palm centre where the throws put it;
        bank_entry (env,) keeps each env's entry (its index in the file)."""
        c, b = self.cfg, self.bank
        m = self.model
        new = wp.to_torch(self._mask).bool()[:, None]
        if c.handover_bank_order == "in_order":
            e = torch.arange(self.num_envs, device=self.device)
            k = b.in_order(e + (wp.to_torch(self._episode).to(torch.int64) - 1) * self.num_envs)
            shape = wp.to_torch(m.obj_shape)
            shape.copy_(torch.where(new[:, 0], b.shape[k].to(shape.dtype), shape))
            for out, table in ((m.obj_size, self._shape_size), (m.obj_mass, self._shape_mass),
                               (m.obj_inertia, self._shape_inertia)):
                t = wp.to_torch(out)
                t.copy_(torch.where(new if t.dim() == 2 else new[:, 0], wp.to_torch(table)[shape.long()], t))
        else:
            k = b.draw(c.seed, wp.to_torch(m.obj_shape), wp.to_torch(self._episode))
        self.bank_entry = torch.where(new[:, 0], b.file_index[k], getattr(self, "bank_entry", b.file_index[k]))
        rot = b.wrist_rot[k]
        wrist = self._palm - (quat_matrix(rot) @ self._centre[:, None])[..., 0]
        vel = b.rel_vel[k]
        if self._path:  # the palm moves on as it did: the object keeps its own velocity
            vel = vel + b.palm_vel[k]
        for out, value in ((self._wrist_rot, rot), (self._wrist_pos, wrist), (self._obj[0], self._palm + b.rel_pos[k]),
                           (self._obj[1], b.obj_rot[k]), (self._obj[2], vel), (self._obj[3], b.obj_omega[k])):
            t = wp.to_torch(out)
            t.copy_(torch.where(new, value, t))

    def _follow_path(self) -> None:
        """The wrist's target at the end of this step: the bank path's pose one step later than the last, from the
        episode's hand-over wrist position (_wrist_pos, which only a reset writes)."""
        step_s = self.sim.substeps * self.model.params.dt
        k = self.bank.in_order(self.bank_entry)  # the entry's place among the bank's sorted ones
        offset, rot = self.bank.wrist_at(k, (self._steps_t + 1).to(torch.float32) * step_s)
        pos, q = (wp.to_torch(a) for a in self._path_target)
        pos.copy_(wp.to_torch(self._wrist_pos) + offset)
        q.copy_(rot)
        self.sim.set_wrist_target(*self._path_target, step_s)

    def _observe(self) -> None:
        observe(self.sim, self._obs_wp[self._which], self.cfg.touch_latch)
        self.sim.derived.touch_seen.zero_()  # the latch starts again for the next decision


def observe(sim: HandSim, obs_out: wp.array, latch: bool) -> None:
    """The proactive brain's observations (ProactiveEnv.obs_size) of sim's current state into obs_out (env, obs):
    bone poses and touch status of the state first (new episodes included); the sensors as they are now, or
    with latch their "touched since zeroed" flags (ProactiveConfig.touch_latch)."""
    m, s, dv = sim.model, sim.state, sim.derived
    sim.sense(s)
    wp.launch(proactive_observe, dim=m.num_envs,
              inputs=[m.num_bones, m.num_sensors, wp.vec3(*PALM_CENTRE), obs_out.shape[1], s.wrist_pos, s.wrist_rot,
                      s.wrist_vel, s.wrist_omega,
                      dv.body_pos, dv.body_rot, dv.body_vel, dv.body_omega, dv.touch_seen if latch else dv.touch,
                      m.obj_shape, s.obj_pos, s.obj_rot, s.obj_vel, s.obj_omega],
              outputs=[obs_out], device=m.device)
