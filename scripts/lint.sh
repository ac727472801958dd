#!/usr/bin/env bash
# Formatting and lint, as the test command runs them: clang-format (the repo's .clang-format) must
# leave every C++ file as it is, and clang-tidy (the repo's .clang-tidy) must find nothing in the
# sources of src/ and apps/ changed since the commit named in .ci/lint-base (every one was clean
# at that commit). A changed header counts by the sources that include it, directly or through
# other headers. A full run takes about 8 CPU minutes, the changed files seconds.
#   scripts/lint.sh [BUILD_DIR]   BUILD_DIR (default build/release) holds compile_commands.json
#   LINT_ALL=1 scripts/lint.sh    clang-tidy over every source
# Exit status: 0 clean, 1 findings, 2 a tool or the build folder is missing.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build/release}
jobs=$(nproc 2>/dev/null || echo 2)
for tool in clang-format clang-tidy; do
  command -v "$tool" >/dev/null || { echo "lint: $tool is missing (scripts/setup.sh installs it)" >&2; exit 2; }
done

# Tracked files and new ones not yet added (but not the ignored build folders).
cxx_files() { git ls-files --cached --others --exclude-standard '*.cpp' '*.h' | grep -E "^($1)/" | sort -u; }
mapfile -t all < <(cxx_files 'src|include|apps|tests|bench|python')
failed=0

echo "== clang-format over ${#all[@]} files"
# One clang-format for all of them; its warnings name the files.
if ! report=$(clang-format --dry-run -Werror "${all[@]}" 2>&1); then
  mapfile -t unformatted < <(grep -oE '^[^:]+\.(cpp|h):' <<<"$report" | tr -d ':' | sort -u)
  echo "lint: not formatted (run clang-format -i on them): ${unformatted[*]:-$report}" >&2
  failed=1
fi

mapfile -t sources < <(cxx_files 'src|apps|python' | grep '\.cpp$')
if [[ "${LINT_ALL:-0}" != 1 ]]; then
  base=$(cat .ci/lint-base 2>/dev/null || true)
  if [[ -z "$base" ]] || ! git cat-file -e "$base^{commit}" 2>/dev/null; then
    echo "lint: the base '$base' of .ci/lint-base is not in this clone; linting every source" >&2
  else
    mapfile -t changed < <({ git diff --name-only --diff-filter=d "$base" -- '*.cpp' '*.h';
                             git ls-files --others --exclude-standard '*.cpp' '*.h'; } | sort -u)
    # The include spelling of each changed header of src/, include/ and apps/: <rectatlas/x/y.h>,
    # "layer/y.h" (private to its layer) or "y.h" (the CLI's). Then the headers that include one
    # of them, until none is added, and the sources that include any.
    # Adds the include spelling of header $1 to patterns.
    spelling() {
      case "$1" in
        include/*.h) patterns+=("<${1#include/}>") ;;
        src/*.h) patterns+=("\"${1#src/}\"") ;;
        apps/rectatlas/*.h) patterns+=("\"${1#apps/rectatlas/}\"") ;;
      esac
    }
    patterns=()
    for f in "${changed[@]}"; do
      spelling "$f"
    done
    mapfile -t headers < <(cxx_files 'src|include|apps' | grep '\.h$')
    includers=()
    while ((${#patterns[@]} > 0)); do
      mapfile -t found < <(printf '%s\n' "${headers[@]}" "${sources[@]}" |
                           xargs grep -lF "${patterns[@]/#/-e}" -- 2>/dev/null || true)
      patterns=()
      for f in "${found[@]}"; do
        [[ " ${includers[*]} " == *" $f "* ]] && continue
        includers+=("$f")
        spelling "$f"
      done
    done
    mapfile -t sources < <(printf '%s\n' "${changed[@]}" "${includers[@]}" |
                           grep -E '^(src|apps|python)/.*\.cpp$' | sort -u || true)
  fi
fi

echo "== clang-tidy over ${#sources[@]} source files"
if ((${#sources[@]} > 0)); then
  [[ -f "$build/compile_commands.json" ]] ||
    { echo "lint: no $build/compile_commands.json (configure that build first)" >&2; exit 2; }
  out=$(mktemp)
  trap 'rm -f "$out"' EXIT
  if ! printf '%s\n' "${sources[@]}" |
      xargs -P "$jobs" -n 2 clang-tidy -p "$build" --quiet --warnings-as-errors='*' >"$out" 2>&1; then
    # Each finding once (one in a header is reported by every source that includes it), without
    # the counts clang-tidy prints.
    awk '/^[^ ]+:[0-9]+:[0-9]+: (warning|error|note):/ { if (b != "" && !seen[b]++) printf "%s", b; b = "" }
         !/^[0-9]+ (warning|error)s? .*(generated|treated as errors)\.$/ { b = b $0 "\n" }
         END { if (b != "" && !seen[b]++) printf "%s", b }' "$out" >&2
    echo "lint: clang-tidy found problems" >&2
    failed=1
  fi
fi
if ((failed)); then exit 1; fi
echo "lint: clean"
