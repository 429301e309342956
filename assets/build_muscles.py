"""Builds the soft muscle layer (thesis Section 4.1, Figures 4.4a and 4.5) into assets/muscles.npz, and its
variant with the lumbricales reaching over the heel of the palm into assets/muscles_heel.npz.

    python -m warp_hand.assets.build_muscles     (or python assets/build_muscles.py)

Each muscle is a closed triangle mesh (trimesh) swept along a centre line with elliptical cross
sections that taper to the two end caps:
- four lumbricales in the palm, from the middle of each metacarpal over the MCP joint onto the
  proximal phalanx, on the palm side;
- the thenar (intrinsic thumb) muscles, a larger bulge along the thumb metacarpal toward the palm;
- the soft layer inside the fingers: one pad on the palm side of each phalanx (14 pads).
Every vertex is a point mass. Its rest position is skinned to at most two bones (linear blend
skinning): pads follow their phalanx rigidly; a lumbricale's proximal end (its attachment points)
stays with the metacarpal and its distal end with the proximal phalanx, blending between them so
that it curves as the finger flexes; the thenar blends from the palm (Index1) to Thumb1.
Positions are in the wrist frame at the rest pose q = 0 [m].

The thesis names the muscles, not where a lumbricale starts; ours (muscles.npz, hand "soft") start at 35% of the
metacarpal, so the layer ends 1-2 cm before the heel of the hand in a 1 cm step, and the palm slopes to the
wrist. muscles_heel.npz (hand "soft_heel") starts them at the metacarpals' bases, with the same 1,424 points: the
palm is padded to the heel, as a real palm is by the thenar and hypothenar eminences (tools/tilt_on_palm.py).
"""
from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import trimesh

HERE = Path(__file__).resolve().parent


def smoothstep(x, a, b):
    t = np.clip((x - a) / (b - a), 0.0, 1.0)
    return t * t * (3.0 - 2.0 * t)


