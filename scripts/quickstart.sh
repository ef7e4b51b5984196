#!/usr/bin/env bash
# README's first command: set up, build (Release), run the default scene and the
# flagship (the energetic Taylor bar: impact, plastic heating, runaway).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
./build/ember prm/heat_plate_with_hole.prm --output-dir output/heat_plate_with_hole
echo
echo "Default scene done: fields (open fields.pvd in ParaView), time_series.csv and"
echo "summary.json are in $(pwd)/output/heat_plate_with_hole"

# The flagship: mechanics, heat and chemistry coupled, about 10 s.
./build/ember prm/taylor_bar_energetic_pbx9501.prm --output-dir output/taylor_bar_energetic_pbx9501 \
  --set "Output/Formats=vtu"
echo
# Debian's python3 has python3-matplotlib (a python3 of its own on the PATH may not).
"$( [ -x /usr/bin/python3 ] && echo /usr/bin/python3 || echo python3 )" scripts/energetic_bar_headline.py output/taylor_bar_energetic_pbx9501
