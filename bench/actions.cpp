// Action recognition speed: descriptor extraction and R_a classification of one 32-frame fish
// sequence (paper: 50 trees, depth 20), R_a trained on a reduced synthetic fish set, and the
// sliding-window labelling of a long recording (frames per second).
#include <benchmark/benchmark.h>

#include <vector>

#include <liex/action/classifier.hpp>
#include <liex/action/continuous.hpp>
#include <liex/action/descriptor.hpp>
#include <liex/action/feature_set.hpp>
#include <liex/action/fish_actions.hpp>
#include <liex/action/fish_recording.hpp>

namespace {

using Fish = liex::FishSkeleton;

struct ActionBenchData {
  liex::FishActionSet set;
  liex::ActionClassifier lie, joints;
  std::vector<liex::PoseTrack<Fish>> queries;  // 32-frame test sequences
  liex::ActionDescriptorOptions descriptor;
};

const ActionBenchData& data() {
  static const ActionBenchData d = [] {
    ActionBenchData b;
    b.descriptor.compact = liex::CompactLieForm::fish();
    liex::FishActionOptions o;
    o.n_train = 180;  // 4 per class and training fish
    o.n_test = 0;
    b.set = liex::generate_fish_actions(o);
    liex::ActionExtractionOptions<double> xo;
    xo.descriptor = b.descriptor;
    auto source = [&](int i) { return b.set.tracks[static_cast<std::size_t>(i)]; };
    const Fish fish;
    const auto lie = liex::extract_action_features(fish, b.set.samples, source, liex::ActionFeatureKind::lie, xo);
    const auto joints = liex::extract_action_features(fish, b.set.samples, source, liex::ActionFeatureKind::joints, xo);
    const liex::ActionClassifierParams p;  // 50 trees, depth 20
    b.lie = liex::ActionClassifier::train(lie.features, lie.labels, lie.classes, p);
    b.joints = liex::ActionClassifier::train(joints.features, joints.labels, joints.classes, p);
    liex::Rng rng(7);
    const auto fishes = liex::fish_individuals();
    for (int a = 0; a < liex::fish_action_count; ++a) {
      const auto c = liex::fish_action_controls(static_cast<liex::FishAction>(a), fishes[5], 32, rng);
      auto t = liex::integrate_fish_motion(c, liex::place_in_tank(c, fishes[5].scale, liex::FishTank{}, rng), fishes[5].scale);
      liex::apply_tracking_noise(t, liex::FishTrackingNoise{}, rng);
      b.queries.push_back(std::move(t));
    }
    return b;
  }();
  return d;
}

void run_describe_classify(benchmark::State& state, liex::ActionFeatureKind kind, bool classify) {
  const ActionBenchData& d = data();
  liex::ActionDescriptor<Fish> desc(Fish(), d.descriptor);
  Eigen::VectorXf x(desc.dims(kind));
  std::vector<float> prob(liex::fish_action_count);
  const liex::ActionClassifier& model = kind == liex::ActionFeatureKind::lie ? d.lie : d.joints;
  std::size_t i = 0;
  for (auto _ : state) {
    desc.compute(d.queries[i++ % d.queries.size()], kind, x);
    if (classify) model.forest().predict_proba(liex::learn::DenseFeatureSpace::evaluator(x), prob.data());
    benchmark::DoNotOptimize(x.data());
    benchmark::DoNotOptimize(prob.data());
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["dims"] = static_cast<double>(x.size());
}

void BM_ActionDescriptorFishLie32(benchmark::State& s) { run_describe_classify(s, liex::ActionFeatureKind::lie, false); }
void BM_ActionDescribeClassifyFishLie32(benchmark::State& s) {
  run_describe_classify(s, liex::ActionFeatureKind::lie, true);
}
void BM_ActionDescriptorFishJoints32(benchmark::State& s) {
  run_describe_classify(s, liex::ActionFeatureKind::joints, false);
}
void BM_ActionDescribeClassifyFishJoints32(benchmark::State& s) {
  run_describe_classify(s, liex::ActionFeatureKind::joints, true);
}

// Sliding-window labelling (window 32, stride 4, single thread) of a 1000-frame recording.
void BM_ActionContinuousLabelling1000(benchmark::State& state) {
  const ActionBenchData& d = data();
  liex::FishRecordingOptions ro;
  ro.frames = 1000;
  const liex::FishRecording rec = liex::generate_fish_recording(ro);
  liex::SlidingWindowOptions wo;
  wo.descriptor = d.descriptor;
  wo.threads = 1;
  for (auto _ : state) {
    const Eigen::MatrixXf p = liex::label_frames(Fish(), rec.track, d.lie, wo);
    benchmark::DoNotOptimize(p.data());
  }
  state.SetItemsProcessed(state.iterations() * 1000);  // items = frames
}

}  // namespace

BENCHMARK(BM_ActionDescriptorFishLie32);
BENCHMARK(BM_ActionDescribeClassifyFishLie32);
BENCHMARK(BM_ActionDescriptorFishJoints32);
BENCHMARK(BM_ActionDescribeClassifyFishJoints32);
BENCHMARK(BM_ActionContinuousLabelling1000)->Unit(benchmark::kMillisecond);
