"""HandBuilder reads assets/ and replicates one hand over N envs into a HandModel.

The HandModel holds static data only (per-link and per-bone arrays shared by all envs, per-env
object parameters); the changing state lives in warp_hand.sim.HandState.
Link = one hinge DOF. Links are ordered chain by chain: thumb, index, middle, ring, little.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import warp as wp

from .asset_files import HAND_KINDS, MUSCLE_FILES, asset_path, load_json
from .inertia import capsule_inertia_y
from .objects import ObjectTable
from .rotations import AXES, quat_from_euler_zxy


@dataclass
class HandSpec:
    """The hand of assets/hand.json as NumPy arrays (SI units, radians). Shapes: (links,) or (bones,)."""

    bone_names: list[str]
    link_names: list[str]
    chain_start: np.ndarray
    chain_len: np.ndarray
    chain_root_body: np.ndarray
    link_offset: np.ndarray  # [m], (links, 3), joint position in the previous link's frame
    link_rest_rot: np.ndarray  # quat xyzw, (links, 4)
    link_axis: np.ndarray  # unit, (links, 3), in the link's own frame
    link_body: np.ndarray  # bone attached after this link, -1 for none
    link_kp: np.ndarray  # [N m / rad]
    link_kd: np.ndarray  # [N m s / rad]
    link_qmin: np.ndarray  # [rad]
    link_qmax: np.ndarray  # [rad]
    link_coupled_to: np.ndarray  # link whose target drives this one, -1 for none
    link_coupling_ratio: np.ndarray
    body_link: np.ndarray  # link the bone hangs on, -1 for bones fixed to the wrist
    body_parent: np.ndarray  # parent bone, -1 for the wrist
    body_fixed_pos: np.ndarray  # [m], (bones, 3), pose of fixed bones in the wrist frame
    body_fixed_rot: np.ndarray  # quat, (bones, 4)
    body_mass: np.ndarray  # [kg]
    body_length: np.ndarray  # [m], capsule segment along local +y
    body_radius: np.ndarray  # [m]
    body_com: np.ndarray  # [m], (bones, 3), in the bone frame
    body_inertia: np.ndarray  # [kg m^2], (bones, 3), diagonal about the com
    actions: list[dict] = field(default_factory=list)

    @property
    def num_links(self) -> int:
        return len(self.link_names)

    @property
    def num_bones(self) -> int:
        return len(self.bone_names)

    def link_index(self, name: str) -> int:
        return self.link_names.index(name)


def load_hand_spec(doc: dict | None = None) -> HandSpec:
    """Parse assets/hand.json (or a dict of the same form) into a HandSpec."""
    doc = doc if doc is not None else load_json("hand.json")
    bones = doc["bones"]
    names = [b["name"] for b in bones]
    index = {n: i for i, n in enumerate(names)}
    children = {i: [] for i in range(len(bones))}
    for i, b in enumerate(bones):
        if b["parent"] is not None:
            if b["parent"] not in index:
                raise ValueError(f"hand.json: bone {b['name']} has unknown parent {b['parent']!r}")
            children[index[b["parent"]]].append(i)
    kp_m = float(doc["pd_gains"]["kp_per_mass"])
    kd_m = float(doc["pd_gains"]["kd_per_mass"])
    ratio = float(doc["dip_coupling"]["ratio"])

    nb = len(bones)
    body_mass = np.array([b["mass"] * 1e-3 for b in bones])
    body_length = np.array([b["length"] * 1e-2 for b in bones])
    body_radius = np.array([b["radius"] * 1e-2 for b in bones])
    body_com = np.stack([np.array([0.0, L / 2.0, 0.0]) for L in body_length])
    body_inertia = np.stack([capsule_inertia_y(m, r, L) for m, r, L in zip(body_mass, body_radius, body_length)])
    body_link = -np.ones(nb, dtype=np.int32)
    body_parent = np.array([index[b["parent"]] if b["parent"] is not None else -1 for b in bones], dtype=np.int32)
    body_fixed_pos = np.zeros((nb, 3))
    body_fixed_rot = np.tile([0.0, 0.0, 0.0, 1.0], (nb, 1))

    links: list[dict] = []
    chains: list[tuple[int, int, int]] = []
    joint_first_link: dict[str, int] = {}
    for root in [i for i, b in enumerate(bones) if b["parent"] is None]:
        start = len(links)
        bone = root
        root_body = -1
        if not bones[root]["joint"]["dofs"]:  # a bone fixed to the wrist carries the chain
            root_body = root
            j = bones[root]["joint"]
            body_fixed_pos[root] = np.array(j["pos"]) * 1e-2
            body_fixed_rot[root] = quat_from_euler_zxy(*j["rest_rot_deg"])
            if len(children[root]) > 1:
                raise ValueError(f"hand.json: bone {names[root]} has several children; chains must be serial")
            bone = children[root][0] if children[root] else -1
        while bone >= 0:
            j = bones[bone]["joint"]
            if not j["dofs"]:
                raise ValueError(f"hand.json: only bones on the wrist may be fixed ({names[bone]} is not)")
            for k, dof in enumerate(j["dofs"]):
                lo, hi = (math.radians(v) for v in dof["limit"])
                first = k == 0
                links.append({
                    "name": f"{j['name']}.{dof['axis']}",
                    "offset": np.array(j["pos"]) * 1e-2 if first else np.zeros(3),
                    "rest_rot": quat_from_euler_zxy(*j["rest_rot_deg"]) if first else np.array([0.0, 0, 0, 1]),
                    "axis": np.array(AXES[dof["axis"]]),
                    "body": bone if k == len(j["dofs"]) - 1 else -1,
                    "kp": kp_m * body_mass[bone], "kd": kd_m * body_mass[bone], "qmin": lo, "qmax": hi,
                    "coupled": dof.get("coupled_to"),
                })
                if first:
                    joint_first_link[j["name"]] = len(links) - 1
            body_link[bone] = len(links) - 1
            kids = children[bone]
            if len(kids) > 1:
                raise ValueError(f"hand.json: bone {names[bone]} has several children; chains must be serial")
            bone = kids[0] if kids else -1
        if len(links) - start > 6:
            raise ValueError("hand.json: a chain has more than 6 DOFs (the dynamics kernel solves up to 6)")
        if len(links) > start:
            chains.append((start, len(links) - start, root_body))

    link_names = [link["name"] for link in links]
    coupled_to = []
    for link in links:
        src = link["coupled"]
        if src is None:
            coupled_to.append(-1)
        else:
            if src not in joint_first_link:
                raise ValueError(f"hand.json: coupled_to names unknown joint {src!r}")
            coupled_to.append(joint_first_link[src])
    return HandSpec(
        bone_names=names,
        link_names=link_names,
        chain_start=np.array([c[0] for c in chains], dtype=np.int32),
        chain_len=np.array([c[1] for c in chains], dtype=np.int32),
        chain_root_body=np.array([c[2] for c in chains], dtype=np.int32),
        link_offset=np.stack([link["offset"] for link in links]),
        link_rest_rot=np.stack([link["rest_rot"] for link in links]),
        link_axis=np.stack([link["axis"] for link in links]),
        link_body=np.array([link["body"] for link in links], dtype=np.int32),
        link_kp=np.array([link["kp"] for link in links]),
        link_kd=np.array([link["kd"] for link in links]),
        link_qmin=np.array([link["qmin"] for link in links]),
        link_qmax=np.array([link["qmax"] for link in links]),
        link_coupled_to=np.array(coupled_to, dtype=np.int32),
        link_coupling_ratio=np.array([ratio if c >= 0 else 0.0 for c in coupled_to]),
        body_link=body_link,
        body_parent=body_parent,
        body_fixed_pos=body_fixed_pos,
        body_fixed_rot=body_fixed_rot,
        body_mass=body_mass,
        body_length=body_length,
        body_radius=body_radius,
        body_com=body_com,
        body_inertia=body_inertia,
        actions=doc.get("actions", {}).get("dofs", []),
    )


@dataclass
class SoftSpec:
    """The muscle layer of assets/muscles.npz: one point mass per vertex, skinned to two bones."""

    rest: np.ndarray  # (points, 3) rest positions in the wrist frame at q = 0 [m]
    faces: np.ndarray  # (faces, 3) triangles of the closed muscle meshes
    bones: np.ndarray  # (points, 2) skinning bones
    weights: np.ndarray  # (points, 2) skinning weights, summing to 1
    local: np.ndarray  # (points, 2, 3) the rest position in each skinning bone's frame [m]
    mesh_of_point: np.ndarray  # (points,) index into names
    names: list[str]

    @property
    def num_points(self) -> int:
        return len(self.rest)

    @classmethod
    def load(cls, spec: HandSpec, path=None) -> SoftSpec:
        from .rotations import quat_to_matrix

        path = path or asset_path(MUSCLE_FILES["soft"])
        d = np.load(path)
        rest, bones, weights = d["rest"], d["bones"], d["weights"]
        if bones.max() >= spec.num_bones or not np.allclose(weights.sum(1), 1.0):
            raise ValueError(f"{path} does not fit hand.json (bone index or weights); rebuild it with "
                             "python assets/build_muscles.py")
        pos, rot = host_fk(spec)
        R = np.stack([quat_to_matrix(r) for r in rot])
        local = np.einsum("pkji,pkj->pki", R[bones], rest[:, None, :] - pos[bones])
        return cls(rest, d["faces"], bones, weights, local, d["mesh_of_vertex"], [str(n) for n in d["names"]])


SENSOR_GROUPS = ("inside", "thumb_inside", "outside")


@dataclass
class SensorSpec:
    """The touch sensors of assets/sensors.json (Figure 5.4)."""

    bone: np.ndarray  # (sensors,) bone index
    pos: np.ndarray  # (sensors, 3) centre in the bone frame [m]
    group: np.ndarray  # (sensors,) index into SENSOR_GROUPS
    radius: float  # [m]

    @property
    def num_sensors(self) -> int:
        return len(self.bone)

    @classmethod
    def load(cls, spec: HandSpec, doc: dict | None = None) -> SensorSpec:
        doc = doc if doc is not None else load_json("sensors.json")
        try:
            bone = np.array([spec.bone_names.index(s["bone"]) for s in doc["sensors"]], dtype=np.int32)
            group = np.array([SENSOR_GROUPS.index(s["group"]) for s in doc["sensors"]], dtype=np.int32)
        except ValueError as exc:
            raise ValueError(f"sensors.json names an unknown bone or group: {exc}") from exc
        return cls(bone, np.array([s["pos"] for s in doc["sensors"]], dtype=float), group, float(doc["radius"]))

    def outward(self) -> np.ndarray:
        """(sensors, 3) unit directions in the bone frames from each bone's axis through its sensor."""
        out = self.pos * np.array([1.0, 0.0, 1.0])
        return out / np.linalg.norm(out, axis=1, keepdims=True)

    def layer_heights(self, spec: HandSpec, soft: SoftSpec, point_radius: float) -> np.ndarray:
        """(sensors,) [m] how far the soft layer's rest surface lies out along each sensor's normal: the highest
        rest point (plus its radius) within 8 mm of the normal line through the sensor, 0 where none is."""
        from .rotations import quat_to_matrix

        P, Q = host_fk(spec)
        R = np.stack([quat_to_matrix(q) for q in Q])
        out = self.outward()
        h = np.zeros(self.num_sensors)
        for s in range(self.num_sensors):
            b = self.bone[s]
            c, n = P[b] + R[b] @ self.pos[s], R[b] @ out[s]
            d = soft.rest - c
            along = d @ n
            near = (np.linalg.norm(d - along[:, None] * n, axis=1) < 0.008) & (along > -0.003)
            if near.any():
                h[s] = float(along[near].max()) + point_radius
        return h

    def on_soft_layer(self, spec: HandSpec, soft: SoftSpec, point_radius: float) -> SensorSpec:
        """The sensors raised along their outward normals onto the soft layer's rest surface (layer_heights),
        so that they reach as far beyond the soft hand's surface as beyond the skeleton's bones. Over the palm
        the layer is 8-13 mm thick, beyond the 6 mm reach: an object lying in the soft palm touched no inside
        sensor (tools/rest_on_palm.py)."""
        lift = np.maximum(self.layer_heights(spec, soft, point_radius), 0.0)
        return SensorSpec(self.bone.copy(), self.pos + self.outward() * lift[:, None], self.group.copy(),
                          self.radius)


