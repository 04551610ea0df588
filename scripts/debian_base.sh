#!/usr/bin/env bash
# A minimal Debian 12 root file system from Debian's archive (debootstrap),
# for the tests that install MagDot into a fresh system: its tarball is made
# once and kept in the cache, then unpacked wherever it is asked for.
#
#   bash scripts/debian_base.sh DIR      # DIR: a fresh Debian 12 root
#   bash scripts/debian_base.sh --tar    # only make the cached tarball; print its path
#
# Environment: MAGDOT_CACHE (default /var/cache/magdot), MAGDOT_DEBIAN_MIRROR
# (default: the first Debian archive of this machine's apt sources).
set -euo pipefail

case "${1:-}" in
  ""|-h|--help) sed -n '2,10p' "$0"; exit 0 ;;
esac
[ "$(id -u)" -eq 0 ] || { echo "debian_base.sh: debootstrap and chroot need root" >&2; exit 1; }
command -v debootstrap >/dev/null || { echo "debian_base.sh: debootstrap is missing (apt-get install debootstrap)" >&2; exit 1; }

# The mirror this machine installs from, so the root gets the same versions.
mirror=${MAGDOT_DEBIAN_MIRROR:-}
if [ -z "$mirror" ]; then
  mirror=$(cat /etc/apt/sources.list.d/*.sources 2>/dev/null |
           awk '/^URIs:/ && $2 ~ /\/debian\/?$/ {print $2; exit}')
  [ -n "$mirror" ] || mirror=$(awk '$1 == "deb" && $3 == "bookworm" {print $2; exit}' /etc/apt/sources.list 2>/dev/null || true)
  [ -n "$mirror" ] || mirror=http://deb.debian.org/debian
fi

cache=${MAGDOT_CACHE:-/var/cache/magdot}
tarball=$cache/debian12-minbase.tar
mkdir -p "$cache"
if [ ! -s "$tarball" ]; then
  echo "==> debootstrap bookworm (minbase) from $mirror into the cache" >&2
  work=$(mktemp -d "$cache/debootstrap.XXXXXX")
  trap 'rm -rf "$work"' EXIT
  debootstrap --variant=minbase bookworm "$work/root" "$mirror" > "$work/log" 2>&1 ||
    { tail -20 "$work/log" >&2; echo "debian_base.sh: debootstrap failed (log above)" >&2; exit 1; }
  # The same archives as this machine (updates, security), so apt resolves
  # the versions the programs were built against.
  if ls /etc/apt/sources.list.d/*.sources >/dev/null 2>&1; then
    for f in /etc/apt/sources.list.d/*.sources; do
      grep -q 'debian' "$f" && cp "$f" "$work/root/etc/apt/sources.list.d/"
    done
    rm -f "$work/root/etc/apt/sources.list"
  fi
  rm -rf "$work/root/var/cache/apt/archives/"*.deb "$work/root/var/lib/apt/lists/"*
  tar -C "$work/root" -cf "$tarball.part" .
  mv "$tarball.part" "$tarball"
fi

if [ "$1" = --tar ]; then
  echo "$tarball"
  exit 0
fi
dir=$1
mkdir -p "$dir"
[ -z "$(ls -A "$dir")" ] || { echo "debian_base.sh: $dir is not empty" >&2; exit 1; }
tar -C "$dir" -xf "$tarball"
