// The synthetic fish action set (fish_actions.hpp, fish_motion.hpp): sizes, lengths and the
// subject-disjoint split of the paper's set, determinism, the classes' defining kinematics, the
// tracker noise, descriptor dimensions on generated data, a small-forest classification run, and the
// paper's Lie vs joint-position comparison on the full set over ten seeds.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <set>
#include <string>
#include <vector>

#include "liex/action/descriptor.hpp"
#include "liex/action/experiment.hpp"
#include "liex/action/feature_set.hpp"
#include "liex/action/fish_actions.hpp"
#include "liex/action/fish_tank.hpp"
#include "liex/kinematics/forward_kinematics.hpp"

#include "action/action_test_util.hpp"

using namespace liex;
using action_test::fish_head;

namespace {

// The full-size set is cheap to generate (≈ 0.4 s single-threaded in Release); build it once.
const FishActionSet& full_set() {
  static const FishActionSet set = [] {
    FishActionOptions o;
    o.threads = 2;
    return generate_fish_actions(o);
  }();
  return set;
}

double heading_of(const SE3d& g) {  // in-plane direction of the head (−y of the base frame)
  const Eigen::Vector3d d = g.so3() * Eigen::Vector3d(0.0, -1.0, 0.0);
  return std::atan2(d.y(), d.x());
}

double wrap(double a) { return std::remainder(a, 2.0 * std::numbers::pi); }

// |total heading change| of a clean track, unwrapped frame by frame.
double turn_angle(const PoseTrack<FishSkeleton>& t) {
  const FishSkeleton fish;
  double total = 0.0;
  for (int k = 1; k < t.size(); ++k)
    total += wrap(heading_of(base_transform(fish, t.params[static_cast<std::size_t>(k)])) -
                  heading_of(base_transform(fish, t.params[static_cast<std::size_t>(k - 1)])));
  return std::abs(total);
}

double max_total_bend(const PoseTrack<FishSkeleton>& t) {
  double m = 0.0;
  for (const auto& p : t.params) {
    double s = 0.0;
    for (int j = 1; j <= fish_spine_joints; ++j) s += p(FishSkeleton::dof_start(j));
    m = std::max(m, std::abs(s));
  }
  return m;
}

}  // namespace

TEST(FishActions, PaperSizesLengthsAndSubjectDisjointSplit) {
  const FishActionSet& set = full_set();
  ASSERT_EQ(set.samples.size(), 599u);
  EXPECT_EQ(set.n_train, 426);
  ASSERT_EQ(set.tracks.size(), set.samples.size());
  ASSERT_EQ(set.truth.size(), set.samples.size());
  int shortest = 1000, longest = 0;
  std::map<std::string, std::set<std::string>> classes_of_fish;
  for (std::size_t i = 0; i < set.samples.size(); ++i) {
    const int n = set.tracks[i].size();
    shortest = std::min(shortest, n);
    longest = std::max(longest, n);
    EXPECT_EQ(set.truth[i].size(), n);
    const auto [lo, hi] = fish_action_length_range(set.actions[i]);
    EXPECT_TRUE(n == 7 || n == 135 || (n >= lo && n <= hi)) << set.samples[i].id;
    const int subject = std::stoi(set.samples[i].subject);
    if (static_cast<int>(i) < set.n_train) {
      EXPECT_GE(subject, 1);
      EXPECT_LE(subject, 5);
    } else {
      EXPECT_GE(subject, 6);
      EXPECT_LE(subject, 7);
    }
    EXPECT_EQ(set.samples[i].label, fish_action_name(set.actions[i]));
    classes_of_fish[set.samples[i].subject].insert(set.samples[i].label);
    EXPECT_NO_THROW(validate_track(FishSkeleton(), set.tracks[i]));
  }
  EXPECT_EQ(shortest, 7);
  EXPECT_EQ(longest, 135);
  ASSERT_EQ(classes_of_fish.size(), 7u);
  for (const auto& [fish, classes] : classes_of_fish) EXPECT_EQ(classes.size(), 9u) << "fish " << fish;
  // Every class is balanced to within one sequence per fish.
  for (int a = 0; a < fish_action_count; ++a)
    for (int f = 0; f < 5; ++f) EXPECT_NEAR(fish_cell_count(426, 5, a, f), 426.0 / 45.0, 1.0);
}

