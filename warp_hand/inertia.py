"""Inertia tensors of uniform solids (diagonal, about the centre of mass) [kg m^2]."""
import math

import numpy as np


def sphere_inertia(mass: float, radius: float) -> np.ndarray:
    return np.full(3, 0.4 * mass * radius**2)


def box_inertia(mass: float, half_extents) -> np.ndarray:
    x, y, z = half_extents
    return mass / 3.0 * np.array([y * y + z * z, x * x + z * z, x * x + y * y])


def capsule_inertia_y(mass: float, radius: float, length: float) -> np.ndarray:
    """Capsule along y: a cylinder of the given length with two hemispherical caps."""
    vc = math.pi * radius**2 * length
    vs = 4.0 / 3.0 * math.pi * radius**3
    mc = mass * vc / (vc + vs)
    ms = mass * vs / (vc + vs)
    i_axial = mc * radius**2 / 2.0 + ms * 2.0 * radius**2 / 5.0
    i_perp = mc * (length**2 / 12.0 + radius**2 / 4.0) + ms * (2.0 * radius**2 / 5.0 + length**2 / 4.0
                                                              + 3.0 * length * radius / 8.0)
    return np.array([i_perp, i_axial, i_perp])
