#!/usr/bin/python3
"""Draw verification/bpm_throughput/results.json into doc/figures/bpm_throughput.png:
the four side-by-side runs, and Ember's cost per atom-step against the particle count."""
import json
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))


def main():
    results = json.load(open(os.path.join(HERE, "results.json")))
    figure, (left, right) = plt.subplots(1, 2, figsize=(10, 4))
    labels = list(results["side_by_side"])
    rates = [results["side_by_side"][k]["rate"] / 1e6 for k in labels]
    colours = ["tab:red" if k.startswith("ember") else "tab:grey" for k in labels]
    left.bar([k.replace(" ", "\n") + (" ranks" if k.endswith("2") else " rank") for k in labels], rates, color=colours)
    for x, r in enumerate(rates):
        left.text(x, r, f"{r:.1f}", ha="center", va="bottom")
    left.set_ylabel("M atom-steps per second")
    left.set_title("68,921 bonded spheres, 2000 steps")
    sizes = [r["particles"] for r in results["scaling"]]
    cost = [1e9 / r["rate"] for r in results["scaling"]]
    right.semilogx(sizes, cost, "o-", color="tab:red", label="Ember, 1 rank")
    lammps = results["side_by_side"]["lammps 1"]
    right.semilogx([lammps["particles"]], [1e9 / lammps["rate"]], "s", color="tab:grey", label="LAMMPS, 1 rank")
    right.set_ylim(0, 1.2 * max(cost + [1e9 / lammps["rate"]]))
    right.set_xlabel("particles")
    right.set_ylabel("ns per atom-step")
    right.set_title("cost against size")
    right.legend()
    figure.tight_layout()
    path = os.path.join(ROOT, "doc", "figures", "bpm_throughput.png")
    figure.savefig(path, dpi=120)
    print(path)


if __name__ == "__main__":
    main()
