#!/usr/bin/python3
"""Separation and contact between pieces (doc/mechanics.md, "Failure and separation",
"Contact between pieces"), in one run:

- the separating copper strip (prm/separating_strip_copper.prm) with CRK scni and cut
  kernels, on 1 and 2 ranks, against FE Q1 with the same failure law (failure only);
- the colliding elastic bars (prm/colliding_bars_copper.prm) against elementary wave
  theory: the centres' velocities v0, v0/2, 0 (left) and 0, v0/2, v0 (right).

Writes results.md and results.json beside this script; plot.py draws them into
doc/figures/separation_and_contact.png."""
import argparse
import csv
import json
import os
import subprocess
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
STRIP = os.path.join(ROOT, "prm", "separating_strip_copper.prm")
BARS = os.path.join(ROOT, "prm", "colliding_bars_copper.prm")
# The bars' data (prm/colliding_bars_copper.prm): length, speed, c0 = sqrt(E / rho), and
# the time the gap closes to the contact distance, (1.25 mm - 0.5 mm) / v0.
L, V0, C0, T0 = 20e-3, 100.0, (117e9 / 8930) ** 0.5, 0.75e-3 / 100.0


def ember(args, scene, settings, out, ranks=1):
    command = [args.ember, scene, "--output-dir", out] + sum((["--set", s] for s in settings), [])
    if ranks > 1:
        command = ["mpirun", "-np", str(ranks)] + command
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    done = subprocess.run(command, capture_output=True, text=True, env=env)
    if done.returncode != 0:
        raise SystemExit(f"failed: {' '.join(command)}\n{done.stderr[-2000:]}")
    summary = json.load(open(os.path.join(out, "summary.json")))
    series = list(csv.DictReader(open(os.path.join(out, "time_series.csv"))))
    return summary, series


def column(series, name):
    key = next(k for k in series[0] if k.startswith(name + " ") or k == name)
    return [float(row[key]) for row in series]


def strip_case(args, label, settings, ranks):
    summary, series = ember(args, STRIP, settings, os.path.join(args.work, label), ranks)
    r = summary["results"]
    return {"label": label, "ranks": ranks, "time": column(series, "time"),
            "kinetic": column(series, "kinetic_energy"), "stored": column(series, "stored_energy"),
            "dissipated": column(series, "dissipated_energy"),
            "failed_points": r.get("failed_points"), "fragments": r.get("fragments"),
            "imbalance": r.get("fragment_force_imbalance"), "energy_error": r["max_energy_balance_error"],
            "substeps": r["mechanics_substeps"], "stepping": summary["timers"]["mechanics: time stepping"],
            "cuts_seconds": summary["timers"].get("mechanics: kernel cuts", 0.0)}


def theory_centre_velocities(t):
    """Left and right centres' velocities by one-dimensional wave theory."""
    a, b = T0 + L / (2 * C0), T0 + 3 * L / (2 * C0)
    if t < a:
        return V0, 0.0
    if t < b:
        return V0 / 2, V0 / 2
    return 0.0, V0


def bars_case(args):
    summary, series = ember(args, BARS, ["Time/Time step=0.25e-6"], os.path.join(args.work, "bars"))
    t, ua, ub = column(series, "time"), column(series, "u_x(p1)"), column(series, "u_x(p2)")
    mid = [(t[k] + t[k + 1]) / 2 for k in range(len(t) - 1)]
    va = [(ua[k + 1] - ua[k]) / (t[k + 1] - t[k]) for k in range(len(t) - 1)]
    vb = [(ub[k + 1] - ub[k]) / (t[k + 1] - t[k]) for k in range(len(t) - 1)]
    # The centres' displacements by the theory at the end, integrating its velocities.
    end = t[-1]
    a, b = T0 + L / (2 * C0), T0 + 3 * L / (2 * C0)
    theory_a = V0 * a + V0 / 2 * (b - a)
    theory_b = V0 / 2 * (b - a) + V0 * (end - b)
    r = summary["results"]
    return {"time": mid, "v_left": va, "v_right": vb, "end": end, "u_left": ua[-1], "u_right": ub[-1],
            "theory_u_left": theory_a, "theory_u_right": theory_b, "energy_error": r["max_energy_balance_error"],
            "overlap": r["piece_contact_overlap"], "fragments": r["fragments"],
            "contact_seconds": summary["timers"].get("mechanics: piece contact", 0.0),
            "stepping": summary["timers"]["mechanics: time stepping"]}


