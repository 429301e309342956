"""`warp-hand catch`: the files it writes, the glTF read back with pygltflib, the caught flag against an
independent check on the exported trajectory, and clear errors that leave nothing behind."""
import json

import numpy as np
import pytest
import torch

from warp_hand.cli import main
from warp_hand.policies import shipped_dir
from warp_hand.rotations import quat_to_matrix
from warp_hand.scenarios import PALM_CENTRE


class _Zero(torch.nn.Module):
    """A stand-in policy file (TorchScript, obs -> actions): the arm keeps its start pose."""

    def __init__(self, n: int):
        super().__init__()
        self.n = n
        self.w = torch.nn.Parameter(torch.zeros(1))

    def forward(self, x):
        return torch.zeros(x.shape[0], self.n) + 0.0 * self.w


@pytest.fixture(scope="module")
def policies(tmp_path_factory):
    d = tmp_path_factory.mktemp("policies")
    torch.jit.script(_Zero(7)).save(str(d / "reactive.pt"))
    return d


@pytest.fixture(scope="module")
def batch(policies, tmp_path_factory):
    out = tmp_path_factory.mktemp("catch") / "out"
    args = ["catch", "--policies", str(policies), "--meta", "heuristic", "--proactive", "heuristic", "--hand",
            "skeleton", "--throws", "4", "--videos", "1", "--fps", "30", "--out", str(out), "--no-progress"]
    assert main(args) == 0
    return out


def test_batch_writes_every_file(batch):
    names = {p.name for p in batch.iterdir()}
    assert names == {"frames.npz", "summary.json", "catch.glb", "catches.csv", "catch_000.mp4"}
    summary = json.loads((batch / "summary.json").read_text())
    assert summary["throws"] == 4 and summary["real_time_factor"] > 0
    lines = (batch / "catches.csv").read_text().strip().splitlines()
    assert len(lines) == 5 and lines[0].startswith("shape,")
    assert (batch / "catch_000.mp4").stat().st_size > 10_000


def _gltf_world(g, frame_values, node):
    """World matrix of a node from per-node local (t, r) of one frame, walking up the parents."""
    parent = {c: i for i, n in enumerate(g.nodes) for c in (n.children or [])}
    m = np.eye(4)
    while node is not None:
        t, r = frame_values[node]
        local = np.eye(4)
        local[:3, :3] = quat_to_matrix(r)
        local[:3, 3] = t
        m = local @ m
        node = parent.get(node)
    return m


def test_glb_reads_back_with_the_bones_frames_and_skinned_hand(batch):
    pygltflib = pytest.importorskip("pygltflib")
    g = pygltflib.GLTF2().load(str(batch / "catch.glb"))
    frames = np.load(batch / "frames.npz")
    T = len(frames["t"])
    skin = g.skins[0]
    assert len(skin.joints) == 4 + 19  # shoulder, elbow, wrist, hand and the 19 finger bones
    anim = g.animations[0]
    assert all(g.accessors[s.input].count == T for s in anim.samplers)
    assert len(anim.channels) == 2 * (len(skin.joints) + 1)  # translation + rotation per joint and the object
    blob = g.binary_blob()

    def read(idx, width):
        acc = g.accessors[idx]
        view = g.bufferViews[acc.bufferView]
        dtype = {5126: np.float32, 5123: np.uint16, 5125: np.uint32}[acc.componentType]
        a = np.frombuffer(blob, dtype=dtype, count=acc.count * width, offset=view.byteOffset + (acc.byteOffset or 0))
        return a.reshape(acc.count, width)

    # the local transforms of every node at a late frame, from the animation channels
    f = T - 1
    values = {i: [np.array(n.translation or [0, 0, 0], float), np.array(n.rotation or [0, 0, 0, 1], float)]
              for i, n in enumerate(g.nodes)}
    for ch in anim.channels:
        out = read(anim.samplers[ch.sampler].output, 3 if ch.target.path == "translation" else 4)
        values[ch.target.node][0 if ch.target.path == "translation" else 1] = out[f].astype(float)
    # the object node is where the simulation put the object
    obj_node = next(i for i, n in enumerate(g.nodes) if n.name == "object")
    assert np.allclose(_gltf_world(g, values, obj_node)[:3, 3], frames["obj_pos"][f, 0], atol=1e-5)
    # skinned vertices (glTF's skinning formula) against the hand skin posed independently from the
    # recorded joint angles and wrist pose (host forward kinematics + the skin's 2-bone blend)
    prim = g.meshes[0].primitives[0]
    V = read(prim.attributes.POSITION, 3).astype(float)
    J = read(prim.attributes.JOINTS_0, 4).astype(int)
    W = read(prim.attributes.WEIGHTS_0, 4).astype(float)
    ibm = read(skin.inverseBindMatrices, 16).reshape(-1, 4, 4).transpose(0, 2, 1)
    joint_m = np.stack([_gltf_world(g, values, j) @ ibm[k] for k, j in enumerate(skin.joints)])
    Vh = np.c_[V, np.ones(len(V))]
    posed = np.einsum("vk,vkij,vj->vi", W, joint_m[J], Vh)[:, :3]

    from warp_hand.asset_files import asset_path
    from warp_hand.model import HandBuilder, host_fk

    spec = HandBuilder("skeleton").spec
    sk = np.load(asset_path("skin.npz"))
    wp_, wr = frames["wrist_pos"][f, 0], frames["wrist_rot"][f, 0]
    Rw = quat_to_matrix(wr)
    rest_p, rest_q = host_fk(spec)
    now_p, now_q = host_fk(spec, frames["q"][f, 0])
    expect = np.zeros_like(sk["rest"])
    for j in range(2):
        b = sk["bones"][:, j]
        local = np.einsum("pji,pj->pi", np.stack([quat_to_matrix(q) for q in rest_q])[b], sk["rest"] - rest_p[b])
        Rb = np.stack([Rw @ quat_to_matrix(q) for q in now_q])[b]
        expect += sk["weights"][:, j, None] * (wp_ + now_p[b] @ Rw.T + np.einsum("pij,pj->pi", Rb, local))
    err = np.abs(posed[: len(expect)] - expect).max()
    assert err < 1e-4, f"skinned hand differs from the recorded pose by {err * 1e3:.3f} mm"


