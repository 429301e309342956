"""The real-time motion generator of thesis Fig. 5.1: the meta (timing) brain starts the reactive (arm)
brain and then the proactive (finger) brain on thrown objects, in the timing environment's batched
pipeline, and this module samples what happens into animation frames.

Frames are sampled from the 1 kHz simulation at the nearest millisecond to each frame time (1/fps
apart). The arm is kinematic and moves once per 17 ms tick; its angles are interpolated linearly over
the tick, as the wrist follows it in the simulation.

run_tries (`warp-hand catch --tries K`) plays each throw K times side by side, the brains themselves and K - 1
variants with constant offsets on their actions, and keeps the first that holds.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np
import torch

from .envs.settings import check_settings
from .envs.timing import TimingConfig, TimingEnv
from .evaluation import SHAPES, arm_jitter


@dataclass
class Throw:
    shape: int
    start: np.ndarray  # (3,) [m], world
    target: np.ndarray  # (3,) a point in the arm's reach the ballistic path passes through
    speed: float  # horizontal speed [m/s]

    def describe(self) -> dict:
        return {"shape": SHAPES[self.shape], "start_m": [round(float(x), 4) for x in self.start],
                "target_m": [round(float(x), 4) for x in self.target], "horizontal_speed_m_s": self.speed}


META_SETTINGS = ("proactive_start", "start_range", "start_window")
"""The timing environment's settings that say what a meta brain's actions mean."""


def catching_config(meta=None, **given) -> TimingConfig:
    """The timing environment as a catch runs it: a start outside the 16-24 cm window does not end the throw,
    and only the terms that end an episode are computed (TimingConfig's protime_ends_episode, rewards). A
    trained meta brain brings the settings its actions were trained under (its env_overrides, see
    train.policy_file.load_policy), e.g. proactive_start "distance"."""
    trained = getattr(meta, "env_overrides", None) or {}
    own = check_settings(TimingConfig, {k: v for k, v in trained.items() if k in META_SETTINGS})
    return TimingConfig(**{"protime_ends_episode": False, "rewards": False, **own, **given})


class ThrowError(ValueError):
    pass


def make_throws(n: int, seed: int, shape: str | None = None, start=None, speed: float = 2.0) -> list[Throw]:
    """n throws like the reactive learner's (2-3 m from the head, catchable targets), seeded; shape, start
    and speed override the drawn ones. Raises ThrowError for a throw that cannot reach the hand."""
    from .envs.reactive import ReactiveConfig, ReactiveEnv

    if shape is not None and shape not in SHAPES:
        raise ThrowError(f"unknown shape {shape!r}; choose one of {', '.join(SHAPES)}")
    if not (0.3 <= speed <= 10.0):
        raise ThrowError(f"--speed {speed} m/s: the horizontal speed must be within 0.3 to 10 m/s")
    draw = ReactiveEnv(n, "cpu", ReactiveConfig(seed=seed, shapes=(SHAPES.index(shape),) if shape else (0, 1, 2, 3)))
    starts = draw.obj_pos.numpy().copy()
    if start is not None:
        start = np.asarray(start, dtype=float)
        rel = start - draw.head.numpy()
        flat = math.hypot(rel[0], rel[2])
        if rel[2] < 0.3 or not (0.5 <= flat <= 10.0) or not (0.0 <= start[1] <= 4.0):
            raise ThrowError(f"--throw-from {start.tolist()}: a throw must start in front of the character "
                             f"(z > {draw.head.numpy()[2] + 0.3:.2f}), 0.5 to 10 m from the head horizontally and "
                             f"0 to 4 m above the floor")
        starts[:] = start
    shapes = draw.shape.numpy()
    return [Throw(int(shapes[i]), starts[i], draw.target.numpy()[i].copy(), float(speed)) for i in range(n)]


def host_reader(a):
    """A function that gives warp array a's contents on the host: on the CPU one view, made once, that shares a's
    memory (a numpy() call costs about 10 µs, and the recorder reads three arrays every substep); elsewhere a
    copy each call."""
    if a.device.is_cpu:
        view = a.numpy()
        return lambda: view
    return a.numpy


class Recorder:
    """Samples frames of the first `record` envs of a TimingEnv while it steps (a HandSim observer)."""

    def __init__(self, env: TimingEnv, record: int, fps: float):
        self.env, self.record, self.fps = env, record, fps
        d = env.sim.derived
        self._pen, self._soft_count, self._touch_count = (host_reader(a) for a in (d.contact_pen, d.soft_count,
                                                                                   d.touch_count))
        self.ms = 0  # simulated time [ms] of the state last seen
        self.next_frame = 0
        self.frames: dict[str, list] = {k: [] for k in ("t", "q", "wrist_pos", "wrist_rot", "arm_q", "obj_pos",
                                                        "obj_rot", "touch", "soft_pos", "re_on", "pro_on")}
        self.first_contact_ms = np.full(env.num_envs, -1)
        self.contact_ms = np.zeros(env.num_envs, dtype=int)  # ms with an inside sensor active
        self._arm_from = self._arm_to = env.reactive_env.q.cpu().numpy().copy()
        self.active = np.ones(env.num_envs, dtype=bool)  # envs whose episode has not ended
        self._tick_sub = 0

    def begin_tick(self, arm_before: np.ndarray) -> None:
        self._arm_from = arm_before
        self._arm_to = self.env.reactive_env.q.cpu().numpy().copy()
        self._tick_sub = 0

    def frame_due(self) -> bool:
        return self.ms == round(self.next_frame * 1000.0 / self.fps)

    def __call__(self, state) -> None:  # after each substep
        self.ms += 1
        self._tick_sub += 1
        touching = (self._pen() > 0).any(axis=1) | (self._soft_count() > 0)
        new = touching & (self.first_contact_ms < 0) & self.active
        self.first_contact_ms[new] = self.ms
        self.contact_ms += (self._touch_count()[:, :2].sum(1) > 0) & self.active
        if self.frame_due():
            self.sample(state)

    def sample(self, state) -> None:
        r, env = self.record, self.env
        f = self.frames
        frac = min(self._tick_sub / env.cfg.substeps_per_tick, 1.0)
        f["t"].append(self.ms / 1000.0)
        f["q"].append(state.q.numpy()[:r].copy())
        f["wrist_pos"].append(state.wrist_pos.numpy()[:r].copy())
        f["wrist_rot"].append(state.wrist_rot.numpy()[:r].copy())
        f["arm_q"].append(((1 - frac) * self._arm_from + frac * self._arm_to)[:r])
        f["obj_pos"].append(state.obj_pos.numpy()[:r].copy())
        f["obj_rot"].append(state.obj_rot.numpy()[:r].copy())
        f["touch"].append(env.sim.derived.touch.numpy()[:r] > 0)
        if env.model.num_points:
            f["soft_pos"].append(state.soft_pos.numpy()[:r].copy())
        f["re_on"].append(env.re_on.cpu().numpy()[:r].copy())
        f["pro_on"].append(env.pro_on.cpu().numpy()[:r].copy())
        self.next_frame += 1

    def arrays(self) -> dict[str, np.ndarray]:
        """Frames as arrays (frame, env, ...) (t: (frame,))."""
        return {k: np.asarray(v) for k, v in self.frames.items() if len(v)}


def run_catches(throws: list[Throw], reactive, proactive, meta, hand: str = "soft", device: str = "cpu",
                record: int = 1, fps: float = 60.0, max_s: float = 3.0, seed: int = 0, progress=None,
                aim_gain: float = 0.0, aim_deadband: float = 0.0) -> dict:
    """Run the pipeline on the throws as parallel envs; returns per-env results and the frames of the first
    `record` envs. An env's episode ends as the timing environment ends it (caught = an inside sensor
    touches the object when the proactive phase ends); frames go on until every env has ended. aim_gain,
    aim_deadband: TimingConfig's, the scripted aim correction on top of the reactive brain (gain 0: the brains
    alone)."""
    n = len(throws)
    env = TimingEnv(n, reactive, proactive, device, catching_config(meta, hand=hand, seed=seed, max_s=max_s,
                                                                     aim_gain=aim_gain, aim_deadband=aim_deadband))
    env.auto_reset = False
    t = lambda x, dt=torch.float32: torch.as_tensor(np.asarray(x), dtype=dt)  # noqa: E731
    env.set_throws(t([th.shape for th in throws], torch.long), t([th.start for th in throws]),
                   t([th.target for th in throws]), throws[0].speed)
    vel0 = env.reactive_env.obj_vel.cpu().numpy().copy()
    rec = Recorder(env, min(record, n), fps)
    env.sim.observer = rec
    rec.sample(env.sim.state)  # frame 0 at t = 0
    ended = np.zeros(n, dtype=bool)
    caught = np.zeros(n, dtype=bool)
    end_ms = np.full(n, -1)
    re_start, pro_start = np.full(n, -1), np.full(n, -1)
    obs = env.get_observations()["policy"]
    arm_q = [env.reactive_env.q.cpu().numpy().copy()]  # per tick, NaN once an env's episode has ended
    wall0, ms0 = time.perf_counter(), 0
    for tick in range(env.max_episode_length):
        if tick == 1:  # the real-time factor leaves out the first tick (capturing the CPU graphs, the
            wall0, ms0 = time.perf_counter(), rec.ms  # policies' first TorchScript calls): a one-off cost
        with torch.no_grad():
            actions = meta(obs)
        rec.begin_tick(env.reactive_env.q.cpu().numpy().copy())
        was_re, was_pro = env.re_on.cpu().numpy().copy(), env.pro_on.cpu().numpy().copy()
        obs_td, _, done, _ = env.step(actions)
        obs = obs_td["policy"]
        re_on, pro_on = env.re_on.cpu().numpy(), env.pro_on.cpu().numpy()
        re_start[(re_on & ~was_re) & (re_start < 0)] = rec.ms
        pro_start[(pro_on & ~was_pro) & (pro_start < 0)] = rec.ms
        arm_q.append(np.where(ended[:, None], np.nan, env.reactive_env.q.cpu().numpy()))
        d = done.cpu().numpy() & ~ended
        caught[d] = env.last_flags["held_at_end"].cpu().numpy()[d]
        end_ms[d] = rec.ms
        ended |= d
        rec.active = ~ended
        if progress is not None:
            progress(rec.ms / 1000.0)
        if ended.all():
            break
    wall = time.perf_counter() - wall0
    env.sim.observer = None
    end_ms[~ended] = rec.ms
    jitter = arm_jitter(np.array(arm_q), env.tick)
    results = []
    for i, th in enumerate(throws):
        results.append({
            **th.describe(), "start_velocity_m_s": [round(float(x), 4) for x in vel0[i]],
            "caught": bool(caught[i]), "episode_end_s": float(end_ms[i]) / 1000.0, "ended": bool(ended[i]),
            "reactive_start_s": _seconds(re_start[i]), "proactive_start_s": _seconds(pro_start[i]),
            "first_contact_s": _seconds(rec.first_contact_ms[i]), "held_s": float(rec.contact_ms[i]) / 1000.0,
            "arm_jitter_per_s": float(jitter[i])})
    return {"results": results, "frames": rec.arrays(), "sim_s": rec.ms / 1000.0, "wall_s": wall,
            "real_time_factor": (rec.ms - ms0) / 1000.0 / max(wall, 1e-9), "env": env}


def _seconds(ms) -> float | None:
    return float(ms) / 1000.0 if ms >= 0 else None


def offset_tries(policy, tries: int, std: float, seed: int):
    """policy with a constant offset added to its actions in every env but the first of each throw's `tries` (env e
    is try e % tries of throw e // tries: try 0 plays the brain itself): one offset per env, drawn from N(0, std)
    on the CPU (a generator seeded with seed) at the first call and held for the whole throw, so the motion stays
    as smooth as the brain's. Its attributes (env_overrides) are kept."""
    gen = torch.Generator().manual_seed(seed)
    offsets = {}  # per batch size (the timing environment also calls a brain on a batch of two to check it)

    def act(obs: torch.Tensor) -> torch.Tensor:
        a = policy(obs)
        if a.shape[0] not in offsets:
            o = std * torch.randn(a.shape, generator=gen)
            o[::tries] = 0.0
            offsets[a.shape[0]] = o.to(a.device)
        return a + offsets[a.shape[0]]

    act.__dict__.update(getattr(policy, "__dict__", {}))
    return act


