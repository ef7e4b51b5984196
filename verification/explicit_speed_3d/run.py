#!/usr/bin/python3
"""3d explicit dynamics speed on the copper Taylor bar, FE Q1 and CRK, in one run:

- the issue's bar (prm/taylor_bar_copper_3d.prm: deal.II's cylinder refined twice,
  801 nodes, cells about 4 mm x 0.5 mm x 0.5 mm), first --end-time seconds;
- the well-shaped quarter bar (prm/taylor_bar_copper_3d_quarter.prm, 8 cells across
  the radius, 5002 nodes), first --quarter-end-time seconds, on 1 and 2 ranks;

for FE Q1 (8 Gauss points a cell), FE Q1 at one point a cell with hourglass
control, CRK linear with 27 Gauss points a cell (the default), CRK linear with
8 and 1 points a cell and variationally consistent integration (VCI), and CRK with one point a
particle (scni, stabilized conforming nodal integration). Reported: the cost per node- or particle-step (stepping time x
ranks / (nodes x CFL sub-steps)) against the goals (FE 1.5 us, CRK 3.7 us, the
SPHinXsys figure of issue 17), the force loop's time per part (Mechanics/Profile
force loop, a second run), and the finite-strain patch test of each integration.
Writes results.md (and results.json) beside this script."""

import argparse
import json
import os
import re
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
BAR = os.path.join(ROOT, "prm", "taylor_bar_copper_3d.prm")
QUARTER = os.path.join(ROOT, "prm", "taylor_bar_copper_3d_quarter.prm")
PATCH = os.path.join(ROOT, "tests", "mechanics", "patch_fe_3d_distorted.prm")
sys.path.insert(0, os.path.dirname(HERE))
import discretizations_3d  # noqa: E402

GOAL_US = {"fe": 1.5, "crk": 3.7}
# Measured before this work, not re-run by this script (the scene format has changed since).
BEFORE = """Before (f1d026c, the issue's bar to 10 us, one core): FE 684 sub-steps, forces 4.15 s = 7.6 us a
node-step (the issue measured 9.5 us including the rest of the step); CRK Gauss 27 673 sub-steps, 78-86 s =
145 us a particle-step (the issue: 95 us); CRK 8 points 30 us (the issue). Where the time went (perf, share of
the force loop's samples): FE: eigen-solves 64% (deal.II's Jacobi: 36% in the Hencky trial, 32% for the stable
step's smallest stretch), the rest of the material update 10%, kinematics and internal force 11%, F-bar 5%,
bulk viscosity 1%, assembly into PETSc 1.4%, the cell size recomputed every step 1.5%. CRK Gauss 27: kinematics
68%, internal force 16%, material update 12% (eigen-solve 10%); setup: 15% of the run in a quadratic IndexSet
insertion."""
SPHINXSYS_US = 3.7  # SPHinXsys test_3d_taylor_bar, 4,076 particles, one core (issue 17)
PARTS = ["kinematics", "material_update", "stable_step", "bulk_viscosity", "internal_force",
         "boundary_forces", "communication"]
# The studies' discretizations, and one not timed: 8 Gauss points without VCI fail the patch test.
METHODS = dict(discretizations_3d.METHODS)
METHODS["crk gauss 8"] = ["Discretization/Method=crk", "Discretization/Quadrature points=2"]


def ember(args, scene, settings, out, ranks=1):
    command = [args.ember, scene, "--output-dir", out]
    for setting in settings:
        command += ["--set", setting]
    if ranks > 1:
        command = ["mpirun", "-np", str(ranks)] + command
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    done = subprocess.run(command, capture_output=True, text=True, env=env)
    if done.returncode != 0:
        raise SystemExit(f"failed: {' '.join(command)}\n{done.stderr[-2000:]}")
    return done.stdout, json.load(open(os.path.join(out, "summary.json")))


def timed_run(args, case, scene, method, end_time, ranks):
    out = os.path.join(args.work, f"{case}_{method.replace(' ', '_')}_np{ranks}")
    settings = METHODS[method] + [f"Time/End time={end_time}", "Output/Formats=none"]
    log, summary = ember(args, scene, settings, out, ranks)
    results = summary["results"]
    nodes = results["mechanics_unknowns"] // 3
    steps = results["mechanics_substeps"]
    stepping = summary["timers"]["mechanics: time stepping"]
    reach = re.search(r"(\d+) unknowns reach a point on average, of (\d+)", log)
    row = {"case": case, "method": method, "ranks": ranks, "nodes": nodes, "steps": steps,
           "end_time": end_time, "stepping": stepping, "forces": summary["timers"]["mechanics: forces"],
           "us": 1e6 * stepping * ranks / (nodes * steps),
           "points_a_cell": ("1 a particle" if "nodal integration (" in log else
                             int(re.search(r"(\d+) (quadrature )?points a cell", log).group(1))),
           "unknowns_a_point": int(reach.group(1)) if reach else 8,
           "final_length": results.get("final_length")}
    if ranks == 1:
        # The parts, from a second run with the profile on (it reads the clock per part and cell).
        _, profiled = ember(args, scene, settings + ["Mechanics/Profile force loop=true"], out + "_profile")
        row["parts"] = profiled["results"]["force_profile"]
        row["profiled_forces"] = profiled["timers"]["mechanics: forces"]
    return row


