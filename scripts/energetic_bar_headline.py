#!/usr/bin/env python3
"""The quick start's headline of the energetic Taylor bar (prm/taylor_bar_energetic_pbx9501.prm):
when and where it ignited, from summary.json, and a picture of its history (the hottest point's
temperature and the most reacted point's burnt fraction against time) from time_series.csv,
written as history.png beside them. Usage: energetic_bar_headline.py OUTPUT_DIR"""

import csv
import json
import os
import sys

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:  # the headline still prints; scripts/setup.sh installs python3-matplotlib
    plt = None


def main(directory):
    summary = json.load(open(os.path.join(directory, "summary.json")))
    results = summary.get("results", {})
    if summary.get("status") != "completed":
        print(f"The energetic bar did not complete: {summary.get('message')}")
        return 1
    picture = draw_history(directory)
    ignition = results.get("ignition_time")
    if ignition is None:
        print("Energetic Taylor bar: no ignition by the end of the run.")
    else:
        where = ", ".join(f"{1e3 * x:.2f}" for x in results.get("ignition_location", []))
        print(f"Energetic Taylor bar: ignition at t = {1e6 * ignition:.2f} us at ({where}) mm (r, z).")
    print(f"Its history: {picture or 'no picture (matplotlib is missing)'}; its fields: "
          f"{os.path.abspath(directory)}/fields.pvd (ParaView).")
    return 0


def draw_history(directory):
    """history.png of the run in @p directory; None without matplotlib."""
    if plt is None:
        return None
    with open(os.path.join(directory, "time_series.csv")) as f:
        rows = [{k.split(" [")[0]: float(v) for k, v in row.items()} for row in csv.DictReader(f)]
    t = [1e6 * r["time"] for r in rows]
    fig, (ax_T, ax_burnt) = plt.subplots(1, 2, figsize=(10, 4))
    ax_T.plot(t, [r["T_max"] for r in rows])
    ax_T.set(xlabel="time (us)", ylabel="hottest point (K)")
    ax_burnt.semilogy(t, [max(1 - r["lambda_min"], 1e-12) for r in rows])
    ax_burnt.set(xlabel="time (us)", ylabel="burnt fraction at the most reacted point")
    picture = os.path.join(os.path.abspath(directory), "history.png")
    fig.tight_layout()
    fig.savefig(picture, dpi=120)
    return picture


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1]))
