#!/usr/bin/env bash
# cmake --install and pip install, used as a user would, from outside the source tree:
# the CLI (version, man page, completion, the study's scripts), the Python module with
# /usr/bin/python3, a C++ project that finds the library with find_package(granmod), and the
# Python package that `pip install --no-build-isolation` builds (reusing BUILD_DIR).
# Usage: test_install.sh SOURCE_DIR BUILD_DIR
set -euo pipefail
src=$(cd "$1" && pwd)
build=$(cd "$2" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
prefix=$work/prefix
cmake --install "$build" --prefix "$prefix" >/dev/null
cd "$work"

"$prefix/bin/granmod" --version | grep -q "^granmod [0-9]"
[ -s "$prefix/share/man/man1/granmod.1" ] || { echo "no man page"; exit 1; }
grep -q "complete -o filenames -F _granmod granmod" \
  "$prefix/share/bash-completion/completions/granmod"
[ -f "$prefix/share/granmod/python/report.py" ] || { echo "no study scripts"; exit 1; }
[ -f "$prefix/share/granmod/configs/paper.toml" ] || { echo "no configurations"; exit 1; }
[ -f "$prefix/lib/cmake/granmod/granmodConfig.cmake" ] || { echo "no CMake package"; exit 1; }

# The installed CLI and Python module agree on a packing.
"$prefix/bin/granmod" generate --particles 60 --seed 4 -o gas.data >/dev/null
site=$(echo "$prefix"/lib/python3*/dist-packages)
PYTHONPATH=$site SITE=$site /usr/bin/python3 - <<'PY'
import granmod, os
assert granmod.__file__.startswith(os.environ["SITE"]), granmod.__file__
p = granmod.load("gas.data")
assert len(p.radii) == 60
print("python from the prefix:", granmod.__file__)
PY

# A C++ project of a user: find_package(granmod), link granmod::granmod.
cmake -S "$src/tests/install/consumer" -B consumer -G Ninja -DCMAKE_PREFIX_PATH="$prefix" \
  >/dev/null
cmake --build consumer >/dev/null
out=$(consumer/lattice_moduli)
echo "$out" | grep -q "^granmod [0-9.]* K 0.866025" || { echo "consumer: $out"; exit 1; }

# pip: the package from the source tree, into a target folder (Debian's python is
# externally managed; --target or a virtual environment are the ways in without root damage).
GRANMOD_BUILD_DIR=$build /usr/bin/python3 -m pip install --no-build-isolation --no-deps \
  --no-index --quiet --target "$work/site" "$src" 2>&1 | grep -v "WARNING: Running pip as" || true
PYTHONPATH=$work/site /usr/bin/python3 -c \
  "import granmod; p = granmod.load('gas.data'); assert len(p.radii) == 60; print('pip:', granmod.__file__)"
rm -rf "$src/granmod.egg-info"
echo "install: 1 passed, 0 failed"
