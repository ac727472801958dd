#!/usr/bin/env bash
# Fuzzes the mesh input with libFuzzer for SECONDS per target (default 15) and fails if any target
# finds a crash, a sanitizer report, a timeout, an out-of-memory input or a repaired mesh that
# breaks the half-edge invariants.
#   scripts/fuzz.sh [SECONDS] [BUILD_DIR] [TARGET...]
# Targets (all by default): obj ply off stl (each reader, then repair), sniff (the format chosen
# by content, then its reader) and read_mesh (io::read_mesh on a file, with the repair options
# the CLI can set). Each starts from the seed corpora under tests/fuzz/corpus (its format's; all
# of them for sniff and read_mesh) and the keyword dictionaries under tests/fuzz/dict.
# BUILD_DIR (default build-fuzz) is configured with clang, ASan+UBSan and the fuzz targets when
# it has no CMake cache yet. Findings are written as BUILD_DIR/fuzz-<target>-crash-* etc.
# FUZZ_CORPUS_DIR=DIR keeps what each run finds in DIR/<target> for the next run (by default it
# goes to a temporary folder, so the checked-in seeds only ever hold hand-made files).
set -euo pipefail

seconds=${1:-15}
build=${2:-build-fuzz}
shift $(( $# < 2 ? $# : 2 ))
targets=("$@")
(( ${#targets[@]} > 0 )) || targets=(obj ply off stl sniff read_mesh)
for target in "${targets[@]}"; do
  case $target in
    obj | ply | off | stl | sniff | read_mesh) ;;
    *)
      echo "unknown fuzz target: $target (expected obj, ply, off, stl, sniff or read_mesh)" >&2
      exit 2
      ;;
  esac
done
if ! [[ $seconds =~ ^[1-9][0-9]*$ ]]; then
  # libFuzzer runs without end for -max_total_time=0.
  echo "SECONDS must be a positive whole number, got '$seconds'" >&2
  exit 2
fi
root=$(cd "$(dirname "$0")/.." && pwd)
seeds=$root/tests/fuzz/corpus
dicts=$root/tests/fuzz/dict

if [[ ! -f "$build/CMakeCache.txt" ]]; then
  CC=${CC:-clang} CXX=${CXX:-clang++} cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DRECTATLAS_BUILD_FUZZ=ON -DRECTATLAS_SANITIZE=ON \
    -DRECTATLAS_BUILD_TESTS=OFF -DRECTATLAS_BUILD_BENCH=OFF
fi
cmake --build "$build" -j"$(nproc)" --target "${targets[@]/#/fuzz_}"

scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
failed=()
for target in "${targets[@]}"; do
  case $target in
    obj | ply | off | stl)
      seed_dirs=("$seeds/$target")
      cp "$dicts/$target.dict" "$scratch/$target.dict"
      ;;
    sniff | read_mesh)
      seed_dirs=("$seeds"/obj "$seeds"/ply "$seeds"/off "$seeds"/stl)
      cat "$dicts"/*.dict > "$scratch/$target.dict"
      ;;
  esac
  if [[ -n "${FUZZ_CORPUS_DIR:-}" ]]; then
    corpus=$FUZZ_CORPUS_DIR/$target
  else
    corpus=$scratch/corpus-$target
  fi
  mkdir -p "$corpus"
  echo "== fuzz_$target for ${seconds}s"
  # The first corpus folder receives what the run finds; the seed folders are only read.
  # -max_len: large enough for multi-element binary PLY, small enough to keep runs fast.
  if ! "$build/tests/fuzz/fuzz_$target" "$corpus" "${seed_dirs[@]}" -dict="$scratch/$target.dict" \
      -max_total_time="$seconds" -max_len=16384 -rss_limit_mb=2048 -timeout=10 \
      -print_final_stats=1 -artifact_prefix="$build/fuzz-$target-"; then
    failed+=("fuzz_$target")
  fi
done

if (( ${#failed[@]} > 0 )); then
  echo "fuzzing found problems in: ${failed[*]} (inputs under $build/fuzz-*)" >&2
  exit 1
fi
echo "fuzzing: no findings"