PD_MODES = {"explicit": 0, "implicit_damping": 1, "implicit": 2}


@dataclass
class SimParams:
    """Integration and contact parameters (assets/sim.json), SI units."""

    dt: float
    gravity: tuple[float, float, float]
    pd_mode: str
    limit_k_per_kp: float
    limit_d_per_kd: float
    contact_stiffness: float
    contact_damping: float
    friction: float
    tangential_damping: float
    soft_kp: float
    soft_kd: float
    point_mass: float
    point_radius: float

    @classmethod
    def load(cls, doc: dict | None = None) -> SimParams:
        doc = doc if doc is not None else load_json("sim.json")
        c = doc["contact"]
        p = cls(dt=float(doc["dt"]), gravity=tuple(float(g) for g in doc["gravity"]), pd_mode=doc["pd_mode"],
                limit_k_per_kp=float(doc["joint_limit"]["stiffness_per_kp"]),
                limit_d_per_kd=float(doc["joint_limit"]["damping_per_kd"]),
                contact_stiffness=float(c["stiffness"]), contact_damping=float(c["damping"]),
                friction=float(c["friction"]), tangential_damping=float(c["tangential_damping"]),
                soft_kp=float(doc["soft"]["kp"]), soft_kd=float(doc["soft"]["kd"]),
                point_mass=float(doc["soft"]["point_mass"]), point_radius=float(doc["soft"]["point_radius"]))
        p.validate()
        return p

    def validate(self) -> None:
        if self.pd_mode not in PD_MODES:
            raise ValueError(f"pd_mode must be one of {sorted(PD_MODES)}, not {self.pd_mode!r}")
        if not self.dt > 0.0:
            raise ValueError(f"dt must be positive, not {self.dt}")
        if self.point_mass <= 0.0 or self.point_radius <= 0.0:
            raise ValueError("soft.point_mass and soft.point_radius must be positive")

    @property
    def soft_m_eff(self) -> float:
        """A soft point's implicit mass m + h kd + h^2 kp [kg]."""
        return self.point_mass + self.dt * self.soft_kd + self.dt**2 * self.soft_kp


