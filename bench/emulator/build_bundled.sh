#!/bin/sh
# The bundled emulator examples/emulator/opalinski-2016.json, rebuilt from its training store:
#   bench/emulator/build_bundled.sh STORE.sqlite [DESIGN_FILE] [DESIGN_NAME]
# With the sweep's store: bench/emulator/build_bundled.sh /work/handoff/emulator-train.sqlite
#   examples/emulator/opalinski-2016.toml
# With the small store of bench/emulator/make_small_store.sh (what is bundled today):
#   bench/emulator/build_bundled.sh bench/emulator/out/train.sqlite bench/emulator/small_design.py small-lhs-30
# The store's sha256, the row count, the software version and the command are written into the
# emulator's "provenance".
set -eu
RHEO=${RHEO:-build/app/rheo}
STORE=$1
DESIGN=${2:-}
NAME=${3:-}
OUT=${OUT:-examples/emulator/opalinski-2016.json}
mkdir -p "$(dirname "$OUT")"
set -- --db "$STORE" --out "$OUT" --seed 1 --starts 6
[ -n "$DESIGN" ] && set -- "$@" --design-file "$DESIGN"
[ -n "$NAME" ] && set -- "$@" --design-name "$NAME"
nice -n 10 "$RHEO" emulator build "$@"
"$RHEO" emulator check "$OUT"
