#!/usr/bin/env bash
# Formats every C++ file we own in place with .clang-format (clang-format 14, Debian 12), so that
# scripts/check-style.sh's format half passes. Formatting is idempotent: a second run changes
# nothing. Pass file names to format only those: scripts/format.sh daq/lenze/driver.cpp
set -euo pipefail
cd "$(dirname "$0")/.."
clang_format=${CLANG_FORMAT:-clang-format}
if [ $# -gt 0 ]; then
  "$clang_format" -i "$@"
else
  scripts/owned-sources.sh | xargs -P "$(nproc)" -n 16 "$clang_format" -i
fi
