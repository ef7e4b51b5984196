#!/usr/bin/python3
"""Plot results.md of this study (run.py writes it): peak memory of the largest rank, 1 and 2 ranks.

Writes doc/figures/crk_memory.png. Usage: verification/crk_memory/plot.py
"""
import os
import sys

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(here))
import figures  # noqa: E402

plt = figures.pyplot() or sys.exit("plot.py needs matplotlib (python3-matplotlib)")
labels, memory = [], []
for cells in figures.table_rows(os.path.join(here, "results.md"), 7):
    if cells[1] in ("1", "2"):
        labels.append("%s\n%s rank%s" % (cells[0].split(" (")[0], cells[1], "s" if cells[1] == "2" else ""))
        memory.append(float(cells[3]))
fig, ax = plt.subplots(figsize=(7, 4))
ax.bar(labels, memory, color=["C0", "C0", "C1", "C1"])
for k, m in enumerate(memory):
    ax.text(k, m, "%.0f" % m, ha="center", va="bottom")
ax.set_ylabel("peak memory of the largest rank (MB)")
ax.set_title("2d CRK, 90,601 particles: distributed (Euclidean) against replicated (graph)")
figures.save(fig, "crk_memory")
