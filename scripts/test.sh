#!/usr/bin/env bash
# The whole test suite, as README states it and .ci/run runs it:
#  1. install the Debian packages, 2. release build (warnings are errors) + the style gate
#  (scripts/check-style.sh: clang-format and clang-tidy) + every test not labelled `long`,
#  3. an AddressSanitizer + UndefinedBehaviorSanitizer build (warnings are errors) running the
#  `fast` tests.
# Both builds are unity builds (CMAKE_UNITY_BUILD: each target's sources compiled a few to a unit):
# the sanitizer build's compile jobs take 21 instead of 30 CPU-minutes cold (17 Dec 2026). Names in
# anonymous namespaces must therefore differ between the files of one target, or CI fails. clang-tidy
# needs one entry per source file, so it reads the compilation database of a second, configure-only
# tree (build-tidy; the one generated header it needs, rheo_version.hpp, is written at configure time).
set -euo pipefail
cd "$(dirname "$0")/.."
# Each step prints how long it took: CI's limit is 90 min and the suite's aim 40 (README).
suite_start=$(date +%s)
step() {
  local name=$1 start
  shift
  start=$(date +%s)
  "$@"
  echo "test.sh: $name took $(($(date +%s) - start)) s (suite so far $(($(date +%s) - suite_start)) s)"
}
jobs=$(nproc)
step "installing the packages" scripts/install-deps.sh

step "configuring the release build" cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DRHEO_WERROR=ON \
  -DCMAKE_UNITY_BUILD=ON
step "the release build" cmake --build build -j "$jobs"
step "configuring the style gate's tree" cmake -S . -B build-tidy -G Ninja -DCMAKE_BUILD_TYPE=Release -DRHEO_WERROR=ON
step "the style gate" scripts/check-style.sh build-tidy
step "the release tests" ctest --test-dir build -LE long --output-on-failure -j "$jobs" --timeout 600

step "configuring the sanitizer build" cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=Debug -DRHEO_SANITIZE=ON \
  -DRHEO_BUILD_BENCH=OFF -DRHEO_WERROR=ON -DRHEO_TEST_LABELS=fast -DCMAKE_UNITY_BUILD=ON
step "the sanitizer build" cmake --build build-asan -j "$jobs"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
step "the sanitizer tests" ctest --test-dir build-asan -L fast --output-on-failure -j "$jobs" --timeout 600
