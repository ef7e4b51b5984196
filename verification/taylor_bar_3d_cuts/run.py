#!/usr/bin/python3
"""The 3d quarter copper Taylor bar at 1000 m/s with Johnson-Cook failure and cut kernels
(tests/examples/taylor_bar_copper_3d_quarter_1000_m_per_s_cuts, run longer): how far it gets,
what its energy account says on the way, and what its cuts cost.

Issue 13 asks for 1000 m/s to 40 us with the energy account within 2%. This bar cuts a particle
every few tens of ns after 5 us, and every cut rebuilds the nodal integration around it, so the
rebuild's cost decides how far a run can go (doc/mechanics.md, "Failure and separation").

The test, and so this study, holds every particle against the wall and the symmetry planes
(Mechanics/Particle contact); without it, material flowed through the wall from about 6 us
(doc/mechanics.md, "Failure and separation"; particles_behind_wall.py counts it).

Usage: verification/taylor_bar_3d_cuts/run.py [--build build] [--end 10e-6] [--tabulate-only]
A run to 15 us took 36 minutes on one rank here (2026-12-24, its first half beside a build). Writes results.md and results.json
beside this script; the run stays in <build>/verification/taylor_bar_3d_cuts.
"""
import argparse
import csv
import json
import os
import re
import subprocess

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.dirname(os.path.dirname(here))
parser = argparse.ArgumentParser()
parser.add_argument("--build", default=os.path.join(root, "build"))
parser.add_argument("--end", type=float, default=10e-6)
parser.add_argument("--tabulate-only", action="store_true",
                    help="re-read the run already in the build folder instead of running it")
args = parser.parse_args()
out = os.path.join(args.build, "verification", "taylor_bar_3d_cuts")

# The quick test's settings, read from its .args file so that the study runs what the test runs,
# with its end time replaced.
TEST_ARGS = os.path.join(root, "tests", "examples", "taylor_bar_copper_3d_quarter_1000_m_per_s_cuts.args")


def test_settings():
    with open(TEST_ARGS) as f:
        words = [line.strip() for line in f if line.strip()]
    settings = [words[k + 1] for k in range(len(words) - 1) if words[k] == "--set"]
    return [s for s in settings if not s.startswith("Time/End time=")]


# Locate stiffest mode changes nothing in the run; its log lines say where each estimate's
# stiffest mode sits, which is what a collapsing sub-step needs explained.
SETTINGS = test_settings() + [f"Time/End time={args.end:g}", "Output/Formats=none", "Output/Checkpoint interval=1",
                              "Mechanics/Locate stiffest mode=true"]


