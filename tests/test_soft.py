"""The soft muscle layer: meshes, skinning, local deformation, a press that settles where the springs
predict, a softer rebound than the skeleton's, and no energy gain."""
import math

import numpy as np
import pytest
import trimesh
import warp as wp

from warp_hand.model import HandBuilder, host_fk
from warp_hand.rotations import quat_to_matrix
from warp_hand.scenarios import PALM_UP_FLAT, PRESS_SPOT, reset_all, settle_hand, tilted_palm_track
from warp_hand.sim import HandSim

PALM_UP = PALM_UP_FLAT
WRIST = np.array([0.0, 1.0, 0.0])
FAR_AWAY = [5.0, 5.0, 5.0]


@pytest.mark.parametrize("hand", ["soft", "soft_heel"])
def test_muscle_meshes_are_closed_and_skinned(hand):
    soft = HandBuilder(hand).soft
    assert soft.num_points == 1424
    names = soft.names
    assert sum(n.startswith("lumbricale_") for n in names) == 4 and "thenar" in names
    assert sum(n.startswith("pad_") for n in names) == 14
    for k, name in enumerate(names):
        verts = np.nonzero(soft.mesh_of_point == k)[0]
        faces = soft.faces[np.isin(soft.faces, verts).all(1)]
        assert len(faces) > 0
        mesh = trimesh.Trimesh(soft.rest, faces, process=False)
        mesh.remove_unreferenced_vertices()
        assert mesh.is_watertight and mesh.volume > 0, name
    assert np.allclose(soft.weights.sum(1), 1.0)
    # a lumbricale blends from its metacarpal (attachment end) to the proximal phalanx
    spec = HandBuilder("skeleton").spec
    k = names.index("lumbricale_index")
    bones = soft.bones[soft.mesh_of_point == k]
    assert set(bones[:, 0]) == {spec.bone_names.index("Index1")}
    assert set(bones[:, 1]) == {spec.bone_names.index("Index2")}
    w1 = soft.weights[soft.mesh_of_point == k, 1]
    assert w1.min() == 0.0 and w1.max() == 1.0


def test_heel_layer_differs_only_in_lumbricales_reaching_the_metacarpal_bases():
    """soft_heel's muscles are the thesis layer's but for the lumbricales, whose proximal ends start at their
    metacarpals' bases (y about 1 cm from the wrist joint instead of 3 cm), not a third along."""
    thesis, heel = HandBuilder("soft").soft, HandBuilder("soft_heel").soft
    assert heel.names == thesis.names and np.array_equal(heel.faces, thesis.faces)
    lumb = np.isin(thesis.mesh_of_point, [k for k, n in enumerate(thesis.names) if n.startswith("lumbricale_")])
    assert np.array_equal(heel.rest[~lumb], thesis.rest[~lumb])
    assert heel.rest[lumb, 1].min() < thesis.rest[lumb, 1].min() - 0.015


def test_a_cube_slides_off_the_thesis_palm_at_10_degrees_and_stays_on_the_heel_layer_at_20():
    """The open palm-up hand, fingers raised by the tilt (tools/tilt_on_palm.py): on the thesis layer the
    palm slopes to the wrist where the lumbricales end, and a cube at 10 degrees goes over the heel within 1 s;
    with the layer over the heel it stays within 2 cm of where it was set at 20 degrees, as on the bones."""
    def track(hand, tilt):
        model = HandBuilder(hand).finalize(1, "cpu")
        model.set_object_shapes(np.array([1]))
        return tilted_palm_track(HandSim(model, substeps=20), tilt, seconds=1.0, every=50)

    assert track("soft", 10.0)[-1] < 0.0
    assert track("soft_heel", 20.0)[-1] > 0.052 - 0.02  # PRESS_SPOT y


