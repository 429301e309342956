"""Recorded hand-overs: the proactive brain's first state in the whole pipeline, replayed as the proactive
environment's throws (ProactiveConfig.handover_bank).

The proactive environment's own throws are a parametric guess at what the pipeline hands over (speed, cone,
disc, the hand's tilt); `warp-hand handover --record FILE` writes what it did hand over, per throw: the
object's shape, the wrist's world rotation, the object's position and velocity relative to the palm centre
(the velocity minus the palm's over the last arm tick; the object's own where the arm stops when the proactive
brain starts, `--arm still`), its rotation and angular velocity, all in world axes,
and whether the pipeline held it. A ProactiveEnv with a bank sets each new episode's hand and object from a
draw among the bank's entries of the shape its curriculum chose, with the palm centre where its own throws
put it. What a bank leaves out: the wrist stands still (in the pipeline the arm goes on moving), the fingers and
the soft layer start open and at rest, and the decisions fall every 40 ms from the start (the pipeline's on its
17 ms ticks). With the brains shipped until session 15 a replay holds 4.7% of the 510 held-out hand-overs and
the pipeline 5.5%, 9 of them the same throws (1.3 expected by chance; before session 15's fix of the pipeline's
observed velocities the pipeline held 2.2% and the two agreed no better than chance; TRAINING.md, "Open
problems"). With session 17's brains, on the 509 held-out hand-overs of pipeline_path_s5.npz that the pipeline
held 20.0% of, a replay with the wrist still holds 8.1% (24 the same throws) and one along the path 18.9% (59
the same throws, 19 expected by chance; session 18).

File: a NumPy .npz with the arrays of KEYS ((N,) or (N, k), N >= 1), `version` (FORMAT; format 1, without a
path, still loads) and, all or none, the arrays of PATH_KEYS ((N, T, k), T >= 1) with `path_dt` (the arm tick [s]).
"""
from __future__ import annotations

import os
import zipfile
from pathlib import Path

import numpy as np
import torch

from ..asset_files import asset_path

FORMAT = 2
READABLE = (1, 2)
KEYS = {"shape": (), "wrist_rot": (4,), "rel_pos": (3,), "rel_vel": (3,), "obj_rot": (4,), "obj_omega": (3,),
        "held": ()}
"""Array name -> the shape of one entry (quaternions x, y, z, w as Warp stores them)."""
PATH_KEYS = {"palm_vel": (3,), "wrist_path_pos": (-1, 3), "wrist_path_rot": (-1, 4)}
"""The wrist's path after the hand-over, one entry's shapes (-1: T, the same for every array): palm_vel, the
palm's velocity taken off the object's (the object's own velocity is rel_vel + palm_vel; zero where the arm
stopped); wrist_path_pos[j] and wrist_path_rot[j], the wrist's position minus its position at the hand-over and
its world rotation at (j + 1) path_dt after the hand-over (after the pipeline's episode ended: its last pose)."""


class BankError(ValueError):
    """A hand-over bank that cannot be used, with the reason and the file's name."""


def save(path: str, arrays: dict[str, np.ndarray]) -> None:
    """Write a bank (arrays: KEYS, and PATH_KEYS with path_dt or none of them) through a temporary file and a
    rename: never half a file."""
    problem = _check(arrays)
    if problem:
        raise ValueError(f"bank for {path!r}{problem}")
    has_path = "palm_vel" in arrays  # _check: all of PATH_KEYS or none
    keys = [*KEYS, *(PATH_KEYS if has_path else ())]
    extra = {"path_dt": np.float64(arrays["path_dt"])} if has_path else {}
    tmp = f"{path}.part"
    with open(tmp, "wb") as f:
        np.savez_compressed(f, version=np.int64(FORMAT), **extra, **{k: _stored(k, arrays[k]) for k in keys})
    os.replace(tmp, path)


