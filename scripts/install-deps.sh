#!/usr/bin/env bash
# Install the Debian packages granmod needs. Idempotent: quick and quiet when all are present.
# Usage: scripts/install-deps.sh [--fuzz]   (--fuzz: also clang and libFuzzer, for run-fuzz.sh)
set -euo pipefail
packages=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev libsuitesparse-dev libcli11-dev libtomlplusplus-dev nlohmann-json3-dev
  libfmt-dev libspdlog-dev librandom123-dev libgtest-dev libgmock-dev libbenchmark-dev
  libomp-dev python3-matplotlib python3-numpy lammps clang-format
)
# elasticity: an optimised BLAS for CHOLMOD's supernodal factorisation (the reference BLAS is
# several times slower); Debian's alternatives make it the system libblas.so.3.
packages+=(libopenblas0-pthread)
# The Python module (python/bindings, docs/python.md) and its tests.
packages+=(pybind11-dev python3-dev python3-pytest)
# Installing (docs/install.md): the man page from --help, and pip without the network.
packages+=(help2man python3-pip python3-setuptools python3-wheel)
# The libFuzzer harnesses (fuzz/, scripts/run-fuzz.sh): Debian 12's clang is clang 14.
if [ "${1:-}" = "--fuzz" ]; then
  packages+=(clang libfuzzer-14-dev)
fi
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
echo "install-deps: installing ${missing[*]}" >&2
SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq >/dev/null
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
