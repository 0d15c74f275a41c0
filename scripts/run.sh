#!/usr/bin/env bash
# Command 1 of the README: install what is missing, build, run the main job on the shipped
# Quanser 2DSFJ configuration.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
./build/pbtune simulate configs/paper/exp2_satlag.yaml -o out/exp2_satlag.csv \
  --metrics-json out/exp2_satlag_metrics.json