def _check(data: dict) -> str:
    """What is wrong with a bank's arrays, to follow its name (" lacks ...", ": k has shape ..."; "" where nothing
    is): the keys, shapes, finiteness."""
    missing = sorted(set(KEYS) - set(data))
    if missing:
        return f" lacks {', '.join(missing)}"
    path = [k for k in (*PATH_KEYS, "path_dt") if k in data]
    if path and len(path) != len(PATH_KEYS) + 1:
        return f" has a partial path ({', '.join(path)}): give all of {', '.join((*PATH_KEYS, 'path_dt'))} or none"
    n = len(data["shape"])
    if n < 1:
        return " is empty"
    t = np.shape(data["wrist_path_pos"])[1] if path and np.ndim(data["wrist_path_pos"]) == 3 else 1
    for k, tail in (*KEYS.items(), *(PATH_KEYS.items() if path else ())):
        want = (n, *(t if d == -1 else d for d in tail))
        if np.shape(data[k]) != want:
            return f": {k} has shape {np.shape(data[k])}, not {want}"
        if np.asarray(data[k]).dtype.kind == "f" and not np.isfinite(data[k]).all():
            return f": {k} holds NaN or inf"
    if path and not (np.ndim(data["path_dt"]) == 0 and 0 < float(data["path_dt"]) < 1):
        return f": path_dt must be one number within (0, 1) s, not {data['path_dt']!r}"
    return ""


def _stored(name: str, a) -> np.ndarray:
    """The dtype a bank keeps: shape ids int64, held bool, the rest float32 (what the env computes in)."""
    return np.asarray(a, dtype={"shape": np.int64, "held": bool}.get(name, np.float32))


def resolve(path: str) -> str:
    """The file a bank path names: the path itself where it exists, else for a path "assets/..." (how the
    shipped policies' JSON names their banks, relative to a checkout) the installed package's copy, so that a
    `pip install`ed warp-hand finds the shipped banks from any directory; else the path unchanged."""
    if os.path.isfile(path):
        return path
    parts = Path(path).parts
    if len(parts) > 1 and parts[0] == "assets":
        try:
            return str(asset_path("/".join(parts[1:])))
        except FileNotFoundError:
            pass
    return path


def load(path: str, num_shapes: int = 4) -> dict[str, np.ndarray]:
    """The bank's arrays, checked: present, readable, this format, the right shapes, finite, shape ids in
    range; a BankError names the file and what is wrong. `path` goes through resolve(). Several files joined by
    os.pathsep (":" on Linux, as in PATH) are one bank, their entries in that order: all with a path of the same
    length and path_dt, or all without."""
    parts = path.split(os.pathsep)
    if len(parts) == 1:
        return _load_file(path, num_shapes)
    banks = [_load_file(p, num_shapes) for p in parts]
    has_path = {"palm_vel" in b for b in banks}
    if len(has_path) > 1:
        raise BankError(f"handover banks {path!r}: some have the wrist's path and some not")
    with_path = has_path.pop()
    keys = [*KEYS, *(PATH_KEYS if with_path else ())]
    joined = {"version": np.int64(FORMAT)}
    if with_path:
        steps = {b["wrist_path_pos"].shape[1] for b in banks}
        dts = {float(b["path_dt"]) for b in banks}
        if len(steps) > 1 or len(dts) > 1:
            raise BankError(f"handover banks {path!r}: their paths differ in length ({sorted(steps)} steps) or "
                            f"step ({sorted(dts)} s)")
        joined["path_dt"] = np.float64(dts.pop())
    joined.update({k: np.concatenate([b[k] for b in banks]) for k in keys})
    return joined


def _load_file(path: str, num_shapes: int) -> dict[str, np.ndarray]:
    """load() of one file."""
    path = resolve(path)
    if not os.path.isfile(path):
        raise BankError(f"handover bank {path!r} does not exist")
    try:
        with np.load(path, allow_pickle=False) as z:
            data = {k: z[k] for k in z.files}
    except (OSError, ValueError, zipfile.BadZipFile, EOFError) as exc:
        raise BankError(f"handover bank {path!r} cannot be read ({exc.__class__.__name__}: {exc})") from None
    if "version" not in data or int(data["version"]) not in READABLE:
        raise BankError(f"handover bank {path!r} is not of format {' or '.join(map(str, READABLE))} "
                        f"(version {data.get('version')!r})")
    problem = _check(data)
    if problem:
        raise BankError(f"handover bank {path!r}{problem}")
    if data["shape"].min() < 0 or data["shape"].max() >= num_shapes:
        raise BankError(f"handover bank {path!r}: shape ids must be 0..{num_shapes - 1}")
    return data


