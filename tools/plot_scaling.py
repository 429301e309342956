"""Plot time per env-substep against the env count from `warp-hand bench --json` files (BENCHMARKS.md).

    python tools/plot_scaling.py OUT.png LABEL=FILE.json [LABEL=FILE.json ...]
"""
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(argv):
    out, series = argv[0], [a.split("=", 1) for a in argv[1:]]
    fig, ax = plt.subplots(1, 2, figsize=(11, 4.2))
    for label, path in series:
        rows = sorted(json.load(open(path)), key=lambda r: r["num_envs"])
        n = [r["num_envs"] for r in rows]
        rate = [r["env_substeps_per_s"] for r in rows]
        ax[0].loglog(n, rate, "o-", label=label)
        ax[1].loglog(n, [1e9 / r for r in rate], "o-", label=label)
    ax[0].set_ylabel("env-substeps per second")
    ax[1].set_ylabel("ns per env-substep")
    for a in ax:
        a.set_xlabel("envs")
        a.grid(True, which="both", alpha=0.3)
        a.legend(fontsize=8)
    fig.suptitle("warp-hand bench: throughput and cost per env-substep (1 kHz physics, 40 substeps per step)")
    fig.tight_layout()
    fig.savefig(out, dpi=110)


if __name__ == "__main__":
    main(sys.argv[1:])