def test_rest_positions_follow_the_bones_by_linear_blend_skinning():
    """Two envs in two poses: each env's points on its own bones (the soft kernels index flat (env, point) views),
    and soft_predict pulls them toward those rest positions."""
    model = HandBuilder("soft").finalize(2, "cpu")
    sim = HandSim(model, substeps=1)
    spec, soft = model.spec, model.soft
    q = np.zeros((2, model.num_links))
    q[0, spec.link_index("IndexMCP.x")] = math.radians(60)
    q[0, spec.link_index("TMC.x")] = math.radians(30)
    q[1, spec.link_index("MiddleMCP.x")] = math.radians(45)
    reset_all(sim, q, [0, 0, 0], [0, 0, 0, 1.0], FAR_AWAY, [0, 0, 0])
    rest = sim.rest_positions()
    refs = []
    for e in range(2):
        pos, rot = host_fk(spec, q[e])
        R = np.stack([quat_to_matrix(r) for r in rot])
        refs.append(sum(soft.weights[:, j, None] * (pos[soft.bones[:, j]] + np.einsum(
            "pij,pj->pi", R[soft.bones[:, j]], soft.local[:, j])) for j in range(2)))
        assert np.abs(rest[e] - refs[e]).max() < 1e-5, e
    assert np.abs(refs[0] - refs[1]).max() > 0.01  # the two poses differ, so a mixed-up env would show
    # soft_predict skins the same rest positions: points displaced from them by 1 cm move back toward them, each
    # env toward its own (toward the other env's pose they would move by about half their distance)
    disp = np.zeros_like(rest)
    disp[..., 2] = 0.01
    sim.state.soft_pos.assign((rest + disp).astype(np.float32))
    sim.step()
    moved = sim.state.soft_pos.numpy() - (rest + disp)
    pulled = -(moved * disp).sum(-1) / 0.01 ** 2  # the step's share of the way back, point by point
    assert (pulled > 0.0).all()
    off = np.linalg.norm(moved - np.einsum("ep,epi->epi", pulled, -disp), axis=-1)  # motion not straight back
    assert off.max() < 0.2 * 0.01, off.max()
    ref = refs[0]
    # the lumbricale curves: its distal end moved with the flexed phalanx, its attachment end did not
    k = soft.names.index("lumbricale_index")
    sel = soft.mesh_of_point == k
    moved = np.linalg.norm(ref[sel] - soft.rest[sel], axis=1)
    w1 = soft.weights[sel, 1]
    assert moved[w1 == 0].max() < 1e-9 and moved[w1 == 1].min() > 0.005


def test_flat_views_write_through_to_their_arrays():
    model = HandBuilder("soft").finalize(2, "cpu")
    sim = HandSim(model)
    a = sim.state.soft_vel
    v = sim.flat(a)
    assert v is sim.flat(a) and v.shape == (2 * model.num_points,)
    v.fill_(wp.vec3(1.0, 2.0, 3.0))
    assert np.array_equal(a.numpy()[1, -1], [1.0, 2.0, 3.0])


def settle(sim):
    return settle_hand(sim, WRIST, PALM_UP)


def test_press_settles_where_the_springs_predict_and_deforms_locally():
    """A cube pressed onto the palm's lumbricales with 1 N (plus its weight). The prediction from the
    rest geometry alone: each point under the face is pushed down by its overlap s_i and resists with
    kp s_i; the face height z0 and tilt (a, b) solve force and torque balance (a linear system per
    active set). Measured: depth 1.46 mm vs 1.32 mm predicted, tilt 4.0 vs 3.7 degrees; the rest of the
    gap is the points' sideways give (0.4 mm) and the cube's drift (1.8 mm), which the prediction omits."""
    model = HandBuilder("soft").finalize(1, "cpu")
    model.set_object_shapes([1])
    sim = HandSim(model, substeps=10)
    settled = settle(sim)
    Rw = quat_to_matrix(PALM_UP)
    n = Rw[:, 2]
    H = model.objects.by_name("cube").size[0]
    rp, kp = model.params.point_radius, model.params.soft_kp
    spot = WRIST + Rw @ PRESS_SPOT
    rel = settled - spot
    hgt = rel @ n
    X, Y = rel @ Rw[:, 0], rel @ Rw[:, 1]
    under = (np.abs(X) < H) & (np.abs(Y) < H)
    z_touch = (hgt[under] + rp).max()
    c0 = spot + n * (z_touch + H + 1e-4)
    F = 1.0
    load = F + model.obj_mass.numpy()[0] * 9.81
    Xu, Yu, Hu = X[under], Y[under], hgt[under] + rp
    z0, a, b = z_touch - 1e-3, 0.0, 0.0
    for _ in range(50):
        act = (Hu - (z0 + a * Xu + b * Yu) > 0).astype(float)
        A = np.array([[act.sum(), (act * Xu).sum(), (act * Yu).sum()],
                      [(act * Xu).sum(), (act * Xu * Xu).sum(), (act * Xu * Yu).sum()],
                      [(act * Yu).sum(), (act * Xu * Yu).sum(), (act * Yu * Yu).sum()]])
        rhs = np.array([(act * Hu).sum() - load / kp, (act * Hu * Xu).sum(), (act * Hu * Yu).sum()])
        z_new, a, b = np.linalg.solve(A, rhs)
        done = abs(z_new - z0) < 1e-10
        z0 = z_new
        if done:
            break
    pred_depth = z_touch - z0
    pred_tilt = math.degrees(math.atan(math.hypot(a, b)))

    reset_all(sim, np.zeros(model.num_links), WRIST, PALM_UP, c0, [0, 0, 0], obj_rot=PALM_UP)
    sim.state.soft_pos.assign(settled[None])
    sim.control.obj_force.assign((-n * F)[None].astype(np.float32))
    for _ in range(150):  # 1.5 s
        sim.step()
    Rc = quat_to_matrix(sim.state.obj_rot.numpy()[0])
    face = sim.state.obj_pos.numpy()[0] - Rc[:, 2] * H
    depth = z_touch - (face - spot) @ n
    tilt = math.degrees(math.acos(min(1.0, Rc[:, 2] @ n)))
    assert np.linalg.norm(sim.state.obj_vel.numpy()[0]) < 1e-3  # settled
    assert not (sim.derived.contact_pen.numpy()[0] > 0).any()  # held by the soft layer alone
    assert depth == pytest.approx(pred_depth, rel=0.15), (depth, pred_depth)
    assert abs(tilt - pred_tilt) < 1.0
    # force balance on the points: springs + their weight = the load the cube puts on them
    x, rest = sim.state.soft_pos.numpy()[0], sim.rest_positions()[0]
    weight = model.num_points * model.params.point_mass * np.array(model.params.gravity)
    assert np.allclose((kp * (rest - x)).sum(0) + weight, n * load, atol=0.02)
    # local: points more than 3 cm from the pressed face stay within 0.1 mm of where they had settled
    rel_now = x - face
    lateral = np.abs(np.stack([rel_now @ Rc[:, 0], rel_now @ Rc[:, 1]], 1))
    off_face = np.linalg.norm(np.clip(lateral - H, 0, None), axis=1)
    dist = np.hypot(off_face, rel_now @ Rc[:, 2])
    far = dist > 0.03
    assert far.sum() > 300
    assert np.linalg.norm(x[far] - settled[far], axis=1).max() < 1e-4
    assert np.linalg.norm(x - settled, axis=1).max() > 1e-3  # but the pressed points moved by millimetres


