// One Lie-X tracking step (paper Algorithm 3: object view, select, propagate — Brownian base +
// cascade — measure with the learned metric, estimate) at K_r = 200 particles for the mouse, with a
// small model trained once (tests/tracking/tracker_fixture.hpp), on 1 and 2 threads, from the full
// depth frame (preprocessing included). Two frame sources, each played back and forth so that every
// step is a genuine tracking step (no re-initialisation from a jump):
//   - LieXTrackingStep: a rendered synthetic 60-frame walk (tests/tracking/tracker_fixture.hpp);
//   - LieXTrackingStepS3: the first 200 frames of the real mouse test trajectory bii/mouse/S3.txt
//     (the target trajectory), rendered with the mouse camera and sensor (skipped without
//     the data folder).
//
// The speed target is for a `standard`-trained model, whose forests are far larger (tens of
// MB of nodes, so the walk is bound by memory latency): set LIEX_BENCH_MODEL_MOUSE to its model file
// (liex-mouse --preset standard --out DIR → DIR/model.liexmodel) and the bench tracks with it; the
// counter "standard_model" says which model ran.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include <liex/estimation/serialize.hpp>
#include <liex/io/pose_sequence.hpp>
#include <liex/render/sequence_source.hpp>
#include <liex/tracking/lie_x_tracker.hpp>

#include "../tests/common/data_dir.hpp"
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

/// The first `frames` frames of the real mouse test trajectory, fitted to the skeleton and rendered
/// (empty without the data folder).
liex_test::RenderedTrack render_s3(int frames) {
  liex_test::RenderedTrack out;
  const auto path = liex_test::data_dir() / "bii/mouse/S3.txt";
  if (!std::filesystem::exists(path)) return out;
  const liex::PoseSequence all = liex::read_pose_sequence(path);
  liex::PoseSequence seq = liex::PoseSequence::zeros(std::min(frames, all.frames), all.joints);
  for (int f = 0; f < seq.frames; ++f) seq.frame(f) = all.frame(f);
  const liex_test::TrackModel model;
  const auto setup = liex::render::setups::mouse();
  auto renderer = liex::render::make_renderer(setup);
  liex::render::FittedSequenceSource<liex_test::TrackModel> source(liex::render::Species::mouse, model, std::move(seq), {});
  liex::Rng rng(22);
  out.camera = setup.camera;
  for (int f = 0; f < source.frames(); ++f) {
    liex::DepthImage depth;
    renderer.render(source.fit(f).frame_span(), rng, depth);
    out.depth.push_back(std::move(depth));
  }
  return out;
}

struct TrackingBench {
  bool from_file = false;
  liex_test::TrackEstimator estimator = bench_estimator(from_file);
  liex_test::RenderedTrack walk = liex_test::render_walk(60, 21);
  liex_test::RenderedTrack s3 = render_s3(200);
};

const TrackingBench& bench_data() {
  static const TrackingBench b;
  return b;
}

void track_back_and_forth(benchmark::State& state, const liex_test::RenderedTrack& frames) {
  const auto& b = bench_data();
  if (frames.depth.empty()) {
    state.SkipWithError("no frames (the real-data folder bii/mouse/S3.txt is missing; set LIEX_DATA_DIR)");
    return;
  }
  liex::tracking::TrackerOptions o;
  o.particles = 200;
  o.threads = static_cast<int>(state.range(0));
  o.seed = 1;
  liex::tracking::LieXTracker<liex_test::TrackModel, liex_test::TrackForest, liex_test::TrackForest> tracker(b.estimator, o);
  const int n = static_cast<int>(frames.depth.size());
  int f = 0, dir = 1;
  tracker.track(frames.depth[0], frames.camera);  // initialisation (a full estimate) outside the timing
  for (auto _ : state) {
    if (f + dir < 0 || f + dir >= n) dir = -dir;
    f += dir;
    const auto& out = tracker.track(frames.depth[static_cast<std::size_t>(f)], frames.camera);
    benchmark::DoNotOptimize(out.positions.data());
  }
  state.SetItemsProcessed(state.iterations());  // frames
  state.counters["reinit"] = tracker.reinitialisations();
  state.counters["fps"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["standard_model"] = b.from_file ? 1 : 0;
}

void BM_LieXTrackingStep(benchmark::State& state) { track_back_and_forth(state, bench_data().walk); }
void BM_LieXTrackingStepS3(benchmark::State& state) { track_back_and_forth(state, bench_data().s3); }

BENCHMARK(BM_LieXTrackingStep)->ArgNames({"threads"})->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LieXTrackingStepS3)->ArgNames({"threads"})->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);

}  // namespace
