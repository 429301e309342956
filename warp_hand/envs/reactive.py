"""The reactive environment (thesis Sections 5.2 and 6.1): the arm learns to put the palm in the
object's way.

The arm is kinematic and steps at 60 Hz; 7 actions, clamped to [-1, 1] and scaled to 3 degrees of
change per step, move the shoulder (3), elbow (2) and wrist (2) within Table 4.2's limits. The hand
is the simple collider of the thesis (a palm plate). Each episode throws an object from 2-3 m from
the head toward a point within the arm's reach, from every direction in front of the character
except toward its bottom left (Figure 6.3), on a ballistic path whose horizontal speed is 2 m/s
(the thesis's "initial velocity 2 m/s": with gravity a throw from 2-3 m at 2 m/s in total cannot
arrive, so we read it as the horizontal speed of a lob). Catchable throws only: the target point
lies within the reach.

Rewards (weights -0.1, 0.35, 0.65 on the step terms):
- r_disp = (1 - dist / maxDist) * (2 d_shoulder + 0.7 d_elbow + 0.3 d_wrist), d = summed |angle change|
  [rad] of the joint's DOFs this step, dist = object-palm distance, maxDist = its value at the throw;
- r_route = (e^(3 (1 - distRoute / R)) - 1) / (e^3 - 1) for distRoute < R, else 0 (R = route_max), distRoute the
  palm's distance to the object's remaining trajectory (the thesis prints dist/distRoute inside the
  exponent; "no reward beyond 30 cm" and the range 0..1 give this as the intent);
- r_forward = (e^(3 angle / 180) - 1) / (e^3 - 1), angle [deg] between the object's velocity and the palm
  normal (1 when the object flies straight into the palm);
- terminal: +1 when the object hits the palm plate, -1 when it is out of reach (beyond the reach with
  no point of its remaining path within it, or below the lowest reachable height) or behind the shoulder.

Two deviations, measured or argued where they are set: r_route reaches 60 cm, not 30 (route_max), and
the palm hit pays 5 + 25 r_forward, not the thesis's +1. The step terms are positive (up to 1 per step),
and the hit ends the episode, so with +1 a hit is worth less than dodging the object and collecting the
step terms until it flies past (about 0.9 / (1 - 0.9) = 9 at gamma 0.9); and the proactive brain can catch
only what comes at the palm, so a head-on hit pays more (palm_hit_reward, hit_forward_bonus).
Implements rsl-rl's VecEnv contract like ProactiveEnv.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

import numpy as np
import torch
import warp as wp

from ..arm import ArmFK, ArmSpec
from ..objects import ObjectTable
from ..scenarios import PALM_CENTRE
from .common import BatchedVecEnv
from .settings import NON_NEGATIVE, POSITIVE, RANGE, SHARE, Limit

TERMS = ("disp", "route", "forward", "palm_hit", "pos", "handover")
ROUTE_POINTS = 5
EDGE_ACROSS, EDGE_HIGH = 0.2, 0.4
"""[m] from the shoulder: ReactiveConfig.edge_share's edges of the workspace (+x the character's left, +y up)."""
EDGE_DRAWS = 64
"""Candidate targets drawn at once for each target while edge_share is on (about 18% of the draws lie at the edges)."""


def at_workspace_edge(from_shoulder: torch.Tensor) -> torch.Tensor:
    """(k, 3) targets from the shoulder -> (k,): whether each lies across the body or high (edge_share's edges)."""
    return (from_shoulder[:, 0] >= EDGE_ACROSS) | (from_shoulder[:, 1] >= EDGE_HIGH)


def path_offset(local: torch.Tensor, vlocal: torch.Tensor) -> torch.Tensor:
    """(env,) distance from the palm centre at which the straight path from palm-frame position `local` along
    palm-frame velocity `vlocal` crosses the palm's plane (z = 0); NaN where the path does not reach the plane."""
    t = -local[:, 2] / vlocal[:, 2]
    cross = local[:, :2] + vlocal[:, :2] * t[:, None]
    return torch.where((vlocal[:, 2] < 0) & (t >= 0), cross.norm(dim=1), torch.full_like(t, float("nan")))


@dataclass
class ReactiveConfig:
    """Settings of the reactive environment (defaults from Sections 5.2 and 6.1)."""

    shapes: tuple[int, ...] = (0, 1, 2, 3)
    step_hz: float = 60.0
    action_deg: float = 3.0
    throw_distance: tuple[float, float] = (2.0, 3.0)
    """From the head [m]."""
    horizontal_speed: float = 2.0
    throw_height: tuple[float, float] = (1.0, 2.0)
    """Height of the throw's start above the floor [m]."""
    azimuth_deg: float = 70.0
    """Throws come from up to this angle left and right of straight ahead."""
    reach: float = 0.75
    """Arm reach from the shoulder [m] (35 + 25 cm arm, palm centre 6 cm into the 20 cm hand, minus margin)."""
    min_reach: float = 0.3
    edge_share: float = 0.0
    """Ours (session 52; 0: off): the share of throws whose target is drawn from the edges of the workspace only:
    across the body (EDGE_ACROSS or more towards the character's left of the shoulder) or high (EDGE_HIGH or more
    above it). There the whole pipeline held 45-52% of its throws, against 86% in the middle (TRAINING.md session
    52, CPU seeds 5-6); an arena can train the arm on more of them. At 0 the draws are those of before."""
    route_max: float = 0.60
    """r_route's range [m] (thesis: 0.30). Measured, same seed, 1024 envs, 400 iterations (9.8M steps) on the
    CPU: 0.30 reaches 48.5% deterministic palm hits on 4096 new throws, 0.60 reaches 93.8%. Beyond its
    range r_route gives no gradient, and at 0.30 most palms start outside it."""
    weights: tuple[float, float, float] = (-0.1, 0.35, 0.65)
    disp_scaled_by_distance: bool = True
    """r_disp scaled by (1 - dist / maxDist) as Eq. 5.1; False: a constant penalty (the ablation of Section 6.7)."""
    palm_hit_reward: float = 5.0
    """Flat part of the terminal reward of a palm hit (thesis: 1 for any hit; see the module docstring)."""
    hit_forward_bonus: float = 25.0
    """Our addition for the catching pipeline: a palm hit pays palm_hit_reward + hit_forward_bonus * r_forward
    of the hit (r_forward: 1 head-on, 0.18 side-on at 90 degrees, less from behind): 30 head-on, 9.5 side-on.
    Measured (same seed and budget, TRAINING.md): a flat 10 for any hit gives 93.8% hits but 58 degrees off
    head-on on average, and in the whole pipeline 22% of the objects reach the proactive brain from behind the
    palm; 5 + 25 r_forward gives 91.5% hits at 35 degrees, and 1% from behind. 10 r_forward alone (no flat
    part) made dodging pay more than hitting: 37% hits."""
    hit_centre_bonus: float = 0.0
    """Ours (session 6; 0: off): a palm hit pays hit_centre_bonus x max(0, 1 - offset / 8 cm) more, offset the
    object centre's distance from the palm centre in the palm's plane at the hit. The proactive brain is trained
    on throws at the palm centre and holds fewer off it (ProactiveConfig.aim_offset)."""
    hit_slow_bonus: float = 0.0
    """Ours (session 12; 0: off): a palm hit pays hit_slow_bonus x max(0, 1 - v_rel / hit_slow_speed) more, v_rel
    the object's speed relative to the palm at the hit (the palm's velocity over the step). The proactive brains
    hold slow arrivals far better than the pipeline's 4-7 m/s ones (TRAINING.md, "Open problems"): a catcher
    gives with the hand."""
    hit_slow_speed: float = 6.0
    """v_rel [m/s] at and above which hit_slow_bonus pays nothing."""
    hit_fingers_down_bonus: float = 0.0
    """Ours (session 13; 0: off): a palm hit pays hit_fingers_down_bonus x r_forward x clamp((0.3 - fingers_up) /
    0.3, 0, 1) more, fingers_up the world-up component of the fingers' direction at the hit (1: fingertips
    straight up): all of it for level or lowered fingertips met head-on. With the fingertips up gravity pulls a
    caught object over the open heel of the hand: the best palm-up proactive brain holds 69% of the thesis's
    throws with fingers_up below -0.4 and 27% above 0.4, and the pipeline hands it fingers_up 0.45 in the median
    (TRAINING.md). Without the r_forward factor the arm turned the palm away from the object to lower them."""
    hit_aim_bonus: float = 0.0
    """Ours (session 13; 0: off): a palm hit pays hit_aim_bonus x r_forward x max(0, 1 - offset / 5 cm) more,
    offset where the object's straight path relative to the palm crosses the palm's plane, from the palm centre
    (where it will land, not where it is at the hit: hit_centre_bonus; none where the path does not reach the
    plane). A scripted grasp holds 17.6% of head-on arrivals at the palm centre and 5.5% over a 3 cm disc
    (TRAINING.md)."""
    hit_tips_bonus: float = 0.0
    """Ours (session 13; 0: off): a palm hit pays hit_tips_bonus x r_forward x clamp((u + 0.3) / 0.6, 0, 1) more,
    u the share of the object's velocity relative to the palm that runs along the fingers (the wrist frame's +y;
    u > 0 towards the fingertips): all of it for an object sliding towards the fingertips, half head-on or
    sideways, none towards the wrist. A scripted grasp holds none of the arrivals that move towards the wrist, and
    the shipped reactive brain hands over 65-67% of its objects so (TRAINING.md)."""
    handover_model: str = ""
    """Ours (session 22; "": off): a warp_hand.handover_model file, P(held | the state at the hand-over) fitted to
    a bank's recorded hand-overs and their outcomes. The first step that brings the object within
    handover_distance of the palm centre pays handover_model_bonus x P(held) (the "handover" term), so the arm
    learns to make the hand-overs the proactive brain holds."""
    handover_model_bonus: float = 0.0
    handover_model_support: bool = False
    """Ours (session 24): pay P(held) x the model's support weight (warp_hand.handover_model: 1 inside the states
    the model was fitted to, 0 far outside them), so that a pose the bank never saw earns nothing; the model file
    must be of format 2."""
    handover_distance: float = 0.24
    """[m]: where the pipeline's heuristic meta brain starts the proactive brain (the shipped brain's 24 cm)."""
    joint_weights: tuple[float, float, float] = (2.0, 0.7, 0.3)
    palm_half: tuple[float, float, float] = (0.045, 0.05, 0.02)
    """Half extents of the simple hand collider, a plate centred on the palm [m]."""
    max_steps: int = 150
    start_pose_deg: tuple[float, ...] = (20.0, 0.0, -60.0, -90.0, 0.0, 0.0, 0.0)
    """Arm angles at reset (shoulder y, x, z, elbow y, z, wrist x, z): upper arm down, forearm forward."""
    seed: int = 0
    LIMITS: ClassVar[dict[str, Limit]] = {
        "step_hz": Limit(0.0, 1000.0, lo_open=True), "action_deg": POSITIVE, "throw_distance": RANGE,
        "horizontal_speed": POSITIVE, "throw_height": Limit(0.0, ordered=True), "azimuth_deg": Limit(0.0, 180.0),
        "reach": POSITIVE, "min_reach": NON_NEGATIVE, "edge_share": SHARE, "hit_centre_bonus": NON_NEGATIVE,
        "route_max": POSITIVE,
        "hit_slow_bonus": NON_NEGATIVE, "hit_slow_speed": POSITIVE, "hit_fingers_down_bonus": NON_NEGATIVE,
        "hit_aim_bonus": NON_NEGATIVE, "hit_tips_bonus": NON_NEGATIVE, "handover_model_bonus": NON_NEGATIVE,
        "handover_distance": POSITIVE,
        "palm_half": POSITIVE,
        "max_steps": Limit(1.0), "seed": NON_NEGATIVE}
    """Allowed values of the settings a config file may give (warp_hand.envs.settings)."""

    @property
    def max_target_reach(self) -> float:
        """The farthest throw target from the shoulder [m]: targets are drawn from min_reach to 0.9 of the reach."""
        return 0.9 * self.reach


class ReactiveEnv(BatchedVecEnv):
    """num_envs reactive environments; torch tensors on the Warp device (zero-copy with the arm kernel)."""

    def __init__(self, num_envs: int, device: str = "cpu", cfg: ReactiveConfig | None = None):
        self.cfg = cfg if cfg is not None else ReactiveConfig()
        c = self.cfg
        self.arm = ArmSpec.load()
        self.wp_device = wp.get_device(device)
        self.device = wp.device_to_torch(self.wp_device)
        self.num_envs = num_envs
        self.num_actions = 7
        self.max_episode_length = c.max_steps
        self.dt = 1.0 / c.step_hz
        self.fk = ArmFK(self.arm, num_envs, self.wp_device)
        t = lambda x: torch.as_tensor(np.asarray(x), dtype=torch.float32, device=self.device)  # noqa: E731
        self.qmin, self.qmax = t(self.arm.qmin), t(self.arm.qmax)
        self.shoulder, self.head = t(self.arm.shoulder_pos), t(self.arm.head_pos)
        self.g = t([0.0, -9.81, 0.0])
        self.palm_centre = t(PALM_CENTRE)
        self.palm_half = t(c.palm_half)
        table = ObjectTable.load()
        self.obj_radius = t([np.linalg.norm(s.size) if s.name != "capsule" else s.size[0] + s.size[1]
                             for s in table.shapes])  # bounding radius per shape [m]
        n = num_envs
        self.q = torch.zeros(n, 7, device=self.device)
        self._palm_cache = None
        self._q_wp = wp.from_torch(self.q)
        self.obj_pos = torch.zeros(n, 3, device=self.device)
        self.obj_vel = torch.zeros(n, 3, device=self.device)
        self.shape = torch.zeros(n, dtype=torch.long, device=self.device)
        self.target = torch.zeros(n, 3, device=self.device)  # the point in reach each throw passes through
        self.max_dist = torch.ones(n, device=self.device)
        self._steps_t = torch.zeros(n, dtype=torch.long, device=self.device)
        self._handed_over = torch.zeros(n, dtype=torch.bool, device=self.device)
        from warp_hand.handover_model import for_settings

        self.handover_model = for_settings(c.handover_model, c.handover_model_bonus, str(self.device),
                                           c.handover_model_support)
        self.gen = torch.Generator(device=self.device).manual_seed(c.seed)
        self.set_shapes(c.shapes)
        self.obs_dim = self.obs_size()
        self._obs = [torch.zeros(n, self.obs_dim, device=self.device) for _ in range(2)]
        self._reset(torch.ones(n, dtype=torch.bool, device=self.device))
        self._observe()

    @staticmethod
    def obs_size() -> int:
        """Elbow, wrist and palm positions (9), the 7 angles, object and palm positions (6), their distance,
        the object's velocity, the 5-point route (15), its 2 points nearest the object (6), the palm normal."""
        return 9 + 7 + 3 + 3 + 1 + 3 + 3 * ROUTE_POINTS + 6 + 3

    # --- VecEnv contract ---------------------------------------------------------------------
    def set_shapes(self, shapes) -> None:
        shapes = tuple(int(s) for s in shapes)
        if not shapes or any(s not in range(4) for s in shapes):
            raise ValueError(f"shapes must be ids 0..3, not {shapes}")
        self.cfg.shapes = shapes
        self._allowed = torch.tensor(shapes, device=self.device)

    def step(self, actions: torch.Tensor):
        c = self.cfg
        if actions.shape != (self.num_envs, 7):
            raise ValueError(f"actions must have shape ({self.num_envs}, 7), not {tuple(actions.shape)}")
        q_old = self.q.clone()
        palm_old = self._palm()[0].clone()
        dq = actions.clamp(-1.0, 1.0) * math.radians(c.action_deg)
        self.q.copy_(torch.minimum(torch.maximum(self.q + dq, self.qmin), self.qmax))
        moved = (self.q - q_old).abs()
        # the object's flight over one step (exact for constant gravity)
        self.obj_pos += self.obj_vel * self.dt + 0.5 * self.g * self.dt**2
        self.obj_vel += self.g * self.dt
        self._steps_t += 1
        palm, normal = self._palm()
        terms = self._rewards(moved, palm, normal)
        w = c.weights
        hit_value = c.palm_hit_reward + c.hit_forward_bonus * terms[:, 2]
        if c.hit_centre_bonus:
            hit_value = hit_value + c.hit_centre_bonus * (1.0 - self.hit_offset() / 0.08).clamp(min=0.0)
        palm_vel = (palm - palm_old) / self.dt
        v_rel = self.obj_vel - palm_vel
        self.hit_rel_speed = v_rel.norm(dim=1)
        if c.hit_slow_bonus:
            hit_value = hit_value + c.hit_slow_bonus * (1.0 - self.hit_rel_speed / c.hit_slow_speed).clamp(min=0.0)
        if c.hit_fingers_down_bonus:
            level = ((0.3 - self.fingers_up()) / 0.3).clamp(0.0, 1.0)
            hit_value = hit_value + c.hit_fingers_down_bonus * terms[:, 2] * level
        if c.hit_aim_bonus:
            off = path_offset(self._obj_in_palm(), (v_rel[:, None] @ self._wrist_R)[:, 0])
            aim = (1.0 - off / 0.05).clamp(min=0.0).nan_to_num(0.0)
            hit_value = hit_value + c.hit_aim_bonus * terms[:, 2] * aim
        if c.hit_tips_bonus:
            u = (v_rel * self._wrist_R[:, :, 1]).sum(dim=1) / self.hit_rel_speed.clamp(min=1e-9)
            hit_value = hit_value + c.hit_tips_bonus * terms[:, 2] * ((u + 0.3) / 0.6).clamp(0.0, 1.0)
        r_handover = torch.zeros(self.num_envs, device=self.device)
        if self.handover_model is not None:
            rel = self.obj_pos - palm
            new = ~self._handed_over & (rel.norm(dim=1) < c.handover_distance)
            if new.any():
                p = self.handover_model(rel, v_rel, palm_vel, self._wrist_R, self.shape, rows=new)
                r_handover = torch.where(new, p, r_handover)
            self._handed_over |= new
        terms = torch.cat([terms, r_handover[:, None]], dim=1)
        reward = (w[0] * terms[:, 0] + w[1] * terms[:, 1] + w[2] * terms[:, 2] + hit_value * terms[:, 3] + terms[:, 4]
                  + c.handover_model_bonus * r_handover)
        terminated = (terms[:, 3] != 0) | (terms[:, 4] != 0)
        return self._finish_step(reward, terms, TERMS, terminated, {"palm_hit": terms[:, 3] > 0})

    # --- physics and rewards -----------------------------------------------------------------
    def _palm(self):
        """Palm centre and normal (env, 3) of the current arm angles; also sets _wrist_R and _wrist_pos.
        Computed once per change of self.q (torch counts in-place writes in q._version): the timing env asks
        for them several times per tick."""
        if self._palm_cache is not None and self._palm_cache[0] == self.q._version:
            return self._palm_cache[1], self._palm_cache[2]
        pos, rot = self.fk(self._q_wp)
        wpos, wrot = wp.to_torch(pos).clone(), wp.to_torch(rot)
        R = quat_matrix(wrot)
        palm = wpos + (R @ self.palm_centre[:, None])[..., 0]
        self._wrist_R = R
        self._wrist_pos = wpos
        self._palm_cache = (self.q._version, palm, R[:, :, 2])
        return palm, R[:, :, 2]

    def route(self, palm: torch.Tensor):
        """The object's remaining ballistic path within the reach, as ROUTE_POINTS points (env, 5, 3),
        and the palm's distance to the whole remaining path (env,) [m]."""
        ts, path, inside = self._flight()
        dist_route = (path - palm[:, None]).norm(dim=-1).min(dim=1).values
        self._reachable_ahead = inside.any(dim=1)
        # 5 points evenly over the reachable section (the current position where none is reachable)
        idx = torch.arange(len(ts), device=self.device).expand(self.num_envs, -1)
        first = torch.where(inside, idx, len(ts)).min(dim=1).values
        last = torch.where(inside, idx, -1).max(dim=1).values
        none = first > last
        first = torch.where(none, torch.zeros_like(first), first)
        last = torch.where(none, torch.zeros_like(last), last)
        frac = torch.linspace(0.0, 1.0, ROUTE_POINTS, device=self.device)
        pick = (first[:, None] + (last - first)[:, None] * frac).round().long()
        pts = torch.gather(path, 1, pick[..., None].expand(-1, -1, 3))
        return pts, dist_route

    def _rewards(self, moved, palm, normal):
        c = self.cfg
        dist = (self.obj_pos - palm).norm(dim=1)
        js, je, jw = c.joint_weights
        raw = js * moved[:, :3].sum(1) + je * moved[:, 3:5].sum(1) + jw * moved[:, 5:].sum(1)
        r_disp = (1.0 - dist / self.max_dist).clamp(0.0, 1.0) * raw if c.disp_scaled_by_distance else raw
        _, dist_route = self.route(palm)
        e3 = math.exp(3.0) - 1.0
        r_route = torch.where(dist_route < c.route_max, (torch.exp(3.0 * (1.0 - dist_route / c.route_max)) - 1) / e3,
                              torch.zeros_like(dist_route))
        v = self.obj_vel / self.obj_vel.norm(dim=1, keepdim=True).clamp(min=1e-9)
        angle = torch.rad2deg(torch.acos((v * normal).sum(1).clamp(-1.0, 1.0)))
        r_forward = (torch.exp(3.0 * angle / 180.0) - 1.0) / e3
        self.last_angle = angle  # [deg] between the object's velocity and the palm normal (180: head-on)
        r_hit, r_pos = self._terminal(self._reachable_ahead)  # (route() just found it)
        return torch.stack([r_disp, r_route, r_forward, r_hit, r_pos], 1)

    def _terminal(self, reachable_ahead: torch.Tensor):
        """(r_hit, r_pos) of the current state: the palm hit (+1), and -1 for an object out of reach (beyond
        the reach with no reachable point left on its path - a lob rising toward the character moves away
        from the shoulder at first but still comes into reach - or below it) or behind the shoulder.
        reachable_ahead: (env,) whether a point of the remaining path lies within the reach."""
        c = self.cfg
        hit = self._palm_hit()
        rel = self.obj_pos - self.shoulder
        out = ((rel.norm(dim=1) > c.reach) & ~reachable_ahead) | (self.obj_pos[:, 1] < self.shoulder[1] - c.reach)
        behind = rel[:, 2] < -0.05
        r_pos = torch.where(~hit & (out | behind), -1.0, 0.0)
        return hit.float(), r_pos

    def _flight(self):
        """The object's next 2 s of ballistic flight: times (81,), points (env, 81, 3) and whether each lies
        within the reach (env, 81)."""
        ts = torch.linspace(0.0, 2.0, 81, device=self.device)
        path = self.ballistic(ts)
        return ts, path, (path - self.shoulder).norm(dim=-1) <= self.cfg.reach

    def ballistic(self, ts: torch.Tensor) -> torch.Tensor:
        """The object's positions ts (T,) [s] from now on its ballistic flight: (env, T, 3)."""
        return self.obj_pos[:, None] + self.obj_vel[:, None] * ts[:, None] + 0.5 * self.g * ts[:, None] ** 2

    def path_distance(self, palm: torch.Tensor) -> torch.Tensor:
        """The palm centre's distance [m] to the object's next 2 s of ballistic flight (env,), to the segments
        between _flight's points (route()'s distance is to the points themselves, 25 ms apart: up to half a step off,
        6 cm at 5 m/s; the chords are off the parabola by g dt^2 / 8, under 1 mm)."""
        _, path, _ = self._flight()
        near, _ = nearest_on_segments(path, palm)
        return (near - palm[:, None]).norm(dim=-1).min(dim=1).values

    def reachable_ahead(self) -> torch.Tensor:
        """Whether any point of the object's next 2 s of flight lies within the reach (env,), as route() finds."""
        return self._flight()[2].any(dim=1)

    def _obj_in_palm(self) -> torch.Tensor:
        """The object centre in the palm frame (env, 3) [m]: relative to the palm centre, z along the normal."""
        return ((self.obj_pos - self._wrist_pos)[:, None] @ self._wrist_R)[:, 0] - self.palm_centre

    def fingers_up(self) -> torch.Tensor:
        """The world-up component of the fingers' direction (the wrist frame's +y) at the current pose (env,)."""
        self._palm()
        return self._wrist_R[:, 1, 1]

    def hit_offset(self) -> torch.Tensor:
        """The object centre's distance [m] from the palm centre in the palm's plane (env,), at the current pose."""
        return self._obj_in_palm()[:, :2].norm(dim=1)

    def _palm_hit(self) -> torch.Tensor:
        """The object overlaps the palm plate: its distance to the plate is below its bounding radius
        (exact for the sphere; conservative for the other shapes)."""
        local = self._obj_in_palm()
        nearest = torch.maximum(torch.minimum(local, self.palm_half), -self.palm_half)
        return (local - nearest).norm(dim=1) < self.obj_radius[self.shape]

    # --- resets and observations ---------------------------------------------------------------
    def _reset(self, mask: torch.Tensor) -> None:
        c, n = self.cfg, int(mask.sum())
        if n == 0:
            return
        dev, g = self.device, self.gen
        u = lambda *s: torch.rand(*s, generator=g, device=dev)  # noqa: E731
        self.q[mask] = torch.deg2rad(torch.tensor(c.start_pose_deg, device=dev))
        self._steps_t[mask] = 0
        self._handed_over[mask] = False
        self.shape[mask] = self._allowed[(u(n) * len(self._allowed)).long().clamp(max=len(self._allowed) - 1)]
        # a catchable target in reach, not at the character's bottom left (+x is its left); edge_share of them at the
        # workspace's edges (drawn only where it is on, so that the draws at 0 stay those of before)
        target = torch.zeros(n, 3, device=dev)
        todo = torch.ones(n, dtype=torch.bool, device=dev)
        edge = u(n) < c.edge_share if c.edge_share > 0 else None
        # session 53: with edges on, EDGE_DRAWS candidates a target a round and the first that fits taken (one draw a
        # round took 7-31 rounds a reset, each a host sync: the likely cause of the edges arena's half rate on the
        # GPU); off, one, as before
        m = 1 if edge is None else EDGE_DRAWS
        while todo.any():
            k = int(todo.sum())
            d = torch.nn.functional.normalize(torch.randn(k * m, 3, generator=g, device=dev), dim=1)
            d[:, 2] = d[:, 2].abs() + 0.3  # in front
            d = torch.nn.functional.normalize(d, dim=1)
            r = c.min_reach + (c.max_target_reach - c.min_reach) * u(k * m)
            cand = self.shoulder + d * r[:, None]
            bottom_left = (cand[:, 0] > self.head[0]) & (cand[:, 1] < self.shoulder[1])
            ok = ~bottom_left
            if edge is not None:
                ok &= ~edge[todo].repeat_interleave(m) | at_workspace_edge(cand - self.shoulder)
            ok, cand = ok.view(k, m), cand.view(k, m, 3)
            first = ok.int().argmax(dim=1)  # the first candidate that fits (argmax gives the first of equal values)
            fits = ok.any(dim=1)
            idx = todo.nonzero()[:, 0][fits]
            target[idx] = cand[fits, first[fits]]
            todo[idx] = False
        az = (2 * u(n) - 1) * math.radians(c.azimuth_deg)
        dist = c.throw_distance[0] + (c.throw_distance[1] - c.throw_distance[0]) * u(n)
        start = self.head.expand(n, 3).clone()
        start[:, 0] += dist * torch.sin(az)
        start[:, 2] += dist * torch.cos(az)
        start[:, 1] = c.throw_height[0] + (c.throw_height[1] - c.throw_height[0]) * u(n)
        self.set_throws(mask, self.shape[mask], start, target, c.horizontal_speed)

    def set_throws(self, mask: torch.Tensor, shape: torch.Tensor, start: torch.Tensor, target: torch.Tensor,
                   horizontal_speed: float) -> None:
        """Throw shape (k,) from start (k, 3) through target (k, 3) at the given horizontal speed [m/s] in the
        k envs of a boolean mask (a ballistic path; the arm keeps its pose)."""
        flat = target - start
        flat[:, 1] = 0
        t = flat.norm(dim=1).clamp(min=1e-6) / horizontal_speed
        vel = (target - start) / t[:, None] - 0.5 * self.g * t[:, None]
        self.shape[mask] = shape
        self.obj_pos[mask] = start
        self.obj_vel[mask] = vel
        self.target[mask] = target
        palm, _ = self._palm()
        self.max_dist[mask] = (start - palm[mask]).norm(dim=1)

    def _observe(self) -> None:
        palm, normal = self._palm()
        pts, _ = self.route(palm)
        d = (pts - self.obj_pos[:, None]).norm(dim=-1)
        near = d.topk(2, dim=1, largest=False).indices
        nearest = torch.gather(pts, 1, near[..., None].expand(-1, -1, 3))
        elbow = self.shoulder + (self._elbow_offset())
        o = self._obs[self._which]
        parts = [elbow - self.shoulder, self._wrist_pos - self.shoulder, palm - self.shoulder, self.q,
                 self.obj_pos - self.shoulder, palm - self.shoulder, (self.obj_pos - palm).norm(dim=1, keepdim=True),
                 self.obj_vel, (pts - self.shoulder).flatten(1), (nearest - self.shoulder).flatten(1), normal]
        torch.cat(parts, dim=1, out=o)

    def _elbow_offset(self) -> torch.Tensor:
        """Elbow position relative to the shoulder from the three shoulder DOFs."""
        R = torch.eye(3, device=self.device).expand(self.num_envs, 3, 3)
        for k in range(3):
            R = R @ axis_angle_matrix(torch.as_tensor(self.arm.dof_axis[k], dtype=torch.float32, device=self.device),
                                      self.q[:, k])
        return (R @ torch.as_tensor(self.arm.dof_offset[3], dtype=torch.float32, device=self.device)[:, None])[..., 0]


def nearest_on_segments(path: torch.Tensor, point: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
    """The point nearest to `point` (env, 3) on each segment between consecutive points of `path` (env, T, 3):
    (env, T - 1, 3), and how far along its segment it lies (env, T - 1; 0 to 1)."""
    a, ab = path[:, :-1], path[:, 1:] - path[:, :-1]
    t = (((point[:, None] - a) * ab).sum(-1) / (ab * ab).sum(-1).clamp(min=1e-12)).clamp(0.0, 1.0)
    return a + t[..., None] * ab, t


def quat_matrix(q: torch.Tensor) -> torch.Tensor:
    x, y, z, w = q.unbind(-1)
    return torch.stack([
        1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w),
        2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w),
        2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)], -1).reshape(*q.shape[:-1], 3, 3)


def axis_angle_matrix(axis: torch.Tensor, angle: torch.Tensor) -> torch.Tensor:
    """Rotation matrices (n, 3, 3) about a fixed unit axis by angles (n,) (Rodrigues)."""
    K = torch.tensor([[0.0, -axis[2], axis[1]], [axis[2], 0.0, -axis[0]], [-axis[1], axis[0], 0.0]],
                     device=angle.device)
    s, c = torch.sin(angle)[:, None, None], torch.cos(angle)[:, None, None]
    return torch.eye(3, device=angle.device) + s * K + (1 - c) * (K @ K)
