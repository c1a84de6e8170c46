#!/usr/bin/env bash
# Installs the Debian packages mechgen needs, only those that are missing (as root; a
# non-root user gets the apt-get command to run instead). Used by run.sh and test.sh.
set -euo pipefail
packages=(
  cmake g++ make pkg-config python3
  libginac-dev libcln-dev libeigen3-dev libyaml-cpp-dev
  libgtest-dev libbenchmark-dev gnuplot-nox python3-sympy python3-numpy python3-matplotlib
  gcc-arm-none-eabi libnewlib-arm-none-eabi libstdc++-arm-none-eabi-newlib qemu-system-arm
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0
echo "setup: installing ${missing[*]}"
if [ "$(id -u)" -ne 0 ]; then
  echo "setup: not root; run: sudo apt-get install -y ${missing[*]}" >&2
  exit 1
fi
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