def run():
    command = [os.path.join(args.build, "ember"), os.path.join(root, "prm", "taylor_bar_copper_3d_quarter.prm"),
               "--output-dir", out]
    for s in SETTINGS:
        command += ["--set", s]
    subprocess.run(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


def count_log(path):
    """Cut events and the particles that broke off, by reason, from the run's log."""
    counts = {"cut_events": 0, "thinly_covered": 0, "folded": 0, "lanczos_iterations": []}
    with open(path) as f:
        for line in f:
            if "kernels cut (" in line:
                counts["cut_events"] += 1
            m = re.search(r": (\d+) particles whose nodal domains the cuts leave too thinly covered", line)
            if m:
                counts["thinly_covered"] += int(m.group(1))
            m = re.search(r": (\d+) particles whose points the rebuilt kinematics fold", line)
            if m:
                counts["folded"] += int(m.group(1))
            m = re.search(r"after (\d+) Lanczos iterations", line)
            if m:
                counts["lanczos_iterations"].append(int(m.group(1)))
    return counts


def value(v, spec, scale=1.0):
    """v formatted by spec, or n/a for a result a stopped run did not write."""
    return "n/a" if v is None else format(v * scale, spec)


def stiff_estimates(path, count=12):
    """The estimates with the largest omega_max, each with where its mode sits (Locate stiffest mode)."""
    estimates = []
    with open(path) as f:
        for line in f:
            m = re.search(r"omega_max = (\S+) 1/s after \d+ Lanczos iterations at t = (\S+) s", line)
            if m:
                estimates.append({"omega": float(m.group(1)), "time_us": float(m.group(2)) * 1e6, "where": ""})
            m = re.search(r"mechanics: stiffest mode (.*)$", line)
            if m and estimates:
                estimates[-1]["where"] = m.group(1)
    if not estimates:
        return [], 0.0, 0
    median = sorted(e["omega"] for e in estimates)[len(estimates) // 2]
    # One row a place: successive estimates often find the same mode again.
    places = {}
    for e in estimates:
        place = e["where"].split(")")[0] + ")"
        row = places.setdefault(place, dict(e, first_us=e["time_us"], last_us=e["time_us"], estimates=0))
        if e["omega"] > row["omega"]:
            row.update(omega=e["omega"], time_us=e["time_us"], where=e["where"])
        row["estimates"] += 1
        row["first_us"] = min(row["first_us"], e["time_us"])
        row["last_us"] = max(row["last_us"], e["time_us"])
    return sorted(places.values(), key=lambda e: -e["omega"])[:count], median, len(estimates)


def main():
    if not args.tabulate_only:
        run()
    with open(os.path.join(out, "summary.json")) as f:
        summary = json.load(f)
    # A run that stopped has no timers and only the results it reached; its message says why.
    results, timers = summary.get("results") or {}, summary.get("timers") or {}
    counts = count_log(os.path.join(out, "log.txt"))
    stiffest, median_omega, n_estimates = stiff_estimates(os.path.join(out, "log.txt"))
    with open(os.path.join(out, "time_series.csv")) as f:
        series = [{"time_us": float(r["time [s]"]) * 1e6, "energy_error": float(r["energy_balance_error [1]"]),
                   "kinetic": float(r["kinetic_energy [J]"]), "stored": float(r["stored_energy [J]"]),
                   "dissipated": float(r["dissipated_energy [J]"]), "external": float(r["external_work [J]"]),
                   "substeps": int(float(r["mechanics_substeps [1]"]))} for r in csv.DictReader(f)]
    cuts_time = timers.get("mechanics: kernel cuts", 0.0)
    record = {"status": summary["status"], "message": summary.get("message", ""), "end_time_asked_us": args.end * 1e6,
              "reached_us": series[-1]["time_us"], "wall_s": summary["wall_time"],
              "kernel_cuts_s": cuts_time, "estimates_s": timers.get("mechanics: stable-step estimate", 0.0),
              "forces_s": timers.get("mechanics: forces", 0.0), "commit": summary["commit"],
              "source_head": subprocess.run(["git", "-C", root, "rev-parse", "--short", "HEAD"], capture_output=True,
                                            text=True).stdout.strip(),
              "results": {k: results.get(k) for k in
                          ["mechanics_substeps", "max_energy_balance_error", "energy_balance_error", "kernel_cuts",
                           "failed_points", "free_particles", "final_length", "mushroom_radius",
                           "max_point_temperature", "max_plastic_strain", "particle_contact_penetration",
                           "particles_behind_planes_by_0.1h"]},
              "log": {k: v for k, v in counts.items() if k != "lanczos_iterations"},
              "stiffest_estimates": stiffest, "median_omega": median_omega,
              "series": series}
    with open(os.path.join(here, "results.json"), "w") as f:
        json.dump(record, f, indent=1)
    r = record["results"]
    lines = ["# 3d quarter copper Taylor bar at 1000 m/s with cut kernels", "",
             f"Written by run.py: ember built from {record['commit']} (a -dirty build is the tree before "
             f"its commit), tabulated at {record['source_head']}; one rank. Status: **{record['status']}**, "
             f"reached {record['reached_us']:.2f} us of {record['end_time_asked_us']:.2f} us."
             + (f" It stopped: {record['message']}" if record["message"] else ""), "",
             "| quantity | value |", "|---|---|",
             f"| wall time | {record['wall_s']:.0f} s |",
             f"| kernel cuts (rebuilds and the re-estimates inside them) | {cuts_time:.0f} s "
             f"({cuts_time / max(r['kernel_cuts'] or counts['cut_events'] or 1, 1):.2f} s a cut event) |",
             f"| stable-step estimates (all) | {record['estimates_s']:.0f} s |",
             f"| force evaluations | {record['forces_s']:.0f} s |",
             f"| sub-steps | {value(r['mechanics_substeps'], '.0f')} |",
             f"| cut events | {value(r['kernel_cuts'], '.0f')} |",
             f"| failed points / free particles | {value(r['failed_points'], '.0f')} / {value(r['free_particles'], '.0f')} |",
             f"| broke off: too thinly covered / folded by the rebuild | {counts['thinly_covered']} / {counts['folded']} |",
             f"| energy balance error, largest / last | {value(r['max_energy_balance_error'], '.2e')} / "
             f"{value(r['energy_balance_error'], '.2e')} |",
             f"| final length / mushroom radius | {value(r['final_length'], '.2f', 1e3)} mm / "
             f"{value(r['mushroom_radius'], '.2f', 1e3)} mm |",
             f"| largest point temperature | {value(r['max_point_temperature'], '.0f')} K |",
             f"| particles behind the wall or a symmetry plane by more than 0.1 h at the end / the deepest "
             f"penetration over the run (h = mean cell size) | {value(r['particles_behind_planes_by_0.1h'], '.0f')} / "
             f"{value(r['particle_contact_penetration'], '.2f')} h |", "",
             "The energy account (J): kinetic, stored and dissipated against the initial kinetic energy",
             "plus the work the boundary terms (symmetry penalties, the wall) did on the body.", "",
             "| t (us) | kinetic | stored | dissipated | boundary work | energy balance error | sub-steps |",
             "|---|---|---|---|---|---|---|"]
    lines += [f"| {s['time_us']:.1f} | {s['kinetic']:.1f} | {s['stored']:.2f} | {s['dissipated']:.1f} | "
              f"{s['external']:.2f} | {s['energy_error']:.2e} | {s['substeps']} |" for s in series]
    lines += ["", f"Where the stiffest modes of the run's {n_estimates} stable-step estimates sit (their median "
              f"omega_max: {median_omega:.3g} 1/s; Mechanics/Locate stiffest mode), one row a place, the stiffest "
              "first; each row quotes its stiffest estimate:", "",
              "| t (us), first - last | estimates | omega_max (1/s) | x median | the mode |", "|---|---|---|---|---|"]
    lines += [f"| {e['first_us']:.3f} - {e['last_us']:.3f} | {e['estimates']} | {e['omega']:.3g} | "
              f"{e['omega'] / median_omega:.1f} | {e['where']} |" for e in stiffest]
    with open(os.path.join(here, "results.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines))


main()
