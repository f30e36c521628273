// R_a and the dataset plumbing: classifier training / round trip / determinism, a synthetic action
// problem through the whole pipeline, metrics, manifests, subject splits, confusion output.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <vector>

#include "action/action_test_util.hpp"
#include "io/temp_dir.hpp"
#include "liex/action/classifier.hpp"
#include "liex/action/confusion_plot.hpp"
#include "liex/action/experiment.hpp"
#include "liex/action/feature_set.hpp"
#include "liex/action/manifest.hpp"
#include "liex/learn/serialize.hpp"
#include "liex/skeletons.hpp"

using namespace liex;

namespace {

// Two Gaussian blobs per class in 12 dimensions, classes separated along dimensions 3 and 7.
void blobs(int per_class, int classes, Rng& rng, Eigen::MatrixXf& x, std::vector<int>& y) {
  x.resize(12, per_class * classes);
  y.clear();
  for (int c = 0; c < classes; ++c)
    for (int i = 0; i < per_class; ++i) {
      const int col = c * per_class + i;
      for (int d = 0; d < 12; ++d) x(d, col) = static_cast<float>(standard_normal(rng));
      x(3, col) += 4.0f * static_cast<float>(c);
      x(7, col) -= 3.0f * static_cast<float>(c % 2);
      y.push_back(c);
    }
}

// "<prefix><i>" (built by appending: GCC 12's -Wrestrict misfires on "literal" + std::string&&).
std::string numbered(const char* prefix, int i) {
  std::string s(prefix);
  s += std::to_string(i);
  return s;
}

std::vector<std::uint8_t> bytes_of(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

}  // namespace

TEST(ActionClassifier, DefaultsAreThePapers) {
  const ActionClassifierParams p;
  EXPECT_EQ(p.trees, 50);
  EXPECT_EQ(p.max_depth, 20);
}

TEST(ActionClassifier, LearnsAndRoundTrips) {
  Rng rng(1);
  Eigen::MatrixXf x;
  std::vector<int> y;
  blobs(30, 3, rng, x, y);
  ActionClassifierParams p;
  p.trees = 15;
  p.threads = 2;
  const auto m = ActionClassifier::train(x, y, {"a", "b", "c"}, p, "test:12");
  EXPECT_EQ(m.num_classes(), 3);
  EXPECT_EQ(m.dims(), 12);
  Eigen::MatrixXf xt;
  std::vector<int> yt;
  blobs(20, 3, rng, xt, yt);
  int correct = 0;
  for (int i = 0; i < xt.cols(); ++i) {
    const auto pr = m.predict_proba(xt.col(i));
    float sum = 0.0f;
    for (float v : pr) sum += v;
    EXPECT_NEAR(sum, 1.0f, 1e-5f);
    correct += m.predict(xt.col(i)) == yt[static_cast<std::size_t>(i)];
  }
  EXPECT_GE(correct, 55);  // of 60

  liex_test::TempDir dir;
  m.save(dir / "ra.liex", "fish");
  const auto back = ActionClassifier::load(dir / "ra.liex", "fish");
  EXPECT_EQ(back.classes(), m.classes());
  EXPECT_EQ(back.dims(), 12);
  EXPECT_EQ(back.descriptor(), "test:12");
  for (int i = 0; i < xt.cols(); ++i) EXPECT_EQ(back.predict_proba(xt.col(i)), m.predict_proba(xt.col(i)));
  EXPECT_THROW(ActionClassifier::load(dir / "ra.liex", "mouse"), std::runtime_error);  // other skeleton
  EXPECT_THROW(back.predict(Eigen::VectorXf::Zero(11)), std::invalid_argument);
  // A bare forest file is not an action classifier.
  learn::save_learner(dir / "forest.liex", m.forest());
  EXPECT_THROW(ActionClassifier::load(dir / "forest.liex"), std::runtime_error);
  // The learner concept: predict through an evaluator.
  std::vector<float> out(3);
  const Eigen::VectorXf q = xt.col(0);
  m.predict_proba(learn::DenseFeatureSpace::evaluator(q), out.data());
  EXPECT_EQ(out, m.predict_proba(q));
}

TEST(ActionClassifier, DeterministicForAnyThreadCount) {
  Rng rng(2);
  Eigen::MatrixXf x;
  std::vector<int> y;
  blobs(25, 4, rng, x, y);
  ActionClassifierParams p;
  p.trees = 6;
  p.seed = 77;
  liex_test::TempDir dir;
  p.threads = 1;
  ActionClassifier::train(x, y, {"a", "b", "c", "d"}, p).save(dir / "t1.liex");
  p.threads = 2;
  ActionClassifier::train(x, y, {"a", "b", "c", "d"}, p).save(dir / "t2.liex");
  EXPECT_EQ(bytes_of(dir / "t1.liex"), bytes_of(dir / "t2.liex"));
  p.seed = 78;
  ActionClassifier::train(x, y, {"a", "b", "c", "d"}, p).save(dir / "t3.liex");
  EXPECT_NE(bytes_of(dir / "t1.liex"), bytes_of(dir / "t3.liex"));
  EXPECT_THROW(ActionClassifier::train(x, std::vector<int>(x.cols(), 9), {"a", "b"}, p), std::invalid_argument);
}

TEST(ActionPipeline, SyntheticFishScootVersusTurn) {
  // Poses in, compact Lie descriptor, R_a: straight swimming and turning are told apart whatever
  // the fish's position and heading, for sequences of 7 to 60 frames.
  const FishSkeleton fish;
  Rng rng(8);
  std::vector<ActionSample> samples;
  std::vector<PoseTrack<FishSkeleton>> tracks;
  for (int i = 0; i < 60; ++i) {
    const int kind = i % 2;
    tracks.push_back(action_test::fish_track(fish, 7 + static_cast<int>(uniform_index(rng, 54)), kind, rng));
    samples.push_back({numbered("seq", i), kind ? "turn" : "scoot", std::to_string(i % 6)});
  }
  ActionExtractionOptions<double> xo;
  xo.descriptor.compact = CompactLieForm::fish();
  xo.threads = 2;
  const auto set = extract_action_features(fish, samples, [&](int i) { return tracks[static_cast<std::size_t>(i)]; },
                                           ActionFeatureKind::lie, xo);
  ASSERT_EQ(set.size(), 60);
  EXPECT_EQ(set.dims(), 252);
  EXPECT_EQ(set.classes, (std::vector<std::string>{"scoot", "turn"}));
  const auto [train, test] = split_by_subject(set, {"0", "1", "2"});
  EXPECT_EQ(train.size(), 30);
  EXPECT_EQ(test.size(), 30);
  ActionClassifierParams p;
  p.trees = 20;
  const auto ev = train_and_evaluate(train, test, p, "lie:252");
  EXPECT_GE(ev.metrics.accuracy, 0.95);
  EXPECT_EQ(ev.n_train, 30);
  EXPECT_EQ(ev.n_test, 30);
}

TEST(ActionPipeline, MeasuredSequencesWithGapsAndSkips) {
  // Measured mouse spines (FK + noise, some joints and frames missing) → fitted → descriptors; a
  // too-short sequence is skipped with its reason, and is an error when skipping is off.
  const MouseSkeleton mouse;
  Rng rng(12);
  std::vector<ActionSample> samples;
  std::vector<PoseSequence> seqs;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int i = 0; i < 24; ++i) {
    const int kind = i % 2;  // 0: side-to-side bending; 1: rearing (pitch) while walking
    const int n = 10 + static_cast<int>(uniform_index(rng, 20));
    PoseTrack<MouseSkeleton> t;
    const SE3d g0(SO3d::rot_z(uniform(rng, -3.0, 3.0)), Eigen::Vector3d(uniform(rng, -100, 100), uniform(rng, -100, 100), -850));
    for (int k = 0; k < n; ++k) {
      MouseSkeleton::Params p = MouseSkeleton::Params::Zero();
      const double u = static_cast<double>(k) / (n - 1);
      for (int j = 1; j <= 3; ++j) {
        const int s = MouseSkeleton::dof_start(j);  // (rx = pitch, rz = yaw)
        if (kind == 0) p(s + 1) = 0.4 * std::sin(2 * action_test::pi * u * 2 + j);
        else p(s) = 0.5 * std::sin(action_test::pi * u);
      }
      set_joint_twist(mouse, p, 0, (g0 * SE3d::translation_only(Eigen::Vector3d(0, -1.0 * k, 0))).log());
      t.push_back(p, 1.0, k);
    }
    PoseSequence m = action_test::measure(mouse, t);
    for (int c = 0; c < m.points.cols(); ++c)
      for (int d = 0; d < 3; ++d) m.points(d, c) += 0.2 * standard_normal(rng);
    m.frame(n / 2).col(2).setConstant(nan);
    if (i % 5 == 0) m.frame(3).setConstant(nan);
    seqs.push_back(m);
    samples.push_back({numbered("m", i), kind ? "rear" : "bend", std::to_string(i % 4)});
  }
  seqs.push_back(seqs[0]);
  seqs.back().frames = 6;
  seqs.back().points.conservativeResize(3, 6 * 5);
  samples.push_back({"short", "bend", "0"});
  ActionExtractionOptions<double> xo;
  xo.threads = 2;
  std::vector<SkippedSequence> skipped;
  std::vector<TrackFitReport> reports;
  const auto source = [&](int i) { return seqs[static_cast<std::size_t>(i)]; };
  const auto set = extract_action_features(mouse, samples, source, ActionFeatureKind::both, xo, &skipped, &reports);
  EXPECT_EQ(set.size(), 24);
  ASSERT_EQ(skipped.size(), 1u);
  EXPECT_EQ(skipped[0].id, "short");
  EXPECT_NE(skipped[0].reason.find("6 frames"), std::string::npos) << skipped[0].reason;
  ASSERT_EQ(reports.size(), 25u);
  EXPECT_EQ(reports[0].dropped, (std::vector<int>{3}));
  EXPECT_LT(reports[1].mean_rms_mm, 1.0);
  const auto [train, test] = split_by_subject(set, {"0", "1"});
  ActionClassifierParams p;
  p.trees = 20;
  EXPECT_GE(train_and_evaluate(train.rows(0, 14 * 60), test.rows(0, 14 * 60), p).metrics.accuracy, 0.9);
  xo.skip_unusable = false;
  try {
    extract_action_features(mouse, samples, source, ActionFeatureKind::lie, xo);
    FAIL() << "the short sequence was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("'short'"), std::string::npos) << e.what();
  }
}

