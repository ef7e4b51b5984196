#!/usr/bin/python3
"""Copper Taylor bar (prm/taylor_bar_copper.prm) with FE and CRK at several
mesh resolutions: final length, impact-face (mushroom) radius and peak
equivalent plastic strain, against the published ranges quoted in
/work/shared/reference/README.md. Writes results.md and results.json."""

import argparse
import csv
import json
import os
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
SCENE = os.path.join(ROOT, "prm", "taylor_bar_copper.prm")

# Published ranges (reference README, "Taylor bar impact, copper").
LENGTH_RANGE = (21.4e-3, 21.7e-3)
RADIUS_RANGE = (7.0e-3, 7.2e-3)
STRAIN_NEAR = 3.0


def run(build, method, refinement, work, extra, variant):
    out = os.path.join(work, f"{method}_r{refinement}")
    command = [os.environ.get("EMBER", os.path.join(build, "ember")), "--deterministic", "--output-dir", out,
               "--set", f"Discretization/Method={method}",
               "--set", f"Geometry/Global refinement={refinement}"]
    for setting in extra:
        command += ["--set", setting]
    command.append(SCENE)
    start = time.time()
    done = subprocess.run(command, capture_output=True, text=True)
    wall = time.time() - start
    summary_file = os.path.join(out, "summary.json")
    summary = json.load(open(summary_file)) if os.path.exists(summary_file) else {}
    results = summary.get("results", {})
    return {
        "variant": variant,
        "method": method,
        "refinement": refinement,
        "cells": 10 * 4 ** refinement,
        "status": summary.get("status", "none") if done.returncode == 0 else "failed",
        "message": summary.get("message", done.stderr.strip()[-300:]),
        "final_length": results.get("final_length"),
        "mushroom_radius": results.get("mushroom_radius"),
        "max_plastic_strain": results.get("max_plastic_strain"),
        "centre_plastic_strain": results.get("eps_p(p1)"),
        "half_radius_plastic_strain": results.get("eps_p(p2)"),
        "centre_lift_off": centre_lift_off(out),
        "energy_balance_error": results.get("max_energy_balance_error"),
        "substeps": results.get("mechanics_substeps"),
        "wall_seconds": wall,
    }


def centre_lift_off(out):
    """The largest height of the impact face's centre above the wall (m), from
    time_series.csv (u_y(p1), p1 = (0, 0) on the wall plane y = 0)."""
    path = os.path.join(out, "time_series.csv")
    if not os.path.exists(path):
        return None
    with open(path) as f:
        # Columns are "name [unit]": keyed by name.
        rows = [{k.split(" [")[0]: v for k, v in row.items()} for row in csv.DictReader(f)]
    return max((float(row["u_y(p1)"]) for row in rows if row.get("u_y(p1)")), default=None)


def millimetres(x):
    return f"{x * 1e3:.2f}" if x is not None else "-"


def number(x, form):
    return form.format(x) if x is not None else "-"


def within(value, bounds):
    return value is not None and bounds[0] <= value <= bounds[1]


def write_tables(rows):
    """results.json and results.md from the rows measured so far."""
    json.dump(rows, open(os.path.join(HERE, "results.json"), "w"), indent=1)
    with open(os.path.join(HERE, "results.md"), "w") as md:
        md.write("# Copper Taylor bar, 227 m/s, 80 us (prm/taylor_bar_copper.prm)\n\n")
        md.write(f"Published: final length {LENGTH_RANGE[0]*1e3:.1f}-{LENGTH_RANGE[1]*1e3:.1f} mm, "
                 f"mushroom radius {RADIUS_RANGE[0]*1e3:.1f}-{RADIUS_RANGE[1]*1e3:.1f} mm, "
                 f"peak plastic strain near {STRAIN_NEAR:g} (/work/shared/reference/README.md).\n\n")
        md.write("eps_p centre is the equivalent plastic strain at the centre of the impact face (the "
                 "quadrature point nearest to it), where the peak of the body is; it grows with "
                 "refinement. ")
        md.write("eps_p at r = R0/2 is that of the impact face half the initial radius out (1.6 mm), "
                 "which converges. Lift-off is the largest height the face centre reaches above the "
                 "wall (it leaves the wall a few microseconds after impact and comes back).\n\n")
        md.write("| face | method | cells | status | final length (mm) | in range | mushroom radius (mm) | in range "
                 "| eps_p centre (= peak) | eps_p at r = R0/2 | centre lift-off (mm) | max energy error "
                 "| sub-steps | wall (s) |\n")
        md.write("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n")
        for row in rows:
            md.write("| " + " | ".join([
                row.get("variant", "bilateral"), row["method"], str(row["cells"]), row["status"],
                millimetres(row["final_length"]),
                "yes" if within(row["final_length"], LENGTH_RANGE) else "no",
                millimetres(row["mushroom_radius"]),
                "yes" if within(row["mushroom_radius"], RADIUS_RANGE) else "no",
                number(row.get("centre_plastic_strain"), "{:.2f}") +
                ("" if row.get("centre_plastic_strain") == row["max_plastic_strain"]
                 else f" (peak {number(row['max_plastic_strain'], '{:.2f}')})"),
                number(row.get("half_radius_plastic_strain"), "{:.2f}"),
                millimetres(row.get("centre_lift_off")),
                number(row["energy_balance_error"], "{:.2e}"),
                str(row["substeps"]), f"{row['wall_seconds']:.1f}"]) + " |\n")


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--build", default=os.path.join(ROOT, "build"))
    parser.add_argument("--refinements", default="1,2,3")
    parser.add_argument("--methods", default="fe,crk")
    parser.add_argument("--work", default="/tmp/ember_taylor_bar")
    parser.add_argument("--variant", default="bilateral",
                        help="a label for the rows of this invocation, e.g. bilateral (the scene as it is), "
                             "unilateral or held (with the --set that make them)")
    parser.add_argument("--set", action="append", default=[], metavar="PATH=VALUE",
                        help="extra scene settings, e.g. --set Output/Formats=vtu to keep the "
                             "fields for plot_shape.py")
    parser.add_argument("--tabulate", metavar="LOG", nargs="+",
                        help="only write the tables from the JSON lines previous runs printed "
                             "(e.g. one log per method, run side by side)")
    args = parser.parse_args()
    if args.tabulate:
        write_tables([json.loads(line) for log in args.tabulate for line in open(log) if line.startswith("{")])
        return 0

    rows = []
    for method in args.methods.split(","):
        for r in [int(x) for x in args.refinements.split(",")]:
            row = run(args.build, method, r, args.work, args.set, args.variant)
            rows.append(row)
            print(json.dumps(row), flush=True)
            write_tables(rows)

    return 0


if __name__ == "__main__":
    sys.exit(main())
