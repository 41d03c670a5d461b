#!/usr/bin/env bash
# The speed-up of `rheo sweep` on 2 MPI ranks over 1: one small sweep (8 runs of about 4 s of one
# core each on a free machine) run with `mpirun -np 1` and `mpirun -np 2` into fresh stores.
# Prints the command, the wall and CPU time of each, their ratio, the load average before and
# after, and checks that both stores hold the same runs (the DEM is deterministic).
# Usage: bench/sweep/run_mpi_speedup.sh [BUILD_DIR] [WORK_DIR]
set -euo pipefail
build=${1:-build}
work=${2:-${TMPDIR:-/tmp}/rheo-sweep-bench}
rheo=$(realpath "$build/app/rheo")
mkdir -p "$work"
rm -f "$work"/np*.sqlite*
design="$work/bench-design.toml"
cat > "$design" <<'TOML'
[sweep]
name = "mpi-speedup-bench"
design = "sobol"
points = 8
dem_seeds = [1]
rates_per_s = [20, 60]
normal_stress_Pa = [8000]
[numerics]
particles = 300
strip-length-mm = 2.4
kappa = 2000
max-strain = 0.5
[free.mu]
low = 0.2
high = 0.8
[free.mu-rol]
low = 0.0
high = 0.3
TOML
flags=()
[ "$(id -u)" -eq 0 ] && flags+=(--allow-run-as-root)
flags+=(--oversubscribe)
export OMP_NUM_THREADS=1
echo "# $(date -u +%FT%TZ) $("$rheo" --version)"
echo "# load before: $(uptime)"
declare -A wall cpu
for n in 1 2; do
  cmd=(mpirun "${flags[@]}" -np "$n" "$rheo" sweep -q --threads 1 --design "$design" --db "$work/np$n.sqlite")
  echo "# ${cmd[*]}"
  /usr/bin/time -f "%e %U %S" -o "$work/time-$n" "${cmd[@]}"
  read -r w u s < "$work/time-$n"
  wall[$n]=$w
  cpu[$n]=$(awk -v u="$u" -v s="$s" 'BEGIN { print u + s }')
  printf "%d rank(s): %8.2f s wall, %8.2f s CPU\n" "$n" "${wall[$n]}" "${cpu[$n]}"
done
echo "# load after: $(uptime)"
awk -v w1="${wall[1]}" -v w2="${wall[2]}" -v c1="${cpu[1]}" -v c2="${cpu[2]}" \
  'BEGIN { printf "speed-up of 2 ranks over 1: %.3f (wall); CPU ratio 2/1: %.3f\n", w1 / w2, c2 / c1 }'
# Both stores must hold the same runs: parameters and results without the wall-clock fields.
runs() {
  sqlite3 "$1" "SELECT parameters_json || json_remove(result_json, '$.preparation_wall_s', '$.shear_wall_s')
                FROM simulations ORDER BY parameters_json"
}
if [ "$(runs "$work/np1.sqlite" | sha256sum)" = "$(runs "$work/np2.sqlite" | sha256sum)" ]; then
  echo "same runs in both stores: yes ($(sqlite3 "$work/np1.sqlite" 'SELECT count(*) FROM simulations') runs)"
else
  echo "same runs in both stores: NO" >&2
  exit 1
fi
