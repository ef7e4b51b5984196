#!/usr/bin/python3
"""3d CRK at 1e6 particles (issue 12): memory per rank on 1 and 2 ranks, throughput, FE beside it.

Runs cube.prm (a neo-Hookean cube pulled apart on its x faces, CRK linear with VCI at one
point a cell and hourglass control) at --cells^3 cells, (cells + 1)^3 particles:
  - CRK on 1 rank for --short sub-steps (set-up, memory, cost a particle-step);
  - CRK on 2 ranks for --long sub-steps (memory per rank, throughput over a few hundred steps);
  - FE Q1 at one point a cell on 1 and 2 ranks for --short sub-steps (cost a node-step beside CRK).
Sub-steps are counted by the run (mechanics_substeps); the cost of one is the
"mechanics: time stepping" timer over their number. Peak resident memory is summary.json's
peak_memory_per_rank_mb (VmHWM of each rank). Writes results.md and results.json beside this script and
doc/figures/crk_scale_3d.png.

Usage: verification/crk_scale_3d/run.py [--build build] [--cells 100] [--work /tmp/ember_crk_scale_3d]
                                        [--short 20] [--long 300] [--tabulate-only]
"""
import argparse
import json
import os
import subprocess
import sys
import time

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.dirname(os.path.dirname(here))
sys.path.insert(0, os.path.dirname(here))
import figures  # noqa: E402

parser = argparse.ArgumentParser()
parser.add_argument("--build", default=os.path.join(root, "build"))
parser.add_argument("--cells", type=int, default=100)
parser.add_argument("--work", default="/tmp/ember_crk_scale_3d")
parser.add_argument("--short", type=int, default=20, help="sub-steps of the 1-rank and FE runs")
parser.add_argument("--long", type=int, default=300, help="sub-steps of the 2-rank CRK run")
parser.add_argument("--tabulate-only", action="store_true",
                    help="read the summaries a previous run left in --work instead of running")
args = parser.parse_args()
environment = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
# The critical sub-step of this cube is about 0.16 / cells ms (Lanczos estimate at 20 and 40
# cells), so an end time of n * 0.16 / cells ms gives about n sub-steps.
SUB_STEP = 1.6e-4 / args.cells


def run(method, ranks, sub_steps):
    out = os.path.join(args.work, f"{method}_np{ranks}_{sub_steps}")
    n = args.cells
    end = sub_steps * SUB_STEP
    command = ["mpirun", "-np", str(ranks), os.path.join(args.build, "ember"), os.path.join(here, "cube.prm"),
               "--output-dir", out, "--set", f"Geometry/Generator arguments={n}, {n}, {n} : 0, 0, 0 : 1, 1, 1 : true",
               "--set", f"Time/End time={end:.6g}", "--set", f"Time/Time step={end / 4:.6g}",
               "--set", f"Discretization/Method={method}"]
    if method == "fe":
        command += ["--set", "Discretization/CRK/Integration=gauss"]
    if not args.tabulate_only:
        subprocess.run(command, check=True, stdout=subprocess.DEVNULL, env=environment)
    summary = json.load(open(os.path.join(out, "summary.json")))
    wall = summary["wall_time"]
    r, timers = summary["results"], summary["timers"]
    nodes = r["mechanics_unknowns"] // 3
    stepping = timers["mechanics: time stepping"]
    setup = sum(v for k, v in timers.items() if k != "mechanics: time stepping" and k != "mechanics: forces"
                and k != "output")
    return {"finished": os.path.getmtime(os.path.join(out, "summary.json")), "method": method, "ranks": ranks, "nodes": nodes, "steps": r["mechanics_substeps"],
            "memory": summary["peak_memory_per_rank_mb"], "stepping": stepping, "setup": setup,
            "estimate": timers.get("mechanics: stable-step estimate", 0.0), "wall": wall,
            "per_step_us": stepping / r["mechanics_substeps"] / nodes * ranks * 1e6}


