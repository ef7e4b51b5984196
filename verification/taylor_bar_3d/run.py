#!/usr/bin/python3
"""The copper Taylor bar in 3d (prm/taylor_bar_copper_3d_quarter.prm, a quarter
of the bar on gmsh O-grid meshes) with FE and CRK at several resolutions (cells
across the radius): final length and impact-face (mushroom) radius at 80 us
against the published ranges of /work/shared/reference/README.md, wall time per
resolution, and the 2-rank speed-up of the stepping at the finest resolution.

Rows are kept in results.json beside this script (a row is replaced when its
method, resolution, ranks and end time are run again), so methods may be run by
separate invocations side by side; results.md is rewritten from all rows."""

import argparse
import json
import os
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
SCENE = os.path.join(ROOT, "prm", "taylor_bar_copper_3d_quarter.prm")
sys.path.insert(0, os.path.dirname(HERE))
from discretizations_3d import METHODS  # noqa: E402

# Published ranges (reference README, "Taylor bar impact, copper").
LENGTH_RANGE = (21.4e-3, 21.7e-3)
RADIUS_RANGE = (7.0e-3, 7.2e-3)
# SPHinXsys test_3d_taylor_bar on this machine class (issue 17): 5 particles across the radius.
SPHINXSYS = "SPHinXsys (5 particles across the radius): 21.84 mm, 6.29 mm; it fails at 8 and 10"



def run(args, method, across, ranks, end_time):
    out = os.path.join(args.work, f"{method.replace(' ', '_')}_n{across}_np{ranks}_t{end_time}")
    command = [os.environ.get("EMBER", os.path.join(args.build, "ember")), SCENE, "--output-dir", out,
               "--set", f"Geometry/Mesh script numbers=n={across}",
               "--set", f"Time/End time={end_time}"]
    for setting in METHODS[method]:
        command += ["--set", setting]
    if ranks > 1:
        command = ["mpirun", "-np", str(ranks)] + command
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    start = time.time()
    done = subprocess.run(command, capture_output=True, text=True, env=env)
    wall = time.time() - start
    summary_file = os.path.join(out, "summary.json")
    summary = json.load(open(summary_file)) if os.path.exists(summary_file) else {}
    results, timers = summary.get("results", {}), summary.get("timers", {})
    nodes = results.get("mechanics_unknowns", 0) // 3
    steps = results.get("mechanics_substeps")
    stepping = timers.get("mechanics: time stepping")
    return {
        "method": method, "across": across, "ranks": ranks, "end_time": end_time, "nodes": nodes,
        "status": summary.get("status", "none") if done.returncode == 0 else "failed",
        "message": summary.get("message", done.stderr.strip()[-300:]),
        "final_length": results.get("final_length"), "mushroom_radius": results.get("mushroom_radius"),
        "max_plastic_strain": results.get("max_plastic_strain"),
        "energy_balance_error": results.get("max_energy_balance_error"),
        "substeps": steps, "stepping_seconds": stepping, "wall_seconds": wall,
        "us_per_node_step": 1e6 * stepping * ranks / (nodes * steps) if stepping and steps else None,
    }


def millimetres(x):
    return f"{x * 1e3:.2f}" if x is not None else "-"


def within(value, bounds):
    return "yes" if value is not None and bounds[0] <= value <= bounds[1] else "no"


