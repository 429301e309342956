"""Locating and reading the model files in assets/ (installed as the package warp_hand.assets)."""
import json
from importlib import resources
from pathlib import Path

# The hands HandBuilder builds: the thesis's soft hand, its bones alone (Section 6.5), and the soft hand whose
# lumbricales reach over the heel of the palm (assets/build_muscles.py); the soft ones' muscle layer files.
HAND_KINDS = ("soft", "skeleton", "soft_heel")
MUSCLE_FILES = {"soft": "muscles.npz", "soft_heel": "muscles_heel.npz"}


def asset_path(name: str) -> Path:
    """Path of a file in assets/, e.g. asset_path("hand.json")."""
    path = Path(str(resources.files("warp_hand.assets") / name))
    if not path.exists():
        raise FileNotFoundError(f"warp-hand asset {name!r} not found at {path}")
    return path


def load_json(name: str) -> dict:
    with open(asset_path(name)) as f:
        return json.load(f)
