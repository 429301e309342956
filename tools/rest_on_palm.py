"""Each shape set on the open, palm-up hand and left to rest under gravity for 0.5 s (`scenarios.press_start`):
the inside sensors that touch it, and its height, for the skeleton and the soft hand.

    python tools/rest_on_palm.py

Then, per inside sensor, the soft layer's height over it in the rest pose: the highest rest point (plus its
radius) within 8 mm of the sensor's outward normal line, against the sensors' 6 mm reach.

Found 2026-12-15 (TRAINING.md): with the sensors on the bones, on the soft hand a resting cube, capsule or prism
touched no inside sensor (the skeleton: 5-8), as it rests 8.8 mm higher on the palm's soft layer and the sensors
reach 6 mm; 14 of the 28 inside sensors lay under more layer than that. Since then the soft hand's sensors sit on
the layer (SensorSpec.on_soft_layer): this prints 4-8 touches for every shape, and layer heights near 0.
"""
import numpy as np
import warp as wp

from warp_hand.model import HandBuilder
from warp_hand.scenarios import press_start, settle_hand
from warp_hand.sim import HandSim

SHAPES = ("sphere", "cube", "capsule", "prism")


def main() -> None:
    wp.config.log_level = wp.LOG_WARNING
    print(f"{'hand':9s} {'shape':8s} {'inside touches after 20, 120 .. 420 ms':36s} {'rest height [m]':>15s}")
    for hand in ("skeleton", "soft"):
        for shape in range(4):
            m = HandBuilder(hand).finalize(1, "cpu")
            m.set_object_shapes(np.array([shape]))
            sim = HandSim(m, substeps=20)
            settled = settle_hand(sim)
            press_start(sim, settled if m.num_points else None)
            counts = []
            for _ in range(25):  # 25 steps of 20 ms
                sim.step()
                counts.append(int(sim.derived.touch_count.numpy()[0, :2].sum()))
            print(f"{hand:9s} {SHAPES[shape]:8s} {str(counts[::5]):36s} {float(sim.state.obj_pos.numpy()[0, 1]):15.4f}")


def layer_over_sensors() -> None:
    from warp_hand.model import host_fk
    from warp_hand.rotations import quat_to_matrix

    m = HandBuilder("soft").finalize(1, "cpu")
    P, Q = host_fk(m.spec)
    R = np.stack([quat_to_matrix(q) for q in Q])
    rest, bones, pos = m.soft.rest, m.sensors.bone, np.asarray(m.sensors.pos)
    heights = []
    for s in range(len(bones)):
        b = bones[s]
        c = P[b] + R[b] @ pos[s]
        n = c - (P[b] + R[b] @ np.array([0.0, pos[s][1], 0.0]))
        n /= np.linalg.norm(n)
        d = rest - c
        along = d @ n
        near = (np.linalg.norm(d - along[:, None] * n, axis=1) < 0.008) & (along > -0.003)
        heights.append(float(along[near].max() + m.params.point_radius) if near.any() else 0.0)
    h = np.array(heights[:28]) * 1e3  # the 28 inside sensors come first
    names = [m.spec.bone_names[b] for b in bones[:28]]
    print("soft layer over each inside sensor [mm]:", ", ".join(f"{n} {x:.1f}" for n, x in zip(names, h)))
    print(f"reach {m.sensors.radius * 1e3:.1f} mm; {int((h > m.sensors.radius * 1e3).sum())} of 28 inside sensors "
          f"lie under more layer than they reach through (median layer {np.median(h):.1f} mm)")


if __name__ == "__main__":
    main()
    layer_over_sensors()
