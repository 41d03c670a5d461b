#!/usr/bin/env bash
# Prints the C++ sources and headers we own, one a line, relative to the repository root: every
# .cpp/.hpp git tracks or would track (new files before `git add` too; build trees and their
# generated sources are ignored, templates such as core/version.hpp.in do not match).
# Outside a git checkout: the same by find, skipping build*/.
set -euo pipefail
cd "$(dirname "$0")/.."
if git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  git ls-files --cached --others --exclude-standard -- '*.cpp' '*.hpp'
else
  find . -path './build*' -prune -o -path './.git' -prune -o -type f \( -name '*.cpp' -o -name '*.hpp' \) -print |
    sed 's#^\./##' | sort
fi
