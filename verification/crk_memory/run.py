#!/usr/bin/python3
"""Memory per rank of a CRK run on 1 and 2 ranks, distributed particles against replicated ones.

Runs the rkpm-rk4 tensile scene (verification/peer_rkpm_tensile/tensile.prm) refined to
--cells x --cells cells ((cells + 1)^2 CRK particles), explicit mechanics for a few
sub-steps, with Euclidean windows (particles built on the distributed mesh: each rank keeps
its own and its ghosts) and with graph distances (every rank builds all particles from the
serial mesh), each on 1 and 2 ranks. Reads each rank's peak resident memory
(summary.json peak_memory_per_rank_mb) and writes results.md beside this script.

Usage: verification/crk_memory/run.py [--build build] [--work /tmp/ember_crk_memory] [--cells 300]
"""
import argparse
import json
import os
import subprocess
import time

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.dirname(os.path.dirname(here))
parser = argparse.ArgumentParser()
parser.add_argument("--build", default=os.path.join(root, "build"))
parser.add_argument("--work", default="/tmp/ember_crk_memory")
parser.add_argument("--cells", type=int, default=300)
args = parser.parse_args()
SCENE = os.path.join(root, "verification", "peer_rkpm_tensile", "tensile.prm")
environment = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")


def run(distance, ranks):
    out = os.path.join(args.work, f"{distance}_{ranks}")
    n = args.cells
    command = ["mpirun", "-np", str(ranks), os.path.join(args.build, "ember"), SCENE, "--output-dir", out,
               "--set", f"Geometry/Generator arguments={n}, {n} : 0, 0 : 1, 1 : true",
               "--set", "Time/End time=2e-5", "--set", "Time/Time step=1e-5", "--set", "Output/Monitor points=",
               "--set", f"Discretization/CRK/Kernel distance={distance}"]
    subprocess.run(command, check=True, stdout=subprocess.DEVNULL, env=environment)
    summary = json.load(open(os.path.join(out, "summary.json")))
    return {"memory": max(summary["peak_memory_per_rank_mb"]), "wall": summary["wall_time"],
            "setup": sum(v for k, v in summary["timers"].items() if "setup" in k),
            "particles": summary["results"]["mechanics_unknowns"] // 2}


def main():
    os.makedirs(args.work, exist_ok=True)
    rows = ["| windows (particles) | ranks | particles | peak memory of the largest rank (MB) | 2 ranks / 1 rank | setup (s) | wall (s) |",
            "|---|---|---|---|---|---|---|"]
    for distance, label in [("euclidean", "Euclidean (distributed)"), ("graph", "graph distance (replicated)")]:
        one = run(distance, 1)
        two = run(distance, 2)
        for ranks, r in [(1, one), (2, two)]:
            ratio = "%.2f" % (two["memory"] / one["memory"]) if ranks == 2 else ""
            rows.append("| %s | %d | %d | %.0f | %s | %.1f | %.1f |"
                        % (label, ranks, r["particles"], r["memory"], ratio, r["setup"], r["wall"]))
    text = ["# CRK memory per rank, 1 and 2 ranks", "",
            "Measured by `run.py` in one run on this machine (%s): the tensile scene at %d x %d cells, "
            "explicit mechanics for 2e-5 s. Peak resident memory (VmHWM) of the largest rank." %
            (time.strftime("%Y-%m-%d"), args.cells, args.cells), ""] + rows + [
            "", "Goal (issue 12, for a 3d run of 1e6 particles): 2 ranks at most 0.6x the 1-rank figure."]
    open(os.path.join(here, "results.md"), "w").write("\n".join(text) + "\n")
    print("\n".join(text))


if __name__ == "__main__":
    main()
