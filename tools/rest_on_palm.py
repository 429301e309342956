"""Each shape set on the open, palm-up hand and left to rest under gravity for 0.5 s (`scenarios.press_start`):
the inside sensors that touch it, and its height, for the skeleton and the soft hand.

    python tools/rest_on_palm.py

Then, per inside sensor, the soft layer's height over it in the rest pose: the highest rest point (plus its
radius) within 8 mm of the sensor's outward normal line, against the sensors' 6 mm reach.

Found 2026-12-15 (TRAINING.md): with the sensors on the bones, on the soft hand a resting cube, capsule or prism
touched no inside sensor (the skeleton: 5-8), as it rests 8.8 mm higher on the palm's soft layer and the sensors
reach 6 mm; 14 of the 28 inside sensors lay under more layer than that. Since then the soft hand's sensors sit on
the layer (SensorSpec.on_soft_layer): this prints 4-8 touches for every shape.
"""
import numpy as np
import warp as wp

from warp_hand.evaluation import SHAPES
from warp_hand.model import HandBuilder
from warp_hand.scenarios import press_start, settle_hand
from warp_hand.sim import HandSim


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
    from warp_hand.model import SensorSpec

    b = HandBuilder("soft")
    on_bones = SensorSpec.load(b.spec)  # where assets/sensors.json puts them, before on_soft_layer
    h = on_bones.layer_heights(b.spec, b.soft, b.params.point_radius)[:28] * 1e3  # the 28 inside sensors first
    names = [b.spec.bone_names[k] for k in on_bones.bone[:28]]
    print("soft layer over each inside sensor on its bone [mm]:", ", ".join(f"{n} {x:.1f}" for n, x in zip(names, h)))
    print(f"reach {on_bones.radius * 1e3:.1f} mm; {int((h > on_bones.radius * 1e3).sum())} of 28 inside sensors on "
          f"the bones would lie under more layer than they reach through (median layer {np.median(h):.1f} mm); the "
          f"soft hand raises them onto the layer (SensorSpec.on_soft_layer)")


if __name__ == "__main__":
    main()
    layer_over_sensors()
