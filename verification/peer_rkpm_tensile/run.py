#!/usr/bin/python3
"""Ember's CRK against the peer RKPM code rkpm-rk4 on the peer's tensile case, in one run:

- builds rkpm-rk4 (../shared/peers/rkpm-rk4, needs libeigen3-dev) into --work and runs its
  `tensile` benchmark (441 particles, RK4, dt = 1e-6, 10,001 steps to t = 0.01);
- runs the same case as an Ember scene (tensile.prm) with CRK, and with FE for reference;
- compares cost: particle-steps per second on one core (the peer's steps are RK4 steps of
  four force evaluations, Ember's are central-difference CFL sub-steps of one) and the wall
  time to t = 0.01; and the displacements of the particles at tensile.prm's monitor points
  (the peer's from its last VTK file, x - X).

Usage: verification/peer_rkpm_tensile/run.py [--build build] [--work /tmp/ember_peer_rkpm]
       [--ember-settings "Mechanics/Mean dilatation=false" ...]
Writes results.md beside this script.
"""
import argparse
import json
import os
import shutil
import subprocess
import time

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.dirname(os.path.dirname(here))
peer_source = os.path.normpath(os.path.join(root, "..", "shared", "peers", "rkpm-rk4"))
parser = argparse.ArgumentParser()
parser.add_argument("--build", default=os.path.join(root, "build"))
parser.add_argument("--work", default="/tmp/ember_peer_rkpm")
parser.add_argument("--peer", default=peer_source, help="the rkpm-rk4 source tree")
parser.add_argument("--ember-settings", nargs="*",
                    default=[],
                    help="--set assignments for the Ember runs (default: none, the scene's and Ember's defaults)")
args = parser.parse_args()
os.makedirs(args.work, exist_ok=True)
SCENE = os.path.join(here, "tensile.prm")
DX = 0.05  # the peer's particle spacing, 1 / (21 - 1)


def build_peer():
    if not os.path.isdir("/usr/include/eigen3"):
        raise SystemExit("rkpm-rk4 needs Eigen: apt-get install -y libeigen3-dev")
    build = os.path.join(args.work, "build-rkpm")
    subprocess.run(["cmake", "-S", args.peer, "-B", build, "-DEIGEN3_INCLUDE_DIR=/usr/include/eigen3",
                    "-DCMAKE_BUILD_TYPE=Release"], check=True, stdout=subprocess.DEVNULL)
    subprocess.run(["cmake", "--build", build, "-j2", "--target", "tensile"], check=True, stdout=subprocess.DEVNULL)
    return os.path.join(build, "bin", "tensile")


def run_peer(program):
    folder = os.path.join(args.work, "run-rkpm")
    shutil.rmtree(folder, ignore_errors=True)
    os.makedirs(folder)
    start = time.time()
    with open(os.path.join(folder, "log"), "w") as log:
        subprocess.run([program], cwd=folder, check=True, stdout=log)
    wall = time.time() - start
    last = sorted(f for f in os.listdir(folder) if f.endswith(".vtk"))[-1]
    return {"wall": wall, "steps": 10001, "particles": 441, "positions": read_vtk_points(os.path.join(folder, last)),
            "last_file": last}


def read_vtk_points(path):
    """The current positions of the peer's particles, in its order (particle i * 21 + j at X = (i dx, j dx))."""
    lines = open(path).read().split("\n")
    start = next(i for i, line in enumerate(lines) if line.startswith("POINTS"))
    n = int(lines[start].split()[1])
    return [tuple(float(v) for v in lines[start + 1 + k].split()[:2]) for k in range(n)]


def run_ember(method, extra=()):
    out = os.path.join(args.work, "ember_" + method + "".join("_" + str(len(e)) for e in extra))
    command = [os.path.join(args.build, "ember"), SCENE, "--output-dir", out, "--set", f"Discretization/Method={method}"]
    for setting in list(args.ember_settings) + list(extra):
        command += ["--set", setting]
    start = time.time()
    subprocess.run(command, check=True, stdout=subprocess.DEVNULL)
    wall = time.time() - start
    summary = json.load(open(os.path.join(out, "summary.json")))
    r = summary["results"]
    return {"wall": wall, "stepping": summary["timers"]["mechanics: time stepping"],
            "setup": sum(v for k, v in summary["timers"].items() if "setup" in k),
            "steps": r["mechanics_substeps"], "particles": r["mechanics_unknowns"] // 2,
            "displacements": [(r[f"u_x(p{k})"], r[f"u_y(p{k})"]) for k in range(1, len(monitor_points()) + 1)]}


