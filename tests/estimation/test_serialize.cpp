// Model files of cascades, metrics and estimators: round trips that predict identically and re-save
// to identical bytes, and a specific error for every kind of bad file.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <string>

#include <unistd.h>

#include <liex/estimation/serialize.hpp>
#include <liex/io/png.hpp>
#include <liex/kinematics/runtime_skeleton.hpp>
#include <liex/skeletons/fish.hpp>
#include <liex/skeletons/hand.hpp>

#include "estimation/tiny_model.hpp"

namespace {

using liex_test::TinyEstimator;
using liex_test::TinyFerns;
using liex_test::TinyForest;
using liex_test::TinyModel;

std::filesystem::path temp_path(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("liex-test-est-serialize-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir / name;
}

std::vector<std::uint8_t> file_bytes(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), {}};
}
void write_file(const std::filesystem::path& p, const std::vector<std::uint8_t>& b) {
  std::ofstream f(p, std::ios::binary);
  f.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
}

/// The message of the exception `f` throws ("" and a test failure when it throws none).
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  ADD_FAILURE() << "no exception";
  return {};
}

/// Size of the container header of a file whose kind and skeleton strings are given.
std::size_t header_size(const std::string& kind, const std::string& skeleton) {
  return 8 + 4 + 8 + kind.size() + 8 + skeleton.size() + 8 + 8;
}

class ModelFiles : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    model_ = std::make_unique<TinyModel>();
    train_ = std::make_unique<liex_test::RenderedSet<TinyModel>>(
        liex_test::render_set(*model_, liex::render::Species::mouse, 40, 1, liex_test::tiny_mouse_view()));
    test_ = std::make_unique<liex_test::RenderedSet<TinyModel>>(
        liex_test::render_set(*model_, liex::render::Species::mouse, 5, 2, liex_test::tiny_mouse_view()));
    estimator_ = std::make_unique<TinyEstimator>(liex_test::train_tiny_estimator(*model_, *train_));
  }
  static void TearDownTestSuite() {
    estimator_.reset();
    test_.reset();
    train_.reset();
    model_.reset();
    std::filesystem::remove_all(temp_path("x").parent_path());
  }

  static std::unique_ptr<TinyModel> model_;
  static std::unique_ptr<liex_test::RenderedSet<TinyModel>> train_, test_;
  static std::unique_ptr<TinyEstimator> estimator_;
};
std::unique_ptr<TinyModel> ModelFiles::model_;
std::unique_ptr<liex_test::RenderedSet<TinyModel>> ModelFiles::train_, ModelFiles::test_;
std::unique_ptr<TinyEstimator> ModelFiles::estimator_;

TEST(SkeletonIdentity, StableFormatDistinctPerSpeciesAndBoneLengths) {
  const std::string mouse = liex::skeleton_identity(liex::MouseSkeleton());
  EXPECT_EQ(mouse.rfind("mouse:5j:12d:", 0), 0u) << mouse;
  EXPECT_EQ(mouse.size(), std::string("mouse:5j:12d:").size() + 16);
  EXPECT_EQ(liex::skeleton_identity(liex::FishSkeleton()).rfind("fish:21j:", 0), 0u);
  EXPECT_EQ(liex::skeleton_identity(liex::HandSkeleton()).rfind("hand:23j:26d:", 0), 0u);
  // Independent of the scalar type and of the global scale; the same skeleton as a runtime model is
  // the same identity.
  EXPECT_EQ(liex::skeleton_identity(liex::MouseSkeletonT<float>()), mouse);
  EXPECT_EQ(liex::skeleton_identity(liex::MouseSkeleton(1.3)), mouse);
  EXPECT_EQ(liex::skeleton_identity(liex::RuntimeSkeleton<double>::from(liex::MouseSkeleton(), "mouse")), mouse);
  // A bone 0.01 mm longer is another skeleton.
  auto offsets = liex::MouseSkeleton().offsets();
  offsets[2].y() += 0.01;
  const std::string longer = liex::skeleton_identity(liex::MouseSkeleton(offsets, 1.0));
  EXPECT_NE(longer, mouse);
  EXPECT_EQ(longer.substr(0, 13), mouse.substr(0, 13));
  EXPECT_EQ(liex::skeleton_name_of_identity(mouse), "mouse");
}

