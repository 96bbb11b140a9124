#!/usr/bin/env bash
# Runs the speed benchmarks of two builds alternately on this machine, so that a change can be compared
# with the build before it in one run (same machine, same load): the tandem network tick
# (mcnn_bench_cerebellum), LWPR update/predict (mcnn_bench_lwpr) and the MuJoCo iCub task's real-time
# factor (mcnn_bench_icub). Each benchmark runs ROUNDS times per build, interleaved A B A B ...
# Usage: bench/side_by_side.sh BUILD_A BUILD_B [ROUNDS=3]   (build folders with bench/ inside, Release)
set -euo pipefail
a=$1 b=$2 rounds=${3:-3}
for build in "$a" "$b"; do
  for exe in mcnn_bench_cerebellum mcnn_bench_lwpr mcnn_bench_icub; do
    [[ -x "$build/bench/$exe" ]] || { echo "missing $build/bench/$exe" >&2; exit 1; }
  done
done
for ((r = 1; r <= rounds; ++r)); do
  for build in "$a" "$b"; do
    echo "== round $r: $build"
    "$build/bench/mcnn_bench_cerebellum" 20000 | grep -E '^ +[0-9]+ '
    "$build/bench/mcnn_bench_lwpr" 1 | grep -E '^(cross|six_input)' || true
    "$build/bench/mcnn_bench_icub" 1 | grep -E '^ *(I|II|III|IV) ' || true
  done
done
