"""Locating and reading the model files in assets/ (installed as the package warp_hand.assets)."""
import json
from importlib import resources
from pathlib import Path


def asset_path(name: str) -> Path:
    """Path of a file in assets/, e.g. asset_path("hand.json")."""
    path = Path(str(resources.files("warp_hand.assets") / name))
    if not path.exists():
        raise FileNotFoundError(f"warp-hand asset {name!r} not found at {path}")
    return path


def load_json(name: str) -> dict:
    with open(asset_path(name)) as f:
        return json.load(f)
