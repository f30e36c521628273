// Preprocessing throughput: the object view (foreground extraction — depth range, largest connected
// component, statistics — and the object-only crop) of one rendered, noisy full frame per
// iteration, with each species' preset options; the per-frame cost every estimate and tracking step
// starts with (frames/s = items/s).
#include <vector>

#include <benchmark/benchmark.h>

#include "liex/estimation/object_view.hpp"
#include "liex/pipeline/presets.hpp"
#include "liex/render/setups.hpp"

namespace {

using namespace liex::render;

void run(benchmark::State& state, Species species) {
  const RenderSetup setup = setups::for_species(species);
  const auto config = liex::pipeline::make_config(species, liex::pipeline::Preset::standard);
  DepthRenderer renderer = make_renderer(setup);
  RandomPoseSource source = make_pose_source(setup);
  liex::Rng rng(3);
  std::vector<liex::DepthImage> frames(16);
  for (auto& f : frames) renderer.render(source.sample(rng).frame_span(), rng, f);
  liex::ObjectViewWorkspace ws;
  Eigen::Vector3d start;
  std::size_t k = 0;
  long pixels = 0;
  for (auto _ : state) {
    const liex::DepthView view = liex::make_object_view(frames[k++ % frames.size()], setup.camera, config.view, ws, start);
    pixels += ws.foreground.pixel_count;
    benchmark::DoNotOptimize(view.depth->data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["object_px"] = state.iterations() > 0 ? static_cast<double>(pixels) / static_cast<double>(state.iterations()) : 0.0;
  state.SetLabel(std::string(species_name(species)) + " " + std::to_string(setup.camera.width) + "x" +
                 std::to_string(setup.camera.height));
}

void BM_ObjectViewMouse(benchmark::State& state) { run(state, Species::mouse); }
void BM_ObjectViewFish(benchmark::State& state) { run(state, Species::fish); }
void BM_ObjectViewHand(benchmark::State& state) { run(state, Species::hand); }

BENCHMARK(BM_ObjectViewMouse)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ObjectViewFish)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ObjectViewHand)->Unit(benchmark::kMicrosecond);

}  // namespace