def run_tries(throws: list[Throw], reactive, proactive, meta, tries: int, std: tuple[float, float],
              record: int = 1, seed: int = 0, **kw) -> dict:
    """Each throw played `tries` times side by side (run_catches' envs throw-major): the first try by the brains
    themselves, the others with constant offsets on the reactive and proactive actions of std[0] and std[1]
    (offset_tries; the meta brain as it is). Returns run_catches' dict with, for each throw, the row and the frames
    of its first try that held (try 0 where none held), "try" (which) and "tries_held" (how many held) added to
    the row; the frames of the first `record` throws. This searches the brains' motion in the simulator, as an
    animator would retake a shot: a throw caught on a later try is not the brains' own catch."""
    if tries < 1:
        raise ValueError(f"tries must be at least 1, not {tries}")
    played = [th for th in throws for _ in range(tries)]
    re, pro = (offset_tries(p, tries, sd, seed + k) for k, (p, sd) in enumerate(zip((reactive, proactive), std)))
    run = run_catches(played, re, pro, meta, record=min(record, len(throws)) * tries, seed=seed, **kw)
    caught = np.array([r["caught"] for r in run["results"]]).reshape(len(throws), tries)
    pick = caught.argmax(1)  # each throw's first try that held (0 where none did)
    chosen = np.arange(len(throws)) * tries + pick
    results = [{**run["results"][e], "try": int(pick[i]), "tries_held": int(caught[i].sum())}
               for i, e in enumerate(chosen)]
    rec = run["frames"]["q"].shape[1] // tries  # throws recorded
    frames = {k: (v if k == "t" else v[:, chosen[:rec]]) for k, v in run["frames"].items()}
    return {**run, "results": results, "frames": frames}
