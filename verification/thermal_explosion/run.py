#!/usr/bin/python3
"""Thermal explosion of PBX 9501 bodies in a hot bath, measured in one invocation:

1. histories: the seed sphere (prm/pbx9501_sphere_hot_bath.prm) at 475 K with FE and
   CRK (runaway at the centre) and at 460 K (none), T_c = 467.99 K by the formula; the
   centre temperature against time goes to doc/figures/pbx9501_sphere_hot_bath.png;
2. coupling: the 1 cm disk at 470 K (prm/pbx9501_disk_hot_bath.prm, FE Q1): ignition
   time and wall time of the monolithic ARKODE system at two tolerances and of Strang
   splitting at four macro steps, errors against monolithic at rtol 1e-9;
3. ranks: a CRK disk with --particles-refinement particles (refinement 7 ~ 8e4 particles,
   ~ 1e5 with the boundary layer) to ignition on 1 and 2 MPI ranks, Strang splitting, with
   the cost split between conduction (heat: ...) and chemistry (chemistry: ...).

Usage: verification/thermal_explosion/run.py [--build build] [--crk-refinement 7] [--skip-ranks]
Writes results.md beside this script and the figure into doc/figures.
"""
import argparse
import csv
import json
import os
import subprocess
import time

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.dirname(os.path.dirname(here))
parser = argparse.ArgumentParser()
parser.add_argument("--build", default=os.path.join(root, "build"))
parser.add_argument("--crk-refinement", type=int, default=7)
parser.add_argument("--skip-ranks", action="store_true")
parser.add_argument("--only-ranks", action="store_true", help="part 3 alone (appends to results.md)")
args = parser.parse_args()
work = os.path.join(args.build, "verification", "thermal_explosion")
ember = os.path.join(args.build, "ember")
env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
sphere = "prm/pbx9501_sphere_hot_bath.prm"
disk = "prm/pbx9501_disk_hot_bath.prm"


def run(name, scene, settings, ranks=1):
    out = os.path.join(work, name)
    command = [ember, os.path.join(root, scene), "--output-dir", out]
    for setting in settings:
        command += ["--set", setting]
    if ranks > 1:
        command = ["mpirun", "-np", str(ranks)] + command
    start = time.time()
    subprocess.run(command, check=True, stdout=subprocess.DEVNULL, env=env)
    wall = time.time() - start
    with open(os.path.join(out, "summary.json")) as f:
        summary = json.load(f)
    return out, summary, wall


def history(out, column="T(p1)"):
    with open(os.path.join(out, "time_series.csv")) as f:
        # Columns are "name [unit]": keyed by name.
        rows = [{k.split(" [")[0]: v for k, v in row.items()} for row in csv.DictReader(f)]
    return [float(r["time"]) for r in rows], [float(r[column]) for r in rows]


lines = []

