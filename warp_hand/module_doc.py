"""A module's docstring without importing it: `--help` texts of subcommands whose modules import torch or rsl-rl
(seconds on a small machine) for commands that need neither."""
from __future__ import annotations

import ast
import importlib.util


def module_doc(name: str) -> str | None:
    """The docstring of module `name` (dotted), read from its source file."""
    spec = importlib.util.find_spec(name)
    if spec is None or spec.origin is None:
        raise ImportError(f"no module named {name!r}")
    with open(spec.origin, encoding="utf-8") as f:
        return ast.get_docstring(ast.parse(f.read()), clean=False)
