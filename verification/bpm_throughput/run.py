#!/usr/bin/python3
"""Throughput of the bonded particle model against LAMMPS, in one run (doc/bpm.md,
"Performance"):

- the aggregate of ../shared/peers/lammps/bonded_aggregate.in (68,921 spheres, 201,720
  bonds, Hertz contact, a wall) as prm/bpm_bonded_aggregate.prm, and Debian's LAMMPS on that
  input, each on 1 and 2 ranks, the four runs taken in turn --repeats times (medians);
- Ember's cost per atom-step from 1,331 to 1,030,301 particles (blocks of n^3 on one rank,
  200 steps each);
- memory: the resident size of runs with and without bonds, per particle and per bond.

Atom-steps per second = particles x velocity-Verlet steps / the wall time of the steps
(Ember: its timer "bpm: steps"; LAMMPS: its "Loop time"). Writes results.md and
results.json beside this script; plot.py draws doc/figures/bpm_throughput.png."""
import argparse
import json
import os
import re
import shutil
import statistics
import subprocess

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
SCENE = os.path.join(ROOT, "prm", "bpm_bonded_aggregate.prm")
LAMMPS_INPUT = os.path.join(os.path.dirname(ROOT), "shared", "peers", "lammps", "bonded_aggregate.in")
ENV = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")


