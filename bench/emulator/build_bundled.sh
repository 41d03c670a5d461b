#!/bin/sh
# The bundled emulator examples/emulator/opalinski-2016.json, rebuilt from its training store:
#   [CHECK_DB=CHECK.sqlite] bench/emulator/build_bundled.sh STORE.sqlite [DESIGN_FILE] [DESIGN_NAME]
# What is bundled today: the retraining sweep of examples/emulator/opalinski-2016-design.toml (one
# DEM seed per point), with the seed-to-seed SD and the held-out check from the runs of
# examples/emulator/opalinski-2016-check.toml (seeds 2 and 3):
#   CHECK_DB=emulator-check.sqlite bench/emulator/build_bundled.sh emulator-train.sqlite \
#       examples/emulator/opalinski-2016-design.toml
# The store's sha256, the row count, the software versions (of the DEM runs and of the build) and
# the command are written into the emulator's "provenance".
set -eu
RHEO=${RHEO:-build/app/rheo}
STORE=$1
DESIGN=${2:-}
NAME=${3:-}
CHECK_DB=${CHECK_DB:-}
OUT=${OUT:-examples/emulator/opalinski-2016.json}
mkdir -p "$(dirname "$OUT")"
set -- --db "$STORE" --out "$OUT" --seed 1 --starts 6
[ -n "$DESIGN" ] && set -- "$@" --design-file "$DESIGN"
[ -n "$NAME" ] && set -- "$@" --design-name "$NAME"
[ -n "$CHECK_DB" ] && set -- "$@" --seed-sd-db "$CHECK_DB"
nice -n 10 "$RHEO" emulator build "$@"
if [ -n "$CHECK_DB" ]; then
  "$RHEO" emulator check "$OUT" --db "$CHECK_DB"
else
  "$RHEO" emulator check "$OUT"
fi
