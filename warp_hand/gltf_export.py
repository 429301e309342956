"""glTF 2.0 (.glb) export of a catching animation: the arm and hand as one skinned mesh on a joint
hierarchy (shoulder, elbow, wrist, hand, then the 19 finger bones along their chains), animated with a
translation and a rotation per joint and frame, plus the thrown object as its own animated node.

glTF's frame is ours: +y up, metres, right-handed; the character faces +z. Quaternions are (x, y, z, w)
in both. The bind pose is the first frame's arm pose with the fingers at rest (q = 0). Written with the
standard library and NumPy only; tests read the file back with pygltflib.
"""
from __future__ import annotations

import json
import struct
from pathlib import Path

import numpy as np
import trimesh

from .arm import ArmSpec
from .asset_files import asset_path
from .model import HandSpec, host_fk_world
from .rotations import quat_mul, quat_to_matrix

ARM_JOINTS = ("shoulder", "elbow", "wrist", "hand")


def _conj(q):
    return np.array([-q[0], -q[1], -q[2], q[3]])


def _local(pp, pq, cp, cq):
    return quat_to_matrix(pq).T @ (cp - pp), quat_mul(_conj(pq), cq)


def _matrix(p, q) -> np.ndarray:
    m = np.eye(4)
    m[:3, :3] = quat_to_matrix(q)
    m[:3, 3] = p
    return m


class Skeleton:
    """Joint names, parents and world poses per frame for the arm + hand of a catch recording."""

    def __init__(self, spec: HandSpec, arm: ArmSpec):
        self.spec, self.arm = spec, arm
        self.names = list(ARM_JOINTS) + list(spec.bone_names)
        self.parents = np.array([-1, 0, 1, 2] + [4 + b if b >= 0 else 3 for b in spec.body_parent])

    def world(self, arm_q: np.ndarray, wrist_pos: np.ndarray, wrist_rot: np.ndarray, q: np.ndarray):
        """World positions (joints, 3) and quaternions (joints, 4) for one frame."""
        jp, jq = self.arm.joint_frames(arm_q)
        bp, bq = host_fk_world(self.spec, q, wrist_pos, wrist_rot)
        return np.concatenate([jp, [wrist_pos], bp]), np.concatenate([jq, [wrist_rot], bq])

    def local(self, P: np.ndarray, Q: np.ndarray):
        lp, lq = np.empty_like(P), np.empty_like(Q)
        for j, par in enumerate(self.parents):
            if par < 0:
                lp[j], lq[j] = P[j], Q[j]
            else:
                lp[j], lq[j] = _local(P[par], Q[par], P[j], Q[j])
        return lp, lq


def _capsule_between(a: np.ndarray, b: np.ndarray, radius: float) -> trimesh.Trimesh:
    length = float(np.linalg.norm(b - a))
    m = trimesh.creation.capsule(height=length, radius=radius, count=[12, 12])  # along z, centred
    z = (b - a) / max(length, 1e-9)
    T = trimesh.geometry.align_vectors([0, 0, 1], z)
    T[:3, 3] = (a + b) / 2
    m.apply_transform(T)
    return m


class _Glb:
    def __init__(self):
        self.bin = bytearray()
        self.doc = {"asset": {"version": "2.0", "generator": "warp-hand"}, "buffers": [], "bufferViews": [],
                    "accessors": [], "nodes": [], "meshes": [], "skins": [], "animations": [], "scenes": [],
                    "scene": 0}

    def accessor(self, data: np.ndarray, kind: str, ctype: int, target: int | None = None, minmax=False) -> int:
        data = np.ascontiguousarray(data)
        while len(self.bin) % 4:
            self.bin.append(0)
        view = {"buffer": 0, "byteOffset": len(self.bin), "byteLength": data.nbytes}
        if target is not None:
            view["target"] = target
        self.bin.extend(data.tobytes())
        self.doc["bufferViews"].append(view)
        acc = {"bufferView": len(self.doc["bufferViews"]) - 1, "componentType": ctype, "count": int(data.shape[0]),
               "type": kind}
        if minmax:
            flat = data.reshape(data.shape[0], -1)
            acc["min"], acc["max"] = flat.min(0).tolist(), flat.max(0).tolist()
        self.doc["accessors"].append(acc)
        return len(self.doc["accessors"]) - 1

    def write(self, path: Path) -> None:
        while len(self.bin) % 4:
            self.bin.append(0)
        self.doc["buffers"] = [{"byteLength": len(self.bin)}]
        js = json.dumps(self.doc, separators=(",", ":")).encode()
        js += b" " * (-len(js) % 4)
        total = 12 + 8 + len(js) + 8 + len(self.bin)
        with open(path, "wb") as f:
            f.write(struct.pack("<III", 0x46546C67, 2, total))
            f.write(struct.pack("<II", len(js), 0x4E4F534A) + js)
            f.write(struct.pack("<II", len(self.bin), 0x004E4942) + bytes(self.bin))


FLOAT, U16, U32 = 5126, 5123, 5125


