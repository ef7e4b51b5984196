#!/usr/bin/python3
"""AMG scaling of 2D Q1 heat conduction: wall time split and CG iterations across
refinements, on 1 and 2 MPI ranks, with the parallel speed-up. Every number comes
from the summary.json of a run made by this script, in this one invocation.

Usage: verification/heat_amg_scaling/run.py [--build build] [--max-refinement 10]
Writes results.md (the table) and results.json beside this script.
"""
import argparse
import json
import os
import subprocess
import sys

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.dirname(os.path.dirname(here))

parser = argparse.ArgumentParser()
parser.add_argument("--build", default=os.path.join(root, "build"))
parser.add_argument("--min-refinement", type=int, default=6)
parser.add_argument("--max-refinement", type=int, default=10)
parser.add_argument("--repeat", type=int, default=2, help="runs per case; the fastest counts")
args = parser.parse_args()

env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
           OMP_NUM_THREADS="1")
ember = os.path.join(args.build, "ember")
work = os.path.join(args.build, "verification", "heat_amg_scaling")


def run(refinement, ranks):
    best = None
    for attempt in range(args.repeat):
        out = os.path.join(work, f"r{refinement}_n{ranks}")
        command = ([] if ranks == 1 else ["mpirun", "-np", str(ranks), "--bind-to", "core"]) + [
            ember, os.path.join(here, "poisson_q1.prm"), "--output-dir", out,
            "--set", f"Geometry/Global refinement={refinement}"]
        subprocess.run(command, env=env, check=True, stdout=subprocess.DEVNULL)
        with open(os.path.join(out, "summary.json")) as f:
            s = json.load(f)
        if best is None or s["wall_time"] < best["wall_time"]:
            best = s
    t = best["timers"]
    return {
        "refinement": refinement, "ranks": ranks, "unknowns": best["n_unknowns"],
        "mesh": t.get("mesh", 0), "setup": t.get("basis: setup", 0) + t["heat: setup"], "assembly": t["heat: assembly"],
        "solve": t["heat: solve"], "errors": t.get("verification", 0), "wall": best["wall_time"],
        "iterations": best["results"]["heat_linear_iterations"],
        "L2": best["results"]["convergence"]["cycles"][0]["L2"],
    }


rows = []
for r in range(args.min_refinement, args.max_refinement + 1):
    for n in (1, 2):
        rows.append(run(r, n))
        print(rows[-1], file=sys.stderr)

lines = ["| refinement | unknowns | ranks | mesh (s) | setup (s) | assembly (s) | solve (s) | errors (s) | total (s) | CG iterations | L2 error | speed-up (total) | speed-up (solve) |",
         "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
for row in rows:
    serial = next(x for x in rows if x["refinement"] == row["refinement"] and x["ranks"] == 1)
    lines.append("| {refinement} | {unknowns} | {ranks} | {mesh:.3f} | {setup:.3f} | {assembly:.3f} | {solve:.3f} | {errors:.3f} | "
                 "{wall:.2f} | {iterations} | {L2:.3e} | {su:.2f} | {ss:.2f} |".format(
                     su=serial["wall"] / row["wall"], ss=serial["solve"] / row["solve"], **row))
table = "\n".join(lines)
with open(os.path.join(here, "results.md"), "w") as f:
    f.write(table + "\n")
with open(os.path.join(here, "results.json"), "w") as f:
    json.dump(rows, f, indent=1)
print(table)
