import warp as wp

wp.config.quiet = True
wp.init()


def load_tool(name: str):
    """tools/NAME.py as a module (tools/ is scripts, not a package; its folder on the path, as for a script run
    from there, so that one tool can import another)."""
    import importlib.util
    import sys
    from pathlib import Path

    tools = Path(__file__).parents[1] / "tools"
    if str(tools) not in sys.path:
        sys.path.append(str(tools))
    spec = importlib.util.spec_from_file_location(name, tools / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module
