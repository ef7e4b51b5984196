#!/usr/bin/python3
"""Draw results.json of run.py into doc/figures/separation_and_contact.png: the separating
strip's energies (CRK with cut kernels against FE with failure only), and the colliding
bars' centre velocities against wave theory."""
import json
import os
import sys

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(here))
import figures  # noqa: E402
import run  # noqa: E402

plt = figures.pyplot()
if plt is None:
    sys.exit("plot.py: matplotlib is missing")
results = json.load(open(os.path.join(here, "results.json")))

fig, (left, right) = plt.subplots(1, 2, figsize=(11, 4.5))
for strip, style in zip([s for s in results["strips"] if s["ranks"] == 1], ["-", "--"]):
    t = [1e6 * x for x in strip["time"]]
    for name, colour in (("kinetic", "tab:blue"), ("dissipated", "tab:red"), ("stored", "tab:green")):
        left.plot(t, strip[name], style, color=colour, label=f"{name}, {strip['label']}")
left.set_xlabel("t (us)")
left.set_ylabel("energy (J/m)")
left.set_title("separating strip: CRK cut kernels (solid), FE failure only (dashed)")
left.legend(fontsize=7)
left.grid(alpha=0.3)

bars = results["bars"]
t = [1e6 * x for x in bars["time"]]
theory = [run.theory_centre_velocities(x) for x in bars["time"]]
right.plot(t, [a for a, _ in theory], "k:", label="wave theory")
right.plot(t, [b for _, b in theory], "k:")
right.plot(t, bars["v_left"], color="tab:blue", label="left bar's centre")
right.plot(t, bars["v_right"], color="tab:orange", label="right bar's centre")
right.set_xlabel("t (us)")
right.set_ylabel("velocity (m/s)")
right.set_title("colliding bars: contact between pieces")
right.legend(fontsize=8)
right.grid(alpha=0.3)
figures.save(fig, "separation_and_contact")