TEST(ActionMetrics, PrecisionRecallF1) {
  // truth:     a a a b b c   predicted: a a b b c c  (d never occurs)
  const auto m = compute_action_metrics({0, 0, 0, 1, 1, 2}, {0, 0, 1, 1, 2, 2}, {"a", "b", "c", "d"});
  EXPECT_EQ(m.total, 6);
  EXPECT_EQ(m.correct, 4);
  EXPECT_NEAR(m.accuracy, 4.0 / 6, 1e-12);
  EXPECT_EQ(m.confusion(0, 1), 1);
  EXPECT_EQ(m.confusion(1, 2), 1);
  EXPECT_NEAR(m.per_class[0].precision, 1.0, 1e-12);
  EXPECT_NEAR(m.per_class[0].recall, 2.0 / 3, 1e-12);
  EXPECT_NEAR(m.per_class[0].f1, 0.8, 1e-12);
  EXPECT_NEAR(m.per_class[1].precision, 0.5, 1e-12);
  EXPECT_NEAR(m.per_class[1].recall, 0.5, 1e-12);
  EXPECT_NEAR(m.per_class[2].precision, 0.5, 1e-12);
  EXPECT_NEAR(m.per_class[2].recall, 1.0, 1e-12);
  EXPECT_EQ(m.per_class[3].support, 0);
  EXPECT_EQ(m.per_class[3].f1, 0.0);
  EXPECT_NEAR(m.mean_class_accuracy, (2.0 / 3 + 0.5 + 1.0) / 3, 1e-12);  // over the classes present
  EXPECT_THROW(compute_action_metrics({0}, {0, 1}, {"a", "b"}), std::invalid_argument);
  EXPECT_THROW(compute_action_metrics({0}, {4}, {"a", "b"}), std::invalid_argument);

  const std::string text = format_confusion_text(m);
  EXPECT_NE(text.find("accuracy 0.6667 (4 / 6)"), std::string::npos) << text;
  const std::string svg = render_confusion_svg(m, "t <&>");
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  EXPECT_NE(svg.find("t &lt;&amp;&gt;"), std::string::npos);
  EXPECT_EQ(std::count(svg.begin(), svg.end(), '\n') > 16, true);
}

