"""tools/cpu_commands.py: every recorded command of a substep is timed, the JSON adds them up, and the CPU graph's
substep is timed beside them."""
import json

from conftest import load_tool


def test_each_command_of_a_substep_is_timed(tmp_path):
    tool = load_tool("cpu_commands")
    out = tmp_path / "commands.json"
    assert tool.main(["--hand", "skeleton", "--envs", "2", "--repeats", "2", "--json", str(out)]) == 0
    r = json.loads(out.read_text())
    names = [row["command"] for row in r["commands"]]
    for kernel in ("hand_kinematics", "bone_object_contact", "object_step", "hand_dynamics", "wrist_step"):
        assert kernel in names  # the substep's launches, by their kernels
    assert "soft_predict" not in names  # the skeleton has no soft layer
    assert all(row["us"] > 0 for row in r["commands"])
    assert abs(r["substep_us"] - sum(row["us"] for row in r["commands"])) < 0.05
    assert r["threads_of_copy"] == 2 and r["empty_kernel_us"] > 0
    assert r["graph_substep_us"] > 0  # the same substep from the CPU graph