# 1. Seed sphere histories (and 2. below), unless only part 3 is asked for.
if not args.only_ranks:
    cases = [("sphere_fe_475", ["Time/End time=100", "Time/Time step=2"], "FE Q2, 475 K"),
             ("sphere_crk_475", ["Time/End time=100", "Time/Time step=2", "Discretization/Method=crk"], "CRK linear, 475 K"),
             ("sphere_fe_460", ["Time/End time=1500", "Heat/Fixed temperature=460", "Heat/Initial temperature=460"],
              "FE Q2, 460 K")]
    lines += ["## Seed sphere (r = 1 cm, T_c = 467.99 K by the formula)", "",
              "| case | ignition time (s) | centre T at the end (K) | wall (s) |", "|---|---|---|---|"]
    curves = []
    for name, settings, label in cases:
        out, s, wall = run(name, sphere, settings)
        r = s["results"]
        ignition = r.get("ignition_time")
        lines.append(f"| {label} | {ignition if ignition is not None else 'none'} | {r['T(p1)']:.2f} | {wall:.1f} |")
        curves.append((label, history(out)))

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(1, 2, figsize=(10, 4))
    for label, (t, T) in curves:
        target = ax[1] if "460" in label else ax[0]
        target.plot(t, T, label=label)
    ax[0].set_title("bath 475 K: runaway at the centre")
    ax[1].set_title("bath 460 K: a steady, hotter centre")
    for a in ax:
        a.set_xlabel("t (s)")
        a.set_ylabel("centre temperature (K)")
        a.legend()
    fig.tight_layout()
    os.makedirs(os.path.join(root, "doc", "figures"), exist_ok=True)
    fig.savefig(os.path.join(root, "doc", "figures", "pbx9501_sphere_hot_bath.png"), dpi=120)

    # 2. Monolithic against Strang on the disk at 470 K.
    _, reference, _ = run("disk_reference", disk, ["Time/Time step=5", "Chemistry/ARKODE/Relative tolerance=1e-9",
                                                    "Chemistry/ARKODE/Absolute tolerance=1e-11"])
    t_ref = reference["results"]["ignition_time"]
    lines += ["", f"## Coupling: disk r = 1 cm at 470 K, FE Q1 (reference: monolithic, rtol 1e-9, ignition at {t_ref:.4f} s)", "",
              "| coupling | macro step (s) | ARKODE rtol | ignition time (s) | relative error | wall (s) | ARKODE steps |",
              "|---|---|---|---|---|---|---|"]
    variants = [("monolithic", 20, 1e-4), ("monolithic", 20, 1e-6), ("strang", 8, 1e-6), ("strang", 4, 1e-6),
                ("strang", 2, 1e-6), ("strang", 1, 1e-6)]
    for coupling, step, rtol in variants:
        _, s, wall = run(f"disk_{coupling}_{step}_{rtol:g}", disk,
                         [f"Coupling/Heat and chemistry/Scheme={coupling}", f"Time/Time step={step}",
                          f"Chemistry/ARKODE/Relative tolerance={rtol}", f"Chemistry/ARKODE/Absolute tolerance={rtol * 1e-2}"])
        t = s["results"]["ignition_time"]
        lines.append(f"| {coupling} | {step} | {rtol:g} | {t:.4f} | {abs(t - t_ref) / t_ref:.2e} | {wall:.2f} | "
                     f"{s['results']['arkode']['steps']} |")



# 3. A large CRK disk on 1 and 2 ranks.
if not args.skip_ranks:
    lines += ["", f"## CRK disk on 1 and 2 ranks (refinement {args.crk_refinement}, Strang, 2 s steps, 470 K)", "",
              "| ranks | particles | ignition time (s) | wall (s) | conduction (s) | chemistry (s) | speed-up |",
              "|---|---|---|---|---|---|---|"]
    base = None
    for ranks in (1, 2):
        _, s, wall = run(f"crk_disk_r{args.crk_refinement}_{ranks}", disk,
                         ["Discretization/Method=crk", f"Geometry/Global refinement={args.crk_refinement}",
                          "Coupling/Heat and chemistry/Scheme=strang", "Time/Time step=2", "Time/End time=200",
                          "Heat/Linear solver/Solver=mumps"], ranks)
        timers = s["timers"]
        conduction = sum(v for k, v in timers.items() if k.startswith("heat:"))
        chemistry = sum(v for k, v in timers.items() if k.startswith("chemistry:"))
        base = base or wall
        lines.append(f"| {ranks} | {s['results'].get('heat_unknowns', s.get('n_unknowns'))} | "
                     f"{s['results'].get('ignition_time')} | {wall:.1f} | {conduction:.1f} | {chemistry:.1f} | "
                     f"{base / wall:.2f} |")

table = "\n".join(lines) + "\n"
with open(os.path.join(here, "results.md"), "a" if args.only_ranks else "w") as f:
    f.write(f"Measured {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())} on this machine "
            f"({os.cpu_count()} cores) in one invocation of run.py.\n\n" + table)
print(table)
