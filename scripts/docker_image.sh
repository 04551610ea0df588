#!/usr/bin/env bash
# Builds the MagDot image (deploy/Dockerfile) from a built tree, with no
# image registry: the Debian 12 base is imported from debootstrap
# (scripts/debian_base.sh) unless the daemon has it, the runtime .deb is
# made by CPack. Talks to the daemon of DOCKER_HOST (default: the system's).
#
#   bash scripts/docker_image.sh [BUILD] [TAG]     (default build/, magdot:VERSION)
#
# Prints the image's size at the end.
set -euo pipefail
case "${1:-}" in -h|--help) sed -n '2,8p' "$0"; exit 0 ;; esac
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=$(cd "${1:-$root/build}" && pwd)
version=$(awk -F= '/^CMAKE_PROJECT_VERSION:/ {print $2}' "$build/CMakeCache.txt")
tag=${2:-magdot:$version}
docker=${DOCKER:-/usr/bin/docker}
base=magdot-debian:12

if ! "$docker" image inspect "$base" >/dev/null 2>&1; then
  echo "==> importing $base from debootstrap" >&2
  "$docker" import "$(bash "$root/scripts/debian_base.sh" --tar)" "$base" >/dev/null
fi
context=$(mktemp -d "$build/docker-context.XXXXXX")
trap 'rm -rf "$context"' EXIT
echo "==> the runtime package" >&2
(cd "$build" && cpack -G DEB -B "$context/cpack" >/dev/null)
cp "$context"/cpack/magdot_"$version"_*.deb "$root/deploy/Dockerfile" "$context/"
echo "==> docker build $tag" >&2
# The build's RUN steps reach Debian's archive over the host's network: the
# daemon may have no bridge at all.
"$docker" build --network host --build-arg BASE="$base" -t "$tag" "$context" >&2
"$docker" image inspect "$tag" --format '{{.Size}}' | awk -v t="$tag" '{printf "%s: %.1f MB\n", t, $1 / 1e6}'
