#!/usr/bin/env bash
# Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
#
# A plugin folder can be deleted and everything else still builds and tests
# (docs/architecture.md). On a copy of the source tree without any plugin
# (every plugins/<category>/<name> but the shared libraries of common/):
#   1. CMake configures it, with the tests and benchmarks (and the fuzz build
#      where clang is installed): no target, test or source names a deleted
#      plugin without asking whether it is built;
#   2. `ninja -n` finds every source file of every build step;
#   3. no remaining source file includes a header that only a deleted plugin
#      folder had.
# Usage: plugin_removal_test.sh SOURCE_DIR WORK_DIR
set -euo pipefail
src=$1
work=$2
rm -rf "$work"
mkdir -p "$work/src"
for e in CMakeLists.txt LICENSE README.md core docs plugins scenarios tests tools; do
  cp -r "$src/$e" "$work/src/"
done
removed=()
while read -r d; do
  removed+=("${d#"$work/src/"}")
done < <(find "$work/src/plugins" -mindepth 2 -maxdepth 2 -type d ! -path "*/plugins/common/*" | LC_ALL=C sort)
if ((${#removed[@]} == 0)); then
  echo "plugin_removal_test: no plugin folder found under $src/plugins" >&2
  exit 1
fi
# The headers that only the deleted folders have.
headers=()
for d in "${removed[@]}"; do
  while read -r h; do headers+=("$(basename "$h")"); done < <(find "$work/src/$d" -name '*.hpp' -o -name '*.h')
done
for d in "${removed[@]}"; do rm -rf "${work:?}/src/$d"; done
echo "plugin_removal_test: removed ${#removed[@]} plugin folders: ${removed[*]}"

cmake -S "$work/src" -B "$work/build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DOMNIEXEC_BUILD_TESTS=ON -DOMNIEXEC_BUILD_BENCHMARKS=ON -DCMAKE_EXPORT_COMPILE_COMMANDS=ON >"$work/configure.log" 2>&1 || {
  echo "plugin_removal_test: CMake failed on the tree without plugins ($work/configure.log):" >&2
  tail -30 "$work/configure.log" >&2
  exit 1
}
grep "left out" "$work/configure.log" || true
fail=0
if ! ninja -C "$work/build" -n >"$work/ninja-n.log" 2>&1; then
  echo "plugin_removal_test: a build step names a missing file ($work/ninja-n.log):" >&2
  tail -20 "$work/ninja-n.log" >&2
  fail=1
fi
if command -v clang++-14 >/dev/null; then
  cmake -S "$work/src" -B "$work/fuzz" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 -DOMNIEXEC_FUZZ=ON \
    -DOMNIEXEC_BUILD_TESTS=OFF -DOMNIEXEC_BUILD_BENCHMARKS=OFF -DCMAKE_EXPORT_COMPILE_COMMANDS=ON >"$work/fuzz-configure.log" 2>&1 || {
    echo "plugin_removal_test: the fuzz build's CMake failed without plugins ($work/fuzz-configure.log):" >&2
    tail -30 "$work/fuzz-configure.log" >&2
    exit 1
  }
  if ! ninja -C "$work/fuzz" -n fuzz >"$work/fuzz-ninja-n.log" 2>&1; then
    echo "plugin_removal_test: a fuzz build step names a missing file ($work/fuzz-ninja-n.log):" >&2
    tail -20 "$work/fuzz-ninja-n.log" >&2
    fail=1
  fi
fi
# The files compiled in either build, and every remaining header.
files=$(sed -n 's/^ *"file": "\(.*\)",\?$/\1/p' "$work"/build/compile_commands.json "$work"/fuzz/compile_commands.json 2>/dev/null | sort -u)
files="$files
$(find "$work/src" -name '*.hpp' -o -name '*.h')"
for h in "${headers[@]}"; do
  # Still there elsewhere (a header of the same name in a remaining folder)?
  if [ -n "$(find "$work/src" -name "$h" -print -quit)" ]; then continue; fi
  if hits=$(echo "$files" | xargs grep -s -n -e "#include [\"<]\(.*/\)\?$h[\">]"); then
    echo "plugin_removal_test: a deleted plugin's header is still included:" >&2
    echo "$hits" | sed "s|$work/src/||" >&2
    fail=1
  fi
done

if ((fail)); then exit 1; fi
echo "plugin_removal_test: the tree without plugins configures and every build step has its files"