def test_caught_flag_agrees_with_the_exported_trajectory(batch):
    """Independent check: at the episode's end the object is within 12 cm of the palm centre and moves
    with the hand (relative speed under 0.5 m/s), from the recorded frames alone."""
    frames = np.load(batch / "frames.npz")
    rows = json.loads((batch / "summary.json").read_text())
    import csv

    with open(batch / "catches.csv") as fh:
        results = list(csv.DictReader(fh))
    assert rows["caught"] == sum(r["caught"] == "True" for r in results)
    t = frames["t"]
    for i, r in enumerate(results[: frames["q"].shape[1]]):
        k = int(np.searchsorted(t, float(r["episode_end_s"]) - 1e-9))
        k = min(max(k, 1), len(t) - 1)
        palm = [frames["wrist_pos"][j, i] + quat_to_matrix(frames["wrist_rot"][j, i]) @ PALM_CENTRE for j in (k - 1, k)]
        dist = np.linalg.norm(frames["obj_pos"][k, i] - palm[1])
        rel_v = np.linalg.norm((frames["obj_pos"][k, i] - frames["obj_pos"][k - 1, i]) - (palm[1] - palm[0])) / (
            t[k] - t[k - 1])
        held = dist < 0.12 and rel_v < 0.5
        assert held == (r["caught"] == "True"), (i, dist, rel_v, r["caught"])


@pytest.mark.parametrize("extra, message", [
    (["--shape", "banana"], "invalid choice"),
    (["--throw-from", "0", "1.5", "-2"], "must start in front of the character"),
    (["--speed", "0"], "horizontal speed must be within"),
    (["--proactive", "trained"], "no proactive_skeleton policy"),
    (["--meta", "trained"], "no timing policy"),
])
def test_bad_input_is_one_clear_error_and_writes_nothing(policies, tmp_path, capsys, extra, message):
    out = tmp_path / "out"
    with pytest.raises(SystemExit) as e:
        main(["catch", "--policies", str(policies), "--meta", "heuristic", "--proactive", "heuristic", "--hand",
              "skeleton", "--out", str(out), "--no-progress", *extra])
    assert e.value.code == 2
    assert message in capsys.readouterr().err
    assert not out.exists() and list(tmp_path.iterdir()) == []


def test_missing_and_mismatched_policy_files(tmp_path, capsys):
    with pytest.raises(SystemExit):
        main(["catch", "--policies", str(tmp_path), "--out", str(tmp_path / "o"), "--no-progress"])
    assert "no reactive policy" in capsys.readouterr().err
    torch.jit.script(_Zero(5)).save(str(tmp_path / "reactive.pt"))
    with pytest.raises(SystemExit):
        main(["catch", "--policies", str(tmp_path), "--meta", "heuristic", "--proactive", "heuristic",
              "--out", str(tmp_path / "o"), "--no-progress"])
    assert "gives (5,) actions, not (7,)" in capsys.readouterr().err
    assert not (tmp_path / "o").exists()


def test_unwritable_output_folder(policies, tmp_path, capsys):
    target = tmp_path / "file"
    target.write_text("x")
    with pytest.raises(SystemExit):
        main(["catch", "--policies", str(policies), "--out", str(target), "--no-progress"])
    assert "exists and is not a folder" in capsys.readouterr().err


def test_readme_main_command_with_the_shipped_brains(tmp_path, capsys):
    """README's main job (`warp-hand catch`, no arguments): the shipped reactive and soft-hand proactive brains
    on one throw, CPU, writing every file; with no timing.pt shipped, --meta auto says it uses the heuristic."""
    out = tmp_path / "catch-out"
    assert main(["catch", "--out", str(out), "--fps", "20", "--no-progress"]) == 0
    assert {p.name for p in out.iterdir()} == {"frames.npz", "summary.json", "catch.glb", "catch.mp4"}
    summary = json.loads((out / "summary.json").read_text())
    assert isinstance(summary["caught"], bool) and summary["real_time_factor"] > 0
    assert summary["meta"] == ("trained" if (shipped_dir() / "timing.pt").is_file() else "heuristic")
    if summary["meta"] == "heuristic":
        assert "no timing brain (timing.pt)" in capsys.readouterr().out
    assert (out / "catch.mp4").stat().st_size > 10_000
