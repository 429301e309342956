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


def camera_for(frames: dict, env: int, arm: ArmSpec, palm: np.ndarray):
    """(position, focal point, view up): looks at the shoulder, the hand and the last 60 cm of the object's
    approach from the character's front right, above."""
    pts = [arm.shoulder_pos, *frames["wrist_pos"][:, env]]
    obj = frames["obj_pos"][:, env]
    near = np.linalg.norm(obj - palm, axis=1) < 0.6
    pts += list(obj[near]) if near.any() else [obj[-1]]
    pts = np.array(pts)
    lo, hi = pts.min(0), pts.max(0)
    centre = 0.5 * (lo + hi) / 2 + 0.5 * palm  # the hand nearer the middle of the picture
    radius = max(float(np.linalg.norm(hi - lo)) / 2, 0.35)
    direction = np.array([-0.55, 0.35, 1.0])
    direction /= np.linalg.norm(direction)
    return (centre + direction * radius * 2.6).tolist(), centre.tolist(), [0.0, 1.0, 0.0]


def render_catch(path: str, frames: dict, env: int, sim, fps: float, view: str = "skin", title: str = "",
                 progress=None) -> int:
    """Render the recorded env (index into the frames' env axis; the sim's env of the same index) to an MP4
    or GIF (by the path's suffix). Returns the number of frames written."""
    pv = _pv()
    spec = sim.model.spec
    arm = ArmSpec.load()
    p = pv.Plotter(off_screen=True, window_size=(960, 720))
    p.set_background("white")
    scene = HandScene(sim, p, env=env, skin=(view == "skin"), points=False, solid_skin=True)
    arm_actors = ArmActors(p, arm)
    T = len(frames["t"])
    palm = frames["wrist_pos"][-1, env]
    p.camera_position = camera_for(frames, env, arm, palm)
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
