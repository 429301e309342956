"""Offscreen pyvista video (MP4 or GIF) of one recorded catch: the arm, the hand (skin or bones; the soft
layer's muscles coloured by displacement), the touch sensors and the object, from a fixed camera that
frames the arm, the hand and the object's final approach."""
from __future__ import annotations

import numpy as np
import trimesh

from .arm import ArmSpec
from .model import host_fk_world
from .rotations import quat_to_matrix
from .viewer import HandScene, _polydata, _pv


def bone_world(spec, q, wrist_pos, wrist_rot):
    """Bone positions (bones, 3) and rotation matrices (bones, 3, 3) in the world for one frame."""
    P, Q = host_fk_world(spec, q, wrist_pos, wrist_rot)
    return P, np.stack([quat_to_matrix(b) for b in Q])


class ArmActors:
    """Upper arm and forearm capsules, a torso box and a head sphere."""

    def __init__(self, plotter, arm: ArmSpec):
        self.arm = arm
        self.local, self.meshes = [], []
        for k, r in ((3, 0.045), (5, 0.035)):  # segment k ends at the joint whose offset is dof_offset[k]
            off = arm.dof_offset[k]
            L = float(np.linalg.norm(off))
            cap = trimesh.creation.capsule(height=L, radius=r, count=[12, 12])
            T = trimesh.geometry.align_vectors([0, 0, 1], off / L)
            T[:3, 3] = off / 2
            cap.apply_transform(T)
            self.local.append(cap.vertices.copy())
            mesh = _polydata(cap.vertices, cap.faces)
            self.meshes.append(mesh)
            plotter.add_mesh(mesh, color="peachpuff", smooth_shading=True)
        pv = _pv()
        s, h = arm.shoulder_pos, arm.head_pos
        torso_c = np.array([h[0], s[1] - 0.25, h[2]])
        plotter.add_mesh(pv.Box(bounds=(torso_c[0] - 0.17, torso_c[0] + 0.17, torso_c[1] - 0.3, torso_c[1] + 0.3,
                                        torso_c[2] - 0.1, torso_c[2] + 0.1)), color="lightsteelblue")
        plotter.add_mesh(pv.Sphere(radius=0.1, center=h), color="lightsteelblue")

    def show(self, arm_q: np.ndarray) -> None:
        P, Q = self.arm.joint_frames(arm_q)
        for mesh, local, j in zip(self.meshes, self.local, (0, 1)):
            mesh.points = P[j] + local @ quat_to_matrix(Q[j]).T


VIEW_ANGLE = 30.0
"""The camera's vertical view angle [deg] (VTK's default, which render_catch keeps)."""
WINDOW = (960, 720)
"""render_catch's picture [px]."""
ASPECT = WINDOW[0] / WINDOW[1]
FIT = {"left": 0.85, "right": 0.68, "bottom": 0.85, "top": 0.72}
"""Where the framed points may lie, as fractions of the half width / half height from the centre of the picture:
the right side keeps clear of the soft layer's colour bar (from 0.88 of the width), the top of the caption."""
DIRECTION = np.array([-0.55, 0.35, 1.0]) / np.linalg.norm([-0.55, 0.35, 1.0])
"""From the camera's focal point towards it: the character's front right (it faces +z, its right is -x), above."""


def framed_points(frames: dict, env: int, arm: ArmSpec, spec, every: int = 4) -> np.ndarray:
    """What a catch's video must show (n, 3): the shoulder and elbow, every bone of the hand and the last 60 cm of
    the object's approach to the palm (where the hand ends the catch), from every few frames and the last."""
    T = len(frames["t"])
    steps = sorted(set(range(0, T, every)) | {T - 1})
    palm = frames["wrist_pos"][-1, env]
    pts = [arm.shoulder_pos[None]]
    for f in steps:
        pts.append(arm.joint_frames(frames["arm_q"][f, env])[0])
        pts.append(bone_world(spec, frames["q"][f, env], frames["wrist_pos"][f, env], frames["wrist_rot"][f, env])[0])
    obj = frames["obj_pos"][:, env]
    near = np.linalg.norm(obj - palm, axis=1) < 0.6
    pts.append(obj[near] if near.any() else obj[-1:])
    return np.concatenate(pts)


