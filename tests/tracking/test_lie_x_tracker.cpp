// The Lie-X tracker (Algorithm 3) on a tiny trained mouse model and rendered mouse trajectories:
// determinism, thread-count independence, tracking vs per-frame estimation, re-initialisation on a
// jump, the group-mean estimate; and the offline Savitzky–Golay smoother.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include <liex/tracking/lie_x_tracker.hpp>
#include <liex/tracking/smoothing.hpp>

#include "learn/mean_leaf_forest.hpp"
#include "tracking/tracker_fixture.hpp"

namespace {

using liex::tracking::LieXTracker;
using liex::tracking::TrackerOptions;
using liex_test::TrackForest;
using liex_test::TrackModel;
using Tracker = LieXTracker<TrackModel, TrackForest, TrackForest>;

struct Fixture {
  liex_test::TrackEstimator estimator;
  liex_test::RenderedTrack walk;
};

const Fixture& fixture() {
  static const Fixture f{liex_test::train_tiny_mouse_estimator(), liex_test::render_walk(30, 21)};
  return f;
}

struct TrackRun {
  std::vector<liex::JointArray<TrackModel, Eigen::Vector3d>> positions;
  std::vector<float> predicted;
  std::vector<long> initialised;  // frames that (re-)initialised
  double mean_error = 0;
  int reinitialisations = 0;
};

TrackRun run(const liex_test::RenderedTrack& seq, const TrackerOptions& o,
             const liex_test::TrackEstimator& estimator = fixture().estimator) {
  Tracker tracker(estimator, o);
  TrackRun r;
  for (std::size_t f = 0; f < seq.depth.size(); ++f) {
    const auto& out = tracker.track(seq.depth[f], seq.camera);
    r.positions.push_back(out.positions);
    r.predicted.push_back(out.predicted_error_mm);
    if (out.initialised) r.initialised.push_back(out.frame);
    r.mean_error += liex_test::mean_joint_error(out.positions, seq.truth[f]);
  }
  r.mean_error /= static_cast<double>(seq.depth.size());
  r.reinitialisations = tracker.reinitialisations();
  return r;
}

double per_frame_error(const liex_test::RenderedTrack& seq) {
  const auto& est = fixture().estimator;
  liex::EstimatorWorkspace<TrackModel> ws;
  liex::Rng rng(5);
  double err = 0;
  for (std::size_t f = 0; f < seq.depth.size(); ++f)
    err += liex_test::mean_joint_error(est.estimate(seq.depth[f], seq.camera, rng, ws).positions, seq.truth[f]);
  return err / static_cast<double>(seq.depth.size());
}

bool same_track(const TrackRun& a, const TrackRun& b) {
  if (a.positions.size() != b.positions.size()) return false;
  for (std::size_t f = 0; f < a.positions.size(); ++f) {
    if (a.predicted[f] != b.predicted[f]) return false;
    for (std::size_t j = 0; j < a.positions[f].size(); ++j)
      if (a.positions[f][j] != b.positions[f][j]) return false;
  }
  return a.initialised == b.initialised;
}

TEST(LieXTracker, SameSeedGivesTheSameTrack) {
  TrackerOptions o;
  o.seed = 7;
  const TrackRun a = run(fixture().walk, o), b = run(fixture().walk, o);
  EXPECT_TRUE(same_track(a, b));
  o.seed = 8;
  EXPECT_FALSE(same_track(a, run(fixture().walk, o)));
}

TEST(LieXTracker, ThreadCountDoesNotChangeTheTrack) {
  TrackerOptions o;
  o.seed = 3;
  o.threads = 1;
  const TrackRun one = run(fixture().walk, o);
  o.threads = 2;
  const TrackRun two = run(fixture().walk, o);
  EXPECT_TRUE(same_track(one, two));
}

TEST(LieXTracker, TrackingBeatsPerFrameEstimation) {
  const double estimation = per_frame_error(fixture().walk);
  TrackerOptions o;
  o.seed = 1;
  const TrackRun tracked = run(fixture().walk, o);
  o.joint_start = liex::tracking::JointStart::particle;
  const TrackRun from_particle = run(fixture().walk, o);
  o.joint_start = liex::tracking::JointStart::home;
  o.init_from_candidates = false;
  const TrackRun single = run(fixture().walk, o);
  std::printf("mouse walk (30 frames): per-frame estimation %.2f mm, tracking %.2f mm (%d re-initialisations); "
              "joints from the particle: %.2f mm (%d); initialised around the estimate only: %.2f mm (%d)\n",
              estimation, tracked.mean_error, tracked.reinitialisations, from_particle.mean_error,
              from_particle.reinitialisations, single.mean_error, single.reinitialisations);
  EXPECT_LE(tracked.mean_error, estimation);
  ASSERT_FALSE(tracked.initialised.empty());
  EXPECT_EQ(tracked.initialised.front(), 0);
}

TEST(LieXTracker, HeadTailCheckEntersTheParticleWeightsOnlyWhenAsked) {
  // The fixture's estimator plus a small head/tail check R_o trained on its own rendered frames.
  liex_test::TrackEstimator checked = fixture().estimator;
  const TrackModel model;
  const auto train = liex_test::render_set(model, liex::render::Species::mouse, 60, 61, liex_test::mouse_track_view());
  liex::HeadTailCheckOptions ho;
  ho.pairs_per_image = 2;
  checked.set_head_tail_check(liex::HeadTailCheck<TrackModel, TrackForest>::train(
      model, train.examples, ho, liex_test::mean_leaf_forest(4, 10, 60, 62)));
  auto track = [&](const liex_test::TrackEstimator& est, bool use_check, int threads) {
    TrackerOptions o;
    o.seed = 4;
    o.threads = threads;
    o.head_tail_check = use_check;
    return run(fixture().walk, o, est);
  };
  const TrackRun plain = track(fixture().estimator, true, 1);  // asked, but the model has no check
  const TrackRun off = track(checked, false, 1);
  const TrackRun on = track(checked, true, 1);
  std::printf("mouse walk: tracking %.2f mm without R_o in the weights, %.2f mm with\n", off.mean_error, on.mean_error);
  EXPECT_FALSE(same_track(off, on));
  EXPECT_TRUE(std::isfinite(on.mean_error));
  EXPECT_LT(on.mean_error, 2.0 * off.mean_error + 5.0);  // a sane track, not a lost one
  EXPECT_TRUE(same_track(on, track(checked, true, 2)));    // thread-count independent
  // On a model without a check the option changes nothing.
  EXPECT_TRUE(same_track(plain, track(fixture().estimator, false, 1)));
}

TEST(LieXTracker, ReinitialisesWhenTheObjectJumps) {
  constexpr int kJump = 10;
  const auto seq = liex_test::render_walk(20, 33, kJump);
  TrackerOptions o;
  o.seed = 2;
  // The paper's Brownian proposal: only a re-initialisation can bring the track to the new place.
  // (With the default mixture proposal the particles proposed around the frame's own estimate
  // follow the jump without one: FollowsAJumpWithTheMixtureProposal.)
  o.proposal_share = 0.0;
  const TrackRun r = run(seq, o);
  {
    auto o1 = o;
    o1.init_from_candidates = false;
    const TrackRun r1 = run(seq, o1);
    double e1 = 0;
    for (int f = kJump + o.lost_frames; f < 20; ++f) e1 += liex_test::mean_joint_error(r1.positions[f], seq.truth[f]);
    std::printf("initialised around the estimate only: after the jump %.1f mm\n", e1 / (20 - kJump - o.lost_frames));
  }
  std::printf("jump at frame %d: initialised at", kJump);
  for (long f : r.initialised) std::printf(" %ld", f);
  std::printf("; error before %.1f mm, at the jump %.1f mm\n",
              liex_test::mean_joint_error(r.positions[kJump - 1], seq.truth[kJump - 1]),
              liex_test::mean_joint_error(r.positions[kJump], seq.truth[kJump]));
  bool reinitialised_after_jump = false;
  for (long f : r.initialised)
    if (f >= kJump && f < kJump + o.lost_frames) reinitialised_after_jump = true;
  EXPECT_TRUE(reinitialised_after_jump);
  EXPECT_GE(r.reinitialisations, 1);
  // Recovered: after the re-initialisation the track is as good as per-frame estimation on the new
  // segment (which is where the re-initialisation starts from), not stuck at the old place.
  const auto& est = fixture().estimator;
  liex::EstimatorWorkspace<TrackModel> ws;
  liex::Rng rng(5);
  double after = 0, estimated = 0;
  for (int f = kJump + o.lost_frames; f < 20; ++f) {
    const double e = liex_test::mean_joint_error(r.positions[f], seq.truth[f]);
    const double pe = liex_test::mean_joint_error(est.estimate(seq.depth[f], seq.camera, rng, ws).positions, seq.truth[f]);
    std::printf("  frame %d: tracking %.1f mm, per-frame estimation %.1f mm\n", f, e, pe);
    after += e;
    estimated += pe;
  }
  after /= 20 - kJump - o.lost_frames;
  estimated /= 20 - kJump - o.lost_frames;
  std::printf("after the re-initialisation: tracking %.2f mm, per-frame estimation %.2f mm\n", after, estimated);
  EXPECT_LT(after, 50.0);  // the old place is > 120 mm away
  EXPECT_LE(after, 1.25 * estimated);
}

TEST(LieXTracker, FollowsAJumpWithTheMixtureProposal) {
  constexpr int kJump = 10;
  const auto seq = liex_test::render_walk(20, 33, kJump);
  TrackerOptions o;  // proposal_share 0.1
  o.seed = 2;
  o.lost_frames = 0;  // never re-initialise: the proposal alone must find the new place
  const TrackRun r = run(seq, o);
  EXPECT_EQ(r.reinitialisations, 0);
  const auto& est = fixture().estimator;
  liex::EstimatorWorkspace<TrackModel> ws;
  liex::Rng rng(5);
  double after = 0, estimated = 0;
  for (int f = kJump + 2; f < 20; ++f) {
    after += liex_test::mean_joint_error(r.positions[f], seq.truth[f]);
    estimated += liex_test::mean_joint_error(est.estimate(seq.depth[f], seq.camera, rng, ws).positions, seq.truth[f]);
  }
  after /= 20 - kJump - 2;
  estimated /= 20 - kJump - 2;
  std::printf("mixture proposal, 2 frames after the jump on: tracking %.2f mm, per-frame estimation %.2f mm\n", after,
              estimated);
  EXPECT_LE(after, 1.25 * estimated);
}

TEST(LieXTracker, EstimateIsTheWeightedMeanOfTheParticles) {
  TrackerOptions o;
  o.particles = 50;
  Tracker tracker(fixture().estimator, o);
  const auto& seq = fixture().walk;
  for (int f = 0; f < 4; ++f) tracker.track(seq.depth[f], seq.camera);
  const auto& out = tracker.last();
  const auto& pf = tracker.filter();
  EXPECT_FALSE(out.initialised);
  EXPECT_GT(out.ess, 0.0);
  EXPECT_LE(out.ess, 50.0 + 1e-9);
  double wsum = 0;
  for (int j = 0; j < 5; ++j) {
    Eigen::Vector3d m = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < pf.size(); ++i) m += pf.weights()[i] * pf.particles()[i].pose.position(j);
    EXPECT_LT((m - out.positions[static_cast<std::size_t>(j)]).norm(), 1e-9);
  }
  // The base is the weighted Karcher mean: the weighted tangent residuals vanish at it.
  liex::Twist<double> residual = liex::Twist<double>::Zero();
  for (std::size_t i = 0; i < pf.size(); ++i) {
    wsum += pf.weights()[i];
    residual += pf.weights()[i] * (out.base.inverse() * pf.particles()[i].pose.frames[0]).log();
  }
  EXPECT_NEAR(wsum, 1.0, 1e-12);
  EXPECT_LT(residual.norm(), 1e-8);
  // The best particle is the one of lowest predicted error.
  float lowest = 1e30f;
  for (const auto& p : pf.particles()) lowest = std::min(lowest, p.error_mm);
  EXPECT_EQ(out.best_error_mm, lowest);
}

