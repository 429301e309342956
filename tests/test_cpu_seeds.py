"""tools/cpu_seeds.sh: the CPU seeds check runs every seed once over the cores, passes the flags on, skips seeds
already written, and fails when a seed fails. A stand-in python writes aim_assist.py's JSON."""
import json
import os
import subprocess
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
FAKE = """#!/usr/bin/env bash
# stands in for `python tools/aim_assist.py ...`: logs its arguments, writes the --json file; seed 13 fails
echo "$@" >> "$LOG"
while [ $# -gt 0 ]; do
  case $1 in --json) out=$2 ;; --seed) seed=$2 ;; esac; shift
done
[ "$seed" = 13 ] && exit 1
echo '{"envs": 512, "held": 0.5}' > "$out"
"""


def _run(tmp_path: Path, seeds: str, *flags: str) -> tuple[subprocess.CompletedProcess, Path, list[str]]:
    fake, log, pol, out = tmp_path / "python", tmp_path / "log", tmp_path / "pol", tmp_path / "out"
    fake.write_text(FAKE)
    fake.chmod(0o755)
    pol.mkdir(exist_ok=True)
    env = os.environ | {"PYTHON": str(fake), "LOG": str(log), "SEEDS": seeds, "CORES": "0 0"}
    res = subprocess.run(["bash", "tools/cpu_seeds.sh", "x", str(pol), str(out), *flags], cwd=ROOT, env=env,
                         capture_output=True, text=True)
    return res, out, log.read_text().splitlines() if log.exists() else []


def test_every_seed_runs_once_with_the_flags_and_done_seeds_are_skipped(tmp_path):
    res, out, calls = _run(tmp_path, "5 6 7", "--gain", "0")
    assert res.returncode == 0, res.stderr
    assert sorted(p.name for p in out.glob("*.json")) == ["x_s5.json", "x_s6.json", "x_s7.json"]
    assert json.loads((out / "x_s6.json").read_text())["held"] == 0.5
    assert len(calls) == 3 and all(c.endswith("--gain 0") and "--throws 512" in c for c in calls)
    res, _, calls = _run(tmp_path, "5 6 7 8", "--gain", "0")  # 5-7 are there: only 8 runs
    assert res.returncode == 0 and len(calls) == 4 and "--seed 8" in calls[-1]


def test_a_failed_seed_fails_the_check_and_leaves_no_json(tmp_path):
    res, out, _ = _run(tmp_path, "12 13")
    assert res.returncode != 0 and "seed 13 failed" in res.stderr
    assert sorted(p.name for p in out.glob("*.json*")) == ["x_s12.json"]
