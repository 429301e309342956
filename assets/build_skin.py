"""Builds the visual skin of the hand (thesis Figure 4.4b) into assets/skin.npz.

    python assets/build_skin.py

A render mesh only (no physics): a capsule around every bone, 2.5 mm outside its collision
capsule, plus a rounded palm slab over the metacarpals. Each vertex is skinned (linear blend
skinning) to at most two bones: capsule vertices to their bone, palm vertices to the two nearest
metacarpals by inverse distance. Positions are in the wrist frame at the rest pose q = 0 [m].
"""
from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import trimesh

HERE = Path(__file__).resolve().parent
SKIN = 0.0025


def main(out: Path = HERE / "skin.npz") -> int:
    sys.path.insert(0, str(HERE.parent))
    from warp_hand.model import host_fk, load_hand_spec
    from warp_hand.rotations import quat_to_matrix

    spec = load_hand_spec()
    pos, rot = host_fk(spec)
    verts, faces, bones, weights = [], [], [], []
    offset = 0
    for b in range(spec.num_bones):
        L, r = spec.body_length[b], spec.body_radius[b] + SKIN
        m = trimesh.creation.capsule(height=L, radius=r, count=[12, 12])  # along z, centred
        v = m.vertices[:, [0, 2, 1]] * [1, 1, -1]  # a rotation taking the capsule's z axis to y
        v = v + [0.0, L / 2.0, 0.0]
        f = m.faces
        world = pos[b] + v @ quat_to_matrix(rot[b]).T
        verts.append(world)
        faces.append(f + offset)
        bones.append(np.stack([np.full(len(v), b), np.full(len(v), b)], 1))
        weights.append(np.tile([1.0, 0.0], (len(v), 1)))
        offset += len(v)
    # palm slab: a rounded box over the metacarpals
    metas = [spec.bone_names.index(n) for n in ("Index1", "Middle1", "Ring1", "Little1")]
    slab = trimesh.creation.box(extents=[0.075, 0.07, 0.02])
    slab = slab.subdivide().subdivide()
    v = slab.vertices + [-0.003, 0.043, 0.001]
    centres = np.stack([pos[b] + quat_to_matrix(rot[b])[:, 1] * spec.body_length[b] / 2 for b in metas])
    d = np.linalg.norm(v[:, None, :2] - centres[None, :, :2], axis=2)
    near = np.argsort(d, axis=1)[:, :2]
    inv = 1.0 / np.maximum(np.take_along_axis(d, near, 1), 1e-4)
    w = inv / inv.sum(1, keepdims=True)
    verts.append(v)
    faces.append(slab.faces + offset)
    bones.append(np.array(metas)[near])
    weights.append(w)
    V = np.concatenate(verts)
    np.savez_compressed(out, rest=V, faces=np.concatenate(faces), bones=np.concatenate(bones).astype(np.int32),
                        weights=np.concatenate(weights))
    print(f"wrote {out}: {len(V)} skin vertices")
    return 0


if __name__ == "__main__":
    sys.exit(main())