def rebound_speed(hand: str) -> float:
    model = HandBuilder(hand).finalize(1, "cpu")
    sim = HandSim(model, substeps=1)
    Rw = quat_to_matrix(PALM_UP)
    n = Rw[:, 2]
    spot = WRIST + Rw @ PRESS_SPOT
    reset_all(sim, np.zeros(model.num_links), WRIST, PALM_UP, spot + n * 0.10, -n * 2.0)
    touched, best = False, 0.0
    for _ in range(150):
        sim.step()
        if (sim.derived.contact_pen.numpy()[0] > 0).any() or (model.num_points and sim.derived.soft_count.numpy()[0]):
            touched = True
        if touched:
            best = max(best, float(sim.state.obj_vel.numpy()[0] @ n))
    assert touched
    return best


def test_sphere_rebounds_slower_from_the_soft_hand():
    """A sphere thrown at 2 m/s onto the flat palm: measured rebound 0.38 m/s (skeleton), 0.14 m/s (soft)."""
    skeleton, soft = rebound_speed("skeleton"), rebound_speed("soft")
    assert skeleton > 0.1
    assert soft < 0.6 * skeleton, (soft, skeleton)


def test_energy_does_not_grow_when_a_sphere_lands_on_the_soft_palm():
    model = HandBuilder("soft").finalize(1, "cpu")
    sim = HandSim(model, substeps=5)
    settle(sim)
    Rw = quat_to_matrix(PALM_UP)
    n = Rw[:, 2]
    spot = WRIST + Rw @ PRESS_SPOT
    reset_all(sim, np.zeros(model.num_links), WRIST, PALM_UP, spot + n * 0.08, -n * 1.0)
    sim.step()
    energies = [sim.energy()[0]]
    for _ in range(100):  # 0.5 s: impact, rolling, cushioning
        sim.step()
        energies.append(sim.energy()[0])
    energies = np.array(energies)
    assert np.isfinite(energies).all()
    assert energies.max() < energies[0] + 2e-3, f"energy rose by {energies.max() - energies[0]:.4f} J"
    assert energies[-1] < energies[0] - 0.01  # the impact dissipated energy


