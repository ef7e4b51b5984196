#!/usr/bin/python3
"""Plot results.md of this study (run.py writes it): peak memory of the largest rank, 1 and 2 ranks.

Writes doc/figures/crk_memory.png. Usage: verification/crk_memory/plot.py
"""
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.dirname(os.path.dirname(here))
labels, memory = [], []
for line in open(os.path.join(here, "results.md")):
    cells = [c.strip() for c in line.strip().strip("|").split("|")]
    if len(cells) == 7 and cells[1] in ("1", "2"):
        labels.append("%s\n%s rank%s" % (cells[0].split(" (")[0], cells[1], "s" if cells[1] == "2" else ""))
        memory.append(float(cells[3]))
fig, ax = plt.subplots(figsize=(7, 4))
ax.bar(labels, memory, color=["C0", "C0", "C1", "C1"])
for k, m in enumerate(memory):
    ax.text(k, m, "%.0f" % m, ha="center", va="bottom")
ax.set_ylabel("peak memory of the largest rank (MB)")
ax.set_title("2d CRK, 90,601 particles: distributed (Euclidean) against replicated (graph)")
fig.tight_layout()
fig.savefig(os.path.join(root, "doc", "figures", "crk_memory.png"), dpi=110)
