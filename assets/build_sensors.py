"""Writes the 35 touch sensors of Figure 5.4 into assets/sensors.json.

    python assets/build_sensors.py

Each sensor is a sphere bound to a bone: centre on the bone's surface at a fraction `t` of its
length, on the palm side (bone frame +z, the side a finger flexes toward) for the 28 inside
sensors, on the back (-z) and outer side (-x) of the thumb for the 7 outside ones. The radius (6 mm)
is the reach beyond the surface. On the soft hand the model raises each sensor along its normal onto
the soft layer's rest surface (`SensorSpec.on_soft_layer` in warp_hand/model.py): the layer is up to
13 mm thick over the palm, and sensors left on the bones missed an object lying in the soft palm.
"""
from __future__ import annotations

import json
import math
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
RADIUS = 0.006  # [m]

INSIDE = (
    [("Index1", 0.35), ("Index1", 0.75), ("Middle1", 0.35), ("Middle1", 0.75), ("Ring1", 0.35), ("Ring1", 0.75),
     ("Little1", 0.35), ("Little1", 0.75)]  # palm: 8
    + [(f + "2", t) for f in ("Index", "Middle", "Ring", "Little") for t in (0.3, 0.75)]  # proximal phalanges: 8
    + [(f + k, 0.55) for f in ("Index", "Middle", "Ring", "Little") for k in "34"]  # middle and distal: 8
    + [("Thumb1", 0.3), ("Thumb1", 0.75), ("Thumb2", 0.5), ("Thumb3", 0.55)]  # inside of the thumb: 4
)
OUTSIDE = [("Thumb1", 0.3, 0.0), ("Thumb1", 0.75, 0.0), ("Thumb1", 0.55, -90.0), ("Thumb2", 0.3, 0.0),
           ("Thumb2", 0.75, -90.0), ("Thumb3", 0.4, 0.0), ("Thumb3", 0.8, -90.0)]  # angle from the back (-z)


def main(out: Path = HERE / "sensors.json") -> int:
    sys.path.insert(0, str(HERE.parent))
    from warp_hand.model import load_hand_spec

    spec = load_hand_spec()
    sensors = []
    for bone, t in INSIDE:
        b = spec.bone_names.index(bone)
        r = float(spec.body_radius[b])
        sensors.append({"bone": bone, "pos": [0.0, round(t * float(spec.body_length[b]), 5), round(r, 5)],
                        "group": "thumb_inside" if bone.startswith("Thumb") else "inside"})
    for bone, t, ang in OUTSIDE:
        b = spec.bone_names.index(bone)
        r = float(spec.body_radius[b])
        a = math.radians(ang)  # 0: straight out of the back (-z); -90: the outer side (-x)
        sensors.append({"bone": bone, "pos": [round(r * math.sin(a), 5), round(t * float(spec.body_length[b]), 5),
                                              round(-r * math.cos(a), 5)], "group": "outside"})
    doc = {"about": "Touch sensors (thesis Figure 5.4): spheres bound to bones; pos in the bone's frame [m]. Groups: "
                    "inside (24, palm and fingers), thumb_inside (4; together the 28 inside sensors), outside (7, "
                    "on the back and outer side of the thumb). Built by assets/build_sensors.py.",
           "radius": RADIUS, "sensors": sensors}
    out.write_text(json.dumps(doc, indent=1) + "\n")
    print(f"wrote {out}: {len(sensors)} sensors")
    return 0


if __name__ == "__main__":
    sys.exit(main())
