"""The batched hand simulator: state, control and the substep loop.

All arrays are world-major: (num_envs, ...) with units in the field comments. Two HandStates swap
each substep; the substeps of one policy step are captured once as a graph and replayed (a CUDA graph
on a GPU, with no host synchronisation inside; Warp's CPU graph on the CPU, with no Python between the
launches).
"""
from __future__ import annotations

import functools
import os
import time

import numpy as np
import warp as wp

from warp_hand.kernels.contact import bone_object_contact
from warp_hand.kernels.hand_dynamics import hand_dynamics
from warp_hand.kernels.hand_kinematics import hand_kinematics
from warp_hand.kernels.object_body import MAX_WORDS, object_step
from warp_hand.kernels.reset import reset_envs
from warp_hand.kernels.sensors import touch_sensors
from warp_hand.kernels.soft import soft_integrate, soft_predict, soft_reset
from warp_hand.kernels.wrist import process_targets, wrist_command, wrist_step

from .model import HandModel
from .rotations import quat_to_matrix

OBJECT_LANES = 32
"""Lanes of the object solve's block per env on a GPU (WARP_HAND_OBJECT_LANES overrides; BENCHMARKS.md,
session 25)."""


def object_lanes(text: str) -> int:
    """WARP_HAND_OBJECT_LANES's value as a lane count, or a ValueError that names the variable."""
    try:
        n = int(text)
    except ValueError:
        n = 0
    if n < 1 or n > 1024 or n & (n - 1):
        raise ValueError(f"WARP_HAND_OBJECT_LANES must be a power of two from 1 to 1024, not {text!r}")
    return n


class HandState:
    """What changes each substep.

    q, qd: joint angles [rad] and rates [rad/s], (env, links), relative to the wrist.
    wrist_pos [m], wrist_rot (quat xyzw), wrist_vel [m/s], wrist_omega [rad/s], (env,).
    obj_pos [m], obj_rot, obj_vel [m/s] (centre of mass), obj_omega [rad/s], (env,), world frame.
    soft_pos [m], soft_vel [m/s]: the soft layer's point masses, (env, points), world frame.
    """

    def __init__(self, model: HandModel):
        n, nl, d = model.num_envs, model.num_links, model.device
        self.q = wp.zeros((n, nl), dtype=float, device=d)
        self.qd = wp.zeros((n, nl), dtype=float, device=d)
        self.wrist_pos = wp.zeros(n, dtype=wp.vec3, device=d)
        self.wrist_rot = wp.array(np.tile([0, 0, 0, 1.0], (n, 1)).astype(np.float32), dtype=wp.quat, device=d)
        self.wrist_vel = wp.zeros(n, dtype=wp.vec3, device=d)
        self.wrist_omega = wp.zeros(n, dtype=wp.vec3, device=d)
        self.obj_pos = wp.array(np.tile([0, 10.0, 0], (n, 1)).astype(np.float32), dtype=wp.vec3, device=d)
        self.obj_rot = wp.array(np.tile([0, 0, 0, 1.0], (n, 1)).astype(np.float32), dtype=wp.quat, device=d)
        self.obj_vel = wp.zeros(n, dtype=wp.vec3, device=d)
        self.obj_omega = wp.zeros(n, dtype=wp.vec3, device=d)
        self.soft_pos = wp.zeros((n, model.num_points), dtype=wp.vec3, device=d)
        self.soft_vel = wp.zeros((n, model.num_points), dtype=wp.vec3, device=d)

    FIELDS = ("q", "qd", "wrist_pos", "wrist_rot", "wrist_vel", "wrist_omega",
              "obj_pos", "obj_rot", "obj_vel", "obj_omega", "soft_pos", "soft_vel")

    def assign(self, other: HandState) -> None:
        for name in self.FIELDS:
            wp.copy(getattr(self, name), getattr(other, name))


