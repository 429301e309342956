"""The thrown objects of assets/objects.json: shape ids, sizes, masses and inertias."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .asset_files import load_json
from .inertia import box_inertia, capsule_inertia_y, sphere_inertia


@dataclass
class ObjectShape:
    id: int
    name: str
    size: np.ndarray  # sphere (r, 0, 0); cube/prism half extents; capsule (r, half_length, 0) [m]
    mass: float  # [kg]
    inertia: np.ndarray  # body-frame diagonal about the centre [kg m^2]


@dataclass
class ObjectTable:
    shapes: list[ObjectShape]

    @classmethod
    def load(cls, doc: dict | None = None) -> ObjectTable:
        doc = doc if doc is not None else load_json("objects.json")
        shapes = []
        for i, s in enumerate(doc["shapes"]):
            if s["id"] != i:
                raise ValueError(f"objects.json: shape ids must be 0, 1, 2, ... in order (got {s['id']} at {i})")
            m = float(s["mass"])
            kind = s["name"]
            if kind == "sphere":
                size = np.array([s["radius"], 0.0, 0.0])
                inertia = sphere_inertia(m, s["radius"])
            elif kind in ("cube", "prism"):
                size = np.array(s["half_extents"], dtype=float)
                inertia = box_inertia(m, size)
            elif kind == "capsule":
                size = np.array([s["radius"], s["half_length"], 0.0])
                inertia = capsule_inertia_y(m, s["radius"], 2.0 * s["half_length"])
            else:
                raise ValueError(f"objects.json: unknown shape {kind!r}")
            shapes.append(ObjectShape(i, kind, size, m, inertia))
        if [s.name for s in shapes] != ["sphere", "cube", "capsule", "prism"]:
            raise ValueError("objects.json must list sphere, cube, capsule, prism as ids 0..3 (kernel shape ids)")
        return cls(shapes)

    def by_name(self, name: str) -> ObjectShape:
        for s in self.shapes:
            if s.name == name:
                return s
        raise ValueError(f"unknown shape {name!r}; known: {self.describe()}")

    def describe(self) -> str:
        return ", ".join(f"{s.id}={s.name}" for s in self.shapes)