def write_tables(rows):
    rows = sorted(rows, key=lambda r: (r["end_time"] != max(x["end_time"] for x in rows), r["method"],
                                       r["across"], r["ranks"]))
    json.dump(rows, open(os.path.join(HERE, "results.json"), "w"), indent=1)
    with open(os.path.join(HERE, "results.md"), "w") as md:
        md.write("# Copper Taylor bar in 3d, 227 m/s (prm/taylor_bar_copper_3d_quarter.prm)\n\n")
        md.write(f"Published at 80 us: final length {LENGTH_RANGE[0]*1e3:.1f}-{LENGTH_RANGE[1]*1e3:.1f} mm, "
                 f"mushroom radius {RADIUS_RANGE[0]*1e3:.1f}-{RADIUS_RANGE[1]*1e3:.1f} mm "
                 f"(/work/shared/reference/README.md). {SPHINXSYS} (issue 17).\n\n")
        md.write("Quarter bar, O-grid hexahedra with n cells across the radius (n + 1 nodes or particles "
                 "on a radius). Cost per node-step = stepping time x ranks / (nodes x CFL sub-steps). "
                 "The 80-us runs take minutes to hours and were run side by side (up to three on the two "
                 "cores), so their times carry contention; the speed table is "
                 "verification/explicit_speed_3d/results.md.\n\n")
        md.write("| method | n across radius | nodes | ranks | end time (us) | status | final length (mm) | in range "
                 "| mushroom radius (mm) | in range | peak eps_p | sub-steps | stepping (s) | wall (s) "
                 "| us per node-step |\n")
        md.write("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n")
        for r in rows:
            final = abs(r["end_time"] - 80e-6) < 1e-12
            md.write("| " + " | ".join([
                r["method"], str(r["across"]), str(r["nodes"]), str(r["ranks"]), f"{r['end_time'] * 1e6:g}",
                r["status"] if r["status"] != "failed" else "failed: " + r["message"][-80:].replace("|", "/"),
                millimetres(r["final_length"]), within(r["final_length"], LENGTH_RANGE) if final else "",
                millimetres(r["mushroom_radius"]), within(r["mushroom_radius"], RADIUS_RANGE) if final else "",
                f"{r['max_plastic_strain']:.2f}" if r.get("max_plastic_strain") is not None else "-",
                str(r["substeps"]), f"{r['stepping_seconds'] or 0:.1f}", f"{r['wall_seconds']:.1f}",
                f"{r['us_per_node_step']:.2f}" if r["us_per_node_step"] else "-"]) + " |\n")
        speedups = []
        for one in rows:
            two = [r for r in rows if r["ranks"] == 2 and r["method"] == one["method"] and
                   r["across"] == one["across"] and r["end_time"] == one["end_time"]]
            if one["ranks"] == 1 and two and one["stepping_seconds"] and two[0]["stepping_seconds"]:
                speedups.append(f"| {one['method']} | {one['across']} | {one['end_time'] * 1e6:g} | "
                                f"{one['stepping_seconds']:.1f} | {two[0]['stepping_seconds']:.1f} | "
                                f"{one['stepping_seconds'] / two[0]['stepping_seconds']:.2f} |")
        if speedups:
            md.write("\n2 ranks against 1 (the stepping, same run window):\n\n"
                     "| method | n across radius | end time (us) | 1 rank (s) | 2 ranks (s) | speed-up |\n"
                     "|---|---|---|---|---|---|\n" + "\n".join(speedups) + "\n")


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--build", default=os.path.join(ROOT, "build"))
    parser.add_argument("--methods", default="fe,fe one point,crk vci 8",
                        help="comma-separated, of: " + ", ".join(METHODS))
    parser.add_argument("--resolutions", default="6,10,16", help="cells across the radius (even)")
    parser.add_argument("--end-time", type=float, default=80e-6)
    parser.add_argument("--speedup-time", type=float, default=5e-6,
                        help="run window of the 1- and 2-rank comparison at the finest resolution (0: none)")
    parser.add_argument("--ranks", type=int, default=1, help="MPI ranks of the full-length runs")
    parser.add_argument("--speedup-only", action="store_true",
                        help="only the 1- and 2-rank comparison (at the largest of --resolutions)")
    parser.add_argument("--work", default="/tmp/ember_taylor_bar_3d")
    parser.add_argument("--tabulate", metavar="LOG", nargs="+",
                        help="only add the JSON lines that runs printed (e.g. invocations side by side) "
                             "to results.json and rewrite results.md")
    args = parser.parse_args()

    results_file = os.path.join(HERE, "results.json")
    rows = json.load(open(results_file)) if os.path.exists(results_file) else []
    resolutions = [int(x) for x in args.resolutions.split(",")]

    def keep(row):
        rows[:] = [r for r in rows if (r["method"], r["across"], r["ranks"], r["end_time"]) !=
                   (row["method"], row["across"], row["ranks"], row["end_time"])] + [row]
        write_tables(rows)
        print(json.dumps(row), flush=True)

    if args.tabulate:
        for line in (line for log in args.tabulate for line in open(log) if line.startswith("{")):
            row = json.loads(line)
            row["method"] = {"crk vci8": "crk vci 8"}.get(row["method"], row["method"])  # the first runs' name
            keep(row)
        return 0

    methods = args.methods.split(",")
    for method in methods:
        if method not in METHODS:
            parser.error(f"unknown method '{method}' (one of: {', '.join(METHODS)})")
    for method in methods:
        for across in resolutions if not args.speedup_only else []:
            keep(run(args, method, across, args.ranks, args.end_time))
        if args.speedup_time > 0:
            for ranks in (1, 2):
                keep(run(args, method, max(resolutions), ranks, args.speedup_time))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