def main():
    os.makedirs(args.work, exist_ok=True)
    runs = [run("crk", 1, args.short), run("crk", 2, args.long), run("fe", 1, args.short), run("fe", 2, args.short)]
    rows = ["| method | ranks | particles or nodes | sub-steps | peak memory a rank (MB) | bytes a particle (largest rank x ranks) "
            "| set-up (s) | of which stable-step estimate (s) | core-us a particle-step | wall (s) |",
            "|---|---|---|---|---|---|---|---|---|---|"]
    for r in runs:
        rows.append("| %s | %d | %d | %d | %s | %.0f | %.1f | %.1f | %.2f | %.0f |"
                    % (r["method"].upper() if r["method"] == "fe" else "CRK", r["ranks"], r["nodes"], r["steps"],
                       ", ".join("%.0f" % m for m in r["memory"]), max(r["memory"]) * r["ranks"] * 2**20 / r["nodes"],
                       r["setup"], r["estimate"], r["per_step_us"], r["wall"]))
    crk1, crk2, fe1, fe2 = runs
    ratios = [
        "| memory of the largest rank, 2 ranks / 1 rank, CRK | %.2f (goal: at most 0.6) |"
        % (max(crk2["memory"]) / max(crk1["memory"])),
        "| memory, 2 ranks / 1 rank, FE | %.2f |" % (max(fe2["memory"]) / max(fe1["memory"])),
        "| 2-rank speed-up of a sub-step, CRK | %.2f (goal: at least 1.8) |"
        % ((crk1["stepping"] / crk1["steps"]) / (crk2["stepping"] / crk2["steps"])),
        "| 2-rank speed-up of a sub-step, FE | %.2f |"
        % ((fe1["stepping"] / fe1["steps"]) / (fe2["stepping"] / fe2["steps"])),
        "| CRK / FE cost a particle-step against a node-step, 1 rank | %.2f (goal: at most 1.5) |"
        % (crk1["per_step_us"] / fe1["per_step_us"]),
        "| CRK / FE memory, 1 rank | %.2f |" % (max(crk1["memory"]) / max(fe1["memory"])),
    ]
    text = ["# 3d CRK at scale: memory per rank, throughput, FE beside it", "",
            "Measured by `run.py` in one run on this machine (%s, 2 cores): cube.prm at %d^3 cells. "
            "Set-up is every timed section but the stepping and output (mesh, basis, mechanics set-up, "
            "stable-step estimate)." % (time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime(max(r["finished"] for r in runs))), args.cells), "",
            ] + rows + ["", "| ratio | measured |", "|---|---|"] + ratios
    text += ["", "![](../../doc/figures/crk_scale_3d.png)"]
    open(os.path.join(here, "results.md"), "w").write("\n".join(text) + "\n")
    json.dump(runs, open(os.path.join(here, "results.json"), "w"), indent=1)
    plot(runs)
    print("\n".join(text))


def plot(runs):
    plt = figures.pyplot()
    if plt is None:
        return
    labels = ["%s, %d rank%s" % ("CRK" if r["method"] == "crk" else "FE Q1", r["ranks"], "s" if r["ranks"] > 1 else "")
              for r in runs]
    fig, ax = plt.subplots(1, 2, figsize=(11, 4))
    ax[0].bar(labels, [max(r["memory"]) / 1024 for r in runs], color=["C0", "C0", "C1", "C1"])
    ax[0].set_ylabel("peak memory of the largest rank (GB)")
    ax[1].bar(labels, [r["per_step_us"] for r in runs], color=["C0", "C0", "C1", "C1"])
    ax[1].set_ylabel("core-microseconds a particle (node) sub-step")
    for a in ax:
        a.tick_params(axis="x", labelrotation=20)
    fig.suptitle("3d explicit mechanics, %d particles (cube.prm)" % runs[0]["nodes"])
    figures.save(fig, "crk_scale_3d")


if __name__ == "__main__":
    main()
