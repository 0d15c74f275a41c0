#!/usr/bin/env bash
# Regenerates the numbers of docs/performance.md: Google Benchmark wall-clock times (simulation,
# horizon, evaluation scaling in scenarios and threads, identify on the rotary-axis log, the
# shipped tunes), callgrind instruction
# counts of single runs, and the check that the shipped saturated-lag tune still writes the
# gains of configs/gains/tuned_satlag.yaml digit for digit.
# Usage: bash scripts/performance.sh [quick|scaling]
#   quick: only what the targets of docs/performance.md need: the paper runs' distance from the
#   stored reference, the simulation benchmarks (and the
#   plain-loop floor), the instruction counts and the shipped saturated-lag tune on its 2 threads
#   with its gain check; without quick also the evaluation scaling, identify and every shipped
#   tune (Google Benchmark, 1 and 2 threads).
#   scaling: only the scaling tables of docs/performance.md, written into it between the
#   `<!-- performance:NAME -->` markers (nothing else of the page is touched): the simulation's
#   time against horizon, one design's cost against scenarios, horizon and threads, and every
#   shipped tune spec (configs/tune/*.yaml) on 2 and 1 threads with its throughput. Wall-clock
#   numbers: each table says the machine's load average while it was measured.
# Needs valgrind for the instruction counts (skipped when it is missing).
set -euo pipefail
mode=${1:-}
cd "$(dirname "$0")/.."
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j "$(nproc)" --target pbtune_cli pbtune_bench pbtune_simulate_repeat \
  sim_reference_test >/dev/null

echo "== the seven paper runs against the stored reference (tests/data/sim_reference.txt)"
./build/sim_reference_test | grep -E "^largest position"

if [ "$mode" = scaling ]; then
  json=$(mktemp -d)
  trap 'rm -rf "$json"' EXIT
  bench() {  # name filter repetitions
    local load
    load=$(cut -d' ' -f1 /proc/loadavg)
    ./build/pbtune_bench --benchmark_filter="$2" --benchmark_repetitions="$3" \
      --benchmark_out="$json/$1.json" --benchmark_out_format=json >/dev/null 2>&1
    echo "$load $(cut -d' ' -f1 /proc/loadavg)" > "$json/$1.load"
  }
  echo "== time against horizon (exp1_red.yaml, rig-like), median of 5"
  bench horizon 'SimulateConfigScenario/(exp1_red_rig|horizon_)' 5
  echo "== one design's cost: scenarios, horizon, threads, median of 3"
  bench evaluate 'EvaluateDesign' 3
  echo "== every shipped tune spec on 2 and 1 threads, one run each"
  bench tunes 'TuneShippedSpec' 1
  /usr/bin/python3 - "$json" "$(git rev-parse --short HEAD)$(git diff --quiet HEAD -- src include || echo '+changes')" <<'PY'
import json, os, re, sys
folder, commit = sys.argv[1], sys.argv[2]
def load(name):
    data = json.load(open(os.path.join(folder, name + ".json")))
    rows = data["benchmarks"]
    if any(b.get("run_type") == "aggregate" for b in rows):  # repetitions: their medians
        rows = [b for b in rows if b.get("aggregate_name") == "median"]
    before, after = open(os.path.join(folder, name + ".load")).read().split()
    return rows, "commit %s; load average %s before, %s after (2 shared cores: wall clock includes waiting for a core)" % (commit, before, after)
def ms(b):
    scale = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}[b["time_unit"]]
    return b["real_time"] * scale, b["cpu_time"] * scale
blocks = {}
rows, note = load("horizon")
out = [note + ", median of 5:", "", "| horizon [s] | RK4 steps | wall clock [ms] | CPU [ms] | CPU per step [ns] |", "| --- | --- | --- | --- | --- |"]
def horizon(b):
    m = re.search(r"horizon_([0-9_]+)s", b["name"])
    return float(m.group(1).replace("_", ".")) if m else 10.0
