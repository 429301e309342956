"""tools/seed_compare.py: the paired seed comparison reads both JSON layouts and sums only common seeds."""
import importlib.util
import json
from pathlib import Path

import pytest

spec = importlib.util.spec_from_file_location("seed_compare", Path(__file__).resolve().parents[1] / "tools" /
                                              "seed_compare.py")
sc = importlib.util.module_from_spec(spec)
spec.loader.exec_module(sc)


def test_it_reads_whole_files_and_log_tails_and_pairs_common_seeds(tmp_path):
    for s, h in ((1, 0.5), (2, 0.25), (3, 0.75)):  # a whole (pretty-printed) JSON file
        (tmp_path / f"cpu_a_s{s}.json").write_text(json.dumps({"envs": 512, "held": h}, indent=1))
    for s, h in ((1, 0.5), (2, 0.5)):  # a log whose last line is the JSON
        (tmp_path / f"seeds_b_s{s}.json").write_text("Warp 1.19 initialized\n" + json.dumps({"envs": 512, "held": h}))
    a, b = sc.held(str(tmp_path / "cpu_a_s*.json")), sc.held(str(tmp_path / "seeds_b_s*.json"))
    assert a == {1: 256, 2: 128, 3: 384} and b == {1: 256, 2: 256}
    r = sc.against(a, b)
    assert (r["seeds"], r["new"], r["base"], r["diff"], r["ahead"], r["behind"]) == ([1, 2], 384, 512, -128, 0, 1)
    assert r["t"] == pytest.approx(-1.0)  # differences 0 and -128: mean -64 over stdev 90.5 / sqrt(2)
    assert sc.against({1: 3, 2: 4}, {1: 1, 2: 2})["t"] is None  # equal differences: no spread
    with pytest.raises(ValueError):
        sc.against({1: 3}, {2: 3})
    assert sc.line("a", r) == "a: 384 against 512 on seeds 1-2 (2): -128 (ahead on 0, behind on 1, paired t -1.00)"
    spread = {s: 1 for s in (5, 6, 7, 9, 15, 16)}
    assert "on seeds 5-7, 9, 15-16 (6)" in sc.line("b", sc.against(spread, spread))


def test_a_failed_run_is_named(tmp_path):
    (tmp_path / "seeds_c_s4.json").write_text("Traceback (most recent call last):\n  ...\n")
    with pytest.raises(ValueError, match="seeds_c_s4.json"):
        sc.held(str(tmp_path / "seeds_c_s*.json"))
