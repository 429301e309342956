"""The warp-hand command: throw demo, bench rows, clear errors."""
import json

import pytest

from warp_hand.cli import main


def test_throw_prints_what_happened(capsys):
    assert main(["throw", "--shape", "cube", "--duration", "0.3"]) == 0
    out = capsys.readouterr().out
    assert "threw a cube at 2.0 m/s" in out and "first contact after" in out and "real time" in out


def test_bench_writes_one_row_per_env_count(tmp_path):
    path = tmp_path / "bench.json"
    assert main(["bench", "--device", "cpu", "--envs", "1,3", "--steps", "2", "--substeps", "5",
                 "--json", str(path)]) == 0
    rows = json.loads(path.read_text())
    assert [r["num_envs"] for r in rows] == [1, 3]
    for r in rows:
        assert r["device"] == "cpu" and r["substeps"] == 10 and r["env_substeps_per_s"] > 0
        assert {"kinematics", "contact", "object", "dynamics", "wrist"} <= set(r["kernels"])
        assert all(v > 0 for v in r["kernels"].values())


def test_unknown_device_is_a_clear_error(capsys):
    assert main(["bench", "--device", "tpu"]) == 2
    assert "unknown or unavailable device 'tpu'" in capsys.readouterr().err
    with pytest.raises(SystemExit) as e:
        main(["throw", "--device", "tpu"])
    assert e.value.code == 2
    assert "unknown or unavailable device 'tpu'" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        main(["throw", "--shape", "banana"])
