#!/usr/bin/env bash
# The whole test suite, as README states it and .ci/run runs it:
#  1. install the Debian packages, 2. release build (warnings are errors) + the style gate
#  (scripts/check-style.sh: clang-format and clang-tidy) + every test not labelled `long`,
#  3. an AddressSanitizer + UndefinedBehaviorSanitizer build (warnings are errors) running the
#  `fast` tests.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
jobs=$(nproc)

cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DRHEO_WERROR=ON
cmake --build build -j "$jobs"
scripts/check-style.sh build
ctest --test-dir build -LE long --output-on-failure -j "$jobs" --timeout 600

cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=Debug -DRHEO_SANITIZE=ON -DRHEO_BUILD_BENCH=OFF -DRHEO_WERROR=ON \
  -DRHEO_TEST_LABELS=fast
cmake --build build-asan -j "$jobs"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build-asan -L fast --output-on-failure -j "$jobs" --timeout 600
