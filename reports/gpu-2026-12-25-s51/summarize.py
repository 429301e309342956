"""Session 51: the soft brain trained 9.3 minutes on four corrected banks (b60) against the shipped brains, as
`catch` runs them (the correction on), seed by seed: GPU (seeds/, 2,048 throws a seed) against session 50's (+1, +1)
sweep runs, CPU (cpu_b60/, 512 a seed) against session 50's CPU check. Run from the repository root."""
import json
from pathlib import Path

HERE = Path(__file__).parent
S50 = HERE.parent / "gpu-2026-12-25-s50"


def held(path: Path) -> int:
    text = path.read_text().strip()
    r = json.loads(text[text.index("\n{") + 1:] if text[0] != "{" else text)  # a device run's follows Warp's lines
    return round(r["held"] * r["envs"])


def compare(name: str, seeds, new: str, old: str, base: Path = S50) -> list[int]:
    d = [(s, held(HERE / new.format(s=s)), held(base / old.format(s=s))) for s in seeds]
    diffs = [a - b for _, a, b in d]
    n, mean = len(diffs), sum(diffs) / len(diffs)
    sd = (sum((x - mean) ** 2 for x in diffs) / (n - 1)) ** 0.5
    print(f"{name}: b60 {sum(a for _, a, _ in d)} shipped {sum(b for _, _, b in d)} ({sum(diffs):+d}); "
          f"ahead on {sum(x > 0 for x in diffs)}, behind on {sum(x < 0 for x in diffs)} of {n}; "
          f"paired t {mean / (sd / n ** 0.5):.2f}")
    print("   ", " ".join(f"{s}:{a}/{b}" for s, a, b in d))
    return diffs


compare("GPU seeds 15-17", range(15, 18), "seeds/seeds_b60_s{s}.json", "assist/assist_p11_s{s}.json")
compare("GPU held-out seeds 22-33", range(22, 34), "seeds/seeds_b60_s{s}.json", "assist/assist_p11_s{s}.json")
cpu = compare("CPU 17 seeds", [*range(5, 10), *range(15, 27)], "cpu_b60/cpu_b60_s{s}.json",
              "assist_cpu/assist_p11_s{s}.json")
cpu += compare("CPU seeds 27-32 (both brains run in session 51)", range(27, 33), "cpu_b60/cpu_b60_s{s}.json",
               "cpu_shipped/cpu_shipped_s{s}.json", base=HERE)
m = sum(cpu) / len(cpu)
sd = (sum((x - m) ** 2 for x in cpu) / (len(cpu) - 1)) ** 0.5
print(f"CPU, all {len(cpu)} seeds: {sum(cpu):+d} of {512 * len(cpu)}; paired t {m / (sd / len(cpu) ** 0.5):.2f}")