TEST(FishActions, DeterministicForAnyThreadCountAndSeedDependent) {
  FishActionOptions o;
  o.n_train = 27;
  o.n_test = 18;
  o.max_frames = 40;
  o.threads = 1;
  const FishActionSet a = generate_fish_actions(o);
  o.threads = 3;
  const FishActionSet b = generate_fish_actions(o);
  ASSERT_EQ(a.tracks.size(), 45u);
  ASSERT_EQ(a.tracks.size(), b.tracks.size());
  for (std::size_t i = 0; i < a.tracks.size(); ++i) {
    ASSERT_EQ(a.tracks[i].size(), b.tracks[i].size());
    for (int k = 0; k < a.tracks[i].size(); ++k) {
      EXPECT_TRUE(a.tracks[i].params[static_cast<std::size_t>(k)] == b.tracks[i].params[static_cast<std::size_t>(k)]);
      EXPECT_EQ(a.tracks[i].scales[static_cast<std::size_t>(k)], b.tracks[i].scales[static_cast<std::size_t>(k)]);
    }
  }
  o.seed = 2;
  const FishActionSet c = generate_fish_actions(o);
  EXPECT_NE(a.tracks[0].params[3], c.tracks[0].params[3]);
  o.pivot = std::nan("");  // a turning centre that is not on the body
  EXPECT_THROW(generate_fish_actions(o), std::invalid_argument);
}

TEST(FishActions, ClassesFollowTheirDefinitions) {
  const FishActionSet& set = full_set();
  std::map<FishAction, std::vector<double>> turn, rise, travel, bend;
  for (std::size_t i = 0; i < set.truth.size(); ++i) {
    const auto& t = set.truth[i];
    const double body = 30.0 * t.scales[0];
    turn[set.actions[i]].push_back(turn_angle(t) * 180.0 / std::numbers::pi);
    rise[set.actions[i]].push_back((fish_head(t, t.size() - 1) - fish_head(t, 0)).z() / body);
    travel[set.actions[i]].push_back((fish_head(t, t.size() - 1) - fish_head(t, 0)).norm() / body);
    bend[set.actions[i]].push_back(max_total_bend(t) * 180.0 / std::numbers::pi);
  }
  auto mean = [](const std::vector<double>& v) {
    double s = 0.0;
    for (double x : v) s += x;
    return s / static_cast<double>(v.size());
  };
  // Turn angles: scoot < J-turn < R-turn (> 60° on average) < C-turn (≈ 180°).
  EXPECT_LT(mean(turn[FishAction::scoot]), 20.0);
  EXPECT_GT(mean(turn[FishAction::j_turn]), mean(turn[FishAction::scoot]));
  EXPECT_GT(mean(turn[FishAction::r_turn]), 60.0);
  EXPECT_GT(mean(turn[FishAction::c_turn]), 140.0);
  EXPECT_LT(mean(turn[FishAction::c_turn]), 200.0);
  // The defining ranges overlap between neighbours (genuinely confusable classes).
  auto max_of = [](const std::vector<double>& v) { return *std::max_element(v.begin(), v.end()); };
  auto min_of = [](const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); };
  EXPECT_GT(max_of(turn[FishAction::scoot]), min_of(turn[FishAction::j_turn]));
  EXPECT_GT(max_of(turn[FishAction::j_turn]), min_of(turn[FishAction::r_turn]));
  EXPECT_GT(max_of(turn[FishAction::r_turn]), min_of(turn[FishAction::c_turn]));
  EXPECT_GT(max_of(bend[FishAction::j_turn]), min_of(bend[FishAction::r_turn]));
  // J-turn bends 30°–60° (scaled by the fish's style, plus the swimming wave); C-turn bends most.
  EXPECT_GT(mean(bend[FishAction::j_turn]), 30.0);
  EXPECT_LT(mean(bend[FishAction::j_turn]), 75.0);
  EXPECT_GT(mean(bend[FishAction::c_turn]), mean(bend[FishAction::r_turn]));
  // Surface goes up (toward the top-view camera, +z), dive down.
  for (double r : rise[FishAction::surface]) EXPECT_GT(r, 0.0);
  for (double r : rise[FishAction::dive]) EXPECT_LT(r, 0.0);
  // Freeze and thrash hardly travel; scoot does.
  EXPECT_LT(mean(travel[FishAction::freeze]), 0.1);
  EXPECT_LT(mean(travel[FishAction::thrash]), 0.3 * mean(travel[FishAction::scoot]));
  EXPECT_GT(mean(travel[FishAction::scoot]), 1.0);
}