TEST(LieXTracker, ChecksAgainstAFullEstimateRescueTheTrack) {
  // check_every = 1: each frame a full estimate is made beside the track; a margin no estimate can
  // beat never re-initialises, one every estimate beats re-initialises on every frame from the
  // check's estimate (whose pose is then the frame's output), and the run stays deterministic.
  const auto& seq = fixture().walk;
  TrackerOptions o;
  o.particles = 40;
  o.check_every = 1;
  o.lost_frames = 1;
  o.loss_threshold_mm = 1e9;  // only the checks may re-initialise
  o.lost_distance_factor = 0;
  o.check_margin_mm = 1e9;
  Tracker never(fixture().estimator, o);
  o.check_margin_mm = -1e9;
  Tracker always(fixture().estimator, o), again(fixture().estimator, o);
  const int n = 8;
  for (int f = 0; f < n; ++f) {
    never.track(seq.depth[f], seq.camera);
    const auto& a = always.track(seq.depth[f], seq.camera);
    const auto& b = again.track(seq.depth[f], seq.camera);
    EXPECT_TRUE(a.initialised);
    for (int j = 0; j < 5; ++j) {
      EXPECT_EQ(a.positions[static_cast<std::size_t>(j)], b.positions[static_cast<std::size_t>(j)]);
      EXPECT_EQ(a.positions[static_cast<std::size_t>(j)], always.last_full_estimate().positions[static_cast<std::size_t>(j)]);
    }
  }
  EXPECT_EQ(never.reinitialisations(), 0);
  EXPECT_EQ(always.reinitialisations(), n - 1);
}