class HandModel:
    """Static data on a Warp device: the hand's link and bone arrays plus per-env object parameters.

    Per-env arrays (shape (num_envs,)): obj_shape (shape id), obj_size [m], obj_mass [kg],
    obj_inertia [kg m^2, body-frame diagonal]; the environments rewrite them at reset.
    """

    def __init__(self, spec: HandSpec, params: SimParams, objects: ObjectTable, num_envs: int, device,
                 soft: SoftSpec | None = None, sensors: SensorSpec | None = None):
        if num_envs < 1:
            raise ValueError(f"num_envs must be at least 1, not {num_envs}")
        self.spec = spec
        self.params = params
        self.objects = objects
        self.num_envs = num_envs
        self.device = device
        self.num_links = spec.num_links
        self.num_bones = spec.num_bones
        self.num_chains = len(spec.chain_start)
        f32 = np.float32

        def arr(a, dtype):
            return wp.array(np.asarray(a, dtype=np.int32 if dtype is int else f32), dtype=dtype, device=device)

        self.chain_start = arr(spec.chain_start, int)
        self.chain_len = arr(spec.chain_len, int)
        self.chain_root_body = arr(spec.chain_root_body, int)
        self.link_offset = arr(spec.link_offset, wp.vec3)
        self.link_rest_rot = arr(spec.link_rest_rot, wp.quat)
        self.link_axis = arr(spec.link_axis, wp.vec3)
        self.link_body = arr(spec.link_body, int)
        self.link_kp = arr(spec.link_kp, float)
        self.link_kd = arr(spec.link_kd, float)
        self.link_qmin = arr(spec.link_qmin, float)
        self.link_qmax = arr(spec.link_qmax, float)
        self.link_coupled_to = arr(spec.link_coupled_to, int)
        self.link_coupling_ratio = arr(spec.link_coupling_ratio, float)
        self.body_fixed_pos = arr(spec.body_fixed_pos, wp.vec3)
        self.body_fixed_rot = arr(spec.body_fixed_rot, wp.quat)
        self.body_mass = arr(spec.body_mass, float)
        self.body_length = arr(spec.body_length, float)
        self.body_radius = arr(spec.body_radius, float)
        self.body_com = arr(spec.body_com, wp.vec3)
        self.body_inertia = arr(spec.body_inertia, wp.vec3)
        shape0 = objects.shapes[0]
        self.obj_shape = wp.full(num_envs, shape0.id, dtype=int, device=device)
        self.obj_size = wp.array(np.tile(shape0.size, (num_envs, 1)).astype(f32), dtype=wp.vec3, device=device)
        self.obj_mass = wp.full(num_envs, shape0.mass, dtype=float, device=device)
        self.obj_inertia = wp.array(np.tile(shape0.inertia, (num_envs, 1)).astype(f32), dtype=wp.vec3,
                                    device=device)
        self.gravity = wp.vec3(*params.gravity)
        self.pd_mode = PD_MODES[params.pd_mode]
        # touch sensors
        self.sensors = sensors if sensors is not None else SensorSpec.load(spec)
        self.num_sensors = self.sensors.num_sensors
        self.sensor_bone = arr(self.sensors.bone, int)
        self.sensor_pos = arr(self.sensors.pos, wp.vec3)
        self.sensor_group = arr(self.sensors.group, int)
        # soft layer (empty arrays for the skeleton-only hand: the same code path with no points)
        self.soft = soft
        self.num_points = soft.num_points if soft is not None else 0
        if soft is not None:
            self.point_bone0 = arr(soft.bones[:, 0], int)
            self.point_bone1 = arr(soft.bones[:, 1], int)
            self.point_weight1 = arr(soft.weights[:, 1], float)
            self.point_local0 = arr(soft.local[:, 0], wp.vec3)
            self.point_local1 = arr(soft.local[:, 1], wp.vec3)
        else:
            self.point_bone0 = self.point_bone1 = wp.zeros(0, dtype=int, device=device)
            self.point_weight1 = wp.zeros(0, dtype=float, device=device)
            self.point_local0 = self.point_local1 = wp.zeros(0, dtype=wp.vec3, device=device)

    def set_object_shapes(self, shape_ids) -> None:
        """Set each env's object shape from an int array of shape (num_envs,) (host or device)."""
        ids = np.asarray(shape_ids.numpy() if hasattr(shape_ids, "numpy") else shape_ids, dtype=np.int32)
        if ids.shape != (self.num_envs,):
            raise ValueError(f"shape_ids must have shape ({self.num_envs},), not {ids.shape}")
        table = self.objects
        for bad in set(ids.tolist()) - set(range(len(table.shapes))):
            raise ValueError(f"unknown shape id {bad}; known: {table.describe()}")
        self.obj_shape.assign(ids)
        self.obj_size.assign(np.stack([table.shapes[i].size for i in ids]).astype(np.float32))
        self.obj_mass.assign(np.array([table.shapes[i].mass for i in ids], dtype=np.float32))
        self.obj_inertia.assign(np.stack([table.shapes[i].inertia for i in ids]).astype(np.float32))


