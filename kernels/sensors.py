"""Touch sensors over (env, sensor): is the sensor sphere overlapping the object's exact shape?

Writes touch[e, s] (1 or 0) and per-env counts of active sensors by group (0 inside, 1 inside of
the thumb, 2 outside of the thumb) with atomic adds, the pattern of MuJoCo Warp's touch sensor.
"""
import warp as wp

from .geometry import shape_sdf


@wp.kernel
def touch_sensors(
    # model
    sensor_bone: wp.array(dtype=int),
    sensor_pos: wp.array(dtype=wp.vec3),
    sensor_group: wp.array(dtype=int),
    sensor_radius: float,
    obj_shape: wp.array(dtype=int),
    obj_size: wp.array(dtype=wp.vec3),
    # state in
    body_pos_in: wp.array2d(dtype=wp.vec3),
    body_rot_in: wp.array2d(dtype=wp.quat),
    obj_pos_in: wp.array(dtype=wp.vec3),
    obj_rot_in: wp.array(dtype=wp.quat),
    # out
    touch_out: wp.array2d(dtype=float),
    group_count_out: wp.array2d(dtype=int),
    seen_out: wp.array2d(dtype=float),
):
    """touch_out: (env, sensors); group_count_out: (env, 3), zeroed before the launch; seen_out: (env, sensors),
    set to 1 where a sensor touches and never cleared here (a latch: "touched at some substep since the
    environment last zeroed it", so that a decision sees an impact of a few substeps)."""
    e, s = wp.tid()
    b = sensor_bone[s]
    x = body_pos_in[e, b] + wp.quat_rotate(body_rot_in[e, b], sensor_pos[s])
    oq = obj_rot_in[e]
    xl = wp.quat_rotate(wp.quat_inverse(oq), x - obj_pos_in[e])
    if shape_sdf(obj_shape[e], obj_size[e], xl) < sensor_radius:
        touch_out[e, s] = 1.0
        seen_out[e, s] = 1.0
        wp.atomic_add(group_count_out, e, sensor_group[s], 1)
    else:
        touch_out[e, s] = 0.0
