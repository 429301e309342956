"""Checks of an environment's settings as a config file gives them (`"env": {...}`, `--env JSON`): names,
types and ranges, so that a bad value is one clear error naming the setting, before anything runs or is
written (issue 9).

Types come from each setting's default: a float takes a number (finite), an int an integer, a bool only
true/false, a tuple a list of as many numbers as the default (shape ids: one or more). Ranges come from the
config class's LIMITS.
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

from ..asset_files import HAND_KINDS


@dataclass(frozen=True)
class Limit:
    """Allowed values of a setting (of each element of a tuple). lo/hi inclusive unless lo_open;
    ordered: a (low, high) pair with low <= high; choices: the allowed strings."""

    lo: float | None = None
    hi: float | None = None
    lo_open: bool = False
    ordered: bool = False
    choices: tuple[str, ...] = ()

    def problem(self, value) -> str | None:
        """What the value should be, or None if it is allowed."""
        if self.choices:
            return None if value in self.choices else f"one of {', '.join(map(repr, self.choices))}"
        items = value if isinstance(value, tuple) else (value,)
        low = self.lo is not None and any(x <= self.lo if self.lo_open else x < self.lo for x in items)
        if low or (self.hi is not None and any(x > self.hi for x in items)):
            parts = ([f"{'>' if self.lo_open else '>='} {self.lo:g}"] if self.lo is not None else []) + (
                [f"<= {self.hi:g}"] if self.hi is not None else [])
            return " and ".join(parts)
        if self.ordered and len(items) == 2 and items[0] > items[1]:
            return "a (low, high) pair with low <= high"
        return None


POSITIVE = Limit(lo=0.0, lo_open=True)
NON_NEGATIVE = Limit(lo=0.0)
RANGE = Limit(lo=0.0, lo_open=True, ordered=True)  # a (low, high) pair of positive values
HANDS = Limit(choices=HAND_KINDS)
SHARE = Limit(0.0, 1.0)  # a share of the envs or throws


def _default(f: dataclasses.Field):
    if f.default is not dataclasses.MISSING:
        return f.default
    if f.default_factory is not dataclasses.MISSING:
        return f.default_factory()
    return None


def _typed(name: str, value, default):
    """value converted to the default's type, or a ValueError naming the setting."""
    def bad(want: str):
        return ValueError(f"setting {name!r} must be {want}, not {value!r}")

    if isinstance(default, bool):
        if not isinstance(value, bool):
            raise bad("true or false")
        return value
    if isinstance(default, (int, float)):
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise bad("a number")
        if isinstance(default, int) and not isinstance(value, int):
            raise bad("an integer")
        if not math.isfinite(value):
            raise bad("finite")
        return type(default)(value)
    if isinstance(default, str):
        if not isinstance(value, str):
            raise bad("a string")
        return value
    if isinstance(default, tuple):
        ids = bool(default) and all(isinstance(x, int) and not isinstance(x, bool) for x in default)
        want = "a list of one or more integers" if ids else f"a list of {len(default)} numbers"
        if not isinstance(value, (list, tuple)) or (len(value) != len(default) and not ids) or not value:
            raise bad(want)
        element = default[0] if ids else 0.0  # shape ids are integers, every other tuple holds floats
        try:
            return tuple(_typed(name, x, element) for x in value)
        except ValueError:
            raise bad(want) from None
    if isinstance(default, dict):
        if not isinstance(value, dict):
            raise bad("an object")
        return value
    return value


def check_settings(cls, overrides: dict | None) -> dict:
    """The overrides of config class cls, typed and range-checked (lists become tuples); a ValueError names
    the first bad or unknown setting."""
    fields = {f.name: f for f in dataclasses.fields(cls)}
    overrides = dict(overrides or {})
    bad = sorted(set(overrides) - set(fields))
    if bad:
        raise ValueError(f"unknown {cls.__name__} setting(s) {', '.join(bad)}; known: {', '.join(sorted(fields))}")
    limits = getattr(cls, "LIMITS", {})
    out = {}
    for name, value in overrides.items():
        value = _typed(name, value, _default(fields[name]))
        limit = limits.get(name)
        why = limit.problem(value) if limit is not None else None
        if why:
            raise ValueError(f"setting {name!r} must be {why}, not {value!r}")
        out[name] = value
    return out


def env_config(cls, overrides: dict | None, **given):
    """cls(**given) with the config file's "env" overrides; unknown names, wrong types and values out of range
    are errors (check_settings)."""
    return cls(**{**given, **check_settings(cls, overrides)})
