#!/usr/bin/env bash
# README's first command: set up, build (Release) and run the default scene.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
./build/ember prm/heat_plate_with_hole.prm --output-dir output/heat_plate_with_hole
echo
echo "Default scene done: fields (open fields.pvd in ParaView), time_series.csv and"
echo "summary.json are in $(pwd)/output/heat_plate_with_hole"