TEST(FishActions, EverySequenceStaysInTheTank) {
  // The camera sees only the field of view and the water column; no joint of any frame leaves it.
  const FishActionSet& set = full_set();
  const FishTank tank;
  double lowest = 0.0, highest = -1e9, widest = 0.0;
  for (std::size_t i = 0; i < set.truth.size(); ++i) {
    const TankOverflow ov = tank_overflow(set.truth[i], tank);
    EXPECT_EQ(ov.frames_outside, 0) << set.samples[i].id << ": " << ov.max_mm << " mm outside";
    for (int k = 0; k < set.truth[i].size(); ++k) {
      const auto kk = static_cast<std::size_t>(k);
      for (const auto& p : joint_positions(FishSkeleton().with_scale(set.truth[i].scales[kk]), set.truth[i].params[kk])) {
        lowest = std::min(lowest, p.z());
        highest = std::max(highest, p.z());
        widest = std::max(widest, p.head<2>().cwiseAbs().maxCoeff());
      }
    }
  }
  // The placement spreads the fish over the tank rather than crowding its centre.
  EXPECT_LT(lowest, tank.z_low() + 5.0);
  EXPECT_GT(highest, tank.z_high() - 5.0);
  EXPECT_GT(widest, tank.half_width - 5.0);
}

TEST(FishTank, PitchIsScaledOnlyWhereTheWaterColumnIsTooShallow) {
  const FishIndividual fish = fish_individuals()[0];
  const FishTank tank;
  Rng rng = make_stream(3, 0);
  FishTank shallow = tank;
  shallow.surface_z = tank.bottom_z + 20.0;  // a 14 mm column: too shallow for a dive
  FishControls dive = fish_action_controls(FishAction::dive, fish, 60, rng);
  const std::vector<double> before = dive.pitch;
  const double kept = fit_pitch_to_tank(dive, fish.scale, shallow);
  EXPECT_GT(kept, 0.0);
  EXPECT_LT(kept, 1.0);
  for (std::size_t k = 0; k < before.size(); ++k) EXPECT_DOUBLE_EQ(dive.pitch[k], kept * before[k]);
  const FishState s = place_in_tank(dive, fish.scale, shallow, rng);
  const TankOverflow ov = tank_overflow(integrate_fish_motion(dive, s, fish.scale), shallow);
  EXPECT_LE(ov.max_mm, 1e-3);  // fits up to the bisection's resolution
  // Still a dive: the head ends lower than it starts.
  const auto t = integrate_fish_motion(dive, s, fish.scale);
  EXPECT_LT(fish_head(t, t.size() - 1).z(), fish_head(t, 0).z() - 5.0);
  // From a given depth: a dive started just above the bottom cannot go down far.
  FishControls d2 = fish_action_controls(FishAction::dive, fish, 60, rng);
  EXPECT_LT(fit_pitch_to_tank(d2, fish.scale, tank, tank.z_low() + 2.0), 0.5);
  // A level motion that fits is left bit for bit as it is.
  FishControls scoot = fish_action_controls(FishAction::scoot, fish, 30, rng);
  const FishControls copy = scoot;
  EXPECT_EQ(fit_pitch_to_tank(scoot, fish.scale, tank), 1.0);
  EXPECT_TRUE(scoot.pitch == copy.pitch);
}

