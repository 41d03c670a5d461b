#!/bin/sh
# How a run's cost grows with N: particle-steps per second at 1000, 4000, 16 000 and 64 000 grains
# on the strip of the throughput bench (kappa = 1000, the paper's law shared with LAMMPS), the
# bed's height kept (about 24 grains, as 4000 grains over pi * 95 mm / 10) and the strip made
# longer in proportion, so that the walls grow with N as the bed does. Prints a table, with each
# size's figure relative to the 4000-grain one (flat within 25 % is the aim of issue 13).
# The blow-up guard is raised from 5 % to 10 % of the smaller radius: at 16 000 grains the largest
# overlap of the lid's settling transient reaches 5.0002-5.0035 % (seeds 5 and 6, step ~29 800 of
# the preparation; 22 Dec 2026), the extreme of four times as many contacts, not a blow-up. It
# changes nothing where the overlap stays below 5 %, as it does at 1000 and 4000 grains.
#   [THREADS=1] [STEPS=2000] [SIZES="1000 4000 16000 64000"] bench/dem/run_scaling.sh BUILD_DIR [OUT_DIR]
set -eu
build=${1:?usage: run_scaling.sh BUILD_DIR [OUT_DIR]}
out=${2:-dem-scaling}
rheo="$build/app/rheo"
threads=${THREADS:-1}
steps=${STEPS:-2000}
mkdir -p "$out"
echo "load before: $(cat /proc/loadavg)"
for n in ${SIZES:-1000 4000 16000 64000}; do
  # 29.8451 mm (pi * 95 mm / 10) per 4000 grains.
  length=$(python3 -c "print(29.845130209103033 * $n / 4000)")
  "$rheo" simulate --particles "$n" --strip-length-mm "$length" --kappa 1000 --mu 0.5 --mu-rol 0 --damping 0 \
    --restitution 0.5 --rates 100 --seed 5 --quiet --threads "$threads" --steps "$steps" --max-overlap-fraction 0.1 \
    --json "$out/n$n.json" > "$out/n$n.txt"
done
echo "load after: $(cat /proc/loadavg)"
python3 - "$out" "$threads" ${SIZES:-1000 4000 16000 64000} <<'PY'
import json, sys
out, threads, sizes = sys.argv[1], sys.argv[2], sys.argv[3:]
rows = [(n, json.load(open(f"{out}/n{n}.json"))) for n in sizes]
ref = dict(rows).get("4000") or rows[0][1]
print(f"| grains | particles | particle-steps/s ({threads} thread(s)) | per CPU second | relative to 4000 |")
print("|---|---|---|---|---|")
for n, r in rows:
    print(f"| {n} | {r['particles']} | {r['particle_steps_per_s']:.3g} | {r['particle_steps_per_cpu_s']:.3g} | "
          f"{r['particle_steps_per_s'] / ref['particle_steps_per_s']:.2f} |")
PY
