#!/usr/bin/env bash
# Trains `standard`-preset models with the paper's inference structure (C 7/3/3, cascade trees 3/10/10
# of depth 24, metric 20 trees of depth 15/15/20) and benchmarks per-frame estimation on them at K_t
# 40/40/20, on one and two threads (bench/estimation.cpp). The metric draws 4000 candidate features per
# node for the fish and the mouse (the preset: 800; the paper: 8000); the hand keeps 800, as its metric
# would otherwise train for about half an hour. The mouse and fish presets add as many pose-sampler
# poses as real ones (train.augment = 1, since sessions 9 and 11). Long: each species trains for
# 7–40 minutes on 2 cores.
#
#   scripts/bench_estimation.sh [BUILD_DIR] [species ...]     (default: build, fish mouse hand)
# Models, tables and JSON go to out/bench-<species>/; the benchmark's JSON to out/bench-estimation.json.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
shift || true
species=("$@")
((${#species[@]})) || species=(fish mouse hand)
[[ -x $build/bench/liex-bench ]] || { echo "bench_estimation: build liex first (cmake --build $build)" >&2; exit 1; }
filter=()
for s in "${species[@]}"; do
  case $s in
    fish) sets=(C=7 cascade.trees=3 metric.features=4000) ;;
    mouse) sets=(C=3 cascade.trees=10 metric.features=4000) ;;
    hand) sets=(C=3 cascade.trees=10 metric.depth=20) ;;
    *) echo "bench_estimation: unknown species '$s' (fish, mouse, hand)" >&2; exit 2 ;;
  esac
  model=out/bench-$s/model.liexmodel
  if [[ ! -f $model ]]; then
    args=()
    for kv in "${sets[@]}" cascade.depth=24 metric.trees=20 rf=0 cnn=0; do args+=(--set "$kv"); done
    "$build/examples/liex-$s" --preset standard --seed 1 "${args[@]}" --out "out/bench-$s" --json "out/bench-$s.json"
  fi
  export "LIEX_BENCH_MODEL_${s^^}=$PWD/$model"
  filter+=("Estimate${s^}")
done
"$build/bench/liex-bench" --benchmark_filter="$(IFS='|'; echo "${filter[*]}")" \
  --benchmark_out=out/bench-estimation.json --benchmark_out_format=json
