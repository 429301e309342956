"""pyvista views of the simulation: bones, muscle meshes and point masses coloured by their
displacement from rest [mm], the visual skin, and the object. Used by `warp-hand inspect`."""
from __future__ import annotations

import numpy as np
import trimesh

from .asset_files import asset_path
from .rotations import quat_to_matrix
from .sim import HandSim


def _pv():
    import os

    if not os.environ.get("DISPLAY"):  # headless: go straight to EGL (VTK would try X first and warn)
        os.environ.setdefault("VTK_DEFAULT_OPENGL_WINDOW", "vtkEGLRenderWindow")
    try:
        import pyvista as pv
    except ImportError as exc:  # the viz extra
        raise SystemExit("warp-hand: pyvista is not installed; install the viz extra: pip install -e '.[viz]'") from exc
    return pv


def _polydata(vertices: np.ndarray, faces: np.ndarray):
    pv = _pv()
    cells = np.hstack([np.full((len(faces), 1), 3), faces]).astype(np.int64).ravel()
    return pv.PolyData(np.asarray(vertices, dtype=np.float64), cells)


def object_mesh(shape) -> trimesh.Trimesh:
    if shape.name == "sphere":
        return trimesh.creation.icosphere(subdivisions=3, radius=shape.size[0])
    if shape.name == "capsule":
        m = trimesh.creation.capsule(height=2 * shape.size[1], radius=shape.size[0], count=[24, 24])
        m.vertices = m.vertices[:, [0, 2, 1]] * [1, 1, -1]  # its axis along y
        return m
    return trimesh.creation.box(extents=2 * shape.size)


