#!/usr/bin/env bash
# Trains `standard`-preset models and benchmarks per-frame estimation on them at K_t 40/40/20, on one
# and two threads (bench/estimation.cpp). Since session 16 the standard preset has the paper's
# inference structure itself (C 7/3/3, cascade trees 3/10/10 of depth 24, metric 20 trees of depth
# 15/15/20; the metric draws 4000 candidate tests per node for the fish and the mouse, 800 for the
# hand), so these are the models of the species programs' reference tables. Long: each species
# trains for 10–30 minutes on 2 cores.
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
    fish | mouse | hand) ;;
    *) echo "bench_estimation: unknown species '$s' (fish, mouse, hand)" >&2; exit 2 ;;
  esac
  model=out/bench-$s/model.liexmodel
  if [[ ! -f $model ]]; then
    "$build/examples/liex-$s" --preset standard --seed 1 --set rf=0 --set cnn=0 --out "out/bench-$s" --json "out/bench-$s.json"
  fi
  export "LIEX_BENCH_MODEL_${s^^}=$PWD/$model"
  filter+=("Estimate${s^}")
done
"$build/bench/liex-bench" --benchmark_filter="$(IFS='|'; echo "${filter[*]}")" \
  --benchmark_out=out/bench-estimation.json --benchmark_out_format=json
