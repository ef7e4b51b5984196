#!/usr/bin/python3
"""Plot results.md of this study (run.py writes it): cost per node-step against nodes, FE and CRK.

Writes doc/figures/mechanics_throughput.png. Usage: verification/mechanics_throughput/plot.py
"""
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.dirname(os.path.dirname(here))
rows = []
for line in open(os.path.join(here, "results.md")):
    cells = [c.strip() for c in line.strip().strip("|").split("|")]
    if len(cells) == 9 and cells[0] in ("fe", "crk"):
        rows.append({"method": cells[0], "nodes": int(cells[2]), "ranks": int(cells[3]), "steps": int(cells[4]),
                     "cost": float(cells[8])})
fig, ax = plt.subplots(1, 2, figsize=(10, 4))
for method, label in (("fe", "FE Q1"), ("crk", "CRK linear")):
    one = [r for r in rows if r["method"] == method and r["ranks"] == 1]
    ax[0].semilogx([r["nodes"] for r in one], [r["cost"] for r in one], "o-", label=label)
    ax[1].semilogx([r["nodes"] for r in one], [r["steps"] for r in one], "o-", label=label)
ax[0].set_ylabel("cost of a node (particle) sub-step (us)")
ax[1].set_ylabel("CFL sub-steps to t = 5 us")
for a in ax:
    a.set_xlabel("nodes or particles")
    a.grid(True, which="both", alpha=0.3)
    a.legend()
fig.suptitle("Explicit mechanics, copper Taylor bar, one core")
fig.tight_layout()
fig.savefig(os.path.join(root, "doc", "figures", "mechanics_throughput.png"), dpi=110)