TEST_F(ModelFiles, EstimatorRoundTripPredictsIdenticallyAndResavesIdentically) {
  const auto path = temp_path("estimator.liex");
  liex::save_estimator(path, *estimator_);
  const auto loaded = liex::load_estimator<TinyModel, TinyForest, TinyForest>(path, *model_);
  EXPECT_EQ(loaded.options().candidates, estimator_->options().candidates);
  EXPECT_EQ(loaded.options().view.foreground.far, estimator_->options().view.foreground.far);
  EXPECT_EQ(estimator_->cascade().stages().size(), 4u * 2u);  // base + 3 spine joints, C = 2
  EXPECT_EQ(loaded.cascade().stages().size(), estimator_->cascade().stages().size());

  liex::EstimatorWorkspace<TinyModel> ws_a, ws_b;
  for (std::size_t e = 0; e < test_->examples.size(); ++e) {
    liex::Rng ra = liex::make_stream(7, e), rb = liex::make_stream(7, e);
    const auto a = estimator_->estimate_view(test_->examples[e].view, test_->starts[e], ra, ws_a);
    const auto b = loaded.estimate_view(test_->examples[e].view, test_->starts[e], rb, ws_b);
    EXPECT_EQ(a.predicted_error_mm, b.predicted_error_mm) << "frame " << e;
    EXPECT_EQ(a.chosen, b.chosen);
    EXPECT_EQ(a.nodes_visited, b.nodes_visited);
    for (int j = 0; j < model_->num_joints(); ++j) EXPECT_EQ(a.positions[j], b.positions[j]) << "frame " << e;
  }
  const auto again = temp_path("estimator-again.liex");
  liex::save_estimator(again, loaded);
  EXPECT_EQ(file_bytes(path), file_bytes(again));

  const auto info = liex::inspect_model_file(path);
  EXPECT_EQ(info.kind, "estimator");
  EXPECT_EQ(info.skeleton, liex::skeleton_identity(*model_));
  EXPECT_EQ(info.skeleton_name, "mouse");
  EXPECT_EQ(info.cascade_learner, "forest-regressor");
  EXPECT_EQ(info.metric_learner, "forest-regressor");
  EXPECT_EQ(info.skeleton_scale, 1.0);
}