def write_glb(path, frames: dict, env: int, spec: HandSpec, object_mesh: trimesh.Trimesh) -> dict:
    """Write the recorded env `env` of frames (warp_hand.catching.Recorder.arrays()) to path. Returns counts."""
    arm = ArmSpec.load()
    sk = Skeleton(spec, arm)
    T = len(frames["t"])
    nj = len(sk.names)
    locp, locq = np.zeros((T, nj, 3)), np.zeros((T, nj, 4))
    for f in range(T):
        P, Q = sk.world(frames["arm_q"][f, env], frames["wrist_pos"][f, env], frames["wrist_rot"][f, env],
                        frames["q"][f, env])
        if f == 0:
            bindP, bindQ = sk.world(frames["arm_q"][0, env], frames["wrist_pos"][0, env],
                                    frames["wrist_rot"][0, env], np.zeros(spec.num_links))
        locp[f], locq[f] = sk.local(P, Q)
    # the skinned mesh in the bind pose: hand skin (2 bones per vertex) + upper arm and forearm capsules
    skin = np.load(asset_path("skin.npz"))
    hw = _matrix(bindP[3], bindQ[3])
    verts = [skin["rest"] @ hw[:3, :3].T + hw[:3, 3]]
    faces = [skin["faces"]]
    joints = [np.pad(skin["bones"] + 4, ((0, 0), (0, 2)))]
    weights = [np.pad(skin["weights"], ((0, 0), (0, 2)))]
    offset = len(verts[0])
    for j, (a, b, r) in enumerate(((bindP[0], bindP[1], 0.045), (bindP[1], bindP[2], 0.035))):
        cap = _capsule_between(a, b, r)
        verts.append(cap.vertices)
        faces.append(cap.faces + offset)
        offset += len(cap.vertices)
        joints.append(np.tile([j, 0, 0, 0], (len(cap.vertices), 1)))
        weights.append(np.tile([1.0, 0, 0, 0], (len(cap.vertices), 1)))
    V = np.concatenate(verts).astype(np.float32)
    F = np.concatenate(faces).astype(np.uint32).ravel()
    J = np.concatenate(joints).astype(np.uint16)
    W = np.concatenate(weights).astype(np.float32)
    W /= W.sum(1, keepdims=True)

    g = _Glb()
    mesh_prim = {"attributes": {"POSITION": g.accessor(V, "VEC3", FLOAT, 34962, minmax=True),
                                "JOINTS_0": g.accessor(J, "VEC4", U16, 34962),
                                "WEIGHTS_0": g.accessor(W, "VEC4", FLOAT, 34962)},
                 "indices": g.accessor(F, "SCALAR", U32, 34963), "material": 0}
    g.doc["materials"] = [{"name": "skin", "pbrMetallicRoughness": {"baseColorFactor": [0.93, 0.76, 0.65, 1.0],
                                                                    "metallicFactor": 0.0}},
                          {"name": "object", "pbrMetallicRoughness": {"baseColorFactor": [0.9, 0.3, 0.25, 1.0],
                                                                      "metallicFactor": 0.0}}]
    g.doc["meshes"].append({"name": "arm_and_hand", "primitives": [mesh_prim]})
    ov = np.asarray(object_mesh.vertices, np.float32)
    g.doc["meshes"].append({"name": "object", "primitives": [{
        "attributes": {"POSITION": g.accessor(ov, "VEC3", FLOAT, 34962, minmax=True)},
        "indices": g.accessor(np.asarray(object_mesh.faces, np.uint32).ravel(), "SCALAR", U32, 34963),
        "material": 1}]})
    # joint nodes 0..nj-1, then the skinned mesh node, then the object node
    for j, name in enumerate(sk.names):
        node = {"name": name, "translation": locp[0, j].tolist(), "rotation": locq[0, j].tolist()}
        kids = [int(c) for c in np.nonzero(sk.parents == j)[0]]
        if kids:
            node["children"] = kids
        g.doc["nodes"].append(node)
    ibm = np.stack([np.linalg.inv(_matrix(bindP[j], bindQ[j])).T for j in range(nj)]).astype(np.float32)
    g.doc["skins"].append({"name": "arm_and_hand", "joints": list(range(nj)), "skeleton": 0,
                           "inverseBindMatrices": g.accessor(ibm.reshape(nj, 16), "MAT4", FLOAT)})
    g.doc["nodes"].append({"name": "arm_and_hand", "mesh": 0, "skin": 0})
    g.doc["nodes"].append({"name": "object", "mesh": 1, "translation": frames["obj_pos"][0, env].tolist(),
                           "rotation": frames["obj_rot"][0, env].tolist()})
    g.doc["scenes"].append({"name": "catch", "nodes": [0, nj, nj + 1]})
    times = g.accessor(np.asarray(frames["t"], np.float32) - np.float32(frames["t"][0]), "SCALAR", FLOAT,
                       minmax=True)
    samplers, channels = [], []

    def track(node, path_name, values, kind):
        samplers.append({"input": times, "output": g.accessor(values.astype(np.float32), kind, FLOAT),
                         "interpolation": "LINEAR"})
        channels.append({"sampler": len(samplers) - 1, "target": {"node": node, "path": path_name}})

    for j in range(nj):
        track(j, "translation", locp[:, j], "VEC3")
        track(j, "rotation", _continuous(locq[:, j]), "VEC4")
    track(nj + 1, "translation", frames["obj_pos"][:, env], "VEC3")
    track(nj + 1, "rotation", _continuous(frames["obj_rot"][:, env]), "VEC4")
    g.doc["animations"].append({"name": "catch", "samplers": samplers, "channels": channels})
    g.write(Path(path))
    return {"joints": nj, "frames": T, "vertices": len(V)}


def _continuous(q: np.ndarray) -> np.ndarray:
    """Flip quaternion signs so that consecutive keys interpolate the short way."""
    q = np.array(q, dtype=float)
    for i in range(1, len(q)):
        if np.dot(q[i], q[i - 1]) < 0:
            q[i] = -q[i]
    return q