TEST(FishTank, PlacementKeepsMotionsInsideAndReportsWhatCannotFit) {
  const FishIndividual fish = fish_individuals()[0];
  FishTank tank;
  Rng rng = make_stream(4, 0);
  const FishControls turn = fish_action_controls(FishAction::r_turn, fish, 60, rng);
  for (int i = 0; i < 20; ++i)
    EXPECT_EQ(tank_overflow(integrate_fish_motion(turn, place_in_tank(turn, fish.scale, tank, rng), fish.scale), tank).frames_outside, 0);
  // A straight swim longer than the tank's diagonal cannot fit: the least overflow, centred.
  FishControls far = fish_action_controls(FishAction::scoot, fish, 80, rng);
  for (auto& a : far.advance) a = 3.0;  // 240 mm
  const auto t = integrate_fish_motion(far, place_in_tank(far, fish.scale, tank, rng), fish.scale);
  const TankOverflow ov = tank_overflow(t, tank);
  EXPECT_GT(ov.frames_outside, 0);
  EXPECT_LT(ov.max_mm, 0.5 * (240.0 + 30.0 - 2.0 * tank.half_width));  // better than along an axis
  const Eigen::Vector3d mid = 0.5 * (fish_head(t, 0) + fish_head(t, t.size() - 1));
  EXPECT_LT(mid.head<2>().norm(), 15.0);
  // A motion placed in a tank that is just too small still gets a finite start state.
  tank.half_width = 5.0;
  const FishState s = place_in_tank(turn, fish.scale, tank, rng);
  EXPECT_TRUE(s.position.allFinite());
}

TEST(FishActions, TrackingNoiseIsOfTheEstimatorsOrder) {
  const FishActionSet& set = full_set();
  const FishSkeleton fish;
  double err = 0.0;
  long frames = 0;
  int flips = 0;
  for (std::size_t i = 0; i < set.tracks.size(); ++i)
    for (int k = 0; k < set.tracks[i].size(); ++k) {
      const auto kk = static_cast<std::size_t>(k);
      const auto a = joint_positions(fish.with_scale(set.truth[i].scales[kk]), set.truth[i].params[kk]);
      const auto b = joint_positions(fish.with_scale(set.tracks[i].scales[kk]), set.tracks[i].params[kk]);
      double e = 0.0;
      for (int j = 0; j < 21; ++j) e += (a[static_cast<std::size_t>(j)] - b[static_cast<std::size_t>(j)]).norm() / 21.0;
      err += e;
      ++frames;
      if ((a[0] - b[0]).norm() > 15.0) ++flips;  // head estimated at the tail
    }
  const double mean_err = err / static_cast<double>(frames);
  std::printf("[ fish     ] tracking noise: mean joint error %.3f mm over %ld frames, %d head-tail flips\n", mean_err,
              frames, flips);
  EXPECT_GT(mean_err, 0.2);
  EXPECT_LT(mean_err, 2.0);
  EXPECT_GT(flips, 0);
  EXPECT_LT(flips, frames / 50);
  // No noise: the ground truth itself.
  FishActionOptions o;
  o.n_train = 9;
  o.n_test = 0;
  o.noise = FishTrackingNoise::none();
  const FishActionSet clean = generate_fish_actions(o);
  for (std::size_t i = 0; i < clean.tracks.size(); ++i) EXPECT_TRUE(clean.tracks[i].params == clean.truth[i].params);
}

TEST(FishActions, DescriptorDimensionsOnGeneratedData) {
  FishActionOptions o;
  o.n_train = 9;
  o.n_test = 9;
  const FishActionSet set = generate_fish_actions(o);
  const FishSkeleton fish;
  ActionDescriptorOptions d;
  d.compact = CompactLieForm::fish();
  ActionDescriptor<FishSkeleton> desc(fish, d);
  EXPECT_EQ(desc.dims(ActionFeatureKind::lie), 252);
  EXPECT_EQ(desc.dims(ActionFeatureKind::joints), 888);
  for (const auto& t : set.tracks) {  // includes the pinned 7-frame C-turn
    const Eigen::VectorXf lie = desc.compute(t, ActionFeatureKind::lie);
    const Eigen::VectorXf joints = desc.compute(t, ActionFeatureKind::joints);
    EXPECT_EQ(lie.size(), 252);
    EXPECT_EQ(joints.size(), 888);
    EXPECT_TRUE(lie.allFinite());
    EXPECT_TRUE(joints.allFinite());
  }
}

