#!/usr/bin/env bash
# Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
#
# CTest "out_of_tree_plugin": the walk-through of docs/plugins.md, run for
# real. Installs this build of omniexec into a scratch prefix, builds the
# lowpass plugin in tests/out_of_tree/lowpass against that prefix only
# (find_package(omniexec)), runs the plugin's own test, lists it with the
# installed `omniexec plugins` and runs its scenario with the installed
# `omniexec run` (plant msd and controller pid from the installed tree).
#
# Usage: run.sh <omniexec build folder> <scratch folder (emptied)>
set -euo pipefail

if [[ $# -ne 2 ]]; then
  echo "usage: $0 <omniexec build folder> <scratch folder>" >&2
  exit 2
fi
build=$(cd "$1" && pwd)
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
rm -rf "$2"
mkdir -p "$2"
tmp=$(cd "$2" && pwd)
prefix=$tmp/prefix

step() { printf '\n=== %s\n' "$*"; }
fail() {
  echo "out_of_tree_plugin: FAILED: $*" >&2
  exit 1
}

# Nothing from the caller's environment may point the loader elsewhere.
unset OMNIEXEC_PLUGIN_PATH

step "docs/plugins.md shows the example files verbatim"
doc=$(<"$here/../../docs/plugins.md")
for f in CMakeLists.txt lowpass.cpp lowpass_test.cpp scenario.yaml; do
  text=$(<"$here/lowpass/$f")
  [[ $doc == *"$text"* ]] || fail "docs/plugins.md does not contain tests/out_of_tree/lowpass/$f as it is"
  echo "  $f: ok"
done

step "cmake --install $build --prefix $prefix"
cmake --install "$build" --prefix "$prefix"

step "configure and build tests/out_of_tree/lowpass against $prefix"
args=(-DCMAKE_PREFIX_PATH="$prefix")
if command -v ninja >/dev/null 2>&1; then args+=(-G Ninja); fi
if grep -q '^OMNIEXEC_SANITIZE:BOOL=ON$' "$build/CMakeCache.txt" 2>/dev/null; then
  # A sanitizer build of libomniexec needs the sanitizer runtime loaded
  # first in every program linking it: build the example the same way.
  san="-fsanitize=address,undefined -fno-omit-frame-pointer"
  args+=("-DCMAKE_CXX_FLAGS=$san" "-DCMAKE_EXE_LINKER_FLAGS=$san" "-DCMAKE_MODULE_LINKER_FLAGS=$san")
fi
cmake -S "$here/lowpass" -B "$tmp/build" "${args[@]}"
found=$(sed -n 's/^omniexec_DIR:PATH=//p' "$tmp/build/CMakeCache.txt")
[[ $found == "$prefix/lib/cmake/omniexec" ]] ||
  fail "find_package(omniexec) found '$found', not the scratch prefix"
cmake --build "$tmp/build"
[[ -f $tmp/build/omniexec_plugin_lowpass.so ]] || fail "no omniexec_plugin_lowpass.so in $tmp/build"

step "the plugin's own test (ctest in the out-of-tree build)"
ctest --test-dir "$tmp/build" --output-on-failure

export OMNIEXEC_PLUGIN_PATH=$tmp/build

step "omniexec plugins lowpass"
"$prefix/bin/omniexec" plugins lowpass | tee "$tmp/plugins.txt"
grep -q '^lowpass  (filter, task plugin, version 1.0.0)$' "$tmp/plugins.txt" ||
  fail "omniexec plugins lowpass did not describe the plugin"
grep -qF "$tmp/build/omniexec_plugin_lowpass.so" "$tmp/plugins.txt" ||
  fail "lowpass was not loaded from $tmp/build"
"$prefix/bin/omniexec" plugins msd | grep -qF "$prefix/lib/omniexec/plugins/omniexec_plugin_msd.so" ||
  fail "plant msd is not loaded from the installed tree"

step "omniexec run scenario.yaml --out $tmp/out"
code=0
"$prefix/bin/omniexec" run "$here/lowpass/scenario.yaml" --out "$tmp/out" || code=$?
[[ $code -eq 0 ]] || fail "omniexec run exited $code"
[[ -s $tmp/out/log.csv ]] || fail "no $tmp/out/log.csv"
[[ -s $tmp/out/summary.json ]] || fail "no $tmp/out/summary.json"
head -1 "$tmp/out/log.csv" | grep -qF 'setpoint_smooth.value [1]' ||
  fail "log.csv has no column of the lowpass output"

# A plugin that speaks DDS (docs/plugins.md, "A plugin that speaks DDS"),
# where this omniexec was built with Cyclone DDS: omniexec::dds_types and the
# installed loopback.xml, from the prefix only.
if grep -q 'omniexec::dds_types' "$prefix/lib/cmake/omniexec/omniexecTargets.cmake"; then
  step "configure, build and test tests/out_of_tree/dds_probe against $prefix"
  cmake -S "$here/dds_probe" -B "$tmp/build_dds" "${args[@]}"
  cmake --build "$tmp/build_dds"
  [[ -f $tmp/build_dds/omniexec_plugin_dds_probe.so ]] || fail "no omniexec_plugin_dds_probe.so"
  OMNIEXEC_PREFIX=$prefix ctest --test-dir "$tmp/build_dds" --output-on-failure ||
    fail "the DDS plugin's own test failed"
else
  echo "(this omniexec was built without Cyclone DDS: no omniexec::dds_types to build against)"
fi

echo
echo "out_of_tree_plugin: OK"
