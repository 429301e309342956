"""tools/sphere_probe.py: its two patches change what they say, for the run only."""
import numpy as np
import pytest
import torch
import warp as wp
from conftest import load_tool

from warp_hand.objects import ObjectTable


@pytest.fixture(scope="module")
def probe():
    return load_tool("sphere_probe")


def test_the_objects_are_resized_and_the_sphere_inertia_scaled_then_restored(probe):
    undo = probe.patch_sphere(0.03, 10.0, cube_half=0.03)
    try:
        sphere, cube = ObjectTable.load().shapes[:2]
    finally:
        undo()
    assert np.allclose(cube.size, 0.03) and np.allclose(cube.inertia, cube.mass * (2 * 0.03) ** 2 / 6)  # m a^2 / 6
    assert sphere.size[0] == 0.03
    np.testing.assert_allclose(sphere.inertia, 10.0 * 0.4 * sphere.mass * 0.03**2)  # 2/5 m r^2 of a solid ball
    again, cube = ObjectTable.load().shapes[:2]
    assert again.size[0] == 0.035 and np.allclose(again.inertia, 0.4 * again.mass * 0.035**2)
    assert np.allclose(cube.size, 0.025)


def test_the_brain_sees_a_cube_where_a_sphere_flies(probe):
    from train.curriculum import ShapeCurriculum
    from train.run import make_env

    env = make_env("proactive", 3, "cpu", 1, "skeleton", ShapeCurriculum(starts=(100, 100, 100), lesson=0), {}, None)
    assert (wp.to_torch(env.model.obj_shape) == 0).all()  # lesson 0: spheres only
    undo = probe.patch_seen_as_cube()
    try:
        env._observe()
        seen = env.get_observations()["policy"].clone()
    finally:
        undo()
    env._observe()
    plain = env.get_observations()["policy"]
    # the last six inputs: distance, shape id, one-hot shape
    assert (seen[:, -5] == 1).all() and (seen[:, -4:] == torch.tensor([0.0, 1.0, 0.0, 0.0])).all()
    assert (plain[:, -5] == 0).all() and (plain[:, -4:] == torch.tensor([1.0, 0.0, 0.0, 0.0])).all()
    assert (seen[:, :-5] == plain[:, :-5]).all()  # the rest is the same state
