"""`warp-hand inspect` renders offscreen: a PNG that is not blank, a GIF of the press, clear errors."""
import subprocess
import sys

import numpy as np
import pytest

from warp_hand.cli import main


def _gl_available() -> str | None:
    """Render a sphere offscreen in a subprocess (a missing GL can crash VTK outright)."""
    code = ("import pyvista as pv; p = pv.Plotter(off_screen=True, window_size=(64, 64)); "
            "p.add_mesh(pv.Sphere()); p.screenshot(); print('ok')")
    try:
        r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    except subprocess.TimeoutExpired:
        return "offscreen rendering timed out"
    if r.returncode != 0 or "ok" not in r.stdout:
        return "no offscreen OpenGL here (pyvista/VTK could not render): " + (r.stderr.strip().splitlines() or [""])[-1]
    return None


GL = _gl_available()
needs_gl = pytest.mark.skipif(GL is not None, reason=GL or "")


@needs_gl
def test_offscreen_press_screenshot_is_not_blank(tmp_path, capsys):
    from PIL import Image

    out = tmp_path / "press.png"
    assert main(["inspect", "--scenario", "press", "--duration", "0.2", "--offscreen", "--out", str(out)]) == 0
    img = np.asarray(Image.open(out)).astype(float)
    assert img.shape[:2] == (768, 1024)
    assert img.std() > 10.0  # not a blank frame
    assert "1424 soft points" in capsys.readouterr().out
    assert not list(tmp_path.glob(".inspect-*"))  # written atomically, no leftovers


@needs_gl
def test_offscreen_press_gif(tmp_path):
    out = tmp_path / "press.gif"
    assert main(["inspect", "--scenario", "press", "--duration", "0.2", "--fps", "20", "--offscreen",
                 "--out", str(out)]) == 0
    from PIL import Image

    with Image.open(out) as im:
        assert im.n_frames >= 3


def test_bad_inspect_arguments_are_clear_errors(tmp_path, capsys):
    for argv, msg in [(["--offscreen", "--out", str(tmp_path / "x.jpg")], "must end in .png, .mp4 or .gif"),
                      (["--offscreen"], "--offscreen needs --out"),
                      (["--offscreen", "--out", "/nonexistent/dir/x.png"], "is not a writable folder"),
                      (["--offscreen", "--out", str(tmp_path / "x.png"), "--force", "-1"], "--force must be")]:
        with pytest.raises(SystemExit) as e:
            main(["inspect", *argv])
        assert e.value.code == 2
        assert msg in capsys.readouterr().err
    assert not list(tmp_path.iterdir())