def camera_basis(direction: np.ndarray, up=(0.0, 1.0, 0.0)) -> tuple[np.ndarray, np.ndarray]:
    """The picture's right and up axes in the world for a camera looking along -direction."""
    right = np.cross(np.asarray(up, dtype=float), direction)
    right /= np.linalg.norm(right)
    return right, np.cross(direction, right)


def camera_for(frames: dict, env: int, arm: ArmSpec, spec, margin: float = 0.04):
    """(position, focal point, view up): looks from DIRECTION at framed_points, from just far enough that all of
    them, grown by margin [m] (the bones' and the object's thickness), lie inside FIT, and centred in it (the focal
    point moved across the view until the points' extent in the picture sits in the middle of FIT's)."""
    pts = framed_points(frames, env, arm, spec)
    right, up = camera_basis(DIRECTION)
    t = np.tan(np.radians(VIEW_ANGLE) / 2)
    centre = 0.5 * (pts.min(0) + pts.max(0))
    for _ in range(4):
        rel = pts - centre
        x, y, z = rel @ right, rel @ up, rel @ DIRECTION  # z: towards the camera
        # a point at (x, y, z) is inside when |x| + margin <= fit * t * aspect * (distance - z - margin), likewise y
        need = [z + margin + (np.maximum(x, 0) + margin) / (FIT["right"] * t * ASPECT),
                z + margin + (np.maximum(-x, 0) + margin) / (FIT["left"] * t * ASPECT),
                z + margin + (np.maximum(y, 0) + margin) / (FIT["top"] * t),
                z + margin + (np.maximum(-y, 0) + margin) / (FIT["bottom"] * t)]
        distance = max(float(np.max(need)), 0.5)
        px, py = x / ((distance - z) * t * ASPECT), y / ((distance - z) * t)  # where they land, -1 to 1
        dx = 0.5 * (px.min() + px.max()) - 0.5 * (FIT["right"] - FIT["left"])
        dy = 0.5 * (py.min() + py.max()) - 0.5 * (FIT["top"] - FIT["bottom"])
        centre = centre + right * (dx * distance * t * ASPECT) + up * (dy * distance * t)
    return (centre + DIRECTION * distance).tolist(), centre.tolist(), [0.0, 1.0, 0.0]


def render_catch(path: str, frames: dict, env: int, sim, fps: float, view: str = "skin", title: str = "",
                 progress=None) -> int:
    """Render the recorded env (index into the frames' env axis; the sim's env of the same index) to an MP4
    or GIF (by the path's suffix). Returns the number of frames written."""
    pv = _pv()
    spec = sim.model.spec
    arm = ArmSpec.load()
    p = pv.Plotter(off_screen=True, window_size=WINDOW)
    p.set_background("white")
    scene = HandScene(sim, p, env=env, skin=(view == "skin"), points=False, solid_skin=True)
    arm_actors = ArmActors(p, arm)
    T = len(frames["t"])
    p.camera_position = camera_for(frames, env, arm, spec)
    p.camera.view_angle = VIEW_ANGLE
    label = p.add_text(" ", position=(12, 660), font_size=11, color="black")  # pixels: a vtkTextActor
    if str(path).endswith(".gif"):
        p.open_gif(str(path), fps=fps)
    else:
        p.open_movie(str(path), framerate=fps, quality=7)
    for f in range(T):
        P, R = bone_world(spec, frames["q"][f, env], frames["wrist_pos"][f, env], frames["wrist_rot"][f, env])
        soft = frames["soft_pos"][f, env].astype(np.float64) if "soft_pos" in frames else None
        scene.show(P, R, soft, frames["touch"][f, env], frames["obj_pos"][f, env], frames["obj_rot"][f, env])
        arm_actors.show(frames["arm_q"][f, env])
        phase = "proactive" if frames["pro_on"][f, env] else "reactive" if frames["re_on"][f, env] else "waiting"
        label.SetInput(f"{title}\nt = {frames['t'][f]:.3f} s   {phase}   "
                       f"sensors: {int(frames['touch'][f, env].sum())}")
        p.write_frame()
        if progress is not None:
            progress(1)
    p.close()
    return T
