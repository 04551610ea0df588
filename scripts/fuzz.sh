#!/usr/bin/env bash
# Fuzzes one parser with libFuzzer, under ASan and UBSan (with
# float-cast-overflow), built with clang into build-fuzz/ (apart from the
# other builds).
#
#   bash scripts/fuzz.sh TARGET SECONDS     TARGET: rig, scenario, calibration, recording, results, serial, mcap
#
# The run starts from the seed corpus (tests/fuzz/corpus/TARGET) and keeps
# what it finds in build-fuzz/corpus/TARGET; a failing input is written to
# build-fuzz/crashes/TARGET/ and the script exits non-zero. Once the parser
# is mended, copy that input to tests/fuzz/crashes/TARGET/: the normal
# build's `ctest -R Fuzz` replays it from then on.
# Environment: MAGDOT_JOBS (default 2), MAGDOT_FUZZ_BUILD_DIR (default build-fuzz).
set -euo pipefail
case "${1:-}" in -h|--help|"") sed -n '2,14p' "$0"; exit 0 ;; esac
target=$1
seconds=${2:?"give the seconds to fuzz for"}
case "$target" in rig|scenario|calibration|recording|results|serial|mcap) ;;
  *) echo "fuzz.sh: unknown target '$target' (rig, scenario, calibration, recording, results, serial, mcap)" >&2; exit 2 ;;
esac
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${MAGDOT_FUZZ_BUILD_DIR:-$root/build-fuzz}
jobs=${MAGDOT_JOBS:-2}

# shellcheck source=scripts/clang_build.sh
source "$root/scripts/clang_build.sh"
clang_build_setup "$build" "-fsanitize=fuzzer-no-link,address,undefined,float-cast-overflow" libfuzzer-14-dev \
  -- -DMAGDOT_FUZZ=ON
cmake --build "$build" -j"$jobs" --target "${target}_fuzz"

corpus=$build/corpus/$target crashes=$build/crashes/$target
mkdir -p "$corpus" "$crashes"
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1}"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
echo "==> fuzzing $target for $seconds s"
# rss_limit: a parser that allocates without bound fails, as limits.md promises.
"$build/fuzz/${target}_fuzz" "$corpus" "$root/tests/fuzz/corpus/$target" \
  -max_total_time="$seconds" -rss_limit_mb=1024 -timeout=10 -max_len=65536 \
  -artifact_prefix="$crashes/" -print_final_stats=1
