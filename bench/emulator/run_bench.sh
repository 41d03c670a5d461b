#!/bin/sh
# The emulator's figures: predictions per second on one thread (mean only, mean + SD), the time to
# calibrate one curve (a DEM truth curve, 5 points at 8 kPa; the bundled 14 % log, 12 points), and
# the held-out error against the DEM's seed-to-seed SD (the check runs). Prints the load beside them.
#   bench/emulator/run_bench.sh [BUILD_DIR] [CHECK_STORE]
set -eu
BUILD=${1:-build}
CHECK=${2:-examples/emulator/stores/opalinski-2016-check.sqlite}
E=examples/emulator/opalinski-2016.json
uptime
"$BUILD/bench/emulator_prediction_speed" "$E"
for input in tests/emulator/data/truth-check-2.json examples/semolina-14pct.csv; do
  /usr/bin/time -f "calibrate $input: %e s wall, %U s user" "$BUILD/app/rheo" calibrate "$input" --emulator "$E" -q \
      --json /dev/null
done
"$BUILD/app/rheo" emulator check "$E" --db "$CHECK"
uptime
