// The paper's RF baseline: per-frame estimate (F1 location + heading, F2 joint votes, skeleton fit)
// on a small trained mouse model, 1 thread. Arguments: test pixels per frame, heading hypotheses.
#include <benchmark/benchmark.h>

#include <deque>
#include <vector>

#include <liex/baseline/rf_baseline.hpp>
#include <liex/render/setups.hpp>
#include <liex/skeletons/mouse.hpp>

namespace {

using Mouse = liex::MouseSkeleton;
using Baseline = liex::baseline::RFBaseline<Mouse>;

struct MouseData {
  std::deque<liex::DepthImage> crops;
  std::vector<liex::TrainingExample<Mouse>> examples;
};

MouseData render_mouse(int frames, std::uint64_t seed) {
  const Mouse model;
  auto setup = liex::render::setups::mouse();
  auto renderer = liex::render::make_renderer(setup);
  auto source = liex::render::make_pose_source(setup);
  liex::ObjectViewOptions vo;
  vo.foreground.far = static_cast<float>(liex::render::setups::mouse_floor_mm - 4.0);
  liex::Rng rng(seed);
  MouseData d;
  liex::DepthImage depth;
  liex::ObjectViewWorkspace ws;
  for (int f = 0; f < frames; ++f) {
    const auto& sample = source.sample(rng);
    renderer.render(sample.frame_span(), rng, depth);
    Eigen::Vector3d start;
    liex::DepthView view = liex::make_object_view(depth, setup.camera, vo, ws, start);
    d.crops.push_back(ws.crop);
    view.depth = &d.crops.back();
    liex::TrainingExample<Mouse> ex;
    ex.view = view;
    ex.truth_params = sample.params;
    ex.truth_scale = sample.scale;
    ex.truth = liex::PoseCandidate<Mouse>(model, ex.truth_params, ex.truth_scale).frames;
    d.examples.push_back(ex);
  }
  return d;
}

struct Trained {
  MouseData train = render_mouse(300, 21);
  MouseData test = render_mouse(20, 22);
  Baseline rf = [this] {
    liex::baseline::RFBaselineParams p;
    p.f1.trees = 7;
    p.f2.trees = 12;
    for (auto* f : {&p.f1, &p.f2}) {
      f->tree.max_depth = 16;
      f->tree.candidate_features = 60;
      f->tree.candidate_thresholds = 8;
    }
    p.train_pixels = 60;
    p.threads = 2;
    p.quiet = true;
    return Baseline::train(Mouse(), train.examples, p);
  }();
};

const Trained& trained() {
  static const Trained t;
  return t;
}

void BM_RFBaselineMouseEstimate(benchmark::State& state) {
  const Trained& t = trained();
  auto p = t.rf.params();
  p.test_pixels = static_cast<int>(state.range(0));
  p.heading_hypotheses = static_cast<int>(state.range(1));
  const Baseline rf(t.rf.model(), p, t.rf.f1(), t.rf.f2(), t.rf.mean_pose());
  Baseline::Workspace ws;
  std::size_t frame = 0, visited = 0, frames = 0;
  for (auto _ : state) {
    const auto r = rf.estimate(t.test.examples[frame].view, ws);
    benchmark::DoNotOptimize(r.positions.data());
    visited += r.nodes_visited;
    ++frames;
    frame = (frame + 1) % t.test.examples.size();
  }
  state.counters["fps"] = benchmark::Counter(static_cast<double>(frames), benchmark::Counter::kIsRate);
  state.counters["nodes/frame"] = static_cast<double>(visited) / static_cast<double>(frames ? frames : 1);
}

BENCHMARK(BM_RFBaselineMouseEstimate)
    ->ArgNames({"pixels", "hypotheses"})
    ->Args({80, 1})
    ->Args({80, 2})
    ->Args({150, 2})
    ->Unit(benchmark::kMicrosecond)
    ->UseRealTime();

}  // namespace
