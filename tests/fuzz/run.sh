#!/usr/bin/env bash
# SPDX-License-Identifier: AGPL-3.0-or-later
# Build the libFuzzer targets for the surface readers and the volume mesh readers (VTU, MSH, SU2, OpenFOAM) (clang, ASan + UBSan)
# and run each for SECONDS (default 60) on a seed corpus of tiny valid files. Fails on any crash, leak
# or sanitizer report.
# Inputs that once failed (tests/fuzz/regressions/<target>/) are replayed first. The fuzzing itself is
# seeded (EIKO_FUZZ_SEED, default 1) so that a CI run repeats what passed here; EIKO_FUZZ_SEED=0 draws
# a random seed, for longer exploring runs: add each input found to the regressions and fix it.
# Usage: tests/fuzz/run.sh [SECONDS]      (BUILD=dir to choose the build directory)
set -eu
SECONDS_TO_RUN=${1:-60}
SRC=$(cd "$(dirname "$0")/../.." && pwd)
BUILD=${BUILD:-$SRC/build-fuzz}
mkdir -p "$BUILD"
command -v clang++ >/dev/null || { echo "run.sh: needs clang++ (apt-get install clang)" >&2; exit 2; }

CXX=clang++ cmake -S "$SRC" -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DEIKO_BUILD_FUZZERS=ON \
    -DEIKO_SANITIZE=ON -DEIKO_BUILD_TESTS=OFF -DEIKO_BUILD_BENCHMARKS=OFF >"$BUILD/configure.log" 2>&1 ||
    { cat "$BUILD/configure.log" >&2; exit 1; }
cmake --build "$BUILD" --target fuzz_readers fuzz_mesh_readers -j2

CORPUS="$BUILD/fuzz-corpus"
mkdir -p "$CORPUS"
printf 'solid a\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid a\n' >"$CORPUS/tri.stl"
printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\ng side\nf 1 3 2\nf 1 2 4\no top\nf 2/1 3/1 4/1\nf -1 -2 -4 1\n' >"$CORPUS/tet.obj"
printf 'OFF\n# tet\n4 4 6\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 1 2 3\n4 2 0 3 1\n' >"$CORPUS/tet.off"
printf 'ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n' >"$CORPUS/tri.ply"
# A binary STL with one triangle and a header that starts with "solid".
python3 - "$CORPUS/bin.stl" <<'PY'
import struct, sys
with open(sys.argv[1], "wb") as f:
    f.write(b"solid binary".ljust(80, b" ") + struct.pack("<I", 1))
    f.write(struct.pack("<12fH", 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0))
PY

# Mesh reader seeds: a tetrahedron's core in each format, made by the Release build's core_fill when
# there is one (tests/run.sh builds it first); without seeds libFuzzer starts from nothing.
MCORPUS="$BUILD/fuzz-corpus-mesh"
mkdir -p "$MCORPUS"
printf 'OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 1 2 3\n3 0 3 2\n' >"$BUILD/seed_tet.off"
CORE_FILL="${EIKO_BUILD_DIR:-$SRC/build}/core_fill"
if [ -x "$CORE_FILL" ]; then
    for fmt in vtu vtu-ascii msh msh2 su2; do
        ext=$fmt; [ $fmt = vtu-ascii ] && ext=vtu; [ $fmt = msh2 ] && ext=msh
        "$CORE_FILL" "$BUILD/seed_tet.off" "$MCORPUS/tet_$fmt.$ext" --format $fmt >/dev/null 2>&1 || true
    done
    # the OpenFOAM reader's five files, each a seed (the target puts the bytes in place of one of them)
    if "$CORE_FILL" "$BUILD/seed_tet.off" "$BUILD/seed_case" --format foam >/dev/null 2>&1; then
        for f in points faces owner neighbour boundary; do cp "$BUILD/seed_case/constant/polyMesh/$f" "$MCORPUS/foam_$f"; done
    fi
fi

fuzz() { # target corpus regressions
    local LOG="$BUILD/$1.log" rc runs
    local env=(ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1)
    set +e
    rc=0
    if ls "$3"/* >/dev/null 2>&1; then
        env "${env[@]}" "$BUILD/$1" -timeout=10 -rss_limit_mb=2048 "$3"/* >"$LOG" 2>&1
        rc=$?
    fi
    if [ $rc -eq 0 ]; then
        env "${env[@]}" "$BUILD/$1" -seed="${EIKO_FUZZ_SEED:-1}" -max_total_time="$SECONDS_TO_RUN" -max_len=4096 \
            -timeout=10 -rss_limit_mb=2048 -dict="$SRC/tests/fuzz/readers.dict" -artifact_prefix="$BUILD/$1-" "$2" >>"$LOG" 2>&1
        rc=$?
    fi
    set -e
    tail -n 5 "$LOG"
    runs=$(grep -Eo 'Done [0-9]+ runs' "$LOG" | tail -n 1 | grep -Eo '[0-9]+' || true)
    if [ $rc -ne 0 ] || grep -Eq 'ERROR: (AddressSanitizer|LeakSanitizer|libFuzzer)|runtime error:' "$LOG"; then
        echo "run.sh: FUZZING $1 FOUND A PROBLEM (exit $rc); see $LOG and the $1-crash-* files in $BUILD" >&2
        exit 1
    fi
    echo "run.sh: $1 clean (its $(ls "$3" | wc -l) regression inputs too), ${runs:-?} executions in $SECONDS_TO_RUN s"
}
fuzz fuzz_readers "$CORPUS" "$SRC/tests/fuzz/regressions/readers"
fuzz fuzz_mesh_readers "$MCORPUS" "$SRC/tests/fuzz/regressions/mesh_readers"