def _uniform(seed: int, env: torch.Tensor, episode: torch.Tensor) -> torch.Tensor:
    """A uniform number in [0, 1) per env from (seed, env, episode), the same on every device (an integer
    hash, not torch's generators, whose streams differ between the CPU and CUDA)."""
    h = (seed * 0x9E3779B1 + env * 0x85EBCA77 + episode * 0xC2B2AE3D) & 0xFFFFFFFF
    for mult in (0x7FEB352D, 0x846CA68B):
        h = ((h ^ (h >> 16)) * mult) & 0xFFFFFFFF
    h = h ^ (h >> 16)
    return h.double() / 2.0 ** 32


class HandoverBank:
    """A loaded bank on a torch device, sorted by shape, that draws entries for new episodes."""

    def __init__(self, path: str, num_shapes: int, device: torch.device):
        data = load(path, num_shapes)
        order = np.argsort(data["shape"], kind="stable")
        self.path = path
        self.size = len(order)
        t = lambda k: torch.as_tensor(data[k][order], dtype=torch.float32, device=device)  # noqa: E731
        self.wrist_rot, self.rel_pos, self.rel_vel = t("wrist_rot"), t("rel_pos"), t("rel_vel")
        self.obj_rot, self.obj_omega = t("obj_rot"), t("obj_omega")
        self.has_path = "palm_vel" in data
        if self.has_path:
            self.palm_vel, self.path_dt = t("palm_vel"), float(data["path_dt"])
            # the poses from the hand-over's on, (N, T + 1, k): point 0 no offset and the hand-over's rotation
            pos = t("wrist_path_pos")
            self._path_pos = torch.cat([torch.zeros_like(pos[:, :1]), pos], 1)
            self._path_rot = torch.cat([self.wrist_rot[:, None], t("wrist_path_rot")], 1)
        self.shape = torch.as_tensor(data["shape"][order], dtype=torch.int64, device=device)
        self.held_in_file = torch.as_tensor(data["held"].astype(bool), device=device)  # in the file's order
        self.file_index = torch.as_tensor(order, dtype=torch.int64, device=device)  # sorted position -> file's
        self._order = torch.as_tensor(np.argsort(order, kind="stable"), dtype=torch.int64, device=device)
        counts = np.bincount(data["shape"], minlength=num_shapes)
        self.counts = torch.as_tensor(counts, dtype=torch.int64, device=device)
        self.offsets = torch.as_tensor(np.concatenate([[0], np.cumsum(counts)[:-1]]), dtype=torch.int64,
                                       device=device)

    def check_shapes(self, shapes) -> None:
        """A BankError if a shape that may be thrown has no entry."""
        lacking = [s for s in shapes if int(self.counts[s]) == 0]
        if lacking:
            raise BankError(f"handover bank {self.path!r} has no entry of shape id(s) {lacking}")

    def in_order(self, i: torch.Tensor) -> torch.Tensor:
        """The sorted indices of the file's entries i mod N (the file's order, not the shape-sorted one)."""
        return self._order[i % self.size]

    def wrist_at(self, k: torch.Tensor, t: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """The wrist's offset from its hand-over position (env, 3) and its world rotation (env, 4) at t (env,) s
        after the hand-over on the paths of entries k (env,): straight between the recorded poses (the hand-over's
        at t = 0: no offset, wrist_rot), the rotation normalized (nlerp); past the path's end its last pose."""
        pos, rot = self._path_pos, self._path_rot
        last = pos.shape[1] - 1  # T, the recorded poses after the hand-over's
        f = (t.to(torch.float32) / self.path_dt).clamp(0, last)
        j = f.floor().to(torch.int64).clamp(max=last - 1)
        w = (f - j.to(f.dtype))[:, None]
        p = pos[k, j] * (1 - w) + pos[k, j + 1] * w
        q0, q1 = rot[k, j], rot[k, j + 1]
        q1 = torch.where((q0 * q1).sum(1, keepdim=True) < 0, -q1, q1)
        q = q0 * (1 - w) + q1 * w
        return p, q / q.norm(dim=1, keepdim=True)

    def draw(self, seed: int, shape: torch.Tensor, episode: torch.Tensor) -> torch.Tensor:
        """Entry indices (env,), each among the entries of its env's shape, from (seed, env, episode)."""
        env = torch.arange(len(shape), device=shape.device, dtype=torch.int64)
        u = _uniform(seed, env, episode.to(torch.int64))
        s = shape.to(torch.int64)
        k = (u * self.counts[s].double()).to(torch.int64).clamp(max=self.counts[s] - 1)
        return self.offsets[s] + k