def run(command, cwd):
    """Run @p command; its output and the largest resident size of its processes (MB)."""
    process = subprocess.Popen(command, cwd=cwd, env=ENV, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    output = process.stdout.read()
    _, status, usage = os.wait4(process.pid, 0)
    if status != 0:
        raise SystemExit(f"failed: {' '.join(command)}\n{output[-2000:]}")
    return output, usage.ru_maxrss / 1024


def with_ranks(command, ranks):
    return (["mpirun", "-np", str(ranks)] if ranks > 1 else []) + command


def ember(args, label, settings, ranks=1):
    out = os.path.join(args.work, label)
    command = [args.ember, SCENE, "--output-dir", out, "--set", "Output/Formats=none"]
    for s in settings:
        command += ["--set", s]
    _, rss = run(with_ranks(command, ranks), args.work)
    summary = json.load(open(os.path.join(out, "summary.json")))
    r = summary["results"]
    seconds = summary["timers"]["bpm: steps"]
    return {"particles": r["particles"], "bonds": r["bonds"], "steps": r["time_steps"], "seconds": seconds,
            "rate": r["particles"] * r["time_steps"] / seconds, "rss_mb": rss, "energy_error": r["energy_error"],
            "neighbour_builds": r["neighbour_builds"]}


def lammps(args, ranks):
    output, rss = run(with_ranks([args.lammps, "-in", LAMMPS_INPUT, "-log", "none"], ranks), args.work)
    loop = re.search(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms", output)
    memory = re.findall(r"Per MPI rank memory allocation \(min/avg/max\) = [0-9.]+ \| ([0-9.]+) \|", output)
    bonds = re.search(r"Added (\d+) bonds", output)
    seconds, steps, atoms = float(loop.group(1)), int(loop.group(3)), int(loop.group(4))
    return {"particles": atoms, "bonds": int(bonds.group(1)) if bonds else None, "steps": steps, "seconds": seconds,
            "rate": atoms * steps / seconds, "rss_mb": rss, "lammps_memory_mb": float(memory[-1]) if memory else None}


def median_of(runs):
    best = dict(runs[0])
    for key in ("seconds", "rate", "rss_mb"):
        best[key] = statistics.median(r[key] for r in runs)
    best["rates"] = [r["rate"] for r in runs]
    return best


def side_by_side(args):
    runs = {"ember 1": [], "ember 2": [], "lammps 1": [], "lammps 2": []}
    for k in range(args.repeats):
        for ranks in (1, 2):
            runs[f"ember {ranks}"].append(ember(args, f"aggregate_{ranks}_{k}", [], ranks))
            runs[f"lammps {ranks}"].append(lammps(args, ranks))
    return {label: median_of(r) for label, r in runs.items()}


def scaling(args):
    rows = []
    for n in args.sizes:
        settings = [f"BPM/Aggregate/Block maximum={n}, {n}, {n}", "Time/End time=0.4", "Time/Time step=0.4"]
        rows.append(dict(ember(args, f"block_{n}", settings), n=n))
        print(f"  {rows[-1]['particles']:>9} particles: {rows[-1]['rate'] / 1e6:.2f} M atom-steps/s", flush=True)
    return rows


def memory(args):
    """Resident size at two sizes without bonds (per particle), and with bonds at the larger (per bond)."""
    runs = {}
    for n in (40, 80):
        runs[n] = ember(args, f"memory_{n}", [f"BPM/Aggregate/Block maximum={n}, {n}, {n}", "Time/End time=0.002",
                                              "Time/Time step=0.002", "BPM/Bonds/Maximum distance=0"])
    bonded = ember(args, "memory_80_bonded", ["BPM/Aggregate/Block maximum=80, 80, 80", "Time/End time=0.002",
                                              "Time/Time step=0.002"])
    per_particle = (runs[80]["rss_mb"] - runs[40]["rss_mb"]) * 2**20 / (runs[80]["particles"] - runs[40]["particles"])
    per_bond = (bonded["rss_mb"] - runs[80]["rss_mb"]) * 2**20 / bonded["bonds"]
    return {"bytes_per_particle": per_particle, "bytes_per_bond": per_bond, "particles": bonded["particles"],
            "bonds": bonded["bonds"], "rss_mb_without_bonds": runs[80]["rss_mb"], "rss_mb_with_bonds": bonded["rss_mb"]}


def write_markdown(results, path):
    s = results["side_by_side"]
    e1, e2, l1, l2 = s["ember 1"], s["ember 2"], s["lammps 1"], s["lammps 2"]
    lines = [
        "# Bonded particle model throughput against LAMMPS",
        "",
        f"Written by `verification/bpm_throughput/run.py` ({results['repeats']} turns of the four runs, medians). "
        f"The aggregate: {e1['particles']:,} spheres, {e1['bonds']:,} bonds (LAMMPS: {l1['particles']:,} atoms, "
        f"{l1['bonds']:,} bonds), {e1['steps']} steps.",
        "",
        "| run | wall time of the steps (s) | M atom-steps/s | each turn | resident size (MB) |",
        "|---|---|---|---|---|",
    ]
    for label, r in s.items():
        turns = ", ".join(f"{x / 1e6:.1f}" for x in r["rates"])
        lines.append(f"| {label} rank{'s' if label.endswith('2') else ''} | {r['seconds']:.2f} | {r['rate'] / 1e6:.1f} "
                     f"| {turns} | {r['rss_mb']:.0f} |")
    lines += [
        "",
        f"- Ember against LAMMPS, one rank: **{e1['rate'] / l1['rate']:.2f}x** the atom-steps per second "
        f"(goal: at least 1x).",
        f"- Two ranks against one: Ember **{e2['rate'] / e1['rate']:.2f}x** (goal: 1.8x), LAMMPS "
        f"{l2['rate'] / l1['rate']:.2f}x.",
        f"- Ember on two ranks against LAMMPS on two: {e2['rate'] / l2['rate']:.2f}x.",
        "",
        "## Cost against the particle count (one rank, 200 steps)",
        "",
        "| n | particles | bonds | M atom-steps/s | ns per atom-step | neighbour builds |",
        "|---|---|---|---|---|---|",
    ]
    for r in results["scaling"]:
        lines.append(f"| {r['n']} | {r['particles']:,} | {r['bonds']:,} | {r['rate'] / 1e6:.2f} | {1e9 / r['rate']:.0f} "
                     f"| {r['neighbour_builds']} |")
    rates = [r["rate"] for r in results["scaling"]]
    m = results["memory"]
    lines += [
        "",
        f"From the smallest to the largest block the cost per atom-step changes by a factor "
        f"{rates[0] / rates[-1]:.2f} (1 would be exactly linear in the particle count).",
        "",
        "## Memory",
        "",
        f"Resident size of {m['particles']:,} particles without bonds: {m['rss_mb_without_bonds']:.0f} MB; with their "
        f"{m['bonds']:,} bonds: {m['rss_mb_with_bonds']:.0f} MB. Per particle **{m['bytes_per_particle']:.0f} bytes** "
        f"(from blocks of 40^3 and 80^3 sites), per bond **{m['bytes_per_bond']:.0f} bytes**.",
        "",
    ]
    lines.append(f"The resident sizes are peaks over the run, setup included (every rank builds the whole aggregate "
                 f"and its bonds before it keeps its share); LAMMPS on one rank: {l1['rss_mb']:.0f} MB.")
    if l1.get("lammps_memory_mb"):
        lines.append(f"LAMMPS reports {l1['lammps_memory_mb']:.1f} MB per rank for its own arrays on the aggregate "
                     f"({l1['lammps_memory_mb'] * 2**20 / l1['particles']:.0f} bytes per atom with its bonds).")
    open(path, "w").write("\n".join(lines) + "\n")


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--ember", default=os.path.join(ROOT, "build", "ember"))
    parser.add_argument("--lammps", default=shutil.which("lmp") or "lmp")
    parser.add_argument("--work", default="/tmp/ember_bpm_throughput")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--sizes", type=int, nargs="+", default=[10, 20, 40, 60, 80, 100])
    parser.add_argument("--markdown-only", action="store_true", help="rewrite results.md from results.json")
    args = parser.parse_args()
    if args.markdown_only:
        results = json.load(open(os.path.join(HERE, "results.json")))
        write_markdown(results, os.path.join(HERE, "results.md"))
        return
    if shutil.which(args.lammps) is None:
        raise SystemExit("LAMMPS (lmp) is missing: bash scripts/setup.sh --studies installs it")
    os.makedirs(args.work, exist_ok=True)
    print("Side by side with LAMMPS ...", flush=True)
    results = {"repeats": args.repeats, "side_by_side": side_by_side(args)}
    print("Scaling ...", flush=True)
    results["scaling"] = scaling(args)
    print("Memory ...", flush=True)
    results["memory"] = memory(args)
    json.dump(results, open(os.path.join(HERE, "results.json"), "w"), indent=1)
    write_markdown(results, os.path.join(HERE, "results.md"))
    print(open(os.path.join(HERE, "results.md")).read())


if __name__ == "__main__":
    main()
