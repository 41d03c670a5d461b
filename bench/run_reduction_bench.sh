#!/usr/bin/env bash
# Generates a force log of at least 10 million rows (the example plan at 50 Hz, 202 repetitions,
# about 500 MB) and measures the reader and the reduction against the line-reading ceiling.
#   bench/run_reduction_bench.sh [BUILD_DIR] [WORK_DIR] [RUNS]
# RUNS (default 1) repeats the whole measurement, each run printing its own ratios: on a shared
# machine, compare the ratios within a run, not absolute times across runs.
set -euo pipefail
build=${1:-build}
work=${2:-${TMPDIR:-/tmp}/rheo-bench}
runs=${3:-1}
mkdir -p "$work"
log="$work/forcelog-10M.csv"
if [ ! -s "$log" ]; then
  "$build/examples/generate_forcelog" --rate-hz 50 --repetitions 202 --seed 1 -o "$log"
fi
echo "$(date -u '+%F %T UTC') $(nproc) cores; $build/bench/reduction_throughput $log --repeat 3"
for ((i = 1; i <= runs; ++i)); do
  "$build/bench/reduction_throughput" "$log" --repeat 3
done
