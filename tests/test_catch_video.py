"""The catch video's camera (warp_hand.catch_video.camera_for) keeps the arm, the hand and the object's approach
inside the picture, clear of the colour bar and the caption. Checked with VTK's own camera, which draws it."""
import numpy as np
import pytest

from warp_hand.arm import ArmSpec
from warp_hand.catch_video import ASPECT, FIT, VIEW_ANGLE, camera_for, framed_points
from warp_hand.model import HandBuilder

vtk = pytest.importorskip("vtkmodules.vtkRenderingCore")


def reach_frames(arm: ArmSpec, start: np.ndarray, end: np.ndarray, T: int = 30) -> dict:
    """An arm that swings from joint angles start to end while an object flies into the hand's final position."""
    s = np.linspace(0.0, 1.0, T)
    arm_q = start[None] + s[:, None] * (end - start)[None]
    wrist = [arm.fk(q) for q in arm_q]
    wrist_pos = np.stack([w[0] for w in wrist])[:, None]
    wrist_rot = np.stack([w[1] for w in wrist])[:, None]
    palm = wrist_pos[-1, 0]
    obj = palm[None] + (1.0 - s)[:, None] * np.array([0.0, 0.4, 2.0])[None]  # from 2 m in front, above
    return {"t": s, "arm_q": arm_q[:, None], "wrist_pos": wrist_pos, "wrist_rot": wrist_rot,
            "q": np.zeros((T, 1, 23)), "obj_pos": obj[:, None]}


def vtk_picture(camera, points: np.ndarray) -> np.ndarray:
    """Normalized device coordinates (n, 2) of points in VTK's camera (position, focal point, view up)."""
    c = vtk.vtkCamera()
    c.SetPosition(*camera[0])
    c.SetFocalPoint(*camera[1])
    c.SetViewUp(*camera[2])
    c.SetViewAngle(VIEW_ANGLE)
    c.SetClippingRange(0.01, 100.0)
    m = c.GetCompositeProjectionTransformMatrix(ASPECT, -1.0, 1.0)
    M = np.array([[m.GetElement(i, j) for j in range(4)] for i in range(4)])
    h = np.hstack([points, np.ones((len(points), 1))]) @ M.T
    assert (h[:, 3] > 0).all()  # in front of the camera
    return h[:, :2] / h[:, 3:]


@pytest.mark.parametrize("end", [[0.3, -0.8, 0.2, 1.6, 0.0, 0.2, 0.0],  # the hand raised before the body
                                 [-1.2, -0.2, 0.6, 0.4, 0.3, 0.0, 0.3]])  # swung out to the side and back
def test_the_camera_frames_the_whole_reach(end):
    arm = ArmSpec.load()
    spec = HandBuilder("soft").spec
    start = np.zeros(7)
    frames = reach_frames(arm, start, np.array(end))
    pts = framed_points(frames, 0, arm, spec)
    assert len(pts) > 19 * 8  # the bones of several frames, the arm's joints and the object
    cam = camera_for(frames, 0, arm, spec)
    xy = vtk_picture(cam, pts)
    assert xy[:, 0].min() >= -FIT["left"] and xy[:, 0].max() <= FIT["right"], (xy.min(0), xy.max(0))
    assert xy[:, 1].min() >= -FIT["bottom"] and xy[:, 1].max() <= FIT["top"], (xy.min(0), xy.max(0))
    # and not from far away: the reach spans at least half of the picture's height or of its width
    span = xy.max(0) - xy.min(0)
    assert max(span[0] / (FIT["left"] + FIT["right"]), span[1] / (FIT["bottom"] + FIT["top"])) > 0.5, span
