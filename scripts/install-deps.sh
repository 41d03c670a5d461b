#!/usr/bin/env bash
# Installs every build and test dependency of rheo from Debian 12 packages. Idempotent.
set -euo pipefail
packages=(
  build-essential cmake ninja-build git pkg-config
  libboost-system-dev libboost-dev libeigen3-dev libsqlite3-dev libsqlitecpp-dev sqlite3
  catch2 libtomlplusplus-dev libcli11-dev libfmt-dev libspdlog-dev libnlopt-cxx-dev
  nlohmann-json3-dev libssl-dev gnuplot-nox libgnuplot-iostream-dev
  libopenmpi-dev openmpi-bin
  clang libclang-rt-14-dev
  clang-format clang-tidy python3
  lammps
  chromium
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO=sudo
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
