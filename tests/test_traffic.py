"""kernels/traffic.py: the per-kernel memory traffic of a substep, per env."""
from warp_hand.kernels.traffic import substep_traffic


def test_traffic_per_env_does_not_depend_on_the_env_count():
    a, b = substep_traffic(soft=False, num_envs=3), substep_traffic(soft=False, num_envs=8)
    assert a == b
    kernels = {"hand_kinematics", "bone_object_contact", "touch_sensors", "object_step", "hand_dynamics",
               "wrist_step", "process_targets"}
    assert set(a) == kernels  # every launch of a skeleton substep (and the targets), no other
    for r in a.values():
        assert r["read"] > 0 and r["write"] > 0 and r["launches"] >= 1


def test_the_soft_layer_dominates_the_soft_substep():
    t = substep_traffic(soft=True, num_envs=2)
    total = sum(r["read"] + r["write"] for r in t.values())
    soft = sum(t[k]["read"] + t[k]["write"] for k in ("soft_predict", "soft_integrate"))
    # 1,424 points: positions, velocities, predicted velocity, normal, depth, force (vec3/float, 4 B)
    assert soft > 0.6 * total and total > 1424 * 3 * 4 * 8
