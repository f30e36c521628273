#!/usr/bin/env bash
# Quick start, command 1: build liex (Release) and run the end-to-end demo on built-in data:
#   - renders random fish, mouse and hand poses to 16-bit depth PNGs with colourised previews;
#   - fits the real mouse and fish spine trajectories to the skeletons (when ../shared/data is present);
#   - evaluates the published Lie-X NYU hand predictions with the community protocol (same condition);
#   - runs the mouse pose-estimation pipeline's quick preset end to end: renders the real trajectories
#     (S1, S2 train, S3 test; the pose sampler when the data is absent), trains Lie-X, and prints the
#     paper's table (RF baseline, Lie-X and its two ablations: mean joint error and frames/s);
#   - tracks the mouse test trajectory with that model (per-frame estimation vs Lie-X tracking);
#   - recognises the nine synthetic fish actions (Lie-algebra vs joint-position features).
# Output goes to ./demo-output (or $LIEX_DEMO_OUT).
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/deps.sh
build=${LIEX_BUILD_DIR:-build}
out=${LIEX_DEMO_OUT:-demo-output}
data=${LIEX_DATA_DIR:-../shared/data}
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DLIEX_BUILD_TESTS=OFF -DLIEX_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build "$build" -j "$(nproc)" --target liex-render liex-fit liex-eval liex-mouse liex-track liex-actions
bin="$build/examples"
mkdir -p "$out"

echo "== liex demo: rendering synthetic depth frames =="
for species in fish mouse hand; do
  "$bin/liex-render" --species "$species" --count 4 --seed 7 --out "$out/render-$species" \
    --json "$out/render-$species/render.json" --quiet
  echo "  $species: depth PNGs and previews in $out/render-$species/ ($(python3 -c "import json;d=json.load(open('$out/render-$species/render.json'));print(f\"{d['frames']} frames {d['width']}x{d['height']}, {d['frames_per_second']:.0f} frames/s\")" 2>/dev/null || echo see render.json))"
done

if [[ -f "$data/bii/mouse/S3.txt" ]]; then
  echo "== liex demo: fitting real joint trajectories to the skeletons =="
  "$bin/liex-fit" --species mouse --input "$data/bii/mouse/S3.txt" --output "$out/fit-mouse-S3.txt" \
    --json "$out/fit-mouse-S3.json" --quiet
  "$bin/liex-fit" --species fish --input "$data/bii/fish/S4.txt" --unit fish --output "$out/fit-fish-S4.txt" \
    --json "$out/fit-fish-S4.json" --quiet
  echo "  fitted poses in $out/fit-mouse-S3.txt, $out/fit-fish-S4.txt (residuals in the .json files)"
  echo "== liex demo: NYU evaluation protocol on the published Lie-X predictions =="
  "$bin/liex-eval" --gt "$data/nyu/nyu_test_groundtruth_label_first200.txt" \
    --pred "$data/nyu/IJCV16_NYU_LieX_first200.txt" --format uvd \
    --json "$out/nyu-eval.json" --plot "$out/nyu-eval.svg" | sed -n '1,3p'
  echo "  curves in $out/nyu-eval.svg"
else
  echo "(real data not found at $data: skipping the fitting and NYU evaluation parts)"
fi
echo "== liex demo: mouse pose estimation (quick preset: training included, about a minute) =="
"$bin/liex-mouse" --preset quick --quiet --out "$out/mouse" --json "$out/mouse.json"
echo "  plots, overlays and per-frame errors in $out/mouse/ (--preset standard gives the reference result)"
if [[ -f "$data/bii/mouse/S3.txt" ]]; then
  echo "== liex demo: tracking the first 300 frames of the mouse test track with that model =="
  "$bin/liex-track" --model "$out/mouse/model.liexmodel" --frames 300 --quiet --out "$out/track" --json "$out/track.json"
  echo "  per-frame errors and plot in $out/track/"
fi
echo "== liex demo: fish action recognition on the synthetic fish action set =="
"$bin/liex-actions" --fish-synthetic --features both --repeats 10 --quiet --json "$out/fish-actions.json" \
  --out "$out/fish-actions" | grep -E "^(sequences|== |lie +accuracy|joints +accuracy|Lie )"
echo "liex demo: done; everything is in $out/"
