#!/usr/bin/env python3
"""A restart test (tests/restart): SCENE.prm runs whole, writing its checkpoints. Then
it runs in two legs: the first stops at a step about 60% of the way (End time set
there), the second resumes from the first leg's last checkpoint with the scene's End
time, writing checkpoints of its own over the one it resumed from. The second leg
must end as the whole run does, and its last checkpoint must hold the same bytes as
the whole run's when both are of the same step.

Then the checkpoint is refused as it should be: on another rank count, truncated,
with a flipped byte, without its manifest; and a refused resume leaves every file
of the folder as it was.

Usage: restart_check.py PROGRAM SCENE WORK RANKS MPIEXEC TOLERANCE
Prints the result (compared with the test's .output by numdiff); exits 1 when the
runs disagree by more than TOLERANCE (relative) or a refusal does not happen.
"""

import csv
import hashlib
import json
import math
import os
import shutil
import subprocess
import sys


def launcher(mpiexec, ranks):
    return [mpiexec, "-np", str(ranks), "--bind-to", "none"] if ranks > 1 else []


def run(command):
    return subprocess.run(command, capture_output=True, text=True)


def numbers(value, path=""):
    """Every number in a JSON value, by its path."""
    if isinstance(value, dict):
        for key, member in value.items():
            yield from numbers(member, path + "/" + key)
    elif isinstance(value, list):
        for i, member in enumerate(value):
            yield from numbers(member, path + "/" + str(i))
    elif isinstance(value, (int, float)) and not isinstance(value, bool):
        yield path, float(value)


def relative_difference(a, b):
    if a == b or (math.isnan(a) and math.isnan(b)):
        return 0.0
    return abs(a - b) / max(abs(a), abs(b))


def compare_results(whole, resumed):
    """Largest relative difference of summary.json's results, and how many numbers."""
    a = dict(numbers(json.load(open(os.path.join(whole, "summary.json")))["results"]))
    b = dict(numbers(json.load(open(os.path.join(resumed, "summary.json")))["results"]))
    if a.keys() != b.keys():
        raise SystemExit("results differ in their keys: " + str(sorted(a.keys() ^ b.keys())))
    return max([relative_difference(a[k], b[k]) for k in a] + [0.0]), len(a)


def compare_series(whole, resumed):
    """Largest relative difference of time_series.csv, with its rows."""
    rows = [list(csv.reader(open(os.path.join(folder, "time_series.csv")))) for folder in (whole, resumed)]
    if len(rows[0]) != len(rows[1]) or rows[0][0] != rows[1][0]:
        raise SystemExit("time_series.csv differs in its rows or columns")
    worst = 0.0
    for x, y in zip(rows[0][1:], rows[1][1:]):
        worst = max([worst] + [relative_difference(float(p), float(q)) for p, q in zip(x, y)])
    return worst, len(rows[0]) - 1


def same_text_files(whole, resumed):
    """The .pvd and .xdmf series name the same outputs at the same times (comments aside: a date)."""

    def content(path):
        return [line for line in open(path) if not line.startswith("#")]

    for name in sorted(os.listdir(whole)):
        if name.endswith((".pvd", ".xdmf")):
            if content(os.path.join(whole, name)) != content(os.path.join(resumed, name)):
                raise SystemExit(name + " differs between the whole and the resumed run")
            yield name


def fingerprint(folder):
    """Every file below @p folder with the hash of its bytes."""
    prints = {}
    for root, _, files in os.walk(folder):
        for name in files:
            path = os.path.join(root, name)
            prints[os.path.relpath(path, folder)] = hashlib.sha1(open(path, "rb").read()).hexdigest()
    return prints


def refusal(program, mpiexec, ranks, work, name, damage, extra=(), keeps_folder=True):
    """Resume from a damaged copy: must exit 2 with a message, the folder untouched if @p keeps_folder
    (a checkpoint that only the rebuilt run can find unfit, another mesh, is refused after the run began)."""
    folder = os.path.join(work, name)
    shutil.copytree(os.path.join(work, "whole"), folder)
    damage(os.path.join(folder, "checkpoint"))
    before = fingerprint(folder)
    result = run(launcher(mpiexec, ranks) + [program, "--deterministic", "--resume", os.path.join(folder, "checkpoint")]
                 + list(extra))
    messages = [line for line in result.stderr.splitlines() if line.startswith("ember: ")]
    untouched = fingerprint(folder) == before
    if result.returncode != 2 or not messages or (keeps_folder and not untouched):
        raise SystemExit(name + ": not refused as it should be (status %d, folder %s): %s"
                         % (result.returncode, "untouched" if untouched else "CHANGED", result.stderr))
    state = "folder untouched" if untouched else "refused once the run was built"
    return "%s: exit status %d, %s; %s" % (name, result.returncode, state, messages[0].replace(work, "<work>"))


