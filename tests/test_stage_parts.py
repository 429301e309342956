"""tools/stage_parts.sh: the device staging re-split into parts, and the install.sh it writes, on a fake staging
(a small Warp-like archive in thirds and two wheels) in a scratch git repository."""
from __future__ import annotations

import io
import lzma
import os
import shutil
import subprocess
import sys
import tarfile
import zipfile
from pathlib import Path

import pytest

SCRIPT = Path(__file__).resolve().parents[1] / "tools" / "stage_parts.sh"
pytestmark = pytest.mark.skipif(shutil.which("xz") is None or shutil.which("git") is None,
                                reason="stage_parts.sh needs xz and git")


def _archive() -> bytes:
    """A tar.xz of a package named warp (init() and __version__) and 3 kB of noise, so that it splits."""
    buf = io.BytesIO()
    with tarfile.open(fileobj=buf, mode="w") as tar:
        for name, data in (("warp/__init__.py", b"__version__ = '0.0.test'\ndef init():\n    pass\n"),
                           ("warp/noise.bin", os.urandom(3000))):
            info = tarfile.TarInfo(name)
            info.size = len(data)
            tar.addfile(info, io.BytesIO(data))
    return lzma.compress(buf.getvalue())


def _wheel(path: Path, name: str) -> None:
    with zipfile.ZipFile(path / f"{name}-0.1-py3-none-any.whl", "w") as z:
        z.writestr(f"{name}/__init__.py", "VALUE = 1\n")
        z.writestr(f"{name}-0.1.dist-info/METADATA", f"Metadata-Version: 2.1\nName: {name}\nVersion: 0.1\n")
        z.writestr(f"{name}-0.1.dist-info/WHEEL",
                   "Wheel-Version: 1.0\nGenerator: test\nRoot-Is-Purelib: true\nTag: py3-none-any\n")
        z.writestr(f"{name}-0.1.dist-info/RECORD", "")


def _env() -> dict:
    env = dict(os.environ)
    env["PATH"] = f"{Path(sys.executable).parent}{os.pathsep}{env['PATH']}"  # python3 is this interpreter, with pip
    env.pop("PYTHONPATH", None)
    return env


def test_stage_parts_splits_the_staging_and_its_install_sh_puts_it_together(tmp_path):
    repo = tmp_path / "repo"
    repo.mkdir()
    subprocess.run(["git", "init", "-q", str(repo)], check=True)
    d = repo / ".devpkgs"
    archive = _archive()
    third = len(archive) // 3 + 1
    for sub, i in (("a", 0), ("c", 1), ("b", 2)):  # the layout of sessions 23-45 (tools/stage_thirds.sh)
        (d / sub).mkdir(parents=True)
        (d / sub / f"warp.part{i:02d}").write_bytes(archive[i * third:(i + 1) * third])
    (d / "b" / "wheels").mkdir()
    (d / "b" / "install.sh").write_text("exit 1\n")  # the old one: replaced
    _wheel(d / "b" / "wheels", "fakeone")
    (d / "d").mkdir()
    _wheel(d / "d", "faketwo")
    cap_mb = 0.0015  # 1,500 bytes a piece
    out = subprocess.run(["bash", str(SCRIPT), str(cap_mb)], cwd=repo, env=_env(), capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    k = -(-len(archive) // 1500)
    assert sorted(p.name for p in d.iterdir()) == [f"p{i}" for i in range(1, k + 1)] + ["w"]
    pieces = [d / f"p{i}" / f"warp.part{i - 1:02d}" for i in range(1, k + 1)]
    assert all(p.stat().st_size <= 1500 for p in pieces)
    assert b"".join(p.read_bytes() for p in pieces) == archive
    assert sorted(p.name for p in (d / "w").iterdir()) == [
        "fakeone-0.1-py3-none-any.whl", "faketwo-0.1-py3-none-any.whl", "install.sh"]
    assert f'call {k + 1}: carry [".devpkgs/w"]' in out.stdout

    # the lent machine: calls 1..k copied the pieces to the staging folder; a stale piece of an older staging
    # (a number past k) is left out of the join
    staged, site = tmp_path / "devpkgs", tmp_path / "site"
    staged.mkdir()
    for p in pieces:
        shutil.copy(p, staged)
    (staged / f"warp.part{k:02d}").write_bytes(b"not part of this staging")
    env = {**_env(), "WARP_HAND_DEVPKGS": str(staged), "WARP_HAND_SITE": str(site)}
    run = subprocess.run(["bash", str(d / "w" / "install.sh")], env=env, capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    assert "stage: warp 0.0.test ready in" in run.stdout
    assert (site / "warp" / "noise.bin").stat().st_size == 3000
    assert (site / "fakeone" / "__init__.py").exists() and (site / "faketwo" / "__init__.py").exists()

    # a fresh machine without one of the pieces: a clear error, nothing joined
    (staged / "warp.part01").unlink()
    run = subprocess.run(["bash", str(d / "w" / "install.sh")], env=env, capture_output=True, text=True)
    assert run.returncode == 3 and "warp.part01 is not on this machine" in run.stderr


def test_stage_parts_refuses_a_cap_that_is_not_a_positive_number(tmp_path):
    subprocess.run(["git", "init", "-q", str(tmp_path)], check=True)
    (tmp_path / ".devpkgs" / "a").mkdir(parents=True)
    (tmp_path / ".devpkgs" / "a" / "warp.part00").write_bytes(_archive())
    _wheel(tmp_path / ".devpkgs" / "a", "fakeone")
    out = subprocess.run(["bash", str(SCRIPT), "zero"], cwd=tmp_path, env=_env(), capture_output=True, text=True)
    assert out.returncode == 2 and "CAP_MB must be a positive number" in out.stderr
    left = sorted(p.name for p in (tmp_path / ".devpkgs" / "a").iterdir())
    assert left == ["fakeone-0.1-py3-none-any.whl", "warp.part00"]  # nothing was moved
