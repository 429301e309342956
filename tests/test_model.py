"""The hand model data of assets/ against the thesis tables and independent inertia references."""
import math

import numpy as np
import pytest
import trimesh

from warp_hand.model import HandBuilder
from warp_hand.objects import ObjectTable

TABLE_4_1 = {  # bone: (grams, cm)
    "Thumb1": (35, 4.92), "Thumb2": (24, 3.41), "Thumb3": (16, 2.21),
    "Index1": (72, 7.11), "Index2": (28, 4.39), "Index3": (16, 2.47), "Index4": (11, 1.73),
    "Middle1": (62, 6.90), "Middle2": (32, 4.76), "Middle3": (18, 2.91), "Middle4": (12, 1.85),
    "Ring1": (57, 5.75), "Ring2": (28, 4.45), "Ring3": (18, 2.94), "Ring4": (12, 1.93),
    "Little1": (57, 5.55), "Little2": (23, 3.46), "Little3": (12, 2.02), "Little4": (11, 1.76),
}


@pytest.fixture(scope="module")
def spec():
    return HandBuilder("skeleton").spec


def test_bones_match_table_4_1(spec):
    assert spec.bone_names == list(TABLE_4_1)
    for b, name in enumerate(spec.bone_names):
        grams, cm = TABLE_4_1[name]
        assert spec.body_mass[b] == pytest.approx(grams * 1e-3)
        assert spec.body_length[b] == pytest.approx(cm * 1e-2)


def test_dofs_of_section_4_1(spec):
    assert spec.num_links == 23
    per_joint = {}
    for n in spec.link_names:
        j = n.split(".")[0]
        per_joint[j] = per_joint.get(j, 0) + 1
    assert per_joint["TMC"] == 3 and per_joint["ThumbMCP"] == 1 and per_joint["ThumbIP"] == 1
    for f in ("Index", "Middle", "Ring", "Little"):
        assert per_joint[f + "MCP"] == 2 and per_joint[f + "PIP"] == 1 and per_joint[f + "DIP"] == 1
    assert per_joint["LittleCMC"] == 2
    assert not any(j in per_joint for j in ("IndexCMC", "MiddleCMC", "RingCMC"))  # fixed
    # DIP targets follow 2/3 of PIP
    for f in ("Index", "Middle", "Ring", "Little"):
        dip = spec.link_index(f + "DIP.x")
        assert spec.link_coupled_to[dip] == spec.link_index(f + "PIP.x")
        assert spec.link_coupling_ratio[dip] == pytest.approx(2.0 / 3.0)
    assert spec.link_qmax[spec.link_index("IndexPIP.x")] == pytest.approx(math.radians(130))
    assert spec.link_qmax[spec.link_index("IndexDIP.x")] == pytest.approx(math.radians(87))
    assert len(spec.actions) == 17  # Table 5.1


def test_pd_gains_scale_with_bone_mass(spec):
    for k, name in enumerate(spec.link_names):
        b = spec.link_body[k]
        if b < 0:  # first DOF of a multi-DOF joint: the gains of the bone it moves
            b = spec.link_body[k + 1] if spec.link_body[k + 1] >= 0 else spec.link_body[k + 2]
        assert spec.link_kp[k] == pytest.approx(331.293 * spec.body_mass[b])
        assert spec.link_kd[k] == pytest.approx(7.098 * spec.body_mass[b])


def test_capsule_inertia_matches_trimesh(spec):
    for b in range(spec.num_bones):
        m, r, L = spec.body_mass[b], spec.body_radius[b], spec.body_length[b]
        # trimesh's capsule is along z; at counts above 32 its mesh comes out short (merged vertices)
        mesh = trimesh.creation.capsule(height=L, radius=r, count=[32, 32])
        assert mesh.extents[2] == pytest.approx(L + 2 * r, abs=1e-9)
        mesh.density = m / mesh.volume
        ref = np.sort(np.diag(mesh.moment_inertia))
        ours = np.sort(spec.body_inertia[b])
        assert np.allclose(ours, ref, rtol=1e-2), spec.bone_names[b]  # the inscribed facets are up to 0.7% low


def test_objects_fit_the_hand_and_have_trimesh_inertia():
    table = ObjectTable.load()
    assert [s.name for s in table.shapes] == ["sphere", "cube", "capsule", "prism"]
    meshes = {
        "sphere": lambda s: trimesh.creation.icosphere(subdivisions=5, radius=s.size[0]),
        "cube": lambda s: trimesh.creation.box(extents=2 * s.size),
        "prism": lambda s: trimesh.creation.box(extents=2 * s.size),
        "capsule": lambda s: trimesh.creation.capsule(height=2 * s.size[1], radius=s.size[0], count=[32, 32]),
    }
    for s in table.shapes:
        mesh = meshes[s.name](s)
        if s.name == "capsule":  # trimesh's capsule is along z, ours along y
            mesh.apply_transform(trimesh.transformations.rotation_matrix(math.pi / 2, [1, 0, 0]))
        mesh.density = s.mass / mesh.volume
        assert np.allclose(np.diag(mesh.moment_inertia), s.inertia, rtol=1e-2), s.name  # facets
        extent = mesh.extents.max()
        assert extent <= 0.10, f"{s.name} is {extent * 100:.1f} cm long: too big for the hand to cover"
        assert 0.03 <= s.mass <= 0.2
