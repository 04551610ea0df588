#!/usr/bin/env bash
# Builds the unit's firmware for the nRF52832 with Debian's
# gcc-arm-none-eabi, apart from the host builds, and prints its flash and
# RAM use; the build fails when either exceeds its budget.
#
#   bash scripts/firmware.sh [BUILD_DIR] [-DMAGDOT_RATE_HZ=100 ...]
#
# BUILD_DIR defaults to build-fw/; further arguments go to cmake (the
# budgets: -DMAGDOT_FLASH_BUDGET=32768 -DMAGDOT_RAM_BUDGET=8192). The image
# is BUILD_DIR/nrf52/magdot-unit.elf (and .hex, to flash).
set -euo pipefail
case "${1:-}" in -h|--help) sed -n '2,11p' "$0"; exit 0 ;; esac
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${1:-$root/build-fw}
[ $# -gt 0 ] && shift
command -v arm-none-eabi-g++ >/dev/null ||
  { echo "firmware.sh: arm-none-eabi-g++ is missing (scripts/bootstrap.sh installs gcc-arm-none-eabi)" >&2; exit 1; }
cmake -S "$root/firmware" -B "$build" -DCMAKE_TOOLCHAIN_FILE="$root/firmware/cmake/arm-none-eabi.cmake" "$@" > /dev/null
# Linked each time, so that each run prints the image's use.
rm -f "$build/nrf52/magdot-unit.elf"
cmake --build "$build" -j"${MAGDOT_JOBS:-2}"
