"""Side-by-side videos of two proactive brains catching the same throw (the thesis's Figures 6.7 to 6.13).

Each brain runs in its own one-env ProactiveEnv built with the same settings and seed, so both start from
the same hand pose and the same throw. Frames are sampled from the 1 kHz simulation (a HandSim observer) at
the video's frame rate; the two hands are drawn in two viewports from the same camera.
"""
from __future__ import annotations

import numpy as np

from .rotations import quat_to_matrix


def record_episode(env, policy, fps: float = 50.0) -> dict[str, np.ndarray]:
    """One episode of env 0 of a fresh ProactiveEnv with `policy` (obs -> actions); returns per-frame arrays
    P (T, bones, 3), R (T, bones, 3, 3), soft (T, points, 3) or absent, touch (T, sensors), obj_pos (T, 3),
    obj_rot (T, 4), held (T,) and t (T,)."""
    sim = env.sim
    every = max(1, int(round(1.0 / (fps * sim.dt))))
    frames: dict[str, list] = {k: [] for k in ("P", "R", "soft", "touch", "obj_pos", "obj_rot", "held", "t")}
    count = [0]

    def grab(s) -> None:
        count[0] += 1
        if count[0] % every:
            return
        sim.sense(s)  # bones and touch of this state (the next substep recomputes them from its own state first)
        frames["P"].append(sim.derived.body_pos.numpy()[0].copy())
        frames["R"].append(np.stack([quat_to_matrix(q) for q in sim.derived.body_rot.numpy()[0]]))
        if env.model.num_points:
            frames["soft"].append(s.soft_pos.numpy()[0].astype(np.float64))
        touch = sim.derived.touch.numpy()[0] > 0
        frames["touch"].append(touch)
        frames["obj_pos"].append(s.obj_pos.numpy()[0].copy())
        frames["obj_rot"].append(s.obj_rot.numpy()[0].copy())
        frames["held"].append(bool(sim.derived.touch_count.numpy()[0, :2].sum() > 0))  # an inside sensor
        frames["t"].append(count[0] * sim.dt)

    env.auto_reset = False
    obs = env.reset()["policy"]
    sim.observer = grab
    try:
        for _ in range(env.max_episode_length):
            obs, _, done, _ = env.step(policy(obs))
            obs = obs["policy"]
            if bool(done[0]):
                break
    finally:
        sim.observer = None
    out = {k: np.asarray(v) for k, v in frames.items() if v}
    out["held_at_end"] = np.array(bool(env.last_flags["held_at_end"][0]))
    return out


def render_side_by_side(path: str, envs: tuple, clips: tuple[dict, dict], titles: tuple[str, str],
                        fps: float = 50.0) -> int:
    """Write an MP4 (or GIF by the suffix) with the two recorded clips next to each other; envs are the two
    ProactiveEnvs they came from (for the hand model and the object shape). Returns the frame count."""
    from .viewer import HandScene, _pv

    pv = _pv()
    p = pv.Plotter(off_screen=True, shape=(1, 2), window_size=(1280, 640), border=False)
    scenes, labels = [], []
    for k in range(2):
        p.subplot(0, k)
        p.set_background("white")
        scenes.append(HandScene(envs[k].sim, p, env=0, skin=False, points=False, scalar_bar=k == 1))
        labels.append(p.add_text(" ", position=(10, 590), font_size=10, color="black"))
    # one camera for both: in front of the palm, a little to the side, framing the hand and the object's start
    first = clips[0]
    palm = first["P"][0].mean(0)
    start = first["obj_pos"][0]
    centre = 0.6 * palm + 0.4 * start
    direction = np.array([0.9, 0.5, 1.0]) / np.linalg.norm([0.9, 0.5, 1.0])
    cam = [(centre + direction * 0.45).tolist(), centre.tolist(), [0.0, 1.0, 0.0]]
    for k in range(2):
        p.subplot(0, k)
        p.camera_position = cam
    if str(path).endswith(".gif"):
        p.open_gif(str(path), fps=fps)
    else:
        p.open_movie(str(path), framerate=fps, quality=7)
    T = max(len(c["t"]) for c in clips)
    for f in range(T):
        for k, c in enumerate(clips):
            i = min(f, len(c["t"]) - 1)  # a clip that ended early holds its last frame
            p.subplot(0, k)
            soft = c["soft"][i] if "soft" in c else None
            scenes[k].show(c["P"][i], c["R"][i], soft, c["touch"][i], c["obj_pos"][i], c["obj_rot"][i])
            end = "   held at the end" if c["held_at_end"] and i == len(c["t"]) - 1 else ""
            labels[k].SetInput(f"{titles[k]}\nt = {c['t'][i]:.3f} s   sensors: {int(c['touch'][i].sum())}{end}")
        p.write_frame()
    p.close()
    return T