TEST(FishActions, SmallForestClassifiesWellAboveChance) {
  FishActionOptions o;
  o.n_train = 90;  // 2 per class and training fish
  o.n_test = 36;   // 2 per class and test fish
  o.max_frames = 48;
  const FishActionSet set = generate_fish_actions(o);
  const FishSkeleton fish;
  ActionExtractionOptions<double> xo;
  xo.descriptor.compact = CompactLieForm::fish();
  xo.skip_unusable = false;
  const ActionFeatureSet all = extract_action_features(
      fish, set.samples, [&](int i) { return set.tracks[static_cast<std::size_t>(i)]; }, ActionFeatureKind::lie, xo);
  const auto [train, test] = split_by_subject(all, set.train_subjects);
  ASSERT_EQ(train.size(), 90);
  ASSERT_EQ(test.size(), 36);
  for (const auto& s : test.subjects) EXPECT_TRUE(s == "6" || s == "7");
  ActionClassifierParams p;
  p.trees = 10;
  p.max_depth = 10;
  p.min_samples = 2;
  const ActionEvaluation ev = train_and_evaluate(train, test, p, "lie:252");
  std::printf("[ fish     ] reduced set, 10 trees: accuracy %.3f\n", ev.metrics.accuracy);
  EXPECT_GT(ev.metrics.accuracy, 0.6);  // chance: 1/9
}

// The paper's comparison (91.33 % vs 79.19 %) on the full set with R_a's defaults (50 trees, depth
// 20), ground truth + tracker noise, seeds 1-10 (each its own data and forests, as `liex-actions
// --fish-synthetic --features both --repeats 10`): the Lie features reach 90 % on every seed and beat
// the joint positions on every seed, by ≥ 10 points on average (measured: Lie 98.27-99.42 %, joints
// 84.97-90.17 %, mean gap +11.04 points; over seeds 1-40 +11.47, docs/actions.md §12). One seed is
// one draw — the gap is below 10 on seeds 1-3 — so the target is on the mean.
TEST(FishActions, LieFeaturesBeatJointPositionsByTenPointsOnAverage) {
  const FishSkeleton fish;
  ActionExtractionOptions<double> xo;
  xo.descriptor.compact = CompactLieForm::fish();
  xo.skip_unusable = false;
  xo.threads = 2;
  const ActionDescriptor<FishSkeleton> desc(fish, xo.descriptor);
  const int seeds = 10;
  double gap_sum = 0.0;
  for (int seed = 1; seed <= seeds; ++seed) {
    FishActionOptions o;
    o.seed = static_cast<std::uint64_t>(seed);
    o.threads = 2;
    const FishActionSet set = generate_fish_actions(o);
    const ActionFeatureSet all = extract_action_features(
        fish, set.samples, [&](int i) { return set.tracks[static_cast<std::size_t>(i)]; }, ActionFeatureKind::both, xo);
    const auto [train, test] = split_by_subject(all, set.train_subjects);
    ASSERT_EQ(test.size(), 173);
    ActionClassifierParams p;
    p.seed = o.seed;
    p.threads = 2;
    const double lie = train_and_evaluate(train.rows(0, desc.lie_dims()), test.rows(0, desc.lie_dims()), p, "lie:252")
                           .metrics.accuracy;
    const double joints = train_and_evaluate(train.rows(desc.lie_dims(), desc.joint_dims()),
                                             test.rows(desc.lie_dims(), desc.joint_dims()), p, "joints:888")
                              .metrics.accuracy;
    std::printf("[ fish     ] seed %d: Lie %.2f %%, joints %.2f %%, gap %+.2f points\n", seed, 100.0 * lie, 100.0 * joints,
                100.0 * (lie - joints));
    EXPECT_GE(lie, 0.90) << "seed " << seed;
    EXPECT_GT(lie, joints) << "seed " << seed;
    gap_sum += lie - joints;
  }
  std::printf("[ fish     ] mean gap over seeds 1-%d: %+.2f points\n", seeds, 100.0 * gap_sum / seeds);
  EXPECT_GE(gap_sum / seeds, 0.10);
}
