"""Session 52: session 51's soft brain (b60) trained on from its checkpoint on the same four banks, re-recorded here:
c60 (the same rate, 1e-4, 5 minutes) and l60 (3e-5, 4 minutes), against b60 and the shipped brain, as `catch` runs
them (the correction on). GPU: 2,048 throws a seed (seeds/ here, session 51's seeds/, session 50's sweep runs for the
shipped brain). CPU: 512 a seed (cpu_l60/ here against session 51's cpu_b60/, and session 50's and 51's runs of the
shipped brain). Then each brain on 8,192 draws of the four banks (evalbank/). Run from the repository root."""
import json
from pathlib import Path

HERE = Path(__file__).parent
S51, S50 = HERE.parent / "gpu-2026-12-25-s51", HERE.parent / "gpu-2026-12-25-s50"
CPU_SEEDS = [*range(5, 10), *range(15, 33)]


def held(path: Path) -> int:
    text = path.read_text().strip()
    r = json.loads(text[text.index("\n{") + 1:] if text[0] != "{" else text)  # a device run's follows Warp's lines
    return round(r["held"] * r["envs"])


def shipped_cpu(s: int) -> Path:
    return S50 / f"assist_cpu/assist_p11_s{s}.json" if s < 27 else S51 / f"cpu_shipped/cpu_shipped_s{s}.json"


def compare(name: str, new: dict[int, Path], old: dict[int, Path]) -> None:
    d = [(s, held(new[s]), held(old[s])) for s in new]
    diffs = [a - b for _, a, b in d]
    n, mean = len(diffs), sum(diffs) / len(diffs)
    sd = (sum((x - mean) ** 2 for x in diffs) / (n - 1)) ** 0.5
    print(f"{name}: {sum(a for _, a, _ in d)} against {sum(b for _, _, b in d)} ({sum(diffs):+d}, "
          f"{n} seeds); ahead on {sum(x > 0 for x in diffs)}, behind on {sum(x < 0 for x in diffs)}; "
          f"paired t {mean / (sd / n ** 0.5):.2f}")


gpu = {name: {s: HERE / f"seeds/seeds_{name}_s{s}.json" for s in range(22, 34)} for name in ("c60", "l60")}
gpu["b60"] = {s: S51 / f"seeds/seeds_b60_s{s}.json" for s in range(22, 34)}
gpu["shipped"] = {s: S50 / f"assist/assist_p11_s{s}.json" for s in range(22, 34)}
for new, old in (("l60", "b60"), ("l60", "shipped"), ("c60", "b60"), ("b60", "shipped")):
    compare(f"GPU seeds 22-33, {new} vs {old}", gpu[new], gpu[old])
cpu = {"l60": {s: HERE / f"cpu_l60/cpu_l60_s{s}.json" for s in CPU_SEEDS},
       "b60": {s: S51 / f"cpu_b60/cpu_b60_s{s}.json" for s in CPU_SEEDS},
       "shipped": {s: shipped_cpu(s) for s in CPU_SEEDS}}
for new, old in (("l60", "b60"), ("l60", "shipped"), ("b60", "shipped")):
    compare(f"CPU 23 seeds, {new} vs {old}", cpu[new], cpu[old])
for name, seeds in (("seeds 5-9", range(5, 10)), ("seeds 15-20", range(15, 21))):
    print(f"CPU {name}: " + ", ".join(f"{k} {sum(held(v[s]) for s in seeds)}" for k, v in cpu.items())
          + f" of {512 * len(seeds)}")
for name in ("shipped", "b60", "c60"):
    r = json.loads((HERE / f"evalbank/evalbank_{name}.json").read_text())
    shapes = ", ".join(f"{k} {v['success']:.1%}" for k, v in r["per_shape"].items())
    print(f"the four banks, {r['episodes']} draws, {name}: {r['success']:.1%} ({shapes})")
for name in ("eval_l60_trainbanks", "eval_l60_banks64-65"):
    r = json.loads((HERE / f"cpu_evalbank/{name}.json").read_text())
    print(f"CPU, l60, {r['episodes']} draws of {r['bank']['file']}: {r['success']:.1%}")
