"""Output folders of `warp-hand catch` and `warp-hand eval`: checked up front, and filled atomically (the
files are written to a temporary folder beside --out and moved in only when all of them are done)."""
from __future__ import annotations

import os
import shutil
import tempfile
from contextlib import contextmanager
from pathlib import Path


def check_out_dir(out: str) -> str | None:
    """Why --out cannot be used, or None."""
    path = Path(out)
    if path.exists() and not path.is_dir():
        return f"--out {out!r} exists and is not a folder"
    parent = path.resolve().parent
    while not parent.exists():
        parent = parent.parent
    if not os.access(path if path.exists() else parent, os.W_OK):
        return f"--out {out!r} is not writable"
    return None


@contextmanager
def staged_output(out: str):
    """Yields a temporary folder; on a clean exit every file in it moves into `out` (made if missing); on an
    error nothing does. The temporary folder is removed either way."""
    out_dir = Path(out)
    parent = out_dir.resolve().parent
    parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{out_dir.name}.partial-", dir=parent))
    try:
        yield tmp
        out_dir.mkdir(exist_ok=True)
        for p in tmp.iterdir():
            os.replace(p, out_dir / p.name)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def check_writable_file(path: str) -> str | None:
    """Why a result file cannot be written at `path`, or None (its folder must exist and be writable)."""
    p = Path(path)
    if p.is_dir():
        return f"{path!r} is a folder"
    parent = p.resolve().parent
    if not parent.is_dir():
        return f"the folder of {path!r} does not exist"
    if not os.access(parent, os.W_OK):
        return f"{path!r} is not writable"
    return None


def write_text_atomic(path: str, text: str) -> None:
    """Write `text` to `path` through a temporary file beside it and a rename: never half a file."""
    tmp = f"{path}.part"
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, path)
