// Forest training on pose-indexed depth features: a learned metric R_m with the mouse standard
// preset's data options (8 perturbed truths per image) and fixed forest parameters (2 trees of
// depth 15, m = 800 candidate tests per node: the standard preset's R_m until session 16, so the
// numbers in docs/pipeline-results.md stay comparable) on rendered sampled mice, on 1 and 2
// threads. Training dominates the species pipelines' run time (the cascade's forests are trained by
// the same train_tree), so this is where its speed is measured.
//
// Counters: samples (training candidates), m, and model_hash = an FNV-1a hash (32 bits) of the
// trained forest's bytes: it must be the same for every thread count and stays the same across
// optimisations of the trainer (same seed → same model bytes).
#include <benchmark/benchmark.h>

#include <cstdint>
#include <memory>

#include <liex/estimation/metric.hpp>
#include <liex/learn/serialize.hpp>
#include <liex/pipeline/dataset.hpp>
#include <liex/pipeline/presets.hpp>
#include <liex/skeletons/mouse.hpp>

namespace {

namespace lp = liex::pipeline;
using Forest = liex::learn::RandomForestRegressor<liex::PoseIndexedFeature>;
using Metric = liex::LearnedMetric<liex::MouseSkeleton, Forest>;

struct TrainingBench {
  lp::PipelineConfig config;
  lp::RenderedDataset<liex::MouseSkeleton> data;
};

const TrainingBench& mouse_training_bench() {
  static const auto b = [] {
    auto t = std::make_unique<TrainingBench>();
    const auto setup = liex::render::setups::for_species(liex::render::Species::mouse);
    t->config = lp::make_config(liex::render::Species::mouse, lp::Preset::standard);
    lp::DatasetOptions d;
    d.seed = 11;
    d.threads = 2;
    t->data = lp::render_dataset(liex::MouseSkeleton{}, setup, lp::poses_from_sampler(setup, 600, 0x7EA1Full), t->config.view, d);
    return t;
  }();
  return *b;
}

std::uint32_t fnv1a(const std::vector<std::uint8_t>& bytes) {
  std::uint32_t h = 2166136261u;
  for (const std::uint8_t c : bytes) h = (h ^ c) * 16777619u;
  return h;
}

void BM_TrainMetricMouse(benchmark::State& state) {
  const TrainingBench& b = mouse_training_bench();
  liex::MetricOptions mo = b.config.training.metric;
  mo.seed = 3;
  liex::learn::ForestParams fp = b.config.training.metric_forest;
  fp.trees = 2;
  fp.tree.max_depth = 15;
  fp.tree.candidate_features = 800;
  fp.threads = static_cast<int>(state.range(0));
  std::uint32_t hash = 0;
  for (auto _ : state) {
    const Metric metric = Metric::train(liex::MouseSkeleton{}, b.data.examples, mo, fp);
    liex::ByteWriter w;
    liex::learn::write_learner(w, metric.learner());
    hash = fnv1a(w.bytes());
    benchmark::DoNotOptimize(hash);
  }
  state.counters["samples"] = static_cast<double>(b.data.examples.size()) * mo.perturbations_per_image;
  state.counters["m"] = fp.tree.candidate_features;
  state.counters["model_hash"] = hash;
}

}  // namespace

BENCHMARK(BM_TrainMetricMouse)->ArgNames({"threads"})->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);
