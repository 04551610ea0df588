# Sourced by scripts/sanitize.sh and scripts/fuzz.sh: their clang build
# apart from the others, after the project's Debian packages.
#
#   clang_build_setup BUILD_DIR "SANITIZE_FLAGS" PACKAGE... -- CMAKE_ARG...
#
# Installs the packages missing (with bootstrap.sh's own), then configures
# BUILD_DIR with clang, RelWithDebInfo, the flags on every compile and
# `-fsanitize=address,undefined,float-cast-overflow` on every link, no
# benchmarks, and the CMake arguments given.
clang_build_setup() {
  local build=$1 flags=$2
  shift 2
  local packages=() cmake_args=()
  while [ $# -gt 0 ] && [ "$1" != -- ]; do packages+=("$1"); shift; done
  [ "${1:-}" = -- ] && shift
  cmake_args=("$@")
  bash "$root/scripts/bootstrap.sh" deps
  local missing=() p
  for p in clang libclang-rt-14-dev "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if [ ${#missing[@]} -gt 0 ]; then
    echo "==> installing Debian packages: ${missing[*]}"
    local sudo=""
    [ "$(id -u)" -ne 0 ] && sudo=sudo
    $sudo apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
  fi
  flags="$flags -fno-sanitize-recover=all -fno-omit-frame-pointer -g"
  echo "==> configuring $build (clang: $flags)"
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
    -DCMAKE_C_FLAGS="$flags" -DCMAKE_CXX_FLAGS="$flags" \
    -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined,float-cast-overflow" \
    -DMAGDOT_BUILD_BENCHMARKS=OFF "${cmake_args[@]}" >/dev/null
}