def test_skeleton_hand_is_the_same_code_path_without_points():
    model = HandBuilder("skeleton").finalize(2, "cpu")
    assert model.num_points == 0
    sim = HandSim(model, substeps=3)
    assert sim.state.soft_pos.shape == (2, 0)
    sim.step()
    assert np.isfinite(sim.state.q.numpy()).all()
    with pytest.raises(ValueError):
        HandBuilder("jelly")
    wp.synchronize()


def test_energy_after_a_reset_counts_the_springs_of_the_new_pose():
    """HandSim.energy's spring term uses rest positions skinned on the current bones: an env reset to another
    wrist pose (points put at rest there) has the energy of a fresh model reset to that pose, not the spring
    energy of the distance to the old pose's rest positions (hundreds of J; issue 9's long run saw 266 J)."""
    away = np.array([0.0, 0.0, 0.0, 1.0])  # fingers up, palm facing +z: 90 degrees from PALM_UP
    obj_far = WRIST + np.array([0.0, 0.0, 1.0])

    def fresh_energy():
        model = HandBuilder("soft").finalize(1, "cpu")
        sim = HandSim(model, substeps=1)
        reset_all(sim, np.zeros(model.num_links), WRIST + 0.3, away, obj_far, np.zeros(3))
        return sim.energy()[0]

    model = HandBuilder("soft").finalize(1, "cpu")
    sim = HandSim(model, substeps=5)
    reset_all(sim, np.zeros(model.num_links), WRIST, PALM_UP, obj_far, np.zeros(3))
    for _ in range(4):
        sim.step()
    reset_all(sim, np.zeros(model.num_links), WRIST + 0.3, away, obj_far, np.zeros(3))
    assert sim.energy()[0] == pytest.approx(fresh_energy(), abs=1e-4)


def test_point_overlaps_match_trimesh_signed_distance():
    """Each soft point's overlap with the object (soft_pen: point radius minus the point's distance to the
    shape, 0 where apart) against trimesh's signed distance to a mesh of the shape, for all four shapes placed
    into the resting palm layer at random orientations: the points the kernel counts as touching, and their
    overlap, agree to the meshes' tessellation. This covers the kernel's skip of points beyond the object's
    bounding sphere (it must not lose a touching point, e.g. near a cube's corners)."""
    rng = np.random.default_rng(7)
    model = HandBuilder("soft").finalize(4, "cpu")
    model.set_object_shapes([0, 1, 2, 3])
    sim = HandSim(model, substeps=1)
    rest = settle_hand(sim)  # env 0's points; every env has the same hand at rest
    table, rp = model.objects.shapes, model.params.point_radius
    centre = rest[np.argmax(rest[:, 1])]  # a point on top of the palm-up layer
    obj_pos = np.array([centre + rng.normal(0, 0.01, 3) for _ in range(4)])
    q = rng.normal(size=(4, 4))
    obj_rot = q / np.linalg.norm(q, axis=1, keepdims=True)
    reset_all(sim, np.zeros(model.num_links), (0.0, 1.0, 0.0), PALM_UP, obj_pos, [0.0, 0.0, 0.0], obj_rot=obj_rot)
    pts = sim.state.soft_pos.numpy().copy()
    sim.step()
    got = sim.derived.soft_pen.numpy()
    for e, shape in enumerate(table[:4]):
        size = np.asarray(shape.size, float)
        if shape.name == "sphere":
            mesh = trimesh.creation.icosphere(subdivisions=4, radius=size[0])
        elif shape.name == "capsule":  # trimesh's capsule runs along z; ours along y
            mesh = trimesh.creation.capsule(height=2 * size[1], radius=size[0], count=[48, 48])
            mesh.apply_transform(trimesh.transformations.rotation_matrix(-math.pi / 2, [1, 0, 0]))
        else:  # cube and prism: boxes of half extents size
            mesh = trimesh.creation.box(extents=2 * size)
        R = quat_to_matrix(obj_rot[e])
        local = (pts[e] - obj_pos[e]) @ R  # world -> object frame
        _, dist, _ = trimesh.proximity.closest_point_naive(mesh, local)  # distance to the surface
        inside = ((local[:, None, :] - mesh.triangles[None, :, 0]) * mesh.face_normals[None]).sum(-1).max(1) < 0
        sd = np.where(inside, -dist, dist)  # convex: inside all face planes
        want = np.maximum(rp - sd, 0.0)
        clear = np.abs(rp - sd) > 3e-4  # away from the contact threshold by more than the tessellation
        assert (want[clear] > 0).sum() >= 5, f"{shape.name}: too few touching points for a check"
        assert np.array_equal(got[e][clear] > 0, want[clear] > 0), shape.name
        assert np.abs(got[e] - want).max() < 3e-4, shape.name