def truncate(checkpoint):
    path = os.path.join(checkpoint, "rank-0000.bin")
    size = os.path.getsize(path)
    with open(path, "r+b") as f:
        f.truncate(size // 2)


def flip_a_byte(checkpoint):
    path = os.path.join(checkpoint, "rank-0000.bin")
    data = bytearray(open(path, "rb").read())
    data[len(data) // 2] ^= 0xFF
    open(path, "wb").write(bytes(data))


def remove_manifest(checkpoint):
    os.remove(os.path.join(checkpoint, "manifest.txt"))


def same_checkpoints(whole, resumed):
    """Whether the last checkpoints of both runs are of one step, and if so whether their states are the same bytes."""
    def step(folder):
        for line in open(os.path.join(folder, "checkpoint", "manifest.txt")):
            if line.startswith("step: "):
                return int(line.split()[1])

    if step(whole) != step(resumed):
        return "last checkpoints: step %d (whole), %d (resumed)" % (step(whole), step(resumed))
    for name in sorted(os.listdir(os.path.join(whole, "checkpoint"))):
        if name.startswith("rank-"):
            a = open(os.path.join(whole, "checkpoint", name), "rb").read()
            b = open(os.path.join(resumed, "checkpoint", name), "rb").read()
            if a != b:
                raise SystemExit("the last checkpoints (step %d) differ in %s" % (step(whole), name))
    return "last checkpoints (step %d): the same bytes in both runs" % step(whole)


def first_leg_end(whole):
    """A time about 60% of the way the whole run went, on a step of the scene's clock."""
    clock = json.load(open(os.path.join(whole, "parameters.json")))["Time"]
    start, dt = float(clock["Start time"]), float(clock["Time step"])
    reached = json.load(open(os.path.join(whole, "summary.json")))["results"]["end_time"]
    return start + math.floor(0.6 * (reached - start) / dt) * dt, clock["End time"]


def main():
    program, scene, work, ranks, mpiexec, tolerance = sys.argv[1:7]
    ranks, tolerance = int(ranks), float(tolerance)
    whole, resumed = os.path.join(work, "whole"), os.path.join(work, "resumed")
    mpi = launcher(mpiexec, ranks)
    first = run(mpi + [program, "--deterministic", scene, "--output-dir", whole])
    if first.returncode != 0:
        raise SystemExit("the whole run failed:\n" + first.stdout + first.stderr)
    summary = json.load(open(os.path.join(whole, "summary.json")))
    print("whole run: %d steps to t = %.6g s, %d checkpoints written"
          % (summary["results"]["time_steps"], summary["results"]["end_time"], summary["checkpoints"]["written"]))

    leg_end, scene_end = first_leg_end(whole)
    leg = run(mpi + [program, "--deterministic", scene, "--output-dir", resumed, "--set", "Time/End time=%r" % leg_end])
    if leg.returncode != 0:
        raise SystemExit("the first leg failed:\n" + leg.stdout + leg.stderr)
    print("first leg: to t = %.6g s" % leg_end)
    second = run(mpi + [program, "--deterministic", "--resume", os.path.join(resumed, "checkpoint"),
                        "--set", "Time/End time=" + scene_end])
    if second.returncode != 0:
        raise SystemExit("the resumed run failed:\n" + second.stdout + second.stderr)
    for line in second.stdout.splitlines():
        if line.startswith("Resumed from"):
            print(line.replace(work, "<work>"))

    results, n_results = compare_results(whole, resumed)
    series, n_rows = compare_series(whole, resumed)
    for name in same_text_files(whole, resumed):
        print(name + ": the same in both runs")
    print("results: %d numbers, largest relative difference %.3g (limit %g)" % (n_results, results, tolerance))
    print("time_series.csv: %d rows, largest relative difference %.3g (limit %g)" % (n_rows, series, tolerance))
    if results > tolerance or series > tolerance:
        raise SystemExit("the resumed run differs from the whole run by more than %g" % tolerance)
    print(same_checkpoints(whole, resumed))

    print(refusal(program, mpiexec, 1 if ranks > 1 else 2, work, "other_rank_count", lambda checkpoint: None))
    print(refusal(program, mpiexec, ranks, work, "truncated", truncate))
    print(refusal(program, mpiexec, ranks, work, "flipped_byte", flip_a_byte))
    print(refusal(program, mpiexec, ranks, work, "no_manifest", remove_manifest))
    print(refusal(program, mpiexec, ranks, work, "other_mesh", lambda checkpoint: None,
                  ["--set", "Geometry/Global refinement=0"], keeps_folder=False))
    print(refusal(program, mpiexec, ranks, work, "other_basis", lambda checkpoint: None,
                  ["--set", "Discretization/Quadrature points=5"], keeps_folder=False))


if __name__ == "__main__":
    main()
