#!/usr/bin/env bash
# The suite under AddressSanitizer and UndefinedBehaviorSanitizer (with
# float-cast-overflow, which -fsanitize=undefined leaves out), built with
# clang into build-sanitize/ (apart from Release and Debug). Any report
# fails the test that made it (-fno-sanitize-recover).
#
#   bash scripts/sanitize.sh                 # build, then every test but the slow accuracy ones
#   bash scripts/sanitize.sh -L accuracy     # build, then ctest with these arguments (the nightly run)
#   bash scripts/sanitize.sh -R 'Dds|Services|Cyclone'
#
# Environment: MAGDOT_JOBS (default 2), MAGDOT_SANITIZE_BUILD_DIR
# (default build-sanitize), MAGDOT_SANITIZE_TARGETS (build only these
# targets, e.g. "dds_test services_test"; default all).
set -euo pipefail
case "${1:-}" in -h|--help) sed -n '2,15p' "$0"; exit 0 ;; esac
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${MAGDOT_SANITIZE_BUILD_DIR:-$root/build-sanitize}
jobs=${MAGDOT_JOBS:-2}

# shellcheck source=scripts/clang_build.sh
source "$root/scripts/clang_build.sh"
clang_build_setup "$build" "-fsanitize=address,undefined,float-cast-overflow"
echo "==> building with $jobs job(s)"
targets=()
for t in ${MAGDOT_SANITIZE_TARGETS:-}; do targets+=(--target "$t"); done
cmake --build "$build" -j"$jobs" "${targets[@]}"

# LeakSanitizer: what libfastrtps and libddsc keep in their singletons until
# the process ends is theirs, not ours (scripts/sanitize.supp names them).
export LSAN_OPTIONS="suppressions=$root/scripts/sanitize.supp:print_suppressions=0"
# new_delete_type_mismatch=0: libfastrtps 2.9's RTPSReader destructor
# deletes an object through a pointer of a smaller type (a 64-byte
# allocation freed as 56 bytes, in ~RTPSReader under delete_datareader), in
# every process that deletes a reader. ASan cannot suppress this check by
# library, so it is off for the whole process: a mismatch in our own code
# would go unseen too (the other checks stay on).
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:new_delete_type_mismatch=0}"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
echo "==> running the tests under the sanitizers"
cd "$build"
# The accuracy tests (label accuracy) run minutes each under the
# sanitizers: left to the nightly run (-L accuracy) unless arguments are given.
[ $# -eq 0 ] && set -- -LE 'accuracy|known-hang'
ctest --output-on-failure -j"$jobs" --timeout 1200 "$@"
