"""tools/device_slim.sh: reports/ leaves the checkout for the GPU calls (the tree outgrew the device's 64 MiB in session
52) and comes back byte for byte; the checkpoints the device scripts name stay. Run in a scratch git checkout."""
from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import pytest

SLIM = Path(__file__).resolve().parents[1] / "tools" / "device_slim.sh"
pytestmark = pytest.mark.skipif(shutil.which("bash") is None or shutil.which("git") is None,
                                reason="device_slim.sh is a bash script over git")

FILES = {
    "reports/gpu-a/checkpoints/named.pt": b"an init the device scripts name",
    "reports/gpu-a/checkpoints/other.pt": b"an older checkpoint",
    "reports/gpu-b/seeds/seeds_s1.json": b'{"held": 0.7}',
    "reports/untracked.txt": b"not committed, still sent",
    "assets/handover/bank.npz": b"a bank outside reports",
}


def _checkout(root: Path) -> Path:
    top = root / "checkout"
    (top / "tools").mkdir(parents=True)
    (top / "tools" / "device_s15.sh").write_text("INIT=${INIT:-reports/gpu-a/checkpoints/named.pt}\n")
    (top / "tools" / "device_env.sh").write_text("# nothing named here\n")
    for rel, data in FILES.items():
        (top / rel).parent.mkdir(parents=True, exist_ok=True)
        (top / rel).write_bytes(data)
    subprocess.run(["git", "init", "-q"], cwd=top, check=True)
    subprocess.run(["git", "add", "tools", "assets", "reports/gpu-a", "reports/gpu-b"], cwd=top, check=True)
    return top


def _slim(top: Path, *args: str, keep: str = "") -> subprocess.CompletedProcess:
    env = {"PATH": "/usr/bin:/bin", "HOME": str(top), "KEEP": keep}
    return subprocess.run(["bash", str(SLIM), *args], cwd=top, capture_output=True, text=True, env=env)


def test_out_moves_reports_but_the_named_checkpoints_and_back_restores_them(tmp_path):
    top, hold = _checkout(tmp_path), tmp_path / "hold"
    res = _slim(top, "out", str(hold))
    assert res.returncode == 0, res.stderr
    assert (top / "reports/gpu-a/checkpoints/named.pt").exists()
    assert (top / "assets/handover/bank.npz").exists()
    for rel in ("reports/gpu-a/checkpoints/other.pt", "reports/gpu-b/seeds/seeds_s1.json", "reports/untracked.txt"):
        assert not (top / rel).exists()
        assert (hold / rel).read_bytes() == FILES[rel]
    assert not (top / "reports/gpu-b").exists()  # emptied folders go too
    assert "moved 3 files" in res.stdout
    res = _slim(top, "back", str(hold))
    assert res.returncode == 0, res.stderr
    for rel, data in FILES.items():
        assert (top / rel).read_bytes() == data
    assert not hold.exists() or not any(p.is_file() for p in hold.rglob("*"))
    status = subprocess.run(["git", "status", "--porcelain"], cwd=top, capture_output=True, text=True, check=True)
    assert "D " not in status.stdout and "?? reports/untracked.txt" in status.stdout  # nothing deleted


def test_keep_names_more_files_to_leave_in(tmp_path):
    top, hold = _checkout(tmp_path), tmp_path / "hold"
    res = _slim(top, "out", str(hold), keep="reports/gpu-a/checkpoints/other.pt")
    assert res.returncode == 0, res.stderr
    assert (top / "reports/gpu-a/checkpoints/other.pt").exists()
    assert "moved 2 files" in res.stdout


def test_out_refuses_a_hold_in_use_and_back_refuses_to_overwrite(tmp_path):
    top, hold = _checkout(tmp_path), tmp_path / "hold"
    assert _slim(top, "out", str(hold)).returncode == 0
    again = _slim(top, "out", str(hold))
    assert again.returncode == 2 and "already holds files" in again.stderr
    (top / "reports/gpu-b/seeds").mkdir(parents=True)
    (top / "reports/gpu-b/seeds/seeds_s1.json").write_bytes(b"written meanwhile")
    back = _slim(top, "back", str(hold))
    assert back.returncode == 2 and "reports/gpu-b/seeds/seeds_s1.json" in back.stderr
    assert (hold / "reports/gpu-a/checkpoints/other.pt").exists()  # nothing moved
    assert (top / "reports/gpu-b/seeds/seeds_s1.json").read_bytes() == b"written meanwhile"


def test_no_command_is_a_usage_error(tmp_path):
    res = _slim(_checkout(tmp_path), "sideways")
    assert res.returncode == 2 and "usage" in res.stderr