class HandBuilder:
    """Reads the model files and builds a HandModel for num_envs envs on a device.

    hand="soft" (the thesis's model, Section 4.1) adds the muscle layer of assets/muscles.npz;
    hand="skeleton" is the bones alone (the comparison of Section 6.5), through the same kernels;
    hand="soft_heel" is the soft hand with its lumbricales reaching over the heel of the palm
    (assets/muscles_heel.npz, same point count; assets/build_muscles.py says why)."""

    def __init__(self, hand: str = "soft", sim: dict | None = None, objects: dict | None = None,
                 hand_doc: dict | None = None):
        if hand not in HAND_KINDS:
            raise ValueError(f"hand must be one of {', '.join(HAND_KINDS)}, not {hand!r}")
        self.spec = load_hand_spec(hand_doc)
        self.params = SimParams.load(sim)
        self.objects = ObjectTable.load(objects)
        self.soft = SoftSpec.load(self.spec, asset_path(MUSCLE_FILES[hand])) if hand in MUSCLE_FILES else None
        self.sensors = SensorSpec.load(self.spec)
        if self.soft is not None:
            self.sensors = self.sensors.on_soft_layer(self.spec, self.soft, self.params.point_radius)

    def finalize(self, num_envs: int, device=None) -> HandModel:
        return HandModel(self.spec, self.params, self.objects, num_envs, wp.get_device(device), self.soft,
                         self.sensors)