def write_results(strips, bars, measured):
    lines = [f"# Separation and contact between pieces (measured {measured}, one invocation of run.py)", "",
             "## The separating copper strip (prm/separating_strip_copper.prm)", "",
             "| case | ranks | failed points | pieces | force imbalance of a piece | largest energy error "
             "| kinetic / stored / dissipated at the end (J/m) | sub-steps | cuts' share of stepping |",
             "|---|---|---|---|---|---|---|---|---|"]
    for s in strips:
        pieces = s["fragments"] if s["fragments"] is not None else "(none kept)"
        imbalance = f"{s['imbalance']:.1e}" if s["imbalance"] is not None else ""
        lines.append(f"| {s['label']} | {s['ranks']} | {s['failed_points']} | {pieces} | {imbalance} "
                     f"| {s['energy_error']:.2e} | {s['kinetic'][-1]:.1f} / {s['stored'][-1]:.1f} / "
                     f"{s['dissipated'][-1]:.1f} | {s['substeps']} | {s['cuts_seconds'] / s['stepping']:.2f} |")
    lines += ["", "## Colliding elastic bars (prm/colliding_bars_copper.prm) against wave theory", "",
              f"c0 = {C0:.1f} m/s; the gap closes to the contact distance at t0 = {1e6 * T0:.2f} us; "
              f"the contact lasts 2 L / c0 = {2e6 * L / C0:.2f} us.", "",
              "| quantity | theory | measured |", "|---|---|---|",
              f"| left centre's displacement at {1e6 * bars['end']:.0f} us (mm) | {1e3 * bars['theory_u_left']:.4f} "
              f"| {1e3 * bars['u_left']:.4f} ({100 * (bars['u_left'] / bars['theory_u_left'] - 1):+.1f}%) |",
              f"| right centre's displacement (mm) | {1e3 * bars['theory_u_right']:.4f} "
              f"| {1e3 * bars['u_right']:.4f} ({100 * (bars['u_right'] / bars['theory_u_right'] - 1):+.1f}%) |",
              f"| largest energy balance error | 0 | {bars['energy_error']:.1e} |",
              f"| largest overlap / contact distance | | {bars['overlap']:.3f} |",
              f"| contact's share of the stepping time | | {bars['contact_seconds'] / bars['stepping']:.2f} |",
              "", "Centre velocities (finite differences of the monitor points' displacement):", "",
              "| t (us) | left: theory | left | right: theory | right |", "|---|---|---|---|---|"]
    for k in range(0, len(bars["time"]), 4):
        t = bars["time"][k]
        ta, tb = theory_centre_velocities(t)
        lines.append(f"| {1e6 * t:.2f} | {ta:.0f} | {bars['v_left'][k]:.1f} | {tb:.0f} | {bars['v_right'][k]:.1f} |")
    lines += ["", "![](../../doc/figures/separation_and_contact.png)"]
    open(os.path.join(HERE, "results.md"), "w").write("\n".join(lines) + "\n")
    json.dump({"measured": measured, "strips": strips, "bars": bars}, open(os.path.join(HERE, "results.json"), "w"))


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--build", default=os.path.join(ROOT, "build"))
    parser.add_argument("--work", default="/tmp/ember_separation_and_contact")
    args = parser.parse_args()
    args.ember = os.path.join(args.build, "ember")
    strips = [strip_case(args, "crk scni, cut kernels", ["Time/Time step=0.25e-6"], 1),
              strip_case(args, "crk scni, cut kernels", ["Time/Time step=0.25e-6"], 2),
              strip_case(args, "fe, failure only", ["Time/Time step=0.25e-6", "Discretization/Method=fe",
                                                    "Mechanics/Separation=none"], 1)]
    bars = bars_case(args)
    write_results(strips, bars, time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime()))
    print(open(os.path.join(HERE, "results.md")).read())


if __name__ == "__main__":
    main()