class HandScene:
    """One env of a HandSim in a pyvista Plotter; call update() after stepping."""

    def __init__(self, sim: HandSim, plotter, env: int = 0, skin: bool = False, points: bool = True,
                 solid_skin: bool = False, scalar_bar: bool = True):
        """solid_skin: an opaque skin and no bones (videos: transparency is slow to render offscreen);
        scalar_bar: the soft points' displacement colour bar."""
        self.sim, self.p, self.env = sim, plotter, env
        m = sim.model
        self.bone_local = []
        self.bone_meshes = []
        for b in range(m.num_bones):
            L, r = m.spec.body_length[b], m.spec.body_radius[b]
            cap = trimesh.creation.capsule(height=L, radius=r, count=[10, 10])
            local = cap.vertices[:, [0, 2, 1]] * [1, 1, -1] + [0.0, L / 2.0, 0.0]
            self.bone_local.append(local)
            mesh = _polydata(local, cap.faces)
            self.bone_meshes.append(mesh)
            if not (skin and solid_skin):
                plotter.add_mesh(mesh, color="ivory", opacity=0.35 if skin or sim.model.num_points else 1.0,
                                 smooth_shading=True)
        self.skin = None
        if skin:
            d = np.load(asset_path("skin.npz"))
            self.skin = {k: d[k] for k in ("rest", "faces", "bones", "weights")}
            self._skin_local = self._bind(self.skin["rest"], self.skin["bones"])
            self.skin_mesh = _polydata(self.skin["rest"], self.skin["faces"])
            plotter.add_mesh(self.skin_mesh, color="peachpuff", opacity=1.0 if solid_skin else 0.5, smooth_shading=True)
        self.soft = m.soft
        if self.soft is not None:
            self.muscle = _polydata(self.soft.rest, self.soft.faces)
            self.muscle["displacement [mm]"] = np.zeros(self.soft.num_points)
            plotter.add_mesh(self.muscle, scalars="displacement [mm]", cmap="plasma", clim=[0.0, 2.0],
                             smooth_shading=True, show_scalar_bar=scalar_bar,
                             scalar_bar_args={"title": "soft point displacement [mm]", "vertical": True,
                                              "position_x": 0.88, "position_y": 0.2, "height": 0.6})
            self.cloud = None
            if points:
                self.cloud = _pv().PolyData(np.asarray(self.soft.rest, dtype=np.float64))
                self.cloud["displacement [mm]"] = np.zeros(self.soft.num_points)
                plotter.add_mesh(self.cloud, scalars="displacement [mm]", cmap="plasma", clim=[0.0, 2.0],
                                 point_size=4, render_points_as_spheres=True, show_scalar_bar=False)
        # touch sensors: green inside, red outside of the thumb; drawn solid when touching
        self.sensor_cloud = None
        shape = m.objects.shapes[int(m.obj_shape.numpy()[env])]
        om = object_mesh(shape)
        self.obj_local = om.vertices.copy()
        self.obj_mesh = _polydata(om.vertices, om.faces)
        plotter.add_mesh(self.obj_mesh, color="tomato", opacity=1.0 if solid_skin else 0.45, smooth_shading=True)
        self.update()

    def _bind(self, rest, bones):
        from .model import host_fk

        pos, rot = host_fk(self.sim.model.spec)
        R = np.stack([quat_to_matrix(r) for r in rot])
        return np.einsum("pkji,pkj->pki", R[bones], rest[:, None, :] - pos[bones])

    def update(self) -> None:
        """Show the sim's current state of this env."""
        sim, e = self.sim, self.env
        sim.kinematics(sim.state)
        P = sim.derived.body_pos.numpy()[e]
        R = np.stack([quat_to_matrix(q) for q in sim.derived.body_rot.numpy()[e]])
        soft = sim.state.soft_pos.numpy()[e].astype(np.float64) if self.soft is not None else None
        self.show(P, R, soft, sim.derived.touch.numpy()[e] > 0, sim.state.obj_pos.numpy()[e],
                  sim.state.obj_rot.numpy()[e])

    def show(self, P, R, soft, touch, obj_pos, obj_rot) -> None:
        """Show bones at world positions P (bones, 3) and rotation matrices R (bones, 3, 3), soft point
        positions (points, 3) or None, sensor touches (sensors,) bool and the object's pose."""
        for b, mesh in enumerate(self.bone_meshes):
            mesh.points = P[b] + self.bone_local[b] @ R[b].T
        if self.skin is not None:
            bones, w = self.skin["bones"], self.skin["weights"]
            x = sum(w[:, j, None] * (P[bones[:, j]] + np.einsum("pij,pj->pi", R[bones[:, j]], self._skin_local[:, j]))
                    for j in range(2))
            self.skin_mesh.points = x
        if self.soft is not None and soft is not None:
            rest = self.rest_positions(P, R)
            disp = np.linalg.norm(soft - rest, axis=1) * 1e3
            self.muscle.points = soft
            self.muscle["displacement [mm]"] = disp
            if self.cloud is not None:
                self.cloud.points = soft
                self.cloud["displacement [mm]"] = disp
        self._draw_sensors(P, R, touch)
        self.obj_mesh.points = obj_pos + self.obj_local @ quat_to_matrix(obj_rot).T

    def _draw_sensors(self, P, R, touch) -> None:
        """Sensor spheres (points): green inside, red outside of the thumb; bright when touching. One
        point cloud updated in place (adding and removing actors would render each time)."""
        sens = self.sim.model.sensors
        x = P[sens.bone] + np.einsum("sij,sj->si", R[sens.bone], sens.pos)
        state = (sens.group == 2) * 2 + touch.astype(int)  # 0/1 inside idle/touching, 2/3 outside
        if self.sensor_cloud is None:
            self.sensor_cloud = _pv().PolyData(x.astype(np.float64))
            self.sensor_cloud["sensor"] = state.astype(float)
            self.p.add_mesh(self.sensor_cloud, scalars="sensor", cmap=["#b8e0b8", "#00c000", "#f0b0b0", "#e00000"],
                            clim=[-0.5, 3.5], point_size=7, render_points_as_spheres=True, show_scalar_bar=False)
        else:
            self.sensor_cloud.points = x.astype(np.float64)
            self.sensor_cloud["sensor"] = state.astype(float)

    def rest_positions(self, P, R) -> np.ndarray:
        s = self.soft
        return sum(s.weights[:, j, None] * (P[s.bones[:, j]] + np.einsum("pij,pj->pi", R[s.bones[:, j]], s.local[:, j]))
                   for j in range(2))
