"""Touch sensors (Figure 5.4): 35 spheres on the bones; overlap with the object's exact shape."""
import numpy as np

from warp_hand.model import SENSOR_GROUPS, HandBuilder, host_fk
from warp_hand.rotations import quat_to_matrix
from warp_hand.scenarios import reset_all
from warp_hand.sim import HandSim


def test_sensor_layout_of_figure_5_4():
    sensors = HandBuilder("skeleton").sensors
    groups = [SENSOR_GROUPS[g] for g in sensors.group]
    assert len(groups) == 35
    assert groups.count("inside") + groups.count("thumb_inside") == 28
    assert groups.count("thumb_inside") >= 2 and groups.count("outside") == 7
    spec = HandBuilder("skeleton").spec
    thumb = {spec.bone_names.index(n) for n in ("Thumb1", "Thumb2", "Thumb3")}
    assert all(b in thumb for b, g in zip(sensors.bone, groups) if g in ("outside", "thumb_inside"))


def test_each_sensor_fires_exactly_when_the_object_overlaps_it():
    """Env 2k puts a sphere's surface 0.8 radius from sensor k (must fire), env 2k+1 at 1.2 radius (must not);
    the sphere comes from outside the hand along the line from the bone axis through the sensor."""
    for shape in ("sphere", "cube", "capsule", "prism"):
        builder = HandBuilder("skeleton")
        sensors = builder.sensors
        n = 2 * sensors.num_sensors
        model = builder.finalize(n, "cpu")
        obj = builder.objects.by_name(shape)
        model.set_object_shapes(np.full(n, obj.id))
        sim = HandSim(model, substeps=1)
        pos, rot = host_fk(model.spec)
        # the object's extent toward the sensor: the radius of the sphere and capsule (its axis, local y, lies
        # across), the half extent along local z of the boxes (a face points at the sensor)
        half = obj.size[2] if shape in ("cube", "prism") else obj.size[0]
        centres = np.zeros((n, 3))
        rots = np.tile([0.0, 0.0, 0.0, 1.0], (n, 1))
        for k in range(sensors.num_sensors):
            b = sensors.bone[k]
            R = quat_to_matrix(rot[b])
            x = pos[b] + R @ sensors.pos[k]
            axis_pt = pos[b] + R @ np.array([0.0, sensors.pos[k][1], 0.0])
            out = (x - axis_pt) / np.linalg.norm(x - axis_pt)
            for j, f in enumerate((0.8, 1.2)):
                centres[2 * k + j] = x + out * (half + f * sensors.radius)
                if shape != "sphere":  # turn the object so that its local +z points back at the sensor
                    z = -out
                    xa = np.cross([0.0, 1.0, 0.0], z) if abs(z[1]) < 0.9 else np.cross([1.0, 0.0, 0.0], z)
                    xa /= np.linalg.norm(xa)
                    from warp_hand.rotations import quat_from_matrix

                    rots[2 * k + j] = quat_from_matrix(np.stack([xa, np.cross(z, xa), z], 1))
        reset_all(sim, np.zeros(model.num_links), [0, 0, 0], [0, 0, 0, 1.0], centres, [0, 0, 0], obj_rot=rots)
        sim.step()
        touch = sim.derived.touch.numpy()
        for k in range(sensors.num_sensors):
            assert touch[2 * k, k] == 1.0, (shape, k)
            assert touch[2 * k + 1, k] == 0.0, (shape, k)
        counts = sim.derived.touch_count.numpy()
        for e in range(n):
            g = np.bincount(sensors.group[touch[e] > 0], minlength=3)
            assert np.array_equal(counts[e], g)


def test_an_object_lying_in_the_palm_touches_inside_sensors_on_both_hands():
    """A cube set on the open palm-up hand and left to rest for 0.2 s touches inside sensors of the skeleton
    and of the soft hand alike. (With the sensors on the bones, the soft layer held it 8.8 mm up, beyond their
    6 mm reach, and it touched none: the soft hand's sensors sit on the layer's rest surface now.)"""
    from warp_hand.scenarios import press_start, settle_hand

    touched = {}
    for hand in ("skeleton", "soft"):
        model = HandBuilder(hand).finalize(1, "cpu")
        model.set_object_shapes(np.array([1]))  # the cube
        sim = HandSim(model, substeps=20)
        settled = settle_hand(sim)
        press_start(sim, settled if model.num_points else None)
        for _ in range(10):
            sim.step()
        touched[hand] = int(sim.derived.touch_count.numpy()[0, :2].sum())
    assert touched["skeleton"] >= 3 and touched["soft"] >= 3, touched


def test_soft_hand_sensors_are_raised_onto_the_layer_along_their_normals():
    skeleton, soft = HandBuilder("skeleton").sensors, HandBuilder("soft").sensors
    lift = soft.pos - skeleton.pos
    out = skeleton.pos * np.array([1.0, 0.0, 1.0])
    out /= np.linalg.norm(out, axis=1, keepdims=True)
    height = (lift * out).sum(1)
    assert np.allclose(lift, height[:, None] * out, atol=1e-9)  # along the outward normal only
    assert height.min() >= 0.0 and (height[:8] > 0.006).all()  # the palm's 8 lie under 8-13 mm of layer
    assert height.max() < 0.02
