#!/bin/sh
# One command: our engine and LAMMPS on the identical strip, seed by seed, then the table (each
# seed, and the mean over the seeds in each engine).
#   [SEEDS="11 12 13 14"] [MAX_STRAIN=4.2] [RATES=...] [KAPPA=4000] [STRIP="..."] [JOBS=1]
#     bench/dem/run_lammps_comparison.sh BUILD_DIR [OUT_DIR]
# STRIP replaces the strip's options below (e.g. STRIP="--material bench/dem/wave1_strip.toml");
# JOBS runs that many seeds at once (each engine on one core either way).
# The strip: 1000 grains over 7.2 mm (~23 diameters high), kappa = 4000 (at kappa = 1000 the bottom
# wall, at 5 m/s for 1200 1/s, drives overlaps past the 5 % bound: the blow-up check stops it), mu = 0.4, e = 0.3, no
# rolling resistance and no local damping (LAMMPS 2021 has neither in our form), as da Cruz
# et al. (2005) for mu(I); each rate runs the same strains in both engines (0.2 transient, then
# recorded up to MAX_STRAIN), so the steady criterion is switched off here. One unit of recorded
# strain on this strip leaves tau/sigma uncertain by about +-10 %: the default records 4 units on
# each of 4 seeds (CPU time per seed: about 80 s ours, 160 s LAMMPS).
set -eu
build=${1:?usage: run_lammps_comparison.sh BUILD_DIR [OUT_DIR]}
out=${2:-dem-lammps-comparison}
rheo="$build/app/rheo"
report="$build/bench/dem_lammps_report"
mkdir -p "$out"
strip=${STRIP:-"--particles 1000 --strip-length-mm 7.2 --kappa ${KAPPA:-4000} --mu 0.4 --mu-rol 0 --damping 0 --restitution 0.3"}
run_seed() {
  seed=$1
  dir="$out/seed$seed"
  mkdir -p "$dir"
  common="$strip --rates ${RATES:-60,200,600,1200} --transient-strain 0.2 --max-strain ${MAX_STRAIN:-4.2}
    --steady-tolerance 1e-12 --seed $seed --threads 1 --quiet"
  # shellcheck disable=SC2086
  /usr/bin/time -f "seed $seed ours: %e s wall, %U s user" "$rheo" simulate $common --json "$dir/ours.json" > "$dir/ours.txt"
  rm -rf "$dir/lammps"
  # shellcheck disable=SC2086
  "$rheo" simulate $common --lammps "$dir/lammps" --lammps-like "$dir/ours.json" > /dev/null
  (cd "$dir/lammps" && OMP_NUM_THREADS=1 /usr/bin/time -f "seed $seed LAMMPS: %e s wall, %U s user" lmp -in in.shear -log log.lammps > lammps.out)
}
runs=""
pids=""
failed=0
wait_all() {
  for pid in $pids; do wait "$pid" || failed=1; done
  pids=""
}
for seed in ${SEEDS:-${SEED:-11 12 13 14}}; do
  run_seed "$seed" &
  pids="$pids $!"
  # shellcheck disable=SC2086
  set -- $pids
  if [ "$#" -ge "${JOBS:-1}" ]; then wait_all; fi
  runs="$runs $out/seed$seed/lammps $out/seed$seed/ours.json"
done
wait_all
if [ "$failed" -ne 0 ]; then
  echo "run_lammps_comparison.sh: a seed failed (its output is in $out)" >&2
  exit 1
fi
# shellcheck disable=SC2086
"$report" $runs