def monitor_points():
    for line in open(SCENE):
        if line.strip().startswith("set Monitor points"):
            return [tuple(float(c) for c in p.split(",")) for p in line.split("=", 1)[1].split(";")]


def peer_displacement(positions, point):
    i, j = round(point[0] / DX), round(point[1] / DX)
    x, y = positions[i * 21 + j]
    return x - i * DX, y - j * DX


def table(peer, ember):
    rows = ["| code | steps | particle-steps/s (one core) | wall to t = 0.01 (s) | Ember CRK's advantage |",
            "|---|---|---|---|---|"]
    peer_rate = peer["particles"] * peer["steps"] / peer["wall"]
    rows.append("| rkpm-rk4 (RK4, 4 force evaluations a step) | %d | %.3g | %.2f | |" % (peer["steps"], peer_rate, peer["wall"]))
    for method, e in ember.items():
        rate = e["particles"] * e["steps"] / e["stepping"]
        advantage = "%.1fx a particle-step, %.1fx in time to solution" % (rate / peer_rate, peer["wall"] / e["wall"]) \
            if method.startswith("crk") else ""
        rows.append("| Ember %s (central differences, CFL sub-steps) | %d | %.3g | %.2f (setup %.2f) | %s |"
                    % (method.replace("crk", "CRK").replace("fe", "FE"), e["steps"], rate, e["wall"], e["setup"],
                       advantage))
    return rows


def displacement_table(peer, ember):
    rows = ["| X | peer u | Ember CRK u | Ember FE u | abs. difference CRK - peer |", "|---|---|---|---|---|"]
    for k, point in enumerate(monitor_points()):
        p = peer_displacement(peer["positions"], point)
        c, f = ember["crk"]["displacements"][k], ember["fe"]["displacements"][k]
        rows.append("| (%.2f, %.2f) | (%.4f, %.4f) | (%.4f, %.4f) | (%.4f, %.4f) | %.2e |"
                    % (point[0], point[1], p[0], p[1], c[0], c[1], f[0], f[1],
                       ((c[0] - p[0]) ** 2 + (c[1] - p[1]) ** 2) ** 0.5))
    return rows


def main():
    peer = run_peer(build_peer())
    # The peer has no F-bar (mean dilatation), Ember has it by default: both.
    ember = {"crk": run_ember("crk"), "crk, no F-bar": run_ember("crk", ["Mechanics/Mean dilatation=false"]),
             "fe": run_ember("fe"), "fe, no F-bar": run_ember("fe", ["Mechanics/Mean dilatation=false"])}
    text = ["# Ember CRK against rkpm-rk4 on its tensile case", "",
            "Measured by `run.py` in one run on this machine (%s); Ember settings: %s." %
            (time.strftime("%Y-%m-%d"), ", ".join(args.ember_settings) or "the scene's"), "",
            "## Cost", ""] + table(peer, ember) + [
            "", "CRK's CFL sub-steps are %.2fx FE's (FE holds the edges strongly, CRK by Nitsche's method)."
            % (ember["crk"]["steps"] / ember["fe"]["steps"]), "",
            "Goals (issue 12): at least 10x a particle-step and at least 20x in time to solution;"
            " CRK's sub-steps at most 1.3x FE's.", "",
            "## Displacements at t = 0.01 (m)", "",
            "The peer's are its particles' x - X in %s (printed to 6 decimals); Ember's are the"
            " displacement field at the same points (CRK coefficients do not interpolate)." % peer["last_file"], ""] + \
        displacement_table(peer, ember)
    open(os.path.join(here, "results.md"), "w").write("\n".join(text) + "\n")
    print("\n".join(text))


if __name__ == "__main__":
    main()
