#!/usr/bin/python3
"""FE vs CRK convergence on the same meshes and quadrature: a smooth solution on the
square, the L-shape corner singularity, and the crack-tip solution on the square with
a slit. Each (geometry, method) is one `ember` run of the scene the quick tests use,
with --set overrides, writing its convergence.csv. This script tabulates the last
errors and rates, plots error vs unknowns and error vs wall time, and reports the
wall time each method needs to reach a given L2 error (log-log interpolation between
cycles). All numbers come from runs made by this one invocation.

Usage: verification/fe_vs_crk/run.py [--build build] [--cycles N]
Writes results.md beside this script and doc/figures/fe_vs_crk_*.png.
"""
import argparse
import csv
import math
import os
import subprocess

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.dirname(os.path.dirname(here))
parser = argparse.ArgumentParser()
parser.add_argument("--build", default=os.path.join(root, "build"))
parser.add_argument("--cycles", type=int, default=6)
parser.add_argument("--reuse", action="store_true", help="tabulate and plot existing results, run nothing")
args = parser.parse_args()
ember = os.path.join(args.build, "ember")
work = os.path.join(args.build, "verification", "fe_vs_crk")
env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1", OMP_NUM_THREADS="1")

CRK = ["Discretization/Method=crk"]
geometries = {
    "square": ("tests/heat/q1_convergence.prm", [
        # FE Q1 goes three cycles further (to 1e6 unknowns) so that it reaches 1e-6.
        ("FE Q1", ["Verification/Refinement cycles=+3"]),
        ("FE Q2", ["Discretization/FE degree=2"]),
        ("CRK linear", CRK),
        ("CRK linear VCI", CRK + ["Discretization/CRK/Integration=vci"]),
        ("CRK linear VCI jitter 0.3", CRK + ["Discretization/CRK/Integration=vci", "Discretization/CRK/Jitter=0.3"]),
        ("CRK quadratic VCI", CRK + ["Discretization/CRK/Basis degree=2", "Discretization/CRK/Integration=vci"]),
    ]),
    "lshape": ("tests/heat/lshape_singularity.prm", [
        ("FE Q1", []),
        ("CRK linear euclidean", CRK),
        ("CRK linear graph", CRK + ["Discretization/CRK/Kernel distance=graph"]),
    ]),
    "slit": ("tests/crk/slit.prm", [
        ("FE Q1", []),
        ("CRK linear euclidean", CRK),
        ("CRK linear graph", CRK + ["Discretization/CRK/Kernel distance=graph"]),
        ("CRK linear visibility", CRK + ["Discretization/CRK/Kernel distance=visibility"]),
        ("CRK quadratic graph VCI", CRK + ["Discretization/CRK/Kernel distance=graph",
                                           "Discretization/CRK/Basis degree=2", "Discretization/CRK/Integration=vci"]),
    ]),
}


def run(geometry, scene, label, overrides):
    out = os.path.join(work, geometry, label.replace(" ", "_"))
    cycles = args.cycles
    command = [ember, os.path.join(root, scene), "--output-dir", out, "--set", "Verification/Expected rates="]
    for o in overrides:
        if o.startswith("Verification/Refinement cycles=+"):
            cycles += int(o.split("+")[1])
        else:
            command += ["--set", o]
    command += ["--set", f"Verification/Refinement cycles={cycles}"]
    if not args.reuse:
        subprocess.run(command, env=env, check=True, stdout=subprocess.DEVNULL)
    with open(os.path.join(out, "convergence.csv")) as f:
        rows = [{k: float(v) for k, v in r.items()} for r in csv.DictReader(f)]
    return rows


def rate(rows, key):
    a, b = rows[-2], rows[-1]
    return math.log(a[key] / b[key]) / math.log(a["h"] / b["h"])


def time_to_reach(rows, target):
    """Wall time at which the L2 error reaches target, by log-log interpolation."""
    for a, b in zip(rows, rows[1:]):
        if b["L2"] <= target < a["L2"]:
            s = math.log(target / a["L2"]) / math.log(b["L2"] / a["L2"])
            return math.exp(math.log(max(a["wall_s"], 1e-6)) + s * (math.log(b["wall_s"]) - math.log(max(a["wall_s"], 1e-6))))
    return None


results = {}
for geometry, (scene, methods) in geometries.items():
    for label, overrides in methods:
        results[(geometry, label)] = run(geometry, scene, label, overrides)

lines = []
for geometry, (scene, methods) in geometries.items():
    lines += [f"### {geometry} (`{scene}`)", "",
              "| method | unknowns | L2 | H1 | Linf | L2 rate | H1 rate | wall (s), last cycle |",
              "|---|---|---|---|---|---|---|---|"]
    for label, _ in methods:
        rows = results[(geometry, label)]
        last = rows[-1]
        lines.append(f"| {label} | {int(last['n_dofs'])} | {last['L2']:.3e} | {last['H1']:.3e} | {last['Linf']:.3e} | "
                     f"{rate(rows, 'L2'):.2f} | {rate(rows, 'H1'):.2f} | {last['wall_s']:.2f} |")
    lines.append("")

# What accuracy costs in time, on the smooth problem.
lines += ["### Wall time to reach an L2 error (square, log-log interpolation between cycles)", "",
          "| method | L2 = 1e-4 | L2 = 1e-5 | L2 = 1e-6 |", "|---|---|---|---|"]
for label, _ in geometries["square"][1]:
    rows = results[("square", label)]
    cells = []
    for target in (1e-4, 1e-5, 1e-6):
        t = time_to_reach(rows, target)
        cells.append(f"{t:.3f} s" if t is not None else "not reached")
    lines.append(f"| {label} | " + " | ".join(cells) + " |")
lines.append("")
table = "\n".join(lines)
with open(os.path.join(here, "results.md"), "w") as f:
    f.write(table)
print(table)

try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    for geometry, (scene, methods) in geometries.items():
        fig, axes = plt.subplots(1, 3, figsize=(15, 4.5))
        for label, _ in methods:
            rows = results[(geometry, label)]
            n = [r["n_dofs"] for r in rows]
            axes[0].loglog(n, [r["L2"] for r in rows], "o-", label=label)
            axes[1].loglog(n, [r["H1"] for r in rows], "o-", label=label)
            axes[2].loglog([max(r["wall_s"], 1e-3) for r in rows], [r["L2"] for r in rows], "o-", label=label)
        axes[0].set(xlabel="unknowns", ylabel="L2 error", title=f"{geometry}: L2 error")
        axes[1].set(xlabel="unknowns", ylabel="H1 seminorm error", title=f"{geometry}: H1 error")
        axes[2].set(xlabel="wall time of the cycle (s)", ylabel="L2 error", title=f"{geometry}: accuracy vs time")
        for a in axes:
            a.grid(True, which="both", alpha=0.3)
        axes[0].legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(os.path.join(root, "doc", "figures", f"fe_vs_crk_{geometry}.png"), dpi=90)
except ImportError:
    print("matplotlib not found: no plots")
