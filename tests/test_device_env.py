"""tools/device_env.sh's restore_banks: the banks an earlier call on a warm GPU machine recorded come back into a
fresh checkout's assets/handover/, and a committed bank of the same name is kept (session 45 lost a call without
them). Run in a scratch folder that stands in for the checkout."""
from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import pytest

ENV_SH = Path(__file__).resolve().parents[1] / "tools" / "device_env.sh"
pytestmark = pytest.mark.skipif(shutil.which("bash") is None, reason="device_env.sh is a bash script")


def _restore(checkout: Path, banks: Path) -> subprocess.CompletedProcess:
    return subprocess.run(["bash", "-c", f'source "{ENV_SH}" && BANKS_DIR="{banks}" restore_banks'],
                          cwd=checkout, capture_output=True, text=True)


def test_restore_banks_copies_the_missing_banks_and_keeps_the_committed_ones(tmp_path):
    checkout, banks = tmp_path / "checkout", tmp_path / "banks"
    (checkout / "warp_hand").mkdir(parents=True)
    (checkout / "assets" / "handover").mkdir(parents=True)
    banks.mkdir()
    (banks / "recorded.npz").write_bytes(b"recorded on the warm machine")
    (banks / "committed.npz").write_bytes(b"an older recording")
    (banks / "notes.txt").write_text("not a bank")
    (checkout / "assets" / "handover" / "committed.npz").write_bytes(b"the committed bank")
    res = _restore(checkout, banks)
    assert res.returncode == 0, res.stderr
    handover = checkout / "assets" / "handover"
    assert (handover / "recorded.npz").read_bytes() == b"recorded on the warm machine"
    assert (handover / "committed.npz").read_bytes() == b"the committed bank"
    assert not (handover / "notes.txt").exists()


def test_restore_banks_does_nothing_without_a_bank_folder(tmp_path):
    """A fresh machine (no earlier bank stage): no error, nothing copied (an unmatched glob is not a file)."""
    (tmp_path / "warp_hand").mkdir()
    (tmp_path / "assets" / "handover").mkdir(parents=True)
    res = _restore(tmp_path, tmp_path / "none")
    assert res.returncode == 0, res.stderr
    assert list((tmp_path / "assets" / "handover").iterdir()) == []