def patch_error(args, method):
    out = os.path.join(args.work, f"patch_{method.replace(' ', '_')}")
    log, _ = ember(args, PATCH, METHODS[method], out)
    line = log.split("L2 error")[1].splitlines()[1].split()
    return float(line[4])


def write_results(rows, patches, measured):
    ranks_one = [r for r in rows if r["ranks"] == 1]
    lines = [f"# 3d explicit speed, copper Taylor bar (measured {measured}, "
             f"{os.cpu_count()} cores, one invocation of run.py)", "",
             "Cost = stepping time x ranks / (nodes or particles x CFL sub-steps). Goals of issue 17: FE Q1 "
             f"{GOAL_US['fe']} us, CRK {GOAL_US['crk']} us (SPHinXsys, test_3d_taylor_bar, one core).", "",
             "| case | method | points a cell | unknowns a point | nodes | ranks | sub-steps | stepping (s) "
             "| cost (us) | goal (us) | cost / SPHinXsys |", "|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        goal = GOAL_US[r["method"].split()[0]]
        lines.append(f"| {r['case']} | {r['method']} | {r['points_a_cell']} | {r['unknowns_a_point']} | {r['nodes']} "
                     f"| {r['ranks']} | {r['steps']} | {r['stepping']:.2f} | {r['us']:.2f} | {goal} "
                     f"| {r['us'] / SPHINXSYS_US:.2f} |")
    lines += ["", BEFORE.replace("\n", " "), "", "2 ranks against 1 (stepping time):", "", "| case | method | speed-up |", "|---|---|---|"]
    for two in [r for r in rows if r["ranks"] == 2]:
        one = next(r for r in ranks_one if r["case"] == two["case"] and r["method"] == two["method"])
        lines.append(f"| {two['case']} | {two['method']} | {one['stepping'] / two['stepping']:.2f} |")
    lines += ["", "Where the force loop's time goes (us per node- or particle-step, from a second run with "
              "Mechanics/Profile force loop = true; the stable step part includes the smallest principal "
              "stretch from the invariants of C, the material update the Hencky eigen-solve):", "",
              "| case | method | " + " | ".join(PARTS) + " | sum of parts | force loop (profiled run) |",
              "|---|---|" + "---|" * (len(PARTS) + 2)]
    for r in ranks_one:
        scale = 1e6 / (r["nodes"] * r["steps"])
        parts = [r["parts"][p] * scale for p in PARTS]
        lines.append(f"| {r['case']} | {r['method']} | " + " | ".join(f"{x:.2f}" for x in parts) +
                     f" | {sum(parts):.2f} | {r['profiled_forces'] * scale:.2f} |")
    lines += ["", "Finite-strain patch test on a distorted mesh (tests/mechanics/patch_fe_3d_distorted.prm: 27 "
              "general trilinear hexahedra, 64 nodes or particles, u = t L X, |F - I| ~ 0.3; L2 error of u at the "
              "end; quick tests hold the passing ones: patch_fe_3d_distorted, patch_fe_3d_one_point_distorted, "
              "patch_crk_3d, patch_crk_3d_vci_8_points):", "",
              "| integration | L2 error |", "|---|---|"]
    lines += [f"| {method} | {error:.2e} |" for method, error in patches.items()]
    open(os.path.join(HERE, "results.md"), "w").write("\n".join(lines) + "\n")
    json.dump({"measured": measured, "rows": rows, "patch": patches},
              open(os.path.join(HERE, "results.json"), "w"), indent=1)


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--build", default=os.path.join(ROOT, "build"))
    parser.add_argument("--end-time", default="10e-6", help="of the issue's bar")
    parser.add_argument("--quarter-end-time", default="2e-6", help="of the quarter bar")
    parser.add_argument("--work", default="/tmp/ember_explicit_speed_3d")
    parser.add_argument("--tabulate", action="store_true", help="only rewrite results.md from results.json")
    args = parser.parse_args()
    args.ember = os.path.join(args.build, "ember")
    if args.tabulate:
        saved = json.load(open(os.path.join(HERE, "results.json")))
        write_results(saved["rows"], saved["patch"], saved.get("measured", "at an earlier run"))
        return 0

    rows = []
    timed = ("fe", "fe one point", "crk gauss 27", "crk vci 8", "crk vci 1", "crk scni", "crk scni 1")
    for method in timed:
        rows.append(timed_run(args, "cylinder 801", BAR, method, args.end_time, 1))
    for method in timed:
        rows.append(timed_run(args, "quarter 5002", QUARTER, method, args.quarter_end_time, 1))
    for method in ("fe", "fe one point", "crk vci 8", "crk vci 1", "crk scni", "crk scni 1"):
        rows.append(timed_run(args, "quarter 5002", QUARTER, method, args.quarter_end_time, 2))
    patches = {method: patch_error(args, method) for method in METHODS}
    write_results(rows, patches, time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime()))
    print(open(os.path.join(HERE, "results.md")).read())
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
