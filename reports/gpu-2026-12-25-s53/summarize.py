"""Session 53's comparisons: the arena runs beside session 52's soft brain (l60) against the shipped brains, on the GPU
seeds 22-33 (2,048 throws each, `seeds/`) and the 23 CPU seeds (512 each, `cpu_plain6/`), and the reach oracle's
figures (`reach_oracle/`). Run from the repository root: python reports/gpu-2026-12-25-s53/summarize.py"""
import glob
import json
import sys

sys.path.insert(0, "tools")
from seed_compare import against as paired  # noqa: E402  (session 54: the helpers moved there)
from seed_compare import held, line  # noqa: E402

HERE, S52 = "reports/gpu-2026-12-25-s53", "reports/gpu-2026-12-25-s52"


def against(name: str, new: dict[int, int], base: dict[int, int]) -> None:
    print(line(name, paired(new, base)))


gpu_base = held(f"{S52}/seeds/seeds_l60_s*.json")
for run in ("edges", "plain", "plain85"):
    against(f"GPU {run}", held(f"{HERE}/seeds/seeds_{run}_s*.json"), gpu_base)
cpu = held(f"{HERE}/cpu_plain6/cpu_plain6_s*.json")
cpu_base = held(f"{S52}/cpu_l60/cpu_l60_s*.json")
against("CPU plain (6 min)", cpu, cpu_base)
for lo, hi in ((5, 9), (15, 20)):
    print(f"  seeds {lo}-{hi}: {sum(cpu[s] for s in range(lo, hi + 1)):,} against "
          f"{sum(cpu_base[s] for s in range(lo, hi + 1)):,}")
oracle = [json.load(open(f)) for f in sorted(glob.glob(f"{HERE}/reach_oracle/reach_oracle_s*.json"))]
if oracle:
    def pooled(key: str) -> str:
        n = sum(o[key]["throws"] for o in oracle)
        k = sum(round(o[key]["share"] * o[key]["throws"]) for o in oracle if o[key]["throws"])
        return f"{k} of {n} ({k / n:.1%})"
    throws = sum(o["throws"] for o in oracle)
    print(f"reach oracle, seeds {[o['seed'] for o in oracle]} ({throws} throws, held "
          f"{sum(round(o['held'] * o['throws']) for o in oracle)}):")
    for key in ("held_throws_met", "held_throws_in_time", "arm_misses_position_only", "arm_misses_met",
                "arm_misses_in_time", "other_misses_met", "unmet_throws_held"):
        print(f"  {key}: {pooled(key)}")
    for o in oracle:
        if "approach_deg_quartiles_held" in o:
            print(f"  seed {o['seed']}: approach (25/50/75%) held {o['approach_deg_quartiles_held']}, arm misses "
                  f"{o['approach_deg_quartiles_arm_misses']}; over 70 degrees {o['approach_over_70_deg_held']:.1%} "
                  f"and {o['approach_over_70_deg_arm_misses']:.1%}")
for f in sorted(glob.glob(f"{HERE}/ik_arm/ik_arm_*.json")):
    r = json.load(open(f))
    extra = f", towards the wrist {r['along_palm'].get('towards the wrist', 0):.1%}" if "along_palm" in r else ""
    print(f"IK arm {f.rsplit('/', 1)[1][7:-5]}: {r['held_count']} of {r['throws']} (seed {r['seed']}){extra}")
for f in sorted(glob.glob(f"{HERE}/grazing_tilt/tilt_*.json")):
    r = json.load(open(f))
    print(f"grazing tilt gain {r['gain']}, within {r.get('within_s', 'any')} s: {r['held_count']} of {r['throws']} "
          f"(seed {r['seed']}), {r['tilted_throws']} met the tilt's test")
for f in sorted(glob.glob(f"{HERE}/graze_deadband/db_*.json")):
    r = json.load(open(f))
    print(f"grazing deadband floor {r['floor']}: {r['held_count']} of {r['throws']} (seed {r['seed']}), "
          f"{r['approach_over_70_deg']:.1%} over 70 degrees")
