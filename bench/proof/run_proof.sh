#!/usr/bin/env bash
# The full blind proof of the diagnosis: N concealed-effect cases over all 17 effects and the
# nulls, made by prove/ (never by the diagnosis's candidate code), diagnosed blind, and scored.
# Usage: bench/proof/run_proof.sh BUILD_DIR OUT_DIR [CASES=120] [SEED=2026]
set -euo pipefail
build=${1:?build directory}
out=${2:?output directory}
cases=${3:-120}
seed=${4:-2026}
mkdir -p "$out"
start=$(date +%s)
"$build/app/rheo" prove --cases "$cases" --seed "$seed" --json "$out/proof.json" --report "$out/cases" | tee "$out/proof.txt"
end=$(date +%s)
echo "proof of $cases cases (seed $seed) in $((end - start)) s on $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg)" | tee -a "$out/proof.txt"
