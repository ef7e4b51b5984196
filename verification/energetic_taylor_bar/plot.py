#!/usr/bin/python3
"""Energetic Taylor bar (prm/taylor_bar_energetic_pbx9501.prm): FE against CRK.

Usage: plot.py FE_OUTPUT_DIR CRK_OUTPUT_DIR
Each directory is that of a finished run (ember ... --output-dir DIR, with
--set Discretization/Method=crk for the second). Plots the hottest temperature
of heat's field and the smallest reactant fraction against time, marks the
recorded ignition time, and writes doc/figures/taylor_bar_energetic.png; prints
the table row of doc/mechanics.md for each run.
"""
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def load(directory):
    with open(os.path.join(directory, "time_series.csv")) as f:
        # Columns are "name [unit]": keyed by name.
        rows = [{k.split(" [")[0]: v for k, v in row.items()} for row in csv.DictReader(f)]
    with open(os.path.join(directory, "summary.json")) as f:
        summary = json.load(f)
    return rows, summary


fig, (ax_T, ax_l) = plt.subplots(1, 2, figsize=(10, 4))
for label, directory, style in (("FE Q1", sys.argv[1], "-"), ("CRK linear", sys.argv[2], "--")):
    rows, summary = load(directory)
    r = summary["results"]
    t = [1e6 * float(row["time"]) for row in rows]
    ax_T.plot(t, [float(row["T_max"]) for row in rows], style, label=label)
    ax_l.semilogy(t, [1 - float(row["lambda_min"]) + 1e-12 for row in rows], style, label=label)
    if r.get("ignition_time") is not None:
        for ax in (ax_T, ax_l):
            ax.axvline(1e6 * r["ignition_time"], linestyle=style, color="gray", linewidth=0.8)
    where = r.get("ignition_location")
    print(
        f"| {label} | {r.get('ignition_time', float('nan')) * 1e6:.3f} | "
        f"({1e3 * where[0]:.3f}, {1e3 * where[1]:.3f}) | {r['peak_point_temperature']:.0f} | "
        f"{r['max_point_temperature']:.0f} | {r['max_plastic_strain']:.2f} | {1e3 * r['final_length']:.2f} | "
        f"{1e3 * r['mushroom_radius']:.2f} | {r['coupled_energy_balance_error']:.1e} | {summary['wall_time']:.1f} |"
    )
ax_T.axhline(800, color="red", linewidth=0.8, label="ignition threshold 800 K")
ax_T.set_xlabel("t (us)")
ax_T.set_ylabel("hottest temperature of heat's field (K)")
ax_T.set_ylim(280, 1200)
ax_T.legend()
ax_l.set_xlabel("t (us)")
ax_l.set_ylabel("1 - smallest reactant fraction")
ax_l.legend()
fig.suptitle("PBX 9501-like Taylor bar at 450 m/s: plastic heating to Arrhenius runaway")
fig.tight_layout()
fig.savefig(os.path.join(root, "doc", "figures", "taylor_bar_energetic.png"), dpi=120)