TEST(ActionManifest, ParsesQuotesColumnsAndReportsErrors) {
  liex_test::TempDir dir;
  {
    std::ofstream f(dir / "m.csv");
    f << "# a comment\n\nlabel, subject ,sequence,extra\nwalk,1,seq/a.txt,x\n\"sit, down\",02,\"seq/b \"\"q\"\".txt\",\n"
         "wave,3,/abs/c.txt,z\n";
  }
  const auto e = read_action_manifest(dir / "m.csv");
  ASSERT_EQ(e.size(), 3u);
  EXPECT_EQ(e[0].sequence, "seq/a.txt");
  EXPECT_EQ(e[0].path, dir.path() / "seq/a.txt");
  EXPECT_EQ(e[0].line, 4);
  EXPECT_EQ(e[1].label, "sit, down");
  EXPECT_EQ(e[1].sequence, "seq/b \"q\".txt");
  EXPECT_EQ(e[1].subject, "02");
  EXPECT_EQ(e[2].path, std::filesystem::path("/abs/c.txt"));
  // Round trip through the writer.
  write_action_manifest(dir / "w.csv", e);
  const auto back = read_action_manifest(dir / "w.csv");
  ASSERT_EQ(back.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(back[i].sequence, e[i].sequence);
    EXPECT_EQ(back[i].label, e[i].label);
    EXPECT_EQ(back[i].subject, e[i].subject);
  }
  auto expect_error = [&](const std::string& text, const std::string& what) {
    try {
      parse_action_manifest(text, ".", "x.csv");
      FAIL() << "accepted: " << text;
    } catch (const std::runtime_error& err) {
      EXPECT_NE(std::string(err.what()).find(what), std::string::npos) << err.what();
    }
  };
  expect_error("sequence,label\na,b\n", "must name the columns");
  expect_error("sequence,label,subject\na,b\n", "line 2: 2 fields");
  expect_error("sequence,label,subject\na,,1\n", "line 2: empty label");
  expect_error("sequence,label,subject\n\"a,b,1\n", "unterminated");
  expect_error("", "empty");
  EXPECT_THROW(read_action_manifest(dir / "missing.csv"), std::runtime_error);
}

TEST(ActionSplit, SubjectsMatchAsTextOrNumbers) {
  EXPECT_TRUE(same_subject("01", "1"));
  EXPECT_TRUE(same_subject("fish_a", "fish_a"));
  EXPECT_FALSE(same_subject("1", "11"));
  EXPECT_FALSE(same_subject("a1", "1"));
  ActionFeatureSet s;
  s.classes = {"x", "y"};
  s.features = Eigen::MatrixXf::Random(3, 4);
  s.labels = {0, 1, 0, 1};
  s.ids = {"a", "b", "c", "d"};
  s.subjects = {"01", "2", "3", "1"};
  const auto [tr, te] = split_by_subject(s, {"1", "3"});
  EXPECT_EQ(tr.ids, (std::vector<std::string>{"a", "c", "d"}));
  EXPECT_EQ(te.ids, (std::vector<std::string>{"b"}));
  EXPECT_EQ(te.features.col(0), s.features.col(1));
  EXPECT_EQ(s.rows(1, 2).features, s.features.middleRows(1, 2));
  EXPECT_THROW(s.rows(2, 2), std::invalid_argument);
}