TEST_F(ModelFiles, EstimatorWithHeadTailCheckRoundTripsWithItsSwitch) {
  // The tiny estimator plus a tiny head/tail check (its mean-leaf forest trained on 2 pairs per image).
  TinyEstimator checked = *estimator_;
  liex::HeadTailCheckOptions ho;
  ho.pairs_per_image = 2;
  auto fp = liex_test::tiny_forest_params();
  fp.tree.leaf_mode = liex::learn::LeafMode::mean;
  checked.set_head_tail_check(liex::HeadTailCheck<TinyModel, TinyForest>::train(*model_, train_->examples, ho, fp));
  ASSERT_TRUE(checked.head_tail_check());
  const auto path = temp_path("checked.liex"), plain = temp_path("plain.liex");
  liex::save_estimator(path, checked);
  liex::save_estimator(plain, *estimator_);
  const auto loaded = liex::load_estimator<TinyModel, TinyForest, TinyForest>(path, *model_);
  ASSERT_TRUE(loaded.head_tail_check());
  EXPECT_TRUE(loaded.options().head_tail_check);
  EXPECT_EQ(loaded.head_tail_check()->reversed_error_mm(), checked.head_tail_check()->reversed_error_mm());
  // A file without a check loads without one (the format of estimators before the check existed).
  const auto plain_loaded = liex::load_estimator<TinyModel, TinyForest, TinyForest>(plain, *model_);
  EXPECT_FALSE(plain_loaded.head_tail_check());
  liex::EstimatorWorkspace<TinyModel> ws_a, ws_b, ws_c;
  auto off = checked;
  auto o = off.options();
  o.head_tail_check = false;
  off.set_options(o);
  for (std::size_t e = 0; e < test_->examples.size(); ++e) {
    liex::Rng ra = liex::make_stream(7, e), rb = liex::make_stream(7, e), rc = liex::make_stream(7, e);
    const auto a = checked.estimate_view(test_->examples[e].view, test_->starts[e], ra, ws_a);
    const auto b = loaded.estimate_view(test_->examples[e].view, test_->starts[e], rb, ws_b);
    EXPECT_EQ(a.predicted_error_mm, b.predicted_error_mm) << "frame " << e;
    EXPECT_EQ(a.chosen, b.chosen);
    for (int j = 0; j < model_->num_joints(); ++j) EXPECT_EQ(a.positions[j], b.positions[j]) << "frame " << e;
    // Switched off, the check leaves the metric's scores (as without a check); on, every expected
    // error is at least the metric's prediction.
    const auto c = off.estimate_view(test_->examples[e].view, test_->starts[e], rc, ws_c);
    liex::Rng rd = liex::make_stream(7, e);
    liex::EstimatorWorkspace<TinyModel> ws_d;
    const auto d = estimator_->estimate_view(test_->examples[e].view, test_->starts[e], rd, ws_d);
    EXPECT_EQ(c.predicted_error_mm, d.predicted_error_mm) << "frame " << e;
    EXPECT_EQ(c.chosen, d.chosen);
    ASSERT_EQ(ws_a.scores.size(), ws_c.scores.size());
    for (std::size_t i = 0; i < ws_a.scores.size(); ++i) EXPECT_GE(ws_a.scores[i], ws_c.scores[i]) << "candidate " << i;
  }
  const auto again = temp_path("checked-again.liex");
  liex::save_estimator(again, loaded);
  EXPECT_EQ(file_bytes(path), file_bytes(again));
  // The switch travels with the file.
  const auto off_path = temp_path("checked-off.liex");
  liex::save_estimator(off_path, off);
  const auto off_loaded = liex::load_estimator<TinyModel, TinyForest, TinyForest>(off_path, *model_);
  EXPECT_TRUE(off_loaded.head_tail_check());
  EXPECT_FALSE(off_loaded.options().head_tail_check);
}

TEST_F(ModelFiles, CascadeAndMetricRoundTrip) {
  const auto cpath = temp_path("cascade.liex"), mpath = temp_path("metric.liex");
  liex::save_cascade(cpath, *model_, estimator_->cascade());
  liex::save_metric(mpath, *model_, estimator_->metric());
  const auto cascade = liex::load_cascade<TinyModel, TinyForest>(cpath, *model_);
  const auto metric = liex::load_metric<TinyModel, TinyForest>(mpath, *model_);
  ASSERT_EQ(cascade.rounds(), 2);
  std::vector<liex::FeatureAnchor> anchors(static_cast<std::size_t>(model_->num_joints()));
  for (std::size_t e = 0; e < test_->examples.size(); ++e) {
    std::vector<liex::PoseCandidate<TinyModel>> init;
    liex::Rng rng(11 + e);
    liex::initial_poses(*model_, test_->starts[e], 2, rng, init);
    for (const auto& c0 : init) {
      auto a = c0, b = c0;
      estimator_->cascade().apply(*model_, test_->examples[e].view, a);
      cascade.apply(*model_, test_->examples[e].view, b);
      EXPECT_EQ(a.params, b.params);
      EXPECT_EQ(estimator_->metric().predict(*model_, test_->examples[e].view, a, anchors.data()),
                metric.predict(*model_, test_->examples[e].view, b, anchors.data()));
    }
  }
  const auto c2 = temp_path("cascade-again.liex"), m2 = temp_path("metric-again.liex");
  liex::save_cascade(c2, *model_, cascade);
  liex::save_metric(m2, *model_, metric);
  EXPECT_EQ(file_bytes(cpath), file_bytes(c2));
  EXPECT_EQ(file_bytes(mpath), file_bytes(m2));
}

