#!/bin/sh
# A small training store for the emulator when the sweep's store is not at hand: a Latin hypercube
# of 30 points over mu 0.1-0.9, mu_rol 0-0.5, damping C 0-0.8 (seed 2026), three of them repeated
# with two more seeds (the DEM's seed-to-seed SD), and three "truth" parameter sets on fresh seeds
# for the calibration's recovery test (stored in a second file). Each curve is a tiny strip of 200
# grains (1.65 mm, the 20-diameter layer), kappa 2000 (1000 blew up at mu_rol 0.39), four rates, four successive values within
# 1 %: about 10 s of CPU per curve. A curve that blows up is reported and skipped.
#   bench/emulator/make_small_store.sh build/app/rheo OUT_DIR
set -eu
RHEO=${1:-build/app/rheo}
OUT=${2:-bench/emulator/out}
HERE=$(dirname "$0")
MATERIAL=$HERE/../../sim/materials/opalinski-2016-table2.toml
mkdir -p "$OUT"
COMMON="--material $MATERIAL --particles 200 --strip-length-mm 1.65 --kappa 2000 --threads 1 --steady-count 4 --rates 400,150,50,15 --quiet"
python3 "$HERE/small_design.py" > "$OUT/runs.txt"
while read -r what seed mu murol damping; do
  db="$OUT/train.sqlite"
  [ "$what" = truth ] && db="$OUT/truth.sqlite"
  json="$OUT/$what-$seed.json"
  [ -s "$json" ] && continue   # resumable: a curve already made is kept
  echo "$what seed $seed mu $mu mu-rol $murol damping $damping" >&2
  nice -n 10 "$RHEO" simulate $COMMON --seed "$seed" --mu "$mu" --mu-rol "$murol" --damping "$damping" \
      --db "$db" --json "$json.part" > /dev/null || { echo "FAILED: $what seed $seed" >&2; continue; }
  mv "$json.part" "$json"
done < "$OUT/runs.txt"
