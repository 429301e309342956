"""`warp-hand eval`: the report folder, the JSON layout, skipped configurations named with their files."""
import json

from warp_hand.cli import main


def test_eval_writes_the_report_and_names_what_it_skipped(tmp_path):
    out, js = tmp_path / "rep", tmp_path / "r.json"
    assert main(["eval", "--throws", "4", "--only", "6.3,6.7", "--out", str(out), "--json", str(js),
                 "--policies", str(tmp_path)]) == 0
    assert {p.name for p in out.iterdir()} == {"REPORT.md", "results.csv", "results.json", "success.png"}
    doc = json.loads(js.read_text())
    heur = doc["configs"]["6.3 skeleton hand, heuristic proactive"]
    assert heur["all"]["episodes"] == 4 and 0.0 <= heur["all"]["success"] <= 1.0
    assert set(heur) - {"all"} <= {"sphere", "cube", "capsule", "prism"}
    for v in heur.values():
        assert {"success", "held_s", "jerk", "tremble_per_s", "penetration_mm", "slip_mm"} <= set(v)
    ours = doc["configs"]["6.7 forward 0.65, distance-scaled displacement (ours)"]  # the shipped reactive brain
    assert ours["all"]["episodes"] == 4
    assert "reactive_forward05.pt" in doc["skipped"]["6.7 forward 0.5"]
    report = (out / "REPORT.md").read_text()
    assert "## 6.7" in report and "Thesis:" in report and "skipped forward 0.5" in report
