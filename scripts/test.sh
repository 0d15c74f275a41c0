#!/usr/bin/env bash
# Command 2 of the README: install what is missing, build, run the whole test suite, then fuzz
# every file loader for a bounded time (scripts/fuzz.sh; PBTUNE_FUZZ_SECONDS per loader, 10 s).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
ctest --test-dir build --output-on-failure -j "$(nproc)"
bash scripts/fuzz.sh