TEST_F(ModelFiles, FernCascadeRoundTripsAndIsNotReadAsForest) {
  const auto ferns = liex_test::train_tiny_cascade<TinyFerns>(*model_, *train_, liex_test::tiny_fern_params());
  const auto path = temp_path("fern-cascade.liex");
  liex::save_cascade(path, *model_, ferns);
  const auto back = liex::load_cascade<TinyModel, TinyFerns>(path, *model_);
  auto a = liex::PoseCandidate<TinyModel>(*model_, liex::zero_params(*model_), 1.0);
  liex::Rng rng(5);
  std::vector<liex::PoseCandidate<TinyModel>> init;
  liex::initial_poses(*model_, test_->starts[0], 1, rng, init);
  a = init[0];
  auto b = a;
  ferns.apply(*model_, test_->examples[0].view, a);
  back.apply(*model_, test_->examples[0].view, b);
  EXPECT_EQ(a.params, b.params);
  const auto msg = error_of([&] { (void)liex::load_cascade<TinyModel, TinyForest>(path, *model_); });
  EXPECT_NE(msg.find("'fern-regressor' learner, expected 'forest-regressor'"), std::string::npos) << msg;
  EXPECT_NE(msg.find(path.string()), std::string::npos) << msg;
}

TEST_F(ModelFiles, EveryKindOfBadFileGivesItsOwnError) {
  const auto good = temp_path("good.liex");
  liex::save_estimator(good, *estimator_);
  const auto bytes = file_bytes(good);
  const auto load = [&](const std::filesystem::path& p) {
    return error_of([&] { (void)liex::load_estimator<TinyModel, TinyForest, TinyForest>(p, *model_); });
  };
  const auto expect = [&](const std::string& name, const std::vector<std::uint8_t>& b, const std::string& needle) {
    const auto p = temp_path(name);
    write_file(p, b);
    const auto msg = load(p);
    EXPECT_NE(msg.find(needle), std::string::npos) << name << ": " << msg;
    EXPECT_NE(msg.find(p.string()), std::string::npos) << name << ": " << msg;
  };
  const std::size_t header = header_size("estimator", liex::skeleton_identity(*model_));
  ASSERT_GT(bytes.size(), header + 100);

  // Truncated: in the header and in the payload.
  expect("trunc-header.liex", {bytes.begin(), bytes.begin() + 30}, "truncated");
  expect("trunc-payload.liex", {bytes.begin(), bytes.end() - 10}, "truncated");
  // A flipped payload byte.
  auto flipped = bytes;
  flipped[header + 40] ^= 0x10;
  expect("flipped.liex", flipped, "corrupted: payload checksum mismatch");
  // Another format version.
  auto version = bytes;
  version[8] = 2;
  expect("version.liex", version, "model format version 2 is not supported");
  // Trailing garbage.
  auto trailing = bytes;
  trailing.push_back(0);
  expect("trailing.liex", trailing, "trailing");
  // An unknown section after the metric (a valid container whose payload has 8 more bytes).
  {
    const auto c = liex::decode_model(bytes, "good");
    auto payload = c.payload;
    liex::ByteWriter w;
    w.put_string("footer");
    const auto extra = w.take();
    payload.insert(payload.end(), extra.begin(), extra.end());
    expect("section.liex", liex::encode_model({c.format_version, c.kind, c.skeleton, payload}),
           "unknown estimator section 'footer' after the metric");
  }
  // A foreign file: a PNG.
  const auto png = temp_path("foreign.png");
  liex::DepthImage img(4, 4);
  liex::write_depth_png16(png, img);
  const auto pmsg = load(png);
  EXPECT_NE(pmsg.find("not a liex model file"), std::string::npos) << pmsg;
  EXPECT_NE(pmsg.find(png.string()), std::string::npos) << pmsg;
  // A missing file.
  EXPECT_NE(load(temp_path("missing.liex")).find("missing.liex"), std::string::npos);

  // The wrong kind: a cascade file loaded as an estimator, an estimator as a metric.
  const auto cpath = temp_path("kind-cascade.liex");
  liex::save_cascade(cpath, *model_, estimator_->cascade());
  EXPECT_NE(load(cpath).find("holds a 'cascade' model, expected 'estimator'"), std::string::npos) << load(cpath);
  const auto kmsg = error_of([&] { (void)liex::load_metric<TinyModel, TinyForest>(good, *model_); });
  EXPECT_NE(kmsg.find("holds a 'estimator' model, expected 'metric'"), std::string::npos) << kmsg;

  // The wrong skeleton: the mouse model for the fish, and for a mouse with one bone changed.
  const auto fmsg = error_of([&] {
    (void)liex::load_estimator<liex::FishSkeleton, TinyForest, TinyForest>(good, liex::FishSkeleton());
  });
  EXPECT_NE(fmsg.find("wrong skeleton: the model was trained for 'mouse:5j:12d:"), std::string::npos) << fmsg;
  EXPECT_NE(fmsg.find("this skeleton is 'fish:21j:"), std::string::npos) << fmsg;
  auto offsets = model_->offsets();
  offsets[3].y() *= 1.05;
  const TinyModel longer(offsets, 1.0);
  const auto lmsg = error_of([&] { (void)liex::load_estimator<TinyModel, TinyForest, TinyForest>(good, longer); });
  EXPECT_NE(lmsg.find("same skeleton name, but different joints, DoF or bone lengths"), std::string::npos) << lmsg;
  // The same skeleton at another global scale.
  const auto smsg = error_of(
      [&] { (void)liex::load_estimator<TinyModel, TinyForest, TinyForest>(good, TinyModel(1.2)); });
  EXPECT_NE(smsg.find("trained with skeleton scale 1.0"), std::string::npos) << smsg;
  // A forest estimator read with a fern cascade type.
  const auto lrn = error_of([&] { (void)liex::load_estimator<TinyModel, TinyFerns, TinyForest>(good, *model_); });
  EXPECT_NE(lrn.find("estimator cascade uses a 'forest-regressor' learner, expected 'fern-regressor'"),
            std::string::npos)
      << lrn;
}