TEST(PoseParticleEstimator, ModeRadiusKeepsTheDominantHypothesisOnly) {
  // Two hypotheses of one mouse: 6 particles near pose A and 4 near A turned round (π about the
  // camera axis through its centroid). The paper's weighted average lies between them; with a mode
  // radius the estimate is the weighted mean of the best particle's cluster alone.
  const TrackModel model;
  using Particle = liex::tracking::PoseParticle<TrackModel>;
  std::vector<Particle> particles;
  std::vector<double> weights;
  auto params = liex::zero_params(model);
  const liex::SE3<double> a(liex::SO3<double>::exp(Eigen::Vector3d(0, 0, 0.3)), Eigen::Vector3d(10, -5, 800));
  const liex::SO3<double> turn = liex::SO3<double>::rot_z(3.14159);
  for (int i = 0; i < 10; ++i) {
    const bool first = i < 6;
    const Eigen::Vector3d jitter(0.3 * i, -0.2 * i, 0.1 * i);
    liex::SE3<double> g = liex::SE3<double>::translation_only(jitter) * a;
    if (!first) {
      const Eigen::Vector3d t = g.translation();
      g = liex::SE3<double>(turn, t - turn * t + Eigen::Vector3d(40, 0, 0)) * g;
    }
    liex::set_base_transform(model, params, g);
    particles.push_back({liex::PoseCandidate<TrackModel>(model, params, 1.0), first ? 4.0f : 6.0f});
    weights.push_back(first ? (i == 2 ? 0.2 : 0.1) : 0.075);
  }
  liex::tracking::PoseParticleEstimator<TrackModel> all(model), mode(model);
  mode.set_mode_radius(15.0);
  all.prepare(particles.size());
  mode.prepare(particles.size());
  Particle out_all, out_mode;
  out_all = out_mode = particles[0];
  all.estimate(particles, weights, out_all);
  mode.estimate(particles, weights, out_mode);
  EXPECT_EQ(all.best(), 2u);
  EXPECT_EQ(mode.best(), 2u);
  for (int j = 0; j < model.num_joints(); ++j) {
    Eigen::Vector3d everything = Eigen::Vector3d::Zero(), cluster = Eigen::Vector3d::Zero();
    double wc = 0;
    for (std::size_t i = 0; i < particles.size(); ++i) {
      everything += weights[i] * particles[i].pose.position(j);
      if (i < 6) cluster += weights[i] * particles[i].pose.position(j), wc += weights[i];
    }
    cluster /= wc;
    EXPECT_LT((all.mean_positions()[static_cast<std::size_t>(j)] - everything).norm(), 1e-9);
    EXPECT_LT((mode.mean_positions()[static_cast<std::size_t>(j)] - cluster).norm(), 1e-9);
  }
  // The cluster's base mean stays next to pose A; the overall one does not.
  EXPECT_LT((mode.mean_base().translation() - a.translation()).norm(), 3.0);
  EXPECT_GT((mode.mean_positions()[4] - all.mean_positions()[4]).norm(), 5.0);
}

