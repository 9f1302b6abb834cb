#!/usr/bin/env bash
# Installs what jetspin needs from Debian's packages (Debian 12). Safe to
# run again: apt-get skips what is already there.
#
#   scripts/setup-debian.sh          build and test
#   scripts/setup-debian.sh --fuzz   also clang for scripts/fuzz.sh: on
#                                    Debian 12 the libFuzzer, ASan and UBSan
#                                    runtimes are in libclang-rt-14-dev,
#                                    only a Recommends of clang's packages,
#                                    so it is named here
set -euo pipefail
pkgs=(build-essential cmake pkg-config libgsl-dev libinih-dev
      libopenmpi-dev openmpi-bin python3 gnuplot-nox)
case "${1:-}" in
--fuzz) pkgs+=(clang libclang-rt-dev) ;;
'') ;;
*) echo "usage: $0 [--fuzz]" >&2; exit 2 ;;
esac
missing=()
for p in "${pkgs[@]}"; do
	dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO=sudo
$SUDO apt-get update -q
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q "${missing[@]}"