/// A cascade payload with one hand-made stage (joint, round, forest of one leaf of `dim` values),
/// wrapped in a valid container, so only the semantic validation can reject it.
std::vector<std::uint8_t> crafted_cascade(const TinyModel& model, int rounds, int joint, int round, int dim,
                                          std::int32_t anchor = 0) {
  liex::ByteWriter w;
  w.put_string("forest-regressor");
  w.put<std::int32_t>(rounds);
  w.put<std::uint64_t>(1);
  w.put<std::int32_t>(joint);
  w.put<std::int32_t>(round);
  // One tree: a split node (feature with `anchor`) and two leaves.
  w.put<std::int32_t>(dim);
  w.put<std::uint64_t>(3);
  const auto node = [&](std::int32_t a, std::int32_t child) {
    liex::PoseIndexedFeature f;
    f.anchor = a;
    for (int k = 0; k < 3; ++k) f.u[k] = f.v[k] = 1.0f;
    liex::write_feature(w, f);
    w.put<float>(0.5f);
    w.put<std::int32_t>(child);
  };
  node(anchor, 1);
  node(0, -1);
  node(0, -2);
  w.put_vector(std::vector<std::int32_t>{0});
  w.put_vector(std::vector<float>(static_cast<std::size_t>(2 * dim), 0.25f));
  return liex::encode_model({liex::kModelFormatVersion, "cascade", liex::skeleton_identity(model), w.take()});
}

