#!/bin/sh
# The emulator's figures: predictions per second on one thread (mean only, mean + SD), the time to
# calibrate one curve (a DEM truth curve, 4 points; the bundled 14 % log, 10 points), and the
# held-out error against the DEM's seed-to-seed SD. Prints the load beside them.
#   bench/emulator/run_bench.sh [BUILD_DIR] [OUT_DIR of make_small_store.sh]
set -eu
BUILD=${1:-build}
OUT=${2:-bench/emulator/out}
E=examples/emulator/opalinski-2016.json
uptime
"$BUILD/bench/emulator_prediction_speed" "$E"
for input in tests/emulator/data/truth-139.json examples/semolina-14pct.csv; do
  /usr/bin/time -f "calibrate $input: %e s wall, %U s user" "$BUILD/app/rheo" calibrate "$input" --emulator "$E" -q \
      --json /dev/null
done
"$BUILD/app/rheo" emulator check "$E" --db "$OUT/truth.sqlite"
uptime
