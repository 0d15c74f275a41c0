#!/usr/bin/env bash
# Command 1 of the README: install what is missing, build, run the main job: the saturated-lag
# tune of the shipped Quanser 2DSFJ configuration, then verify the gain file it wrote.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
./build/pbtune tune configs/tune/quanser_2dsfj_satlag.yaml -o out/quanser_2dsfj_satlag_gains.yaml \
  --log out/quanser_2dsfj_satlag_tune.jsonl
./build/pbtune verify out/quanser_2dsfj_satlag_gains.yaml --junit out/quanser_2dsfj_satlag_verify.xml