TEST(ModelFileValidation, RejectsStagesAndOptionsOutOfRange) {
  const TinyModel model;
  const auto decode = [&](const std::vector<std::uint8_t>& b) {
    return error_of([&] { (void)liex::decode_cascade<TinyModel, TinyForest>(b, "model file 'x.liex'", model); });
  };
  // The well-formed one loads.
  const auto ok = crafted_cascade(model, 2, 1, 1, 2);
  const auto ok_cascade = liex::decode_cascade<TinyModel, TinyForest>(ok, "x", model);
  EXPECT_EQ(ok_cascade.stages().size(), 1u);
  EXPECT_NE(decode(crafted_cascade(model, 2, 7, 1, 2)).find("joint 7 out of range (the skeleton has 5 joints)"),
            std::string::npos);
  EXPECT_NE(decode(crafted_cascade(model, 2, 4, 1, 2)).find("joint 4 has no degrees of freedom"), std::string::npos);
  EXPECT_NE(decode(crafted_cascade(model, 2, 1, 1, 6)).find("learner predicts 6 values, expected 2"),
            std::string::npos);
  EXPECT_NE(decode(crafted_cascade(model, 0, 1, 1, 2)).find("cascade rounds 0 out of range"), std::string::npos);
  EXPECT_NE(decode(crafted_cascade(model, 2, 1, 3, 2)).find("round 3 out of range 1..2"), std::string::npos);
  EXPECT_NE(decode(crafted_cascade(model, 2, 1, 1, 2, 3)).find("feature anchor 3 out of range (0..0)"),
            std::string::npos);
  EXPECT_EQ(decode(crafted_cascade(model, 2, 7, 1, 2)).rfind("model file 'x.liex': cascade stage 0: ", 0), 0u);

  // Options: every field round-trips; out-of-range values are rejected by name.
  liex::EstimatorOptions o;
  o.candidates = 17;
  o.selection = liex::CandidateSelection::average;
  o.initial.scale_min = 0.8;
  o.view.margin_px = 9;
  o.view.foreground.roi = liex::PixelBox{1, 2, 30, 40};
  o.view.foreground.plane_mode = liex::BackgroundPlane::fit_border;
  o.view.foreground.connectivity = liex::Connectivity::four;
  o.view.foreground.plane_fit.seed = 99;
  liex::ByteWriter w;
  liex::write_estimator_options(w, o);
  liex::ByteReader r(w.bytes(), "opts");
  const auto back = liex::read_estimator_options(r);
  r.expect_end();
  EXPECT_EQ(back.candidates, 17);
  EXPECT_EQ(back.selection, liex::CandidateSelection::average);
  EXPECT_EQ(back.initial.scale_min, 0.8);
  EXPECT_EQ(back.view.margin_px, 9);
  ASSERT_TRUE(back.view.foreground.roi.has_value());
  EXPECT_EQ(back.view.foreground.roi->u1, 30);
  EXPECT_EQ(back.view.foreground.plane_mode, liex::BackgroundPlane::fit_border);
  EXPECT_EQ(back.view.foreground.connectivity, liex::Connectivity::four);
  EXPECT_EQ(back.view.foreground.plane_fit.seed, 99u);
  // The consensus selection carries its share.
  o.selection = liex::CandidateSelection::metric_consensus;
  o.consensus_fraction = 0.375;
  o.consensus_radius = std::numeric_limits<double>::infinity();  // no vote: selection byte 2
  {
    liex::ByteWriter wc;
    liex::write_estimator_options(wc, o);
    EXPECT_EQ(wc.bytes().size(), w.bytes().size() + sizeof(double));
    liex::ByteReader rc(wc.bytes(), "opts");
    const auto c = liex::read_estimator_options(rc);
    rc.expect_end();
    EXPECT_EQ(c.selection, liex::CandidateSelection::metric_consensus);
    EXPECT_EQ(c.consensus_fraction, 0.375);
    EXPECT_TRUE(std::isinf(c.consensus_radius));
    EXPECT_EQ(c.candidates, 17);
  }
  // With a radius (the vote) it is selection byte 3, followed by the share and the radius.
  o.consensus_radius = 0.75;
  {
    liex::ByteWriter wc;
    liex::write_estimator_options(wc, o);
    EXPECT_EQ(wc.bytes().size(), w.bytes().size() + 2 * sizeof(double));
    EXPECT_EQ(wc.bytes()[sizeof(std::int32_t)], 3);
    liex::ByteReader rc(wc.bytes(), "opts");
    const auto c = liex::read_estimator_options(rc);
    rc.expect_end();
    EXPECT_EQ(c.selection, liex::CandidateSelection::metric_consensus);
    EXPECT_EQ(c.consensus_fraction, 0.375);
    EXPECT_EQ(c.consensus_radius, 0.75);
  }
  // The initial poses' flags byte: both faces and the area scale (its f64 after the centring byte).
  {
    liex::EstimatorOptions a;
    a.initial.both_faces = true;
    a.initial.area_scale = 8.25;
    liex::ByteWriter wa;
    liex::write_estimator_options(wa, a);
    liex::ByteWriter wp;
    liex::write_estimator_options(wp, liex::EstimatorOptions{});
    EXPECT_EQ(wa.bytes().size(), wp.bytes().size() + sizeof(double));
    liex::ByteReader ra(wa.bytes(), "opts");
    const auto c = liex::read_estimator_options(ra);
    ra.expect_end();
    EXPECT_TRUE(c.initial.both_faces);
    EXPECT_TRUE(c.initial.stratified_angles);
    EXPECT_EQ(c.initial.area_scale, 8.25);
    liex::ByteReader rp(wp.bytes(), "opts");
    const auto plain = liex::read_estimator_options(rp);
    EXPECT_FALSE(plain.initial.both_faces);
    EXPECT_EQ(plain.initial.area_scale, 0.0);
    // The flags byte follows K_t, the selection byte, the threads and the two scale bounds.
    auto bytes = wp.bytes();
    const std::size_t flags = sizeof(std::int32_t) + 1 + sizeof(std::int32_t) + 2 * sizeof(double);
    ASSERT_EQ(bytes[flags], 1);  // stratified only: the byte of files from before the flags
    bytes[flags] = 9;
    liex::ByteReader rb(bytes, "opts");
    try {
      (void)liex::read_estimator_options(rb);
      FAIL() << "flags byte 9 must be rejected";
    } catch (const std::exception& e) {
      EXPECT_NE(std::string(e.what()).find("initial pose flags: invalid byte 9"), std::string::npos) << e.what();
    }
    for (double bad : {-1.0, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
      a.initial.area_scale = bad;
      EXPECT_NE(liex::validate_estimator_options(a).find("initial area scale"), std::string::npos) << bad;
    }
  }
  for (double bad : {0.0, -1.0, std::numeric_limits<double>::quiet_NaN()}) {
    o.consensus_radius = bad;
    EXPECT_NE(liex::validate_estimator_options(o).find("consensus radius"), std::string::npos) << bad;
  }
  o.consensus_radius = std::numeric_limits<double>::infinity();
  EXPECT_EQ(liex::validate_estimator_options(o), "");
  o.consensus_fraction = 0;
  EXPECT_NE(liex::validate_estimator_options(o).find("consensus fraction"), std::string::npos);
  o.consensus_fraction = 1.5;
  EXPECT_NE(liex::validate_estimator_options(o).find("consensus fraction"), std::string::npos);
  o.consensus_fraction = 0.25;
  o.selection = liex::CandidateSelection::average;
  o.candidates = 0;
  EXPECT_NE(liex::validate_estimator_options(o).find("candidates K_t 0"), std::string::npos);
  o.candidates = 4;
  o.threads = 100000;
  EXPECT_NE(liex::validate_estimator_options(o).find("threads"), std::string::npos);
  o.threads = 1;
  o.initial.scale_max = 0.5;
  EXPECT_NE(liex::validate_estimator_options(o).find("scale range"), std::string::npos);
  o.initial.scale_max = 1.1;
  o.view.foreground.near = 1000;
  o.view.foreground.far = 10;
  EXPECT_NE(liex::validate_estimator_options(o).find("near <= far"), std::string::npos);
}

}  // namespace