for b in sorted(rows, key=horizon):
    if "tuning" in b["name"]:
        continue
    wall, cpu = ms(b)
    out.append("| %g | %d | %.3g | %.3g | %.0f |" % (horizon(b), round(b["rk4_steps"]), wall, cpu, 1e6 * cpu / b["rk4_steps"]))
blocks["horizon"] = out
rows, note = load("evaluate")
out = [note + ", median of 3:", "", "| scenarios | horizon [% of the spec's] | threads | wall clock per design [ms] | CPU per design, all threads [ms] | simulations/s | simulations/s per core |", "| --- | --- | --- | --- | --- | --- | --- |"]
def args(b):
    return [int(x) for x in re.findall(r"/(\d+)", b["name"])[:3]]
for b in sorted(rows, key=lambda b: (args(b)[2], args(b)[1], args(b)[0])):
    threads, copies, pct = args(b)
    wall, cpu = ms(b)
    out.append("| %d | %d | %d | %.3g | %.3g | %.0f | %.0f |" % (2 * copies, pct, threads, wall, cpu, b["simulations_per_s"], b["simulations_per_s_per_core"]))
blocks["evaluation-scaling"] = out
rows, note = load("tunes")
out = [note + ", one run each:", "", "| spec | threads | designs | wall clock [s] | CPU, all threads [s] | simulations/s | simulations/s per core | 2 threads vs 1 | cost |", "| --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
by = {}
for b in rows:
    spec, threads = re.match(r"TuneShippedSpec/(\w+)/(\d+)", b["name"]).groups()
    by[(spec, int(threads))] = b
for (spec, threads) in sorted(by, key=lambda k: (k[0], -k[1])):
    b = by[(spec, threads)]
    wall, cpu = ms(b)
    one = by.get((spec, 1))
    speed = ("%.2fx" % (ms(one)[0] / wall)) if one and threads == 2 else ""
    designs = b["designs_per_s"] * wall / 1e3
    out.append("| `configs/tune/%s` | %d | %.0f | %.3g | %.3g | %.0f | %.0f | %s | %.6g |" % (
        b.get("label", spec), threads, designs, wall / 1e3, cpu / 1e3, b["simulations_per_s"],
        b["simulations_per_s_per_core"], speed, b["cost"]))
blocks["tune-specs"] = out
path = "docs/performance.md"
text = open(path).read()
for name, lines in blocks.items():
    pattern = re.compile(r"(<!-- performance:%s -->\n)(.*?)(<!-- /performance:%s -->)" % (name, name), re.S)
    if not pattern.search(text):
        sys.exit("performance.sh: docs/performance.md has no block %s" % name)
    text = pattern.sub(lambda m: m.group(1) + "\n".join(lines) + "\n" + m.group(3), text)
    print("\n".join(lines) + "\n")
open(path + ".tmp", "w").write(text)
os.replace(path + ".tmp", path)
print("performance.sh: wrote the scaling tables of docs/performance.md")
PY
  exit 0
fi

echo "== one evaluation (simulation + metrics), median of 5; PlainReferenceLoop: the same physics"
echo "   as one plain loop (bench/reference_loop_bench.cpp), the floor for exp1_red_rig"
./build/pbtune_bench --benchmark_filter='SimulateConfigScenario|PlainReferenceLoop$' \
  --benchmark_repetitions=5 \
  --benchmark_report_aggregates_only=true 2>/dev/null | grep -E "median|Benchmark"

if [ "$mode" != quick ]; then
  echo "== evaluation scaling: threads x copies of the satlag spec's 2 scenarios, median of 3"
  ./build/pbtune_bench --benchmark_filter='EvaluateDesign' --benchmark_repetitions=3 \
    --benchmark_report_aggregates_only=true 2>/dev/null | grep -E "median|Benchmark"

  echo "== identify the rotary-axis excitation log (25 001 samples, 4 parameters), median of 3"
  ./build/pbtune_bench --benchmark_filter='IdentifyRotaryAxis' --benchmark_repetitions=3 \
    --benchmark_report_aggregates_only=true 2>/dev/null | grep -E "median|Benchmark"
fi

if command -v valgrind >/dev/null; then
  echo "== callgrind instructions per run: (count of 11 runs - count of 1 run) / 10"
  for run in "configs/paper/exp1_red.yaml step" "configs/paper/exp1_red.yaml step tuning" \
             "configs/paper/exp1_red_ideal.yaml step" "configs/paper/exp2_satlag.yaml clamp" \
             "configs/paper/exp2_satlag.yaml step tuning" "configs/paper/exp2_satlag.yaml clamp tuning"; do
    # shellcheck disable=SC2086
    set -- $run
    count() {
      valgrind --tool=callgrind --callgrind-out-file=/dev/null ./build/pbtune_simulate_repeat "$1" "$2" "$3" ${4:-} 2>&1 |
        sed -n 's/.*Collected : \([0-9]*\).*/\1/p'
    }
    one=$(count "$1" "$2" 1 "${3:-}")
    eleven=$(count "$1" "$2" 11 "${3:-}")
    echo "$run: $(( (eleven - one) / 10 )) instructions per run"
  done
  plain() {
    valgrind --tool=callgrind --callgrind-out-file=/dev/null --toggle-collect='*PlainReferenceLoop*' \
      ./build/pbtune_bench --benchmark_filter="PlainReferenceLoop/iterations:$1\$" 2>&1 |
      sed -n 's/.*Collected : \([0-9]*\).*/\1/p'
  }
  one=$(plain 1)
  eleven=$(plain 11)
  echo "PlainReferenceLoop (exp1_red.yaml step as one plain loop): $(( (eleven - one) / 10 )) instructions per run"
fi

echo "== the 6-DoF arm (docs/performance.md, Chain dynamics): one 10 s rig-like run of"
echo "   configs/simulate/puma560_step.yaml with metrics, target 20 ms, median of 3"
cmake --build build -j "$(nproc)" --target pbtune_robot_bench >/dev/null
./build/pbtune_robot_bench --benchmark_filter='puma560_rig_10s$' --benchmark_repetitions=3 \
  --benchmark_report_aggregates_only=true 2>/dev/null | grep -E "median|Benchmark"
if command -v valgrind >/dev/null; then
  robot() {
    valgrind --tool=callgrind --callgrind-out-file=/dev/null ./build/pbtune_simulate_repeat \
      configs/simulate/puma560_step.yaml step "$1" 2>&1 | sed -n 's/.*Collected : \([0-9]*\).*/\1/p'
  }
  one=$(robot 1)
  two=$(robot 2)
  echo "configs/simulate/puma560_step.yaml step: $(( two - one )) instructions per run (2 runs - 1 run)"
fi

if [ "$mode" != quick ]; then
  echo "== whole shipped tunes (one run each)"
  ./build/pbtune_bench --benchmark_filter='TuneShippedSpec' 2>/dev/null | grep -E "Tune|Benchmark"
fi
echo "== the shipped saturated-lag tune (its 2 threads) against configs/gains/tuned_satlag.yaml (date, plant path aside)"
echo "   load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
out=$(mktemp -d)
TIMEFORMAT='   process: %R s wall, %U s user CPU, %S s system CPU'
time (./build/pbtune tune configs/tune/quanser_2dsfj_satlag.yaml -o "$out/gains.yaml" 2>/dev/null |
  grep -E "evaluations in|total cost")
if diff <(grep -v -e 'date:' -e '^plant:' configs/gains/tuned_satlag.yaml) \
        <(grep -v -e 'date:' -e '^plant:' "$out/gains.yaml"); then
  echo "same gains, same cost, digit for digit"
fi
rm -rf "$out"
