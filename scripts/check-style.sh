#!/usr/bin/env bash
# The style gate scripts/test.sh (hence .ci/run) runs: fails when
#   (a) any C++ file we own differs from .clang-format (clang-format --dry-run -Werror), or
#   (b) clang-tidy finds anything (.clang-tidy: WarningsAsErrors '*') in our sources, or in our
#       headers through them (HeaderFilterRegex).
# Usage: scripts/check-style.sh [BUILD_DIR]        BUILD_DIR (default build) must have been
#        configured, and not as a unity build: clang-tidy reads its compile_commands.json, one entry
#        per source (scripts/test.sh gives it a configure-only tree, build-tidy).
#        CHECK_STYLE=format or CHECK_STYLE=tidy runs one half only.
#        clang-tidy reads our libraries, app/, bench/, examples/ and fuzz/; TIDY_TESTS=1 adds the 67
#        test programs (they double the pass; they are built with -Werror and run under ASan/UBSan).
# To fix (a): scripts/format.sh. To see (b) for one file: clang-tidy -p build FILE.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
build=${1:-build}
what=${CHECK_STYLE:-all}
jobs=$(nproc)
clang_format=${CLANG_FORMAT:-clang-format}
clang_tidy=${CLANG_TIDY:-clang-tidy}
status=0

if [ "$what" = all ] || [ "$what" = format ]; then
  echo "check-style: $("$clang_format" --version | head -1), every owned .cpp/.hpp"
  if ! scripts/owned-sources.sh | xargs -P "$jobs" -n 16 "$clang_format" --dry-run -Werror; then
    echo "check-style: FAILED: files differ from .clang-format (the lines above); run scripts/format.sh" >&2
    status=1
  fi
fi

if [ "$what" = all ] || [ "$what" = tidy ]; then
  db="$build/compile_commands.json"
  [ -f "$db" ] || { echo "check-style: $db missing: configure $build first" >&2; exit 2; }
  if grep -q '/Unity/unity_' "$db"; then
    echo "check-style: $build is a unity build, whose $db names no source file; configure a tree" \
      "without -DCMAKE_UNITY_BUILD=ON for clang-tidy (scripts/test.sh uses build-tidy)" >&2
    exit 2
  fi
  # The translation units of the compilation database that are ours (not generated into the
  # build tree); each also checks the headers of ours it includes.
  mapfile -t units < <(python3 - "$db" "$root" "${TIDY_TESTS:-0}" <<'EOF'
import json, os, sys
db, root, with_tests = sys.argv[1], os.path.realpath(sys.argv[2]), sys.argv[3] == "1"
tests = os.path.join(root, "tests") + os.sep
build = os.path.realpath(os.path.dirname(db))
seen = set()
for entry in json.load(open(db)):
    path = os.path.realpath(os.path.join(entry["directory"], entry["file"]))
    if (path.startswith(root + os.sep) and not path.startswith(build + os.sep) and path not in seen
            and (with_tests or not path.startswith(tests))):
        seen.add(path)
        print(path)
EOF
  )
  echo "check-style: $("$clang_tidy" --version | grep -i version | head -1), ${#units[@]} translation units, $jobs jobs"
  start=$(date +%s)
  log=$(mktemp)
  if command -v run-clang-tidy >/dev/null; then
    # run-clang-tidy selects files by regex: each path escaped and anchored, so it selects itself only.
    mapfile -t patterns < <(printf '%s\n' "${units[@]}" | sed 's/[][\.*^$+?(){}|]/\\&/g; s/^/^/; s/$/$/')
    # The build's flags are GCC's: clang must not stop at a GCC-only one (-Wno-restrict), nor at the
    # OpenMP pragmas it reads without GCC's -fopenmp.
    run-clang-tidy -clang-tidy-binary "$(command -v "$clang_tidy")" -p "$build" -j "$jobs" -quiet \
      -extra-arg=-Wno-unknown-warning-option -extra-arg=-Wno-unknown-pragmas \
      "${patterns[@]}" >"$log" 2>&1 || tidy_failed=1
  else
    printf '%s\n' "${units[@]}" |
      xargs -P "$jobs" -n 1 "$clang_tidy" -p "$build" --quiet --extra-arg=-Wno-unknown-warning-option --extra-arg=-Wno-unknown-pragmas >"$log" 2>&1 ||
      tidy_failed=1
  fi
  # Keep the findings and their context; drop the per-file banners and suppressed-warning counts.
  sed 's/\x1b\[[0-9;]*m//g' "$log" | grep -vE '^([^ ]*clang-tidy(-[0-9]+)? .* -p=|[0-9]+ warnings? (and [0-9]+ errors? )?generated\.|Suppressed [0-9]+ warnings|Use -header-filter|Error while processing)' || true
  rm -f "$log"
  echo "check-style: clang-tidy took $(($(date +%s) - start)) s (load average: $(cut -d' ' -f1-3 /proc/loadavg))"
  if [ "${tidy_failed:-0}" = 1 ]; then
    echo "check-style: FAILED: clang-tidy findings above (.clang-tidy lists the checks and why some are off)" >&2
    status=1
  fi
fi

[ "$status" = 0 ] && echo "check-style: clean"
exit "$status"
