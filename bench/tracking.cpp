// One Lie-X tracking step (paper Algorithm 3: object view, select, propagate — Brownian base +
// cascade — measure with the learned metric, estimate) at K_r = 200 particles for the mouse, with a
// small model trained once (tests/tracking/tracker_fixture.hpp), on 1 and 2 threads. The frames are
// a rendered 60-frame walk played back and forth, so every step is a genuine tracking step (no
// re-initialisation from a jump).
//
// The speed target is for a `standard`-trained model, whose forests are far larger (tens of
// MB of nodes, so the walk is bound by memory latency): set LIEX_BENCH_MODEL_MOUSE to its model file
// (liex-mouse --preset standard --out DIR → DIR/model.liexmodel) and the bench tracks with it; the
// counter "standard_model" says which model ran.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>

#include <liex/estimation/serialize.hpp>
#include <liex/tracking/lie_x_tracker.hpp>

#include "../tests/tracking/tracker_fixture.hpp"

namespace {

liex_test::TrackEstimator bench_estimator(bool& from_file) {
  if (const char* path = std::getenv("LIEX_BENCH_MODEL_MOUSE"); path && *path) {
    from_file = true;
    return liex::load_estimator<liex_test::TrackModel, liex_test::TrackForest, liex_test::TrackForest>(
        path, liex_test::TrackModel{});
  }
  std::fprintf(stderr, "liex-bench: LIEX_BENCH_MODEL_MOUSE not set; tracking with a tiny model trained here\n");
  return liex_test::train_tiny_mouse_estimator();
}

struct TrackingBench {
  bool from_file = false;
  liex_test::TrackEstimator estimator = bench_estimator(from_file);
  liex_test::RenderedTrack walk = liex_test::render_walk(60, 21);
};

const TrackingBench& bench_data() {
  static const TrackingBench b;
  return b;
}

void BM_LieXTrackingStep(benchmark::State& state) {
  const auto& b = bench_data();
  liex::tracking::TrackerOptions o;
  o.particles = 200;
  o.threads = static_cast<int>(state.range(0));
  o.seed = 1;
  liex::tracking::LieXTracker<liex_test::TrackModel, liex_test::TrackForest, liex_test::TrackForest> tracker(b.estimator, o);
  const int n = static_cast<int>(b.walk.depth.size());
  int f = 0, dir = 1;
  tracker.track(b.walk.depth[0], b.walk.camera);  // initialisation (a full estimate) outside the timing
  for (auto _ : state) {
    if (f + dir < 0 || f + dir >= n) dir = -dir;
    f += dir;
    const auto& out = tracker.track(b.walk.depth[static_cast<std::size_t>(f)], b.walk.camera);
    benchmark::DoNotOptimize(out.positions.data());
  }
  state.SetItemsProcessed(state.iterations());  // frames
  state.counters["reinit"] = tracker.reinitialisations();
  state.counters["fps"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["standard_model"] = b.from_file ? 1 : 0;
}

BENCHMARK(BM_LieXTrackingStep)->ArgNames({"threads"})->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);

}  // namespace
