#!/usr/bin/python3
"""Plot results.md of this study (run.py writes it): wall time to t = 0.01 and displacements against the peer.

Writes doc/figures/peer_rkpm_tensile.png. Usage: verification/peer_rkpm_tensile/plot.py
"""
import os
import re
import sys

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(here))
import figures  # noqa: E402

plt = figures.pyplot() or sys.exit("plot.py needs matplotlib (python3-matplotlib)")
codes, walls, points = [], [], []
for cells in figures.table_rows(os.path.join(here, "results.md"), 5):
    if cells[0].startswith("rkpm-rk4") or cells[0].startswith("Ember"):
        codes.append(cells[0].split(" (")[0])
        walls.append(float(cells[3].split()[0]))
    elif cells[0].startswith("("):
        points.append([[float(x) for x in re.findall(r"-?\d+\.\d+", c)] for c in cells[:4]])
fig, ax = plt.subplots(1, 2, figsize=(11, 4))
ax[0].barh(codes, walls, color=["C3"] + ["C0"] * (len(codes) - 1))
ax[0].set_xlabel("wall time to t = 0.01 s, one core (s)")
for k, (X, peer, crk, fe) in enumerate(points):
    for component, fill in ((0, None), (1, "none")):
        ax[1].plot(k, peer[component], "ks", mfc=fill, label="rkpm-rk4" if k == component == 0 else None)
        ax[1].plot(k, crk[component], "C0o", mfc=fill, label="Ember CRK" if k == component == 0 else None)
        ax[1].plot(k, fe[component], "C1^", mfc=fill, label="Ember FE" if k == component == 0 else None)
ax[1].set_xticks(range(len(points)))
ax[1].set_xticklabels(["(%.2f, %.2f)" % tuple(p[0]) for p in points], rotation=30)
ax[1].set_ylabel("u_x (filled), u_y (open) at t = 0.01 s (m)")
ax[1].legend()
ax[1].grid(True, alpha=0.3)
fig.suptitle("rkpm-rk4's tensile case, 441 particles")
figures.save(fig, "peer_rkpm_tensile")
