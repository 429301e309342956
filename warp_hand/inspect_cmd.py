"""`warp-hand inspect`: look at the hand, its soft layer and the object in pyvista.

Scenarios: `rest` (the open hand, palm up, points settled under gravity) and `press` (an object
set on the palm and pushed into it with --force newtons plus its weight). --out FILE.png writes the
last frame; FILE.mp4 or FILE.gif records the whole scenario. Without --offscreen a window opens
(needs a display).
"""
from __future__ import annotations

import os
import tempfile
from pathlib import Path

import numpy as np

from .asset_files import HAND_KINDS
from .model import HandBuilder
from .rotations import quat_to_matrix
from .scenarios import PALM_UP_FLAT, press_start, settle_hand
from .sim import HandSim

MOVIE = (".mp4", ".gif")


class InspectError(ValueError):
    pass


def check_args(a) -> None:
    if a.out is not None:
        ext = Path(a.out).suffix.lower()
        if ext not in (".png",) + MOVIE:
            raise InspectError(f"--out must end in .png, .mp4 or .gif, not {a.out!r}")
        parent = Path(a.out).resolve().parent
        if not parent.is_dir() or not os.access(parent, os.W_OK):
            raise InspectError(f"cannot write {a.out!r}: {parent} is not a writable folder")
    if not a.offscreen and not os.environ.get("DISPLAY") and not os.environ.get("WAYLAND_DISPLAY"):
        raise InspectError("no display found: use --offscreen --out FILE.png (or .mp4/.gif)")
    if a.offscreen and a.out is None:
        raise InspectError("--offscreen needs --out FILE.png, .mp4 or .gif")
    if not 0.0 <= a.force <= 50.0:
        raise InspectError(f"--force must be in [0, 50] N, not {a.force}")
    if not 0.0 < a.duration <= 10.0:
        raise InspectError(f"--duration must be in (0, 10] s, not {a.duration}")


def run_inspect(a) -> int:
    import pyvista as pv

    from .viewer import HandScene

    builder = HandBuilder(a.hand)
    model = builder.finalize(1, a.device)
    model.set_object_shapes([builder.objects.by_name(a.shape).id])
    sim = HandSim(model, substeps=10)
    wrist = np.array([0.0, 1.0, 0.0])
    settled = settle_hand(sim, wrist, PALM_UP_FLAT)
    if a.scenario == "press":
        press_start(sim, settled, wrist, PALM_UP_FLAT)
        n = quat_to_matrix(PALM_UP_FLAT)[:, 2]
        sim.control.obj_force.assign((-n * a.force)[None].astype(np.float32))
    p = pv.Plotter(off_screen=a.offscreen, window_size=(1024, 768))
    p.set_background("white")
    scene = HandScene(sim, p, skin=a.skin, points=not a.no_points)
    p.add_text(f"{a.hand} hand, {a.scenario}" + (f", {a.shape} pushed with {a.force:g} N" if a.scenario == "press"
                                                  else ""), font_size=10, color="black")
    palm = wrist + quat_to_matrix(PALM_UP_FLAT) @ np.array([0.0, 0.06, 0.0])
    p.camera.focal_point = palm
    p.camera.position = palm + np.array([0.22, 0.30, 0.26])
    p.camera.up = (0.0, 1.0, 0.0)
    out = Path(a.out) if a.out else None
    movie = out is not None and out.suffix.lower() in MOVIE
    tmp = None
    if out is not None:
        fd, tmp = tempfile.mkstemp(prefix=".inspect-", suffix=out.suffix, dir=out.resolve().parent)
        os.close(fd)
    try:
        steps = int(round(a.duration / (sim.substeps * sim.dt))) if a.scenario == "press" else 0
        every = max(1, int(round(1.0 / (a.fps * sim.substeps * sim.dt))))
        if movie:
            if out.suffix.lower() == ".gif":
                p.open_gif(tmp, fps=a.fps)
            else:
                p.open_movie(tmp, framerate=a.fps)
            p.write_frame()
        for i in range(steps):
            sim.step()
            if movie and i % every == 0:
                scene.update()
                p.write_frame()
        scene.update()
        if out is not None and not movie:
            p.screenshot(tmp)
        elif movie:
            p.write_frame()
        if out is None:
            p.show()
        p.close()
        if tmp is not None:
            mask = os.umask(0)
            os.umask(mask)
            os.chmod(tmp, 0o666 & ~mask)
            os.replace(tmp, out)
            tmp = None
            print(f"wrote {out}")
    finally:
        if tmp is not None and os.path.exists(tmp):
            os.remove(tmp)
    if model.num_points:
        x = sim.state.soft_pos.numpy()[0]
        sim.kinematics(sim.state)
        disp = np.linalg.norm(x - scene.rest_positions(
            sim.derived.body_pos.numpy()[0],
            np.stack([quat_to_matrix(q) for q in sim.derived.body_rot.numpy()[0]])), axis=1)
        print(f"{model.num_points} soft points; largest displacement from rest {disp.max() * 1e3:.2f} mm")
    return 0


def add_parser(sub) -> None:
    i = sub.add_parser("inspect", help="view the hand, soft layer and object in pyvista (PNG, MP4 or GIF)",
                       description=__doc__)
    i.add_argument("--hand", default="soft", choices=HAND_KINDS)
    i.add_argument("--scenario", default="rest", choices=["rest", "press"])
    i.add_argument("--shape", default="cube", choices=["sphere", "cube", "capsule", "prism"],
                   help="the object (press scenario), default cube")
    i.add_argument("--force", type=float, default=1.0, help="push on the object [N], default 1")
    i.add_argument("--duration", type=float, default=1.0, help="simulated seconds of the press, default 1")
    i.add_argument("--fps", type=int, default=30, help="frames per second of a movie, default 30")
    i.add_argument("--skin", action="store_true", help="draw the visual skin over the bones")
    i.add_argument("--no-points", action="store_true", help="hide the point masses (the muscle meshes stay)")
    i.add_argument("--offscreen", action="store_true", help="render without a window (needs --out)")
    i.add_argument("--out", default=None, metavar="FILE", help="write FILE.png (last frame), FILE.mp4 or FILE.gif")
    i.add_argument("--device", default="cpu", help="cpu or cuda, default cpu")
