#!/bin/sh
# The cost of each moist-grain contact part (issue 10 item 5): particle-steps per CPU second of the
# shear steps alone (`rheo simulate --steps`, after the same preparation) on the strip of the
# bulk-effect table (bench/dem/moist_strip.toml: 600 grains + walls, kappa = 1000, 150 1/s), one
# thread, with no part and with each part on, REPEAT times each in turn (so that the machine's
# load falls on all alike), and with CALLGRIND=1 the instructions per particle-step of the step
# loop (valgrind --tool=callgrind, collection only inside ShearCell::run_steps: independent of
# the load). The parameters are those of the table's stronger case; bridge_viscous with
# h_min = 1 um keeps the time step of the plain law (at the default 0.1 um its dashpot would set it).
#   bench/dem/run_part_speed.sh BUILD_DIR [OUT_DIR] [STEPS]        (REPEAT=3, CALLGRIND=0)
set -eu
build=${1:?usage: run_part_speed.sh BUILD_DIR [OUT_DIR] [STEPS]}
out=${2:-dem-part-speed}
steps=${3:-20000}
rheo="$build/app/rheo"
here=$(cd "$(dirname "$0")" && pwd)
strip="$here/moist_strip.toml"
mkdir -p "$out"
cases="off|
capillary_willett|--extra-parts capillary_willett --surface-tension 0.3589 --bridge-volume-fraction 0.02
bridge_viscous|--extra-parts bridge_viscous --viscosity-Pa-s 0.1 --lubrication-min-gap-m 1e-6 --bridge-volume-fraction 0.02
friction_rate|--extra-parts friction_rate --mu 0.2 --friction-mu-static 0.5 --friction-v-c 0.01
softening|--extra-parts softening --moisture-pct 15
all four|--extra-parts capillary_willett,bridge_viscous,friction_rate,softening --surface-tension 0.3589 --bridge-volume-fraction 0.02 --viscosity-Pa-s 0.1 --lubrication-min-gap-m 1e-6 --mu 0.2 --friction-mu-static 0.5 --friction-v-c 0.01 --moisture-pct 15"
echo "load before: $(cat /proc/loadavg)"
for k in $(seq "${REPEAT:-3}"); do
  echo "$cases" | while IFS='|' read -r name options; do
    tag=$(echo "$name" | tr ' ' '_')
    # shellcheck disable=SC2086
    "$rheo" simulate --material "$strip" --threads 1 --quiet --rates 150 --seed 1 --steps "$steps" $options \
      --json "$out/$tag-$k.json" > /dev/null || echo "$name: failed (see above)"
  done
done
echo "load after: $(cat /proc/loadavg)"
if [ "${CALLGRIND:-0}" = 1 ]; then
  echo "$cases" | while IFS='|' read -r name options; do
    tag=$(echo "$name" | tr ' ' '_')
    # shellcheck disable=SC2086
    valgrind --tool=callgrind --collect-atstart=no --toggle-collect='rheo::sim::ShearCell::run_steps*' \
      --callgrind-out-file="$out/$tag.callgrind" "$rheo" simulate --material "$strip" --threads 1 --quiet \
      --rates 150 --seed 1 --steps "$steps" $options --json "$out/$tag-callgrind.json" > /dev/null 2> "$out/$tag.valgrind.txt" ||
      echo "$name: failed under callgrind (see $out/$tag.valgrind.txt)"
    sed -n 's/^summary: \([0-9]*\).*/\1/p' "$out/$tag.callgrind" > "$out/$tag.ir"
  done
fi
python3 - "$out" "$steps" <<'PY'
import glob, json, os, statistics, sys
out, steps = sys.argv[1], int(sys.argv[2])
names = ["off", "capillary_willett", "bridge_viscous", "friction_rate", "softening", "all_four"]
base_cpu = base_ir = None
print("| parts | particle-steps per CPU s (median of runs) | runs | × off | time step s | instructions per particle-step | × off |")
print("|---|---|---|---|---|---|---|")
for name in names:
    runs = [json.load(open(p)) for p in sorted(glob.glob(f"{out}/{name}-[0-9]*.json"))]
    if not runs:
        continue
    cpu = statistics.median(r["particle_steps_per_cpu_s"] for r in runs)
    base_cpu = base_cpu or cpu
    ir_text = ir_ratio = ""
    ir_file = f"{out}/{name}.ir"
    if os.path.exists(ir_file) and open(ir_file).read().strip():
        ir = int(open(ir_file).read()) / (steps * runs[0]["particles"])
        base_ir = base_ir or ir
        ir_text, ir_ratio = f"{ir:.0f}", f"{ir / base_ir:.2f}"
    print(f"| {name.replace('_four', ' four')} | {cpu:.3g} | {len(runs)} | {base_cpu / cpu:.2f} | {runs[0]['time_step_s']:.3g} | {ir_text} | {ir_ratio} |")
PY
