#!/usr/bin/env bash
# Bounded fuzzing of the loaders (part of scripts/test.sh): builds the libFuzzer targets with
# clang + ASan + UBSan into build-fuzz/, runs each for PBTUNE_FUZZ_SECONDS (default 10 s) from
# the committed seeds (tests/fuzz/corpus/<target>; new inputs go to build-fuzz/corpus, not into
# the repository). A crash fails the script; keep its input as tests/fuzz/regressions/<target>/
# so that reliability_test replays it in every normal test run.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${PBTUNE_FUZZ_SECONDS:-10}"
targets=(simulate_config plant tune_spec identify_config gain_file csv_log)
CXX=clang++ cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPBTUNE_BUILD_FUZZERS=ON \
  -DPBTUNE_BUILD_TESTS=OFF -DPBTUNE_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build build-fuzz -j "$(nproc)" --target "${targets[@]/#/fuzz_}"
status=0
for t in "${targets[@]}"; do
  mkdir -p "build-fuzz/corpus/$t" "build-fuzz/crashes/$t"
  echo "fuzz: $t for ${seconds} s"
  if ! ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
      "build-fuzz/fuzz_$t" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=4096 \
      -print_final_stats=1 -artifact_prefix="build-fuzz/crashes/$t/" \
      "build-fuzz/corpus/$t" "tests/fuzz/corpus/$t" >"build-fuzz/fuzz_$t.log" 2>&1; then
    echo "fuzz: $t FAILED; see build-fuzz/fuzz_$t.log; keep the input from build-fuzz/crashes/$t/ as"
    echo "      tests/fuzz/regressions/$t/<name> once fixed"
    tail -n 30 "build-fuzz/fuzz_$t.log"
    status=1
  else
    grep -E "stat::number_of_executed_units|stat::peak_rss_mb" "build-fuzz/fuzz_$t.log" | tr '\n' ' '
    echo
  fi
done
exit "$status"
