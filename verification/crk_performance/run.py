#!/usr/bin/python3
"""CRK performance, measured in one invocation: the crk_benchmark program (neighbour
search against particle count, shape-function evaluations per second, memory per
particle), and FE Q1 against CRK heat conduction at equal unknowns on the unit square
(tests/heat/q1_convergence.prm, one cycle): set-up, assembly and solve times from
summary.json, and their ratios.

Usage: verification/crk_performance/run.py [--build build]
Writes results.md beside this script.
"""
import argparse
import json
import os
import subprocess

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.dirname(os.path.dirname(here))
parser = argparse.ArgumentParser()
parser.add_argument("--build", default=os.path.join(root, "build"))
args = parser.parse_args()
env = dict(os.environ, OMP_NUM_THREADS="1")
work = os.path.join(args.build, "verification", "crk_performance")
os.makedirs(work, exist_ok=True)

subprocess.run(["cmake", "--build", args.build, "--target", "crk_benchmark"], check=True, stdout=subprocess.DEVNULL)
benchmark = subprocess.run([os.path.join(args.build, "crk_benchmark")], cwd=work, check=True,
                           capture_output=True, text=True).stdout

methods = [("FE Q1", []), ("CRK linear", ["Discretization/Method=crk"]),
           ("CRK linear VCI", ["Discretization/Method=crk", "Discretization/CRK/Integration=vci"]),
           ("CRK linear graph", ["Discretization/Method=crk", "Discretization/CRK/Kernel distance=graph"]),
           ("CRK quadratic VCI", ["Discretization/Method=crk", "Discretization/CRK/Basis degree=2",
                                  "Discretization/CRK/Integration=vci"])]
lines = ["| unknowns | method | setup (s) | assembly (s) | solve (s) | iterations | assembly / FE | total / FE | L2 error |",
         "|---|---|---|---|---|---|---|---|---|"]
for refinement in (6, 7):
    fe = None
    for label, overrides in methods:
        out = os.path.join(work, f"r{refinement}_{label.replace(' ', '_')}")
        command = [os.path.join(args.build, "ember"), os.path.join(root, "tests/heat/q1_convergence.prm"),
                   "--output-dir", out, "--set", "Verification/Refinement cycles=1",
                   "--set", "Verification/Expected rates=", "--set", f"Geometry/Global refinement={refinement}"]
        for o in overrides:
            command += ["--set", o]
        subprocess.run(command, env=env, check=True, stdout=subprocess.DEVNULL)
        with open(os.path.join(out, "summary.json")) as f:
            s = json.load(f)
        t = s["timers"]
        # The basis (particles, distances, VCI) is built once a scene, in its own timer section.
        setup = t.get("basis: setup", 0.0) + t["heat: setup"]
        total = setup + t["heat: assembly"] + t["heat: solve"]
        row = dict(setup=setup, assembly=t["heat: assembly"], solve=t["heat: solve"], total=total)
        if fe is None:
            fe = row
        lines.append(f"| {s['n_unknowns']} | {label} | {row['setup']:.3f} | {row['assembly']:.3f} | {row['solve']:.3f} | "
                     f"{s['results']['heat_linear_iterations']} | {row['assembly'] / fe['assembly']:.1f} | "
                     f"{row['total'] / fe['total']:.1f} | {s['results']['convergence']['cycles'][0]['L2']:.3e} |")
table = benchmark + "\n\nFE Q1 against CRK at equal unknowns (unit square, steady heat):\n\n" + "\n".join(lines) + "\n"
with open(os.path.join(here, "results.md"), "w") as f:
    f.write(table)
print(table)
