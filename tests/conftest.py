import warp as wp

wp.config.quiet = True
wp.init()


def load_tool(name: str):
    """tools/NAME.py as a module (tools/ is scripts, not a package)."""
    import importlib.util
    from pathlib import Path

    spec = importlib.util.spec_from_file_location(name, Path(__file__).parents[1] / "tools" / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module
