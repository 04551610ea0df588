#!/usr/bin/env bash
# One-command set-up on Debian 12: install the missing Debian packages, build
# Release into build/, then run the main job (default) or the test suite.
#
#   bash scripts/bootstrap.sh          # set up, build, run the main job
#   bash scripts/bootstrap.sh test     # set up, build, run every test (ctest)
#   bash scripts/bootstrap.sh build    # set up and build only
#   bash scripts/bootstrap.sh deps     # install the missing Debian packages only
#
# Environment: MAGDOT_JOBS (parallel build jobs, default 2), MAGDOT_BUILD_DIR
# (default build).
set -euo pipefail

mode=${1:-run}
case "$mode" in
  run|test|build|deps) ;;
  -h|--help) sed -n '2,13p' "$0"; exit 0 ;;
  *) echo "bootstrap.sh: unknown mode '$mode' (run, test, build or deps)" >&2; exit 2 ;;
esac

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${MAGDOT_BUILD_DIR:-$root/build}
jobs=${MAGDOT_JOBS:-2}

packages=(
  cmake g++ make pkg-config
  libfastrtps-dev libfastcdr-dev fastddsgen   # Fast DDS 2.9 and its IDL compiler
  libeigen3-dev libceres-dev                  # linear algebra, Levenberg-Marquardt
  libyaml-cpp-dev libcli11-dev                # rig/scenario files, command line
  libgtest-dev libgmock-dev libbenchmark-dev  # tests and benchmarks
  cyclonedds-dev cyclonedds-tools             # an independent DDS for the interoperability tests
  fastdds-tools                               # the fastdds tool: Discovery Server (docs/services.md)
  dpkg-dev file lintian debootstrap           # the .deb packages, checked and installed into a fresh Debian
  openssl                                     # magdot security: the CA, certificates, signed documents
  docker.io docker-compose                    # the image and the compose deployment, tested with a daemon of their own
  gcc-arm-none-eabi libnewlib-arm-none-eabi binutils-arm-none-eabi  # the unit's firmware for the nRF52832
  libstdc++-arm-none-eabi-newlib               # its C++ headers (<cstdint>, <cstddef>)
  liburdfdom-tools                            # check_urdf: the URDF of the ROS 2 bridge and magdot export
  libboost-dev nlohmann-json3-dev             # magdot view: HTTP and WebSocket (Boost.Beast), JSON
  gnuplot-nox                                 # magdot plot: the figures (PNG, SVG)
  chromium                                    # the viewer's page in a headless browser (tests)
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
# Node for npm (three.js for the viewer's page; the tests' independent
# readers and browser driver in tests/js): Debian's nodejs and npm when the
# machine has no node of its own.
command -v node >/dev/null && command -v npm >/dev/null || missing+=(nodejs npm)
if [ ${#missing[@]} -gt 0 ]; then
  echo "==> installing Debian packages: ${missing[*]}"
  sudo=""
  if [ "$(id -u)" -ne 0 ]; then
    command -v sudo >/dev/null || { echo "bootstrap.sh: need root or sudo to install ${missing[*]}" >&2; exit 1; }
    sudo="sudo"
  fi
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# The npm packages at the versions of their package-lock.json: the
# viewer's page (three.js, copied into the build) and the tests' readers.
for dir in "$root/tools/view/web" "$root/tests/js"; do
  if ! cmp -s "$dir/package-lock.json" "$dir/node_modules/.magdot-lock"; then
    echo "==> installing npm packages (${dir#"$root"/})"
    (cd "$dir" && npm ci --no-audit --no-fund --loglevel=error && cp package-lock.json node_modules/.magdot-lock)
  fi
done

[ "$mode" = deps ] && exit 0

echo "==> configuring $build (Release)"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
echo "==> building with $jobs job(s)"
cmake --build "$build" -j"$jobs"

case "$mode" in
  build) ;;
  test)
    echo "==> running the test suite"
    cd "$build"
    # known-hang: a test that shows an open bug, run apart (tests/CMakeLists.txt).
    ctest --output-on-failure -j"$jobs" --timeout 900 -LE known-hang
    ;;
  run)
    echo "==> main job"
    exec bash "$root/scripts/main_job.sh" "$build"
    ;;
esac