def host_fk(spec: HandSpec, q: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Bone frames in the wrist frame for joint angles q (links,) [rad] (default: the rest pose q = 0).

    Returns positions (bones, 3) [m] and quaternions (bones, 4); NumPy mirror of kernels.hand_kinematics."""
    from .rotations import quat_axis_angle, quat_mul, quat_to_matrix

    q = np.zeros(spec.num_links) if q is None else np.asarray(q, float)
    pos = np.zeros((spec.num_bones, 3))
    rot = np.tile([0.0, 0.0, 0.0, 1.0], (spec.num_bones, 1))
    for start, n, root in zip(spec.chain_start, spec.chain_len, spec.chain_root_body):
        p, R = np.zeros(3), np.array([0.0, 0.0, 0.0, 1.0])
        if root >= 0:
            p, R = spec.body_fixed_pos[root].copy(), spec.body_fixed_rot[root].copy()
            pos[root], rot[root] = p, R
        for link in range(start, start + n):
            p = p + quat_to_matrix(R) @ spec.link_offset[link]
            R = quat_mul(quat_mul(R, spec.link_rest_rot[link]), quat_axis_angle(spec.link_axis[link], q[link]))
            b = spec.link_body[link]
            if b >= 0:
                pos[b], rot[b] = p, R
    return pos, rot


def host_fk_world(spec: HandSpec, q: np.ndarray, wrist_pos: np.ndarray, wrist_rot: np.ndarray):
    """host_fk composed with a wrist pose: bone positions (bones, 3) [m] and quaternions (bones, 4) in the world."""
    from .rotations import quat_mul, quat_to_matrix

    bp, bq = host_fk(spec, q)
    return wrist_pos + bp @ quat_to_matrix(wrist_rot).T, np.stack([quat_mul(wrist_rot, b) for b in bq])
