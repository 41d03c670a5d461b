#!/bin/sh
# One command: particle-steps per second of our engine on one and two threads and of LAMMPS on one
# core, on the identical strip of the paper's size (4000 grains over pi * 95 mm / 10), kappa = 1000,
# the law both engines share (Hertz, Mindlin, Coulomb mu = 0.5, Tsuji e = 0.5; no rolling part, no
# local damping), after the same preparation; PASSES (3) alternated passes, each ratio taken within
# a pass (beside its reference) and the median printed. FULL_CURVE=1 also times the full 12-rate
# curve of the paper's setup (sim/materials/opalinski-2016-table2.toml) on CURVE_THREADS (2)
# threads; SCALING=1 also runs bench/dem/run_scaling.sh (N = 1000 ... 64 000) on 1 and 2 threads.
#   [PASSES=3] [FULL_CURVE=1] [SCALING=1] bench/dem/run_throughput.sh BUILD_DIR [OUT_DIR] [STEPS]
set -eu
build=${1:?usage: run_throughput.sh BUILD_DIR [OUT_DIR] [STEPS]}
out=${2:-dem-throughput}
steps=${3:-10000}
rheo="$build/app/rheo"
src=$(cd "$(dirname "$0")/../.." && pwd)
mkdir -p "$out"
common="--particles 4000 --kappa 1000 --mu 0.5 --mu-rol 0 --damping 0 --restitution 0.5 --rates 100 --seed 5 --quiet"
rm -rf "$out/lammps"
# shellcheck disable=SC2086
"$rheo" simulate $common --lammps "$out/lammps" > /dev/null
sed -i "s/^run 2000$/run $steps/" "$out/lammps/in.bench"
passes=${PASSES:-3}
pass=1
while [ "$pass" -le "$passes" ]; do
  echo "pass $pass, load before: $(cat /proc/loadavg)"
  for threads in 1 2; do
    # shellcheck disable=SC2086
    "$rheo" simulate $common --threads $threads --steps "$steps" --json "$out/ours_t${threads}_p$pass.json"
  done
  # One thread with the contact kernel compiled for the x86-64 baseline (SSE2) instead of the
  # widest instruction set this CPU has (the default): what the wider vectors give.
  # shellcheck disable=SC2086
  "$rheo" simulate $common --threads 1 --simd baseline --steps "$steps" --json "$out/ours_t1_baseline_p$pass.json"
  # The same with threads that sleep instead of spinning at the barriers (see docs/dem.md).
  # shellcheck disable=SC2086
  OMP_WAIT_POLICY=passive "$rheo" simulate $common --threads 2 --steps "$steps" --json "$out/ours_t2_passive_p$pass.json"
  (cd "$out/lammps" && OMP_NUM_THREADS=1 lmp -in in.bench -log bench.log > "bench_p$pass.out")
  sed -n 's/^Loop time of \([0-9.e+-]*\) on 1 procs for \([0-9]*\) steps with \([0-9]*\) atoms.*/\1 \2 \3/p' \
    "$out/lammps/bench_p$pass.out" | tail -1 > "$out/lammps_loop_p$pass.txt"
  echo "pass $pass, load after: $(cat /proc/loadavg)"
  pass=$((pass + 1))
done
python3 - "$out" "$passes" <<'PY'
import json, statistics, sys
out, passes = sys.argv[1], int(sys.argv[2])
rows = []
for p in range(1, passes + 1):
    seconds, n_steps, atoms = open(f"{out}/lammps_loop_p{p}.txt").read().split()
    lammps = int(n_steps) * int(atoms) / float(seconds)
    one, two, passive, base = (json.load(open(f"{out}/{name}_p{p}.json"))
                               for name in ("ours_t1", "ours_t2", "ours_t2_passive", "ours_t1_baseline"))
    kernel = one.get("simd", "?")
    rows.append((lammps, one["particle_steps_per_s"], two["particle_steps_per_s"], passive["particle_steps_per_s"],
                 base["particle_steps_per_s"]))
print(f"(ours: contact kernel {kernel}; 'baseline kernel' = the same on 1 thread with --simd baseline)")
print("| pass | LAMMPS 1 core | ours 1 thread | ours 2 threads | 2 threads passive | 1 thread, baseline kernel "
      "| ours / LAMMPS | 2 / 1 thread | passive 2 / 1 | baseline kernel / LAMMPS |")
print("|---|---|---|---|---|---|---|---|---|---|")
for p, (l, o1, o2, op, b) in enumerate(rows, 1):
    print(f"| {p} | {l:.3g} | {o1:.3g} | {o2:.3g} | {op:.3g} | {b:.3g} | {o1 / l:.2f} x | {o2 / o1:.2f} x "
          f"| {op / o1:.2f} x | {b / l:.2f} x |")
med = lambda v: statistics.median(v)
print(f"median of {passes} passes: ours 1 thread / LAMMPS 1 core {med([r[1] / r[0] for r in rows]):.2f} x "
      f"(baseline kernel {med([r[4] / r[0] for r in rows]):.2f} x); "
      f"2 / 1 thread {med([r[2] / r[1] for r in rows]):.2f} x (passive {med([r[3] / r[1] for r in rows]):.2f} x)")
PY
if [ "${FULL_CURVE:-0}" = 1 ]; then
  echo "load before the full curve: $(cat /proc/loadavg)"
  /usr/bin/time -f "full 12-rate curve: %e s wall, %U s user" "$rheo" simulate --material "$src/sim/materials/opalinski-2016-table2.toml" \
    --kappa 1000 --threads "${CURVE_THREADS:-2}" --json "$out/full_curve.json" > "$out/full_curve.txt"
  cat "$out/full_curve.txt"
  echo "load after the full curve: $(cat /proc/loadavg)"
fi
if [ "${SCALING:-0}" = 1 ]; then
  for threads in 1 2; do
    THREADS=$threads "$src/bench/dem/run_scaling.sh" "$build" "$out/scaling_t$threads"
  done
fi
