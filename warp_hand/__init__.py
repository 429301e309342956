"""warp-hand: physics-based hand animation that learns to catch, on NVIDIA Warp."""

__version__ = "0.1.0"
