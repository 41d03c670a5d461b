#!/bin/sh
# The bulk effect of each moist-grain contact part (issue 10 item 2, docs/dem.md "Bulk effect of
# the moist parts"): tau/sigma, phi and Z of the strip in bench/dem/moist_strip.toml at three rates,
# each part off and on at two strengths, four seeds, then the table (mean over the seeds, the SE of
# that mean from the seed-to-seed scatter). One curve costs about 6 s of one core (16 Dec 2026);
# the whole table, 36 curves, about 4 minutes of one core (CASES_16KPA=1 adds the cohesion at twice
# the normal stress, 8 curves more). Curves already in OUT_DIR are kept.
#   bench/dem/run_moist_table.sh BUILD_DIR [OUT_DIR]      (SEEDS="1 2 3 4" RATES=60,150,400)
set -eu
build=${1:?usage: run_moist_table.sh BUILD_DIR [OUT_DIR]}
out=${2:-dem-moist-table}
rheo="$build/app/rheo"
here=$(cd "$(dirname "$0")" && pwd)
strip="$here/moist_strip.toml"
seeds=${SEEDS:-"1 2 3 4"}
rates=${RATES:-60,150,400}
mkdir -p "$out"
echo "load before: $(cat /proc/loadavg)"
# name | options. Bond number Bo = F0 / (sigma d t), F0 = pi d Gamma cos(theta) (equal grains), so
# Gamma = Bo sigma t / (pi cos 40 deg): Bo 0.2 -> 0.1196 N/m, Bo 0.6 -> 0.3589 N/m at 8 kPa.
cases="off|
capillary-Bo0.2|--extra-parts capillary_willett --surface-tension 0.1196 --contact-angle-deg 40 --bridge-volume-fraction 0.02
capillary-Bo0.6|--extra-parts capillary_willett --surface-tension 0.3589 --contact-angle-deg 40 --bridge-volume-fraction 0.02
viscous-eta0.01|--extra-parts bridge_viscous --viscosity-Pa-s 0.01 --lubrication-min-gap-m 1e-6 --bridge-volume-fraction 0.02 --contact-angle-deg 40
viscous-eta0.1|--extra-parts bridge_viscous --viscosity-Pa-s 0.1 --lubrication-min-gap-m 1e-6 --bridge-volume-fraction 0.02 --contact-angle-deg 40
friction-drop0.1|--extra-parts friction_rate --mu 0.4 --friction-mu-static 0.5 --friction-v-c 0.01
friction-drop0.3|--extra-parts friction_rate --mu 0.2 --friction-mu-static 0.5 --friction-v-c 0.01
softening-13pct|--extra-parts softening --moisture-pct 13
softening-15pct|--extra-parts softening --moisture-pct 15"
if [ "${CASES_16KPA:-0}" = 1 ]; then
  cases="$cases
off-16kPa|--normal-stress-Pa 16000
capillary-Bo0.3-16kPa|--extra-parts capillary_willett --surface-tension 0.3589 --contact-angle-deg 40 --bridge-volume-fraction 0.02 --normal-stress-Pa 16000"
fi
echo "$cases" | while IFS='|' read -r name options; do
  for seed in $seeds; do
    file="$out/$name-seed$seed.json"
    [ -s "$file" ] && continue
    # shellcheck disable=SC2086
    /usr/bin/time -f "$name seed $seed: %e s wall, %U s user" "$rheo" simulate --material "$strip" --threads 1 --quiet \
      --rates "$rates" --seed "$seed" $options --json "$file.tmp" > /dev/null
    mv "$file.tmp" "$file"
  done
done
echo "load after: $(cat /proc/loadavg)"
python3 "$here/moist_table.py" "$out"