class HandControl:
    """Inputs held over a policy step.

    q_target: PD targets [rad], (env, links); DIP entries are overwritten by 2/3 of PIP.
    wrist_vel_cmd [m/s], wrist_omega_cmd [rad/s], (env,): the kinematic wrist's motion.
    obj_force [N], (env,): an external push on the object's centre of mass (zero unless a scenario presses).
    """

    def __init__(self, model: HandModel):
        n, nl, d = model.num_envs, model.num_links, model.device
        self.q_target = wp.zeros((n, nl), dtype=float, device=d)
        self.wrist_vel_cmd = wp.zeros(n, dtype=wp.vec3, device=d)
        self.wrist_omega_cmd = wp.zeros(n, dtype=wp.vec3, device=d)
        self.obj_force = wp.zeros(n, dtype=wp.vec3, device=d)


class Derived:
    """Quantities computed from the state inside a substep (kinematics, contacts)."""

    def __init__(self, model: HandModel):
        n, nl, nb, d = model.num_envs, model.num_links, model.num_bones, model.device
        self.pd_target = wp.zeros((n, nl), dtype=float, device=d)
        self.link_pos = wp.zeros((n, nl), dtype=wp.vec3, device=d)
        self.link_axis = wp.zeros((n, nl), dtype=wp.vec3, device=d)
        self.link_omega = wp.zeros((n, nl), dtype=wp.vec3, device=d)
        self.body_pos = wp.zeros((n, nb), dtype=wp.vec3, device=d)
        self.body_rot = wp.zeros((n, nb), dtype=wp.quat, device=d)
        self.body_com = wp.zeros((n, nb), dtype=wp.vec3, device=d)
        self.body_vel = wp.zeros((n, nb), dtype=wp.vec3, device=d)
        self.body_omega = wp.zeros((n, nb), dtype=wp.vec3, device=d)
        self.body_inertia = wp.zeros((n, nb), dtype=wp.mat33, device=d)
        self.contact_point = wp.zeros((n, nb), dtype=wp.vec3, device=d)
        self.contact_normal = wp.zeros((n, nb), dtype=wp.vec3, device=d)
        self.contact_pen = wp.zeros((n, nb), dtype=float, device=d)
        self.contact_bone_vel = wp.zeros((n, nb), dtype=wp.vec3, device=d)
        self.contact_force = wp.zeros((n, nb), dtype=wp.vec3, device=d)  # on the object [N]
        npt = model.num_points
        if npt > 32 * MAX_WORDS:
            raise ValueError(f"{npt} soft points: object_step keeps the touching bits of at most {32 * MAX_WORDS}")
        self.soft_vpred = wp.zeros((n, npt), dtype=wp.vec3, device=d)  # velocity without contact [m/s]
        self.soft_normal = wp.zeros((n, npt), dtype=wp.vec3, device=d)
        self.soft_pen = wp.zeros((n, npt), dtype=float, device=d)  # [m]
        self.soft_force = wp.zeros((n, npt), dtype=wp.vec3, device=d)  # on the object [N], where soft_pen > 0
        self.soft_count = wp.zeros(n, dtype=int, device=d)  # points touching the object this substep
        self.soft_bits = wp.zeros((n, (npt + 31) // 32), dtype=wp.uint32, device=d)  # one bit per touching point
        self.touch = wp.zeros((n, model.num_sensors), dtype=float, device=d)  # 1 where a sensor touches the object
        self.touch_count = wp.zeros((n, 3), dtype=int, device=d)  # active inside, thumb-inside, outside sensors
        self.touch_seen = wp.zeros((n, model.num_sensors), dtype=float, device=d)  # 1 where touched since zeroed


def _run_all(commands) -> None:
    for c in commands:
        c()


class HandSim:
    """Steps num_envs hands and objects; ``step()`` runs ``substeps`` substeps of model.params.dt."""

    def __init__(self, model: HandModel, substeps: int = 1, use_graph: bool | None = None):
        if substeps < 1:
            raise ValueError(f"substeps must be at least 1, not {substeps}")
        self.model = model
        self.substeps = substeps
        self.dt = model.params.dt
        self.state = HandState(model)
        self._next = HandState(model)
        self.control = HandControl(model)
        self.derived = Derived(model)
        self.timers: dict[str, float] | None = None
        self.use_graph = True if use_graph is None else use_graph
        """Capture a policy step's launches once as a graph and replay it (wp.capture_launch): a CUDA graph on a
        GPU, on the CPU Warp's own graph (APIC), which replays the launches in C++ with no Python between them
        (BENCHMARKS.md, session 33). False: launch kernel by kernel (on the CPU from recorded commands)."""
        self._graph = None
        self._recording: list | None = None
        self._commands = None  # CPU: the recorded launches of a policy step (see _replay_step)
        self._substep_graphs = None  # CPU with an observer: a graph per substep (see _replay_step)
        self._baked = None  # the settings they were made with (see step)
        self._flat: dict[int, tuple[wp.array, wp.array]] = {}  # id(array): (array, its 1-d view), see flat()
        self.soft_bits_walk = 0 if os.environ.get("WARP_HAND_SOFT_WALK") == "all" else 1
        """1: the object's solve visits only the touching soft points (kernels.soft's bits); 0
        (WARP_HAND_SOFT_WALK=all): it reads every point's depth in an env with any contact, as before 2026-12-15
        (kept to benchmark the two; the trajectories are bitwise equal). The graphs and recorded commands keep
        it, like object_lanes, substeps and dt: step() makes them again when one of these changes."""
        self.object_lanes = object_lanes(os.environ.get("WARP_HAND_OBJECT_LANES", str(OBJECT_LANES)))
        """Threads that share one env's object solve (kernels.object_body): a power of two up to 1024; the CPU
        runs one (unless wp.config.enable_cpu_blocks)."""
        self.observer = None
        """None or a callable(state) run after every substep with the new state, e.g. to sample frames of
        an animation (warp_hand.catching). While it is set, step() does not use the policy step's graph: on CUDA
        it launches kernel by kernel, on the CPU it replays one graph a substep (see _replay_step)."""

    # --- one substep, kernel by kernel --------------------------------------------------------
    def _launch(self, name, kernel, dim, inputs, outputs, block_dim: int | None = None):
        """Launch kernel over dim; with block_dim, one block of that many lanes per element of dim
        (wp.launch_tiled: on the CPU one lane unless wp.config.enable_cpu_blocks)."""
        launch = wp.launch
        if block_dim is not None:
            launch = functools.partial(wp.launch_tiled, block_dim=block_dim)
        if self._recording is not None:  # build a replayable command (see _replay_step)
            cmd = launch(kernel, dim=dim, inputs=inputs, outputs=outputs, device=self.model.device, record_cmd=True)
            self._recording.append(cmd.launch)
            return
        if self.timers is None:
            launch(kernel, dim=dim, inputs=inputs, outputs=outputs, device=self.model.device)
            return
        wp.synchronize_device(self.model.device)  # profiling pass only (warp_hand.kernels.bench)
        t0 = time.perf_counter()
        launch(kernel, dim=dim, inputs=inputs, outputs=outputs, device=self.model.device)
        wp.synchronize_device(self.model.device)
        self.timers[name] = self.timers.get(name, 0.0) + time.perf_counter() - t0

    def kinematics(self, s: HandState) -> None:
        m, d = self.model, self.derived
        self._launch("kinematics", hand_kinematics, (m.num_envs, m.num_chains),
                     inputs=[m.chain_start, m.chain_len, m.chain_root_body, m.link_offset, m.link_rest_rot,
                             m.link_axis, m.link_body, m.body_fixed_pos, m.body_fixed_rot, m.body_com,
                             m.body_inertia, s.q, s.qd, s.wrist_pos, s.wrist_rot, s.wrist_vel, s.wrist_omega],
                     outputs=[d.link_pos, d.link_axis, d.link_omega, d.body_pos, d.body_rot, d.body_com,
                              d.body_vel, d.body_omega, d.body_inertia])

    def _sensors(self, s: HandState) -> None:
        m, d = self.model, self.derived
        self._zero(d.touch_count)
        self._launch("sensors", touch_sensors, (m.num_envs, m.num_sensors),
                     inputs=[m.sensor_bone, m.sensor_pos, m.sensor_group, m.sensors.radius, m.obj_shape, m.obj_size,
                             d.body_pos, d.body_rot, s.obj_pos, s.obj_rot],
                     outputs=[d.touch, d.touch_count, d.touch_seen])

    def sense(self, s: HandState) -> None:
        """Bone kinematics and touch sensors of state s (into self.derived), outside the substep loop."""
        self.kinematics(s)
        self._sensors(s)

    def substep(self, s0: HandState, s1: HandState, pending: bool = False, integrate: bool = True) -> None:
        """One substep from s0 into s1. pending: s0's soft points are not yet integrated; the previous substep
        (from s1, the buffer it started from) is integrated inside soft_predict first. integrate=False leaves
        this substep's soft integration pending (for the next substep or soft_finish)."""
        m, d, c, p, h = self.model, self.derived, self.control, self.model.params, self.dt
        self.kinematics(s0)
        self._launch("contact", bone_object_contact, (m.num_envs, m.num_bones),
                     inputs=[m.body_length, m.body_radius, m.obj_shape, m.obj_size, d.body_pos, d.body_rot,
                             d.body_com, d.body_vel, d.body_omega, s0.obj_pos, s0.obj_rot],
                     outputs=[d.contact_point, d.contact_normal, d.contact_pen, d.contact_bone_vel])
        self._sensors(s0)
        if m.num_points:
            self._zero(d.soft_count)
            self._zero(d.soft_bits)
            f = self.flat
            self._launch("soft_predict", soft_predict, m.num_envs * m.num_points,
                         inputs=[m.num_points, m.num_bones, d.soft_bits.shape[1], m.point_bone0, m.point_bone1,
                                 m.point_weight1, m.point_local0, m.point_local1, p.point_radius, p.point_mass,
                                 p.soft_kp, p.soft_kd, m.gravity, h, m.obj_shape, m.obj_size, f(d.body_pos),
                                 f(d.body_rot), f(d.body_com), f(d.body_vel), f(d.body_omega), f(s0.soft_pos),
                                 f(s0.soft_vel), int(pending), f(s1.soft_pos), s0.obj_pos, s0.obj_rot, f(d.soft_force)],
                         outputs=[f(s0.soft_pos), f(s0.soft_vel), f(d.soft_vpred), f(d.soft_normal),
                                  f(d.soft_pen), d.soft_count, f(d.soft_bits)])
        self.object_solve(s0, s1)
        if m.num_points and integrate:
            self.soft_finish(s0, s1)
        self._launch("dynamics", hand_dynamics, (m.num_envs, m.num_chains),
                     inputs=[m.chain_start, m.chain_len, m.link_body, m.link_kp, m.link_kd, m.link_qmin,
                             m.link_qmax, p.limit_k_per_kp, p.limit_d_per_kd, m.body_mass, m.gravity, m.pd_mode, h,
                             s0.q, s0.qd, s0.wrist_pos, s0.wrist_vel, s0.wrist_omega, d.link_pos, d.link_axis,
                             d.link_omega, d.body_com, d.body_inertia, d.contact_point, d.contact_pen,
                             d.contact_force, d.pd_target, c.wrist_vel_cmd, c.wrist_omega_cmd],
                     outputs=[s1.q, s1.qd])
        self._launch("wrist", wrist_step, m.num_envs,
                     inputs=[h, s0.wrist_pos, s0.wrist_rot, c.wrist_vel_cmd, c.wrist_omega_cmd],
                     outputs=[s1.wrist_pos, s1.wrist_rot, s1.wrist_vel, s1.wrist_omega])

    def object_solve(self, s0: HandState, s1: HandState) -> None:
        """The object's substep from s0 into s1 against this substep's contacts (self.derived), which it
        also gives their forces (kernels.object_body)."""
        m, d, c, p, h = self.model, self.derived, self.control, self.model.params, self.dt
        self._launch("object", object_step, [m.num_envs],
                     inputs=[m.num_bones, m.obj_mass, m.obj_inertia, m.gravity, p.contact_stiffness,
                             p.contact_damping, p.friction, p.tangential_damping, m.num_points, p.soft_m_eff, h,
                             s0.obj_pos, s0.obj_rot, s0.obj_vel, s0.obj_omega, d.contact_point, d.contact_normal,
                             d.contact_pen, d.contact_bone_vel, d.soft_count, d.soft_bits, self.soft_bits_walk,
                             s0.soft_pos, d.soft_normal, d.soft_pen,
                             d.soft_vpred, c.obj_force],
                     outputs=[d.contact_force, d.soft_force, s1.obj_pos, s1.obj_rot, s1.obj_vel, s1.obj_omega],
                     block_dim=self.object_lanes)

    def soft_finish(self, s0: HandState, s1: HandState) -> None:
        """The soft points' integration of the substep that started from s0, into s1."""
        m, d, p = self.model, self.derived, self.model.params
        f = self.flat
        self._launch("soft_integrate", soft_integrate, m.num_envs * m.num_points,
                     inputs=[p.point_mass, p.soft_kp, p.soft_kd, self.dt, f(s0.soft_pos), f(d.soft_vpred),
                             f(d.soft_pen), f(d.soft_force)],
                     outputs=[f(s1.soft_pos), f(s1.soft_vel)])

    def flat(self, a: wp.array) -> wp.array:
        """A 1-d view of the per-env array a ((env, i) at env * a.shape[1] + i), made once and kept: the soft
        kernels index flat views (kernels.soft.soft_predict says why). The view shares a's memory."""
        hit = self._flat.get(id(a))
        if hit is None:
            hit = self._flat[id(a)] = (a, a.flatten())  # a kept alive with its view, so that its id stays its own
        return hit[1]

    def _zero(self, a: wp.array) -> None:
        if self._recording is not None:
            self._recording.append(a.zero_)
        else:
            a.zero_()

    def _record(self, fn, *args) -> list:
        self._recording = []
        try:
            fn(*args)
            return self._recording
        finally:
            self._recording = None

    def _replay_step(self) -> None:
        """The CPU path substep by substep (an observer needs every substep; use_graph=False): each group of
        launches - the targets, one substep, the last soft integration - captured once as its own CPU graph
        (use_graph) or recorded as commands with their arguments packed (warp's record_cmd), and replayed. The
        arrays never change, so both stay valid; substeps alternate between two parities, each kept with and
        without the soft integration folded in (an observer needs every substep whole)."""
        if self.use_graph:
            if self._substep_graphs is None:
                wp.force_load(device=self.model.device)
                self._substep_graphs = self._groups(self._capture)
            rec, run = self._substep_graphs, wp.capture_launch
        else:
            if self._commands is None:
                self._commands = self._groups(self._record)
            rec, run = self._commands, _run_all
        self._policy_step(lambda: run(rec["targets"]),
                          lambda k, s0, s1, pending, integrate: run(rec[pending, integrate, k % 2]),
                          lambda s_in, s_out: run(rec["finish", 0 if s_out is self.state else 1]))

    def _groups(self, grab) -> dict:
        """_replay_step's groups of launches, each grabbed by grab(fn, *args) (_capture or _record)."""
        soft = self.model.num_points > 0
        a, b = self.state, self._next
        rec = {"targets": grab(self._targets)}
        for pending, integrate in {(False, True), (False, not soft), (soft, not soft)}:
            rec[pending, integrate, 0] = grab(self.substep, a, b, pending, integrate)
            rec[pending, integrate, 1] = grab(self.substep, b, a, pending, integrate)
        if soft:
            rec["finish", 0] = grab(self.soft_finish, b, a)
            rec["finish", 1] = grab(self.soft_finish, a, b)
        return rec

    def _capture(self, fn, *args):
        """fn(*args)'s launches as a graph (CUDA, or Warp's CPU graph), not run; the modules loaded beforehand."""
        with wp.ScopedCapture(device=self.model.device) as cap:
            fn(*args)
        return cap.graph

    def _targets(self) -> None:
        m = self.model
        self._launch("targets", process_targets, (m.num_envs, m.num_links),
                     inputs=[m.link_coupled_to, m.link_coupling_ratio, m.link_qmin, m.link_qmax,
                             self.control.q_target],
                     outputs=[self.derived.pd_target])

    def _policy_step(self, targets=None, substep=None, finish=None) -> None:
        """Targets, then the substeps (alternating between the two state buffers), by direct launches or,
        from _replay_step, by recorded ones. With a soft layer and no observer each substep's point integration
        is folded into the next substep's soft_predict, and the last one runs at the end."""
        (targets or self._targets)()
        substep = substep or (lambda k, a, b, pending, integrate: self.substep(a, b, pending, integrate))
        finish = finish or self.soft_finish
        fold = self.model.num_points > 0 and self.observer is None
        s0, s1 = self.state, self._next
        for k in range(self.substeps):
            substep(k, s0, s1, fold and k > 0, not fold)
            s0, s1 = s1, s0
            if self.observer is not None:
                self.observer(s0)
        if fold:  # the last substep's points, from its start (now s1) into s0
            finish(s1, s0)
        if s0 is not self.state:
            self.state.assign(s0)

    def step(self) -> None:
        """Advance every env by substeps * dt seconds."""
        baked = (self.substeps, self.dt, self.soft_bits_walk, self.object_lanes)
        if baked != self._baked:  # settings the graphs and recorded commands keep: made again when they change
            self._graph = self._commands = self._substep_graphs = None
            self._baked = baked
        if not self.use_graph or self.observer is not None:
            if self.timers is None and not self.model.device.is_cuda:
                self._replay_step()
            else:
                self._policy_step()
            return
        if self._graph is None:
            wp.force_load(device=self.model.device)
            self._graph = self._capture(self._policy_step)
        wp.capture_launch(self._graph)

    # --- control and reset ---------------------------------------------------------------------
    def set_wrist_target(self, pos: wp.array, rot: wp.array, duration: float | None = None) -> None:
        """Command the wrist to reach pose (pos (env,) vec3 [m], rot (env,) quat) after `duration` s
        (default: one policy step)."""
        duration = duration if duration is not None else self.substeps * self.dt
        self._launch("wrist_cmd", wrist_command, self.model.num_envs,
                     inputs=[duration, self.state.wrist_pos, self.state.wrist_rot, pos, rot],
                     outputs=[self.control.wrist_vel_cmd, self.control.wrist_omega_cmd])

    def reset(self, mask: wp.array, q: wp.array, wrist_pos: wp.array, wrist_rot: wp.array, obj_pos: wp.array,
              obj_rot: wp.array, obj_vel: wp.array, obj_omega: wp.array) -> None:
        """Reset the envs whose mask (env,) int is nonzero: joints at rest at q (env, links) with zero rates,
        targets = q, the wrist still at the given pose, the object at the given pose and velocity, the sensors'
        latch (derived.touch_seen) cleared. Other envs are untouched."""
        s, c, m = self.state, self.control, self.model
        self._launch("reset", reset_envs, (m.num_envs, m.num_links),
                     inputs=[mask, q, wrist_pos, wrist_rot, obj_pos, obj_rot, obj_vel, obj_omega],
                     outputs=[s.q, s.qd, c.q_target, s.wrist_pos, s.wrist_rot, s.wrist_vel, s.wrist_omega,
                              c.wrist_vel_cmd, c.wrist_omega_cmd, s.obj_pos, s.obj_rot, s.obj_vel, s.obj_omega,
                              self.derived.touch_seen])
        if m.num_points:  # the points start at rest on the reset bones
            self.kinematics(s)
            d, f = self.derived, self.flat
            self._launch("soft_reset", soft_reset, m.num_envs * m.num_points,
                         inputs=[m.num_points, m.num_bones, mask, m.point_bone0, m.point_bone1, m.point_weight1,
                                 m.point_local0, m.point_local1, f(d.body_pos), f(d.body_rot)],
                         outputs=[f(s.soft_pos), f(s.soft_vel)])

    # --- host-side diagnostics (not for the hot path) --------------------------------------------
    def rest_positions(self, kinematics: bool = True) -> np.ndarray:
        """(env, point, 3) rest positions [m] the soft points are pulled toward: skinned on the bones of the
        current state (soft_reset's skinning into scratch arrays; soft_predict skins them anew every substep
        and keeps none). kinematics=False: the bones of self.derived as they stand."""
        m, d = self.model, self.derived
        if kinematics:
            self.kinematics(self.state)
        rest, scratch = wp.empty_like(self.state.soft_pos), wp.empty_like(self.state.soft_vel)
        wp.launch(soft_reset, dim=m.num_envs * m.num_points,
                  inputs=[m.num_points, m.num_bones, wp.ones(m.num_envs, dtype=int, device=m.device),
                          m.point_bone0, m.point_bone1, m.point_weight1, m.point_local0, m.point_local1,
                          self.flat(d.body_pos), self.flat(d.body_rot)],
                  outputs=[rest.flatten(), scratch.flatten()], device=m.device)
        return rest.numpy()

    def energy(self) -> np.ndarray:
        """Kinetic + gravitational potential energy [J] of the moving bones and the object, (env,)."""
        self.kinematics(self.state)
        m, d, s = self.model, self.derived, self.state
        g = np.array(m.params.gravity)
        dyn = m.spec.body_link >= 0
        mass = m.spec.body_mass[dyn]
        v = d.body_vel.numpy()[:, dyn]
        w = d.body_omega.numpy()[:, dyn]
        inertia = d.body_inertia.numpy()[:, dyn]
        com = d.body_com.numpy()[:, dyn]
        e_hand = (0.5 * mass * (v**2).sum(-1) + 0.5 * np.einsum("ebi,ebij,ebj->eb", w, inertia, w)
                  - mass * (com @ g)).sum(-1)
        om = m.obj_mass.numpy()
        ov, ow, op = s.obj_vel.numpy(), s.obj_omega.numpy(), s.obj_pos.numpy()
        rot = s.obj_rot.numpy()
        e_obj = 0.5 * om * (ov**2).sum(-1) - om * (op @ g)
        for i in range(m.num_envs):
            R = quat_to_matrix(rot[i])
            I_w = R @ np.diag(m.obj_inertia.numpy()[i]) @ R.T
            e_obj[i] += 0.5 * ow[i] @ I_w @ ow[i]
        if m.num_points:
            pm = m.params.point_mass
            x, v = s.soft_pos.numpy(), s.soft_vel.numpy()
            e_hand += (0.5 * pm * (v**2).sum(-1) - pm * (x @ g)).sum(-1)
            e_hand += 0.5 * m.params.soft_kp * ((x - self.rest_positions(kinematics=False)) ** 2).sum(-1).sum(-1)
        return e_hand + e_obj
