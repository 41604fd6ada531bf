#!/usr/bin/env bash
# ctest helper: install the build tree into a scratch prefix, then configure,
# build and run the downstream consumer against it.
set -euo pipefail
build="$1"; src="$2"; work="$build/consumer-test"
rm -rf "$work"
cmake --install "$build" --prefix "$work/prefix" > "$work.log" 2>&1 || { cat "$work.log"; exit 1; }
cmake -S "$src/tests/consumer" -B "$work/build" -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_BUILD_TYPE=Release > "$work.log" 2>&1 || { cat "$work.log"; exit 1; }
cmake --build "$work/build" > "$work.log" 2>&1 || { cat "$work.log"; exit 1; }
"$work/build/consumer"