TEST(LieXTracker, RejectsInvalidOptions) {
  const auto& est = fixture().estimator;
  const auto throws_naming = [&](TrackerOptions o, const char* what) {
    try {
      Tracker t(est, o);
      ADD_FAILURE() << "accepted " << what;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  TrackerOptions o;
  o.particles = 0;
  throws_naming(o, "particles");
  o = {};
  o.weight_sigma_mm = 0;
  throws_naming(o, "weight_sigma_mm");
  o = {};
  o.translation_sigma_mm.x() = -1;
  throws_naming(o, "sigmas");
  o = {};
  o.step = 0;
  throws_naming(o, "step");
  o = {};
  o.mode_radius_mm = -1;
  throws_naming(o, "mode_radius_mm");
  o = {};
  o.check_every = -2;
  throws_naming(o, "check_every");
}

// --- Savitzky–Golay smoothing ----------------------------------------------------------------

TEST(Smoothing, KeepsPolynomialsOfTheOrder) {
  std::vector<Eigen::Vector3d> track;
  for (int f = 0; f < 20; ++f)
    for (int j = 0; j < 2; ++j) {
      const double t = f;
      track.emplace_back(1.0 + 2.0 * t - 0.1 * t * t, -3.0 * t + j, 0.5 * t * t);
    }
  const auto out = liex::tracking::savitzky_golay(std::span<const Eigen::Vector3d>(track), 2, {.half_window = 3, .order = 2});
  ASSERT_EQ(out.size(), track.size());
  for (std::size_t i = 0; i < track.size(); ++i) EXPECT_LT((out[i] - track[i]).norm(), 1e-8) << i;
}

TEST(Smoothing, ReducesJitterOfANoisyTrack) {
  liex::Rng rng(9);
  constexpr int kFrames = 120;
  std::vector<Eigen::Vector3d> truth, noisy;
  for (int f = 0; f < kFrames; ++f) {
    const Eigen::Vector3d p(40.0 * std::sin(0.05 * f), 30.0 * std::cos(0.03 * f), 850.0 + 5.0 * std::sin(0.1 * f));
    truth.push_back(p);
    noisy.push_back(p + 3.0 * Eigen::Vector3d(liex::standard_normal(rng), liex::standard_normal(rng),
                                              liex::standard_normal(rng)));
  }
  const auto smooth = liex::tracking::savitzky_golay(std::span<const Eigen::Vector3d>(noisy), 1, {.half_window = 4, .order = 2});
  const auto error = [&](const std::vector<Eigen::Vector3d>& x) {
    double s = 0;
    for (int f = 0; f < kFrames; ++f) s += (x[f] - truth[f]).norm();
    return s / kFrames;
  };
  const auto jitter = [&](const std::vector<Eigen::Vector3d>& x) {  // mean |second difference|
    double s = 0;
    for (int f = 1; f + 1 < kFrames; ++f) s += (x[f + 1] - 2.0 * x[f] + x[f - 1]).norm();
    return s / (kFrames - 2);
  };
  std::printf("smoothing: error %.2f -> %.2f mm, jitter %.2f -> %.2f mm\n", error(noisy), error(smooth), jitter(noisy),
              jitter(smooth));
  EXPECT_LT(error(smooth), 0.75 * error(noisy));
  EXPECT_LT(jitter(smooth), 0.3 * jitter(noisy));
}

TEST(Smoothing, DoesNotSmoothAcrossSegments) {
  std::vector<Eigen::Vector3d> track;
  for (int f = 0; f < 10; ++f) track.emplace_back(f < 5 ? 0.0 : 100.0, 0.0, 0.0);  // a jump at frame 5
  const std::vector<long> starts{5};
  const auto out = liex::tracking::savitzky_golay(std::span<const Eigen::Vector3d>(track), 1, {.half_window = 3, .order = 1},
                                                  std::span<const long>(starts));
  for (int f = 0; f < 10; ++f) EXPECT_NEAR(out[f].x(), track[f].x(), 1e-9) << f;
  const auto blurred = liex::tracking::savitzky_golay(std::span<const Eigen::Vector3d>(track), 1, {.half_window = 3, .order = 1});
  EXPECT_GT(std::abs(blurred[4].x()), 10.0);
}

TEST(Smoothing, RejectsBadInput) {
  const std::vector<Eigen::Vector3d> track(7, Eigen::Vector3d::Zero());
  EXPECT_THROW(liex::tracking::savitzky_golay(std::span<const Eigen::Vector3d>(track), 2, {}), std::invalid_argument);
  EXPECT_THROW(liex::tracking::savitzky_golay(std::span<const Eigen::Vector3d>(track), 1, {.half_window = -1}),
               std::invalid_argument);
  const std::vector<long> starts{9};
  EXPECT_THROW(liex::tracking::savitzky_golay(std::span<const Eigen::Vector3d>(track), 1, {}, std::span<const long>(starts)),
               std::invalid_argument);
}

}  // namespace

// proposal_candidates (default 20) is capped at the model's K_t (10 here): the default, 0 (the
// model's K_t) and 10 give bit-identical tracks; 3 proposes from fewer candidates and differs.
TEST(LieXTracker, ProposalCandidatesAreCappedAtTheModelsKt) {
  ASSERT_EQ(fixture().estimator.options().candidates, 10);
  TrackerOptions o;
  o.seed = 4;
  ASSERT_EQ(o.proposal_candidates, 20);
  const TrackRun by_default = run(fixture().walk, o);
  o.proposal_candidates = 0;
  const TrackRun own = run(fixture().walk, o);
  o.proposal_candidates = 10;
  const TrackRun ten = run(fixture().walk, o);
  o.proposal_candidates = 3;
  const TrackRun three = run(fixture().walk, o);
  ASSERT_EQ(by_default.positions.size(), own.positions.size());
  bool three_differs = false;
  for (std::size_t f = 0; f < own.positions.size(); ++f)
    for (std::size_t j = 0; j < own.positions[f].size(); ++j) {
      EXPECT_EQ(by_default.positions[f][j], own.positions[f][j]) << "frame " << f;
      EXPECT_EQ(ten.positions[f][j], own.positions[f][j]) << "frame " << f;
      three_differs = three_differs || three.positions[f][j] != own.positions[f][j];
    }
  EXPECT_TRUE(three_differs);
}
