#!/usr/bin/env bash
# The README's second command: set up (packages incl. test tools), build, run the whole test suite:
#   1. Release build: all GoogleTest suites + integration tests (OpenFOAM checkMesh, meshio, flow) via CTest
#   2. AddressSanitizer + UBSan build of the unit tests
#   3. short libFuzzer runs of the surface and the mesh readers (EIKO_FUZZ_SECONDS each, default 60)
# SPDX-License-Identifier: AGPL-3.0-or-later
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
export EIKO_BUILD_DIR="${EIKO_BUILD_DIR:-$here/build}"
bash "$here/tools/setup.sh" --test

echo "== Release suite ==" >&2
(cd "$EIKO_BUILD_DIR" && ctest --output-on-failure -j2 --timeout 900)

if [[ "${EIKO_SKIP_ASAN:-0}" != 1 ]]; then
  echo "== AddressSanitizer + UBSan unit tests ==" >&2
  asan="$here/build-asan"
  cmake -S "$here" -B "$asan" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DEIKO_SANITIZE=ON \
        -DEIKO_BUILD_BENCHMARKS=OFF >&2
  cmake --build "$asan" -j"$(nproc)" >&2
  (cd "$asan" && ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
     ctest --output-on-failure -j2 --timeout 900 -LE integration)
fi

if [[ "${EIKO_SKIP_FUZZ:-0}" != 1 && -x "$here/tests/fuzz/run.sh" ]]; then
  echo "== fuzzing the surface and mesh readers ==" >&2
  bash "$here/tests/fuzz/run.sh" "${EIKO_FUZZ_SECONDS:-60}"
fi
echo "eikomesh: all test stages passed" >&2
