#!/usr/bin/python3
"""Plot results.md of this study (run.py writes it): wall time to t = 0.01 and displacements against the peer.

Writes doc/figures/peer_rkpm_tensile.png. Usage: verification/peer_rkpm_tensile/plot.py
"""
import os
import re

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.dirname(os.path.dirname(here))
codes, walls, points = [], [], []
for line in open(os.path.join(here, "results.md")):
    cells = [c.strip() for c in line.strip().strip("|").split("|")]
    if len(cells) == 5 and (cells[0].startswith("rkpm-rk4") or cells[0].startswith("Ember")):
        codes.append(cells[0].split(" (")[0])
        walls.append(float(cells[3].split()[0]))
    if len(cells) == 5 and cells[0].startswith("("):
        vectors = [[float(x) for x in re.findall(r"-?\d+\.\d+", c)] for c in cells[:4]]
        points.append(vectors)
fig, ax = plt.subplots(1, 2, figsize=(11, 4))
ax[0].barh(codes, walls, color=["C3"] + ["C0"] * (len(codes) - 1))
ax[0].set_xlabel("wall time to t = 0.01 s, one core (s)")
for k, (X, peer, crk, fe) in enumerate(points):
    ax[1].plot(k, peer[0], "ks", label="rkpm-rk4" if k == 0 else None)
    ax[1].plot(k, crk[0], "C0o", label="Ember CRK" if k == 0 else None)
    ax[1].plot(k, fe[0], "C1^", label="Ember FE" if k == 0 else None)
    ax[1].plot(k, peer[1], "ks", mfc="none")
    ax[1].plot(k, crk[1], "C0o", mfc="none")
    ax[1].plot(k, fe[1], "C1^", mfc="none")
ax[1].set_xticks(range(len(points)))
ax[1].set_xticklabels(["(%.2f, %.2f)" % tuple(p[0]) for p in points], rotation=30)
ax[1].set_ylabel("u_x (filled), u_y (open) at t = 0.01 s (m)")
ax[1].legend()
ax[1].grid(True, alpha=0.3)
fig.suptitle("rkpm-rk4's tensile case, 441 particles")
fig.tight_layout()
fig.savefig(os.path.join(root, "doc", "figures", "peer_rkpm_tensile.png"), dpi=110)
