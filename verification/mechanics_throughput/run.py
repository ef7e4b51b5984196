#!/usr/bin/python3
"""Throughput of the explicit mechanics on the copper Taylor bar (prm/taylor_bar_copper.prm),
the first --end-time seconds of the impact, measured in one invocation:

- node-steps per second per core (nodes = mechanics unknowns / 2: FE nodes or CRK particles,
  steps = the CFL sub-steps taken), from the "mechanics: time stepping" timer section (it
  contains the force computation), for FE and CRK at several refinements;
- the CRK / FE cost ratio at equal node counts (same mesh: FE Q1 nodes are the particles);
- growth of the cost with the node count (linear expected);
- the speed-up on 2 MPI ranks at the finest refinement.

Usage: verification/mechanics_throughput/run.py [--build build] [--refinements 1 2 3] [--end-time 5e-6]
Writes results.md beside this script.
"""
import argparse
import json
import os
import subprocess
import time

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.dirname(os.path.dirname(here))
parser = argparse.ArgumentParser()
parser.add_argument("--build", default=os.path.join(root, "build"))
parser.add_argument("--refinements", type=int, nargs="+", default=[1, 2, 3])
parser.add_argument("--end-time", default="5e-6")
args = parser.parse_args()
work = os.path.join(args.build, "verification", "mechanics_throughput")
env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")


def run(method, refinement, ranks=1):
    out = os.path.join(work, f"{method}_r{refinement}_np{ranks}")
    command = [os.path.join(args.build, "ember"), os.path.join(root, "prm/taylor_bar_copper.prm"),
               "--output-dir", out, "--set", f"Discretization/Method={method}",
               "--set", f"Geometry/Global refinement={refinement}", "--set", f"Time/End time={args.end_time}",
               "--set", "Output/Formats=none"]
    if ranks > 1:
        command = ["mpirun", "-np", str(ranks)] + command
    start = time.time()
    subprocess.run(command, check=True, stdout=subprocess.DEVNULL, env=env)
    wall = time.time() - start
    with open(os.path.join(out, "summary.json")) as f:
        s = json.load(f)
    r, timers = s["results"], s["timers"]
    stepping = timers["mechanics: time stepping"]  # contains the nested "mechanics: forces"
    nodes = r["mechanics_unknowns"] // 2
    return {"method": method, "refinement": refinement, "ranks": ranks, "nodes": nodes,
            "steps": r["mechanics_substeps"], "stepping": stepping, "wall": wall,
            "rate": nodes * r["mechanics_substeps"] / stepping / ranks}


rows = []
for refinement in args.refinements:
    for method in ("fe", "crk"):
        rows.append(run(method, refinement))
finest = max(args.refinements)
for method in ("fe", "crk"):
    rows.append(run(method, finest, 2))

lines = [f"Measured {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())} on this machine ({os.cpu_count()} cores), "
         f"Taylor bar to t = {args.end_time} s, one invocation of run.py.", "",
         "| method | refinement | nodes | ranks | CFL steps | stepping (s) | wall (s) | node-steps / s / core | cost per node-step (us) |",
         "|---|---|---|---|---|---|---|---|---|"]
for r in rows:
    lines.append(f"| {r['method']} | {r['refinement']} | {r['nodes']} | {r['ranks']} | {r['steps']} | {r['stepping']:.2f} | "
                 f"{r['wall']:.1f} | {r['rate']:.3g} | {1e6 / r['rate']:.2f} |")
lines += ["", "| refinement | CRK / FE cost per node-step | FE cost growth vs previous | CRK cost growth vs previous |",
          "|---|---|---|---|"]
serial = {(r["method"], r["refinement"]): r for r in rows if r["ranks"] == 1}
previous = None
for refinement in args.refinements:
    fe, crk = serial[("fe", refinement)], serial[("crk", refinement)]
    growth = ""
    if previous is not None:
        pf, pc = serial[("fe", previous)], serial[("crk", previous)]
        # Work per simulated time: nodes x steps; linear cost means stepping / (nodes x steps) stays flat.
        growth = (f"| {fe['stepping'] / pf['stepping']:.2f}x for {fe['nodes'] * fe['steps'] / (pf['nodes'] * pf['steps']):.2f}x "
                  f"node-steps | {crk['stepping'] / pc['stepping']:.2f}x for "
                  f"{crk['nodes'] * crk['steps'] / (pc['nodes'] * pc['steps']):.2f}x node-steps |")
    else:
        growth = "| - | - |"
    lines.append(f"| {refinement} | {fe['rate'] / crk['rate']:.2f} {growth}")
    previous = refinement
lines += ["", "| method | refinement | 2-rank speed-up of the stepping |", "|---|---|---|"]
for method in ("fe", "crk"):
    one = serial[(method, finest)]
    two = next(r for r in rows if r["ranks"] == 2 and r["method"] == method)
    lines.append(f"| {method} | {finest} | {one['stepping'] / two['stepping']:.2f} |")
table = "\n".join(lines) + "\n"
with open(os.path.join(here, "results.md"), "w") as f:
    f.write(table)
print(table)
