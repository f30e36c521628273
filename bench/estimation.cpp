// Per-frame Lie-X pose estimation (paper Algorithm 1: object view, K_t initial poses, cascade, learned
// metric) on whole rendered depth frames, for the fish, the mouse and the hand, on 1 and 2 threads.
//
// The speed target is measured on `standard`-trained models at the paper's inference
// parameters (K_t 40/40/20, C 7/3/3, cascade trees 3/10/10 of depth 24, metric 20 trees). Such models
// take a long time to train, so the benchmark loads them from files named by environment variables
// (scripts/bench_estimation.sh trains them and runs this):
//   LIEX_BENCH_MODEL_FISH, LIEX_BENCH_MODEL_MOUSE, LIEX_BENCH_MODEL_HAND   (liex-<species> --out DIR → DIR/model.liexmodel)
// Without a file, a species falls back to a small model trained here with the paper's structure
// (C, trees, K_t) on a few hundred sampled poses. Its trees are shallower than a standard-trained
// model's (little data), so it visits fewer nodes: the counters report the nodes visited per frame
// and which model ran ("standard_model" = 1 when loaded from a file), so the two are never confused.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <string>

#include <liex/estimation/serialize.hpp>
#include <liex/pipeline/presets.hpp>
#include <liex/skeletons/fish.hpp>
#include <liex/skeletons/hand.hpp>
#include <liex/skeletons/mouse.hpp>

namespace {

using Forest = liex::learn::RandomForestRegressor<liex::PoseIndexedFeature>;
namespace lp = liex::pipeline;

/// The paper's inference parameters per species (SPEC §9).
struct PaperInference {
  int candidates, rounds, cascade_trees;
};
PaperInference paper_inference(liex::render::Species s) {
  switch (s) {
    case liex::render::Species::fish: return {40, 7, 3};
    case liex::render::Species::mouse: return {40, 3, 10};
    case liex::render::Species::hand: return {20, 3, 10};
  }
  return {40, 3, 10};
}

template <liex::KinematicModel M>
struct EstimationBench {
  using Estimator = liex::PoseEstimator<M, Forest, Forest>;
  std::unique_ptr<Estimator> estimator;
  std::vector<liex::DepthImage> frames;
  liex::PinholeCamera<double> camera;
  bool from_file = false;
};

template <liex::KinematicModel M>
std::unique_ptr<EstimationBench<M>> make_bench(liex::render::Species species, const M& model, const char* env) {
  auto b = std::make_unique<EstimationBench<M>>();
  const auto setup = liex::render::setups::for_species(species);
  b->camera = setup.camera;
  const PaperInference pi = paper_inference(species);
  lp::PipelineConfig c = lp::make_config(species, lp::Preset::quick);
  if (const char* path = std::getenv(env); path && *path) {
    b->estimator = std::make_unique<typename EstimationBench<M>::Estimator>(liex::load_estimator<M, Forest, Forest>(path, model));
    b->from_file = true;
  } else {
    // The paper's structure on a small sampled set; trained once per process.
    std::fprintf(stderr, "liex-bench: %s not set; training a small %s model with the paper's structure\n", env,
                 std::string(liex::render::species_name(species)).c_str());
    c.training.cascade.rounds = pi.rounds;
    c.training.cascade_forest.trees = pi.cascade_trees;
    c.training.cascade_forest.tree.max_depth = 24;
    c.training.metric_forest.trees = 20;
    c.training.threads = 2;
    const auto poses = lp::poses_from_sampler(setup, 240, 0xBE7C4ull);
    lp::DatasetOptions d;
    d.seed = 7;
    d.threads = 2;
    const auto train = lp::render_dataset(model, setup, poses, c.view, d);
    b->estimator = std::make_unique<typename EstimationBench<M>::Estimator>(
        lp::train_lie_x(model, train, c.training, c.estimator));
  }
  // Test frames: sampled poses rendered with the species' camera and sensor (object always in view).
  const auto test = lp::poses_from_sampler(setup, 24, 0x7E57Bull);
  auto renderer = liex::render::make_renderer(setup);
  for (std::size_t i = 0; i < test.samples.size(); ++i) {
    liex::DepthImage depth;
    renderer.render(test.samples[i].frame_span(), liex::mix_seed(99 + i), depth);
    b->frames.push_back(std::move(depth));
  }
  return b;
}

template <liex::KinematicModel M>
void run_estimation(benchmark::State& state, const EstimationBench<M>& b, liex::render::Species species) {
  auto options = b.estimator->options();
  options.candidates = paper_inference(species).candidates;
  // The species set-up's preprocessing (older model files do not carry it).
  options.view = lp::make_config(species, lp::Preset::standard).view;
  options.threads = static_cast<int>(state.range(0));
  auto estimator = *b.estimator;  // own copy: options (thread pool) per benchmark
  estimator.set_options(options);
  liex::EstimatorWorkspace<M> ws;
  liex::Rng rng = liex::make_stream(5, 0);
  std::size_t f = 0, nodes = 0, frames = 0, failed = 0;
  for (auto _ : state) {
    try {
      const auto r = estimator.estimate(b.frames[f], b.camera, rng, ws);
      nodes += r.nodes_visited;
      benchmark::DoNotOptimize(r.positions.data());
    } catch (const liex::NoForegroundError&) {
      ++failed;
    }
    ++frames;
    f = (f + 1) % b.frames.size();
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["fps"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["nodes/frame"] = frames ? static_cast<double>(nodes) / static_cast<double>(frames) : 0.0;
  state.counters["K_t"] = options.candidates;
  state.counters["C"] = estimator.cascade().rounds();
  state.counters["standard_model"] = b.from_file ? 1 : 0;
  if (failed) state.SkipWithError("frames without an object");
}

void BM_EstimateMouse(benchmark::State& state) {
  static const auto b = make_bench(liex::render::Species::mouse, liex::MouseSkeleton{}, "LIEX_BENCH_MODEL_MOUSE");
  run_estimation(state, *b, liex::render::Species::mouse);
}
void BM_EstimateFish(benchmark::State& state) {
  static const auto b = make_bench(liex::render::Species::fish, liex::FishSkeleton{}, "LIEX_BENCH_MODEL_FISH");
  run_estimation(state, *b, liex::render::Species::fish);
}
void BM_EstimateHand(benchmark::State& state) {
  static const auto b = make_bench(liex::render::Species::hand, liex::HandSkeleton{}, "LIEX_BENCH_MODEL_HAND");
  run_estimation(state, *b, liex::render::Species::hand);
}

BENCHMARK(BM_EstimateMouse)->ArgNames({"threads"})->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_EstimateFish)->ArgNames({"threads"})->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_EstimateHand)->ArgNames({"threads"})->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);

}  // namespace
