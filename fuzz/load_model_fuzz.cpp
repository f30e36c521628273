// libFuzzer entry point for the model-file loaders (liex/io/model_file.hpp, liex/learn/serialize.hpp,
// liex/estimation/serialize.hpp), for the mouse skeleton.
//
// Every input is decoded (1) as a whole model file of every kind — estimator (forest or fern
// cascade), cascade (forest, ferns), metric, forest / fern learner files, and inspect_model — and
// (2) as a bare payload of every kind, bypassing the container checksum, so that mutations reach the
// payload decoders (random mutations almost never keep the FNV checksum valid). Whatever decodes is
// then used — the cascade and metric predict on a small synthetic depth view, the estimator estimates
// it — to check that what the loaders accept is safe to run. A std::exception is the expected
// outcome of bad input; anything else (a crash, an ASan report, UB) is a bug.
//
// Built as `liex-fuzz-load-model` with clang's -fsanitize=fuzzer (LIEX_BUILD_FUZZERS=ON), and linked
// into `liex-fuzz-replay` (fuzz/replay_main.cpp), which the test suite runs on a generated corpus.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <span>
#include <string>
#include <vector>

#include <liex/estimation/serialize.hpp>
#include <liex/learn/serialize.hpp>
#include <liex/skeletons/mouse.hpp>

/// Inputs decoded and exercised without an exception (read by liex-fuzz-replay's summary).
std::size_t liex_fuzz_accepted = 0;

namespace {

using Model = liex::MouseSkeleton;
using Forest = liex::learn::RandomForestRegressor<liex::PoseIndexedFeature>;
using Ferns = liex::learn::RandomFernRegressor<liex::PoseIndexedFeature>;

const Model& mouse() {
  static const Model m;
  return m;
}

/// A 48 × 48 view of a flat blob at 800 mm, the camera looking at it.
struct Scene {
  liex::DepthImage depth{48, 48};
  liex::DepthView view;
  Eigen::Vector3d start{0.0, 0.0, 800.0};
  Scene() {
    for (int v = 8; v < 40; ++v)
      for (int u = 12; u < 36; ++u) depth(u, v) = 800.0f + static_cast<float>((u + v) % 7);
    view.depth = &depth;
    view.camera = {570.3f, 570.3f, 23.5f, 23.5f, 48, 48, "fuzz"};
  }
};
const Scene& scene() {
  static const Scene s;
  return s;
}

template <class F>
void guarded(F&& f) {
  try {
    f();
    ++liex_fuzz_accepted;
  } catch (const std::exception&) {
    // Rejected input: the expected outcome.
  }
}

template <class Learner>
void exercise(const liex::Cascade<Model, Learner>& c) {
  liex::Rng rng(1);
  std::vector<liex::PoseCandidate<Model>> init;
  liex::initial_poses(mouse(), scene().start, 1, rng, init);
  std::size_t visited = 0;
  c.apply(mouse(), scene().view, init[0], &visited);
}

template <class Learner>
void exercise(const liex::LearnedMetric<Model, Learner>& m) {
  liex::Rng rng(2);
  std::vector<liex::PoseCandidate<Model>> init;
  liex::initial_poses(mouse(), scene().start, 1, rng, init);
  liex::FeatureAnchor anchors[Model::num_joints()];
  (void)m.predict(mouse(), scene().view, init[0], anchors);
}

template <class L1, class L2>
void exercise(liex::PoseEstimator<Model, L1, L2>& e) {
  auto o = e.options();
  o.candidates = std::min(o.candidates, 3);  // bounded work per input
  o.threads = 1;
  e.set_options(o);
  liex::Rng rng(3);
  liex::EstimatorWorkspace<Model> ws;
  (void)e.estimate_view(scene().view, scene().start.cast<Model::Scalar>(), rng, ws);
}

template <class Learner>
void exercise_learner(const Learner& l) {
  // A learner file is not tied to the pose features' anchors; predict with anchors of every joint.
  liex::FeatureAnchor anchors[Model::num_joints()];
  for (auto& a : anchors) a.position = Eigen::Vector3f(0, 0, 800);
  bool in_range = true;
  const auto check = [&](const liex::PoseIndexedFeature& f) {
    if (f.anchor < 0 || f.anchor >= Model::num_joints()) in_range = false;
  };
  if constexpr (requires { l.forest(); }) {
    for (const auto& n : l.forest().nodes()) check(n.feature);
  } else {
    for (const auto& f : l.features()) check(f);
  }
  if (!in_range || l.output_dim() > 64) return;  // a bare learner file does not promise either
  float out[64];
  l.predict(liex::PoseFeatureEvaluator{&scene().view, anchors}, out);
}

template <class Learner>
void learner_file(std::span<const std::uint8_t> bytes, const std::string& src) {
  const auto c = liex::decode_model(bytes, src, liex::learn::LearnerTraits<Learner>::kind);
  liex::ByteReader r(c.payload, src);
  const Learner l = liex::learn::LearnerTraits<Learner>::read(r);
  r.expect_end();
  exercise_learner(l);
}

template <class Read>
void bare_payload(std::span<const std::uint8_t> bytes, const std::string& src, Read&& read) {
  liex::ByteReader r(bytes, src);
  auto object = read(r);
  r.expect_end();
  exercise(object);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> bytes(data, size);
  const std::string src = "model file 'fuzz input'";
  const Model& m = mouse();

  // (1) Whole model files.
  try {
    (void)liex::inspect_model(bytes, src);
  } catch (const std::exception&) {
  }
  guarded([&] {
    auto e = liex::decode_estimator<Model, Forest, Forest>(bytes, src, m);
    exercise(e);
  });
  guarded([&] {
    auto e = liex::decode_estimator<Model, Ferns, Forest>(bytes, src, m);
    exercise(e);
  });
  guarded([&] { exercise(liex::decode_cascade<Model, Forest>(bytes, src, m)); });
  guarded([&] { exercise(liex::decode_cascade<Model, Ferns>(bytes, src, m)); });
  guarded([&] { exercise(liex::decode_metric<Model, Forest>(bytes, src, m)); });
  guarded([&] { learner_file<Forest>(bytes, src); });
  guarded([&] { learner_file<Ferns>(bytes, src); });

  // (2) Bare payloads, past the checksum.
  guarded([&] { bare_payload(bytes, src, [&](liex::ByteReader& r) { return liex::read_estimator<Model, Forest, Forest>(r, m); }); });
  guarded([&] { bare_payload(bytes, src, [&](liex::ByteReader& r) { return liex::read_estimator<Model, Ferns, Forest>(r, m); }); });
  guarded([&] { bare_payload(bytes, src, [&](liex::ByteReader& r) { return liex::read_cascade<Model, Forest>(r, m); }); });
  guarded([&] { bare_payload(bytes, src, [&](liex::ByteReader& r) { return liex::read_cascade<Model, Ferns>(r, m); }); });
  guarded([&] { bare_payload(bytes, src, [&](liex::ByteReader& r) { return liex::read_metric<Model, Forest>(r, m); }); });
  guarded([&] {
    liex::ByteReader r(bytes, src);
    (void)liex::read_estimator_options(r);
  });
  return 0;
}
