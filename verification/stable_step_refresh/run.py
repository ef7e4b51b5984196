#!/usr/bin/python3
"""What the stable-step refresh buys (Mechanics/Eigenvalue refresh fraction), measured in one
invocation: each case runs without the refresh (one estimate at the start, and one after each
kernel cut) and with it (a new estimate whenever the spacing bound has fallen below the fraction
of its value at the last one), on the same build, one after the other.

Cases (doc/mechanics.md, "CFL"):
1. fe_227: FE Q1 copper Taylor bar at 227 m/s to 80 us (prm/taylor_bar_copper.prm), the verified
   benchmark: how much the answer moves.
2. scni_1000: the 2d CRK scni bar at 1000 m/s to 40 us (prm/taylor_bar_copper_1000_m_per_s_scni.prm),
   the crushed foot: the spacing bound falls to 3e-4 of its start while the spectrum does not.
3. cuts_3d_1000: the 3d quarter bar at 1000 m/s with Johnson-Cook failure and cut kernels to 2 us
   (tests/examples/taylor_bar_copper_3d_quarter_1000_m_per_s_cuts, run longer).

Usage: verification/stable_step_refresh/run.py [--build build] [--fraction 0.5] [--cases ...] [--tabulate-only]
Writes results.md and results.json beside this script.
"""
import argparse
import json
import os
import subprocess

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.dirname(os.path.dirname(here))
parser = argparse.ArgumentParser()
parser.add_argument("--build", default=os.path.join(root, "build"))
parser.add_argument("--fraction", type=float, default=0.5)
parser.add_argument("--cases", nargs="+", default=["fe_227", "scni_1000", "cuts_3d_1000"])
parser.add_argument("--tabulate-only", action="store_true",
                    help="re-read the runs already in the build folder instead of running them")
args = parser.parse_args()
work = os.path.join(args.build, "verification", "stable_step_refresh")

CUTS_3D = ["Discretization/Method=crk", "Discretization/CRK/Integration=scni",
           "Discretization/CRK/Nodal stabilization=natural", "Mechanics/Initial velocity z=-1000",
           "Material/Failure/Model=johnson-cook", "Mechanics/Separation=cut kernels",
           "Mechanics/Minimum step fraction=1e-4", "Time/End time=2e-6"]
CASES = {"fe_227": ("prm/taylor_bar_copper.prm", ["Discretization/Method=fe", "Time/End time=80e-6"]),
         # (the scene file's own refresh fraction is overridden by each run below)
         "scni_1000": ("prm/taylor_bar_copper_1000_m_per_s_scni.prm", ["Time/End time=40e-6"]),
         "cuts_3d_1000": ("prm/taylor_bar_copper_3d_quarter.prm", CUTS_3D)}
KEPT = ["mechanics_substeps", "mechanics_smallest_substep", "mechanics_eigenvalue_estimates",
        "mechanics_critical_step_ratio", "max_energy_balance_error", "final_length", "mushroom_radius",
        "max_plastic_strain", "kernel_cuts", "failed_points"]


def run(case, fraction):
    scene, settings = CASES[case]
    out = os.path.join(work, f"{case}_fraction_{fraction:g}")
    command = [os.path.join(args.build, "ember"), os.path.join(root, scene), "--output-dir", out,
               "--set", "Output/Formats=none", "--set", f"Mechanics/Eigenvalue refresh fraction={fraction:g}"]
    for s in settings:
        command += ["--set", s]
    if not args.tabulate_only:
        subprocess.run(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    with open(os.path.join(out, "summary.json")) as f:
        s = json.load(f)
    row = {"case": case, "fraction": fraction, "status": s["status"], "wall": s["wall_time"],
           "stepping": s["timers"].get("mechanics: time stepping"),
           "estimating": s["timers"].get("mechanics: stable-step estimate")}
    row.update({k: s.get("results", {}).get(k) for k in KEPT})
    return row


rows = []
for case in args.cases:
    for fraction in (0.0, args.fraction):
        rows.append(run(case, fraction))
with open(os.path.join(here, "results.json"), "w") as f:
    json.dump(rows, f, indent=1)


def fmt(value, digits=4):
    return "-" if value is None else (f"{value:.{digits}g}" if isinstance(value, float) else str(value))


lines = ["# Stable-step refresh: measured", "",
         f"Refresh fraction {args.fraction:g} against none, same build, one invocation of run.py.", "",
         "| case | fraction | status | sub-steps | estimates | last r | stepping (s) | of it estimating (s) "
         "| final length (mm) | mushroom radius (mm) | max energy error |",
         "|---|---|---|---|---|---|---|---|---|---|---|"]
for r in rows:
    lines.append(f"| {r['case']} | {r['fraction']:g} | {r['status']} | {fmt(r['mechanics_substeps'])} "
                 f"| {fmt(r['mechanics_eigenvalue_estimates'])} | {fmt(r['mechanics_critical_step_ratio'], 3)} "
                 f"| {fmt(r['stepping'], 3)} | {fmt(r['estimating'], 3)} "
                 f"| {fmt(1e3 * r['final_length'] if r['final_length'] else None, 6)} "
                 f"| {fmt(1e3 * r['mushroom_radius'] if r['mushroom_radius'] else None, 6)} "
                 f"| {fmt(r['max_energy_balance_error'], 3)} |")
lines += ["", "| case | sub-steps without / with | stepping time without / with | final length with / without - 1 |",
          "|---|---|---|---|"]
for without, with_refresh in zip(rows[0::2], rows[1::2]):
    if without["status"] != "completed" or with_refresh["status"] != "completed":
        continue
    lines.append(f"| {without['case']} | {without['mechanics_substeps'] / with_refresh['mechanics_substeps']:.2f} "
                 f"| {without['stepping'] / with_refresh['stepping']:.2f} "
                 f"| {with_refresh['final_length'] / without['final_length'] - 1:.2e} |")
with open(os.path.join(here, "results.md"), "w") as f:
    f.write("\n".join(lines) + "\n")
print("\n".join(lines))