def sweep(centre: np.ndarray, side: np.ndarray, up: np.ndarray, half_w: np.ndarray, half_t: np.ndarray,
          n_around: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A closed tube: rings of n_around vertices around centre[k] (ellipse half axes half_w along side[k],
    half_t along up[k]) plus one cap vertex at each end. Returns vertices, faces, ring parameter s in [0, 1]."""
    K = len(centre)
    ang = np.linspace(0.0, 2.0 * np.pi, n_around, endpoint=False)
    rings = (centre[:, None, :] + np.cos(ang)[None, :, None] * (half_w[:, None, None] * side[:, None, :])
             + np.sin(ang)[None, :, None] * (half_t[:, None, None] * up[:, None, :]))
    verts = np.concatenate([rings.reshape(-1, 3), centre[:1], centre[-1:]])
    s_ring = np.linspace(0.0, 1.0, K)
    s = np.concatenate([np.repeat(s_ring, n_around), [0.0, 1.0]])
    faces = []
    for k in range(K - 1):
        for j in range(n_around):
            a, b = k * n_around + j, k * n_around + (j + 1) % n_around
            c, d = a + n_around, b + n_around
            faces += [[a, c, b], [b, c, d]]
    first, last = K * n_around, K * n_around + 1
    for j in range(n_around):
        faces.append([first, (j + 1) % n_around, j])
        o = (K - 1) * n_around
        faces.append([last, o + j, o + (j + 1) % n_around])
    return verts, np.array(faces), s


def bone_axis(pos, rot_m, spec, b, t):
    """Point at fraction t along bone b's segment, and the bone's local axes (columns) in the wrist frame."""
    R = rot_m[b]
    return pos[b] + R[:, 1] * spec.body_length[b] * t, R


LAYERS = {"muscles.npz": 0.35, "muscles_heel.npz": 0.0}  # file: where a lumbricale starts along its metacarpal


def build(spec, pos, rot_m, lumbricale_start: float = 0.35):
    """Muscles as a list of dicts: name, vertices, faces, bones (V, 2), weights (V, 2). lumbricale_start: the
    fraction of the metacarpal's length from its base where each lumbricale begins."""
    name_of = {n: i for i, n in enumerate(spec.bone_names)}
    muscles = []
    taper = lambda s: 0.35 + 0.65 * np.sin(np.pi * s) ** 0.7  # noqa: E731

    # lumbricales: along the palm side of each finger's metacarpal, over the MCP onto the phalanx
    for finger in ("Index", "Middle", "Ring", "Little"):
        meta, prox = name_of[finger + "1"], name_of[finger + "2"]
        K, n_around = 14, 12
        s = np.linspace(0.0, 1.0, K)
        start, Rm = bone_axis(pos, rot_m, spec, meta, lumbricale_start)
        mcp, _ = bone_axis(pos, rot_m, spec, meta, 1.0)
        end, Rp = bone_axis(pos, rot_m, spec, prox, 0.35)
        line = np.where(s[:, None] < 0.75, start + (mcp - start) * (s[:, None] / 0.75),
                        mcp + (end - mcp) * ((s[:, None] - 0.75) / 0.25))
        r_meta = spec.body_radius[meta]
        centre = line + Rm[:, 2] * (r_meta + 0.003)
        side = np.tile(Rm[:, 0], (K, 1))
        up = np.tile(Rm[:, 2], (K, 1))
        v, f, sv = sweep(centre, side, up, 0.0085 * taper(s), 0.0045 * taper(s), n_around)
        w1 = smoothstep(sv, 0.55, 0.95)
        muscles.append(dict(name=f"lumbricale_{finger.lower()}", vertices=v, faces=f,
                            bones=np.stack([np.full(len(v), meta), np.full(len(v), prox)], 1),
                            weights=np.stack([1.0 - w1, w1], 1)))

    # thenar: a bulge along the thumb metacarpal, toward the palm, from the palm (Index1) to Thumb1
    th, palm = name_of["Thumb1"], name_of["Index1"]
    K, n_around = 16, 14
    s = np.linspace(0.0, 1.0, K)
    base, Rt = bone_axis(pos, rot_m, spec, th, 0.0)
    tip, _ = bone_axis(pos, rot_m, spec, th, 0.8)
    palm_pt, Rpalm = bone_axis(pos, rot_m, spec, palm, 0.25)
    line = base + (tip - base) * s[:, None]
    inward = palm_pt - base
    inward -= Rt[:, 1] * (inward @ Rt[:, 1])
    inward /= np.linalg.norm(inward)
    up_axis = np.cross(Rt[:, 1], inward)
    if up_axis @ Rpalm[:, 2] < 0:
        up_axis = -up_axis
    centre = line + inward * 0.012 + up_axis * 0.006
    v, f, sv = sweep(centre, np.tile(inward, (K, 1)), np.tile(up_axis, (K, 1)), 0.016 * taper(s), 0.010 * taper(s),
                     n_around)
    w1 = smoothstep(sv, 0.1, 0.7)
    muscles.append(dict(name="thenar", vertices=v, faces=f,
                        bones=np.stack([np.full(len(v), palm), np.full(len(v), th)], 1),
                        weights=np.stack([1.0 - w1, w1], 1)))

    # finger pads: the soft layer on the palm side of each phalanx, rigidly on its bone
    for name in ("Thumb2", "Thumb3") + tuple(f + k for f in ("Index", "Middle", "Ring", "Little") for k in "234"):
        b = name_of[name]
        K, n_around = 5, 7
        s = np.linspace(0.0, 1.0, K)
        R = rot_m[b]
        L, r = spec.body_length[b], spec.body_radius[b]
        line = pos[b] + R[:, 1] * (L * (0.1 + 0.8 * s))[:, None]
        centre = line + R[:, 2] * (0.75 * r)
        v, f, sv = sweep(centre, np.tile(R[:, 0], (K, 1)), np.tile(R[:, 2], (K, 1)), 0.7 * r * taper(s),
                         0.45 * r * taper(s), n_around)
        muscles.append(dict(name=f"pad_{name.lower()}", vertices=v, faces=f,
                            bones=np.stack([np.full(len(v), b), np.full(len(v), b)], 1),
                            weights=np.stack([np.ones(len(v)), np.zeros(len(v))], 1)))
    return muscles


def main(folder: Path = HERE) -> int:
    sys.path.insert(0, str(HERE.parent))
    from warp_hand.model import host_fk, load_hand_spec
    from warp_hand.rotations import quat_to_matrix

    spec = load_hand_spec()
    pos, rot = host_fk(spec)
    rot_m = np.stack([quat_to_matrix(r) for r in rot])
    for name, start in LAYERS.items():
        write(build(spec, pos, rot_m, start), folder / name)
    return 0


def write(muscles: list[dict], out: Path) -> None:
    verts, faces, bones, weights, mesh_of_vertex, names = [], [], [], [], [], []
    offset = 0
    for i, m in enumerate(muscles):
        mesh = trimesh.Trimesh(m["vertices"], m["faces"], process=False)
        if mesh.volume < 0:  # the sweep's winding follows the handedness of its frame
            m["faces"] = m["faces"][:, ::-1].copy()
            mesh = trimesh.Trimesh(m["vertices"], m["faces"], process=False)
        if not mesh.is_watertight or mesh.volume <= 0:
            raise RuntimeError(f"muscle {m['name']} is not a closed, outward-facing mesh")
        verts.append(m["vertices"])
        faces.append(m["faces"] + offset)
        bones.append(m["bones"])
        weights.append(m["weights"])
        mesh_of_vertex.append(np.full(len(m["vertices"]), i))
        names.append(m["name"])
        offset += len(m["vertices"])
    np.savez_compressed(out, rest=np.concatenate(verts), faces=np.concatenate(faces),
                        bones=np.concatenate(bones).astype(np.int32), weights=np.concatenate(weights),
                        mesh_of_vertex=np.concatenate(mesh_of_vertex).astype(np.int32), names=np.array(names))
    print(f"wrote {out}: {offset} point masses in {len(names)} closed muscle meshes")


if __name__ == "__main__":
    sys.exit(main())
