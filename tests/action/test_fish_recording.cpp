// The long synthetic fish recordings (fish_recording.hpp) and the motion model's turning centre
// (fish_motion.hpp): heading changes turn the body about the pivot, and every recording keeps its
// fish inside the tank for every fish of the set, without giving up on any segment.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "liex/action/fish_recording.hpp"
#include "liex/action/fish_tank.hpp"
#include "liex/kinematics/forward_kinematics.hpp"

#include "action/action_test_util.hpp"

using namespace liex;
using action_test::fish_head;

namespace {

/// A motion that only turns: `frames` frames, a total heading change of `total` rad.
FishControls turn_in_place(int frames, double total) {
  FishControls c;
  c.resize(frames);
  for (auto& t : c.turn) t = total / frames;
  return c;
}

}  // namespace

TEST(FishMotion, HeadingChangesTurnTheBodyAboutThePivot) {
  const double scale = 1.1, body = 30.0 * scale;
  const FishState start{Eigen::Vector3d(5.0, -3.0, -420.0), 0.4, 0.0};
  const FishControls c = turn_in_place(20, std::numbers::pi);
  const FishSkeleton fish;
  for (const double pivot : {0.0, fish_turning_pivot, 0.5}) {
    FishState end;
    const auto t = integrate_fish_motion(c, start, scale, &end, pivot);
    // The point `pivot` body lengths behind the head along the (straight) body stays where it was.
    const Eigen::Vector3d centre0 = start.position + SO3d::rot_z(start.heading) * Eigen::Vector3d(0.0, pivot * body, 0.0);
    for (int k = 0; k < t.size(); ++k) {
      const auto pos = joint_positions(fish.with_scale(scale), t.params[static_cast<std::size_t>(k)]);
      const Eigen::Vector3d centre = pos[0] + pivot * (pos[FishTopology::num_joints - 1] - pos[0]);
      EXPECT_LT((centre - centre0).norm(), 1e-9) << "pivot " << pivot << " frame " << k;
    }
    // Half a turn moves the head to the other side of the pivot.
    EXPECT_NEAR((fish_head(t, t.size() - 1) - start.position).norm(), 2.0 * pivot * body, 1e-9);
    EXPECT_NEAR(end.heading, start.heading + std::numbers::pi, 1e-12);
    EXPECT_TRUE(end.position.isApprox(fish_head(t, t.size() - 1)));
  }
  // Continuing from the end state gives the same track as integrating in one go.
  FishControls two = c;
  two.append(c, 0, c.size());
  const auto whole = integrate_fish_motion(two, start, scale);
  FishState mid;
  integrate_fish_motion(c, start, scale, &mid);
  const auto second = integrate_fish_motion(c, mid, scale);
  for (int k = 0; k < second.size(); ++k) EXPECT_LT((fish_head(second, k) - fish_head(whole, c.size() + k)).norm(), 1e-9);
}

TEST(FishRecording, EveryFishStaysInTheTankAndEveryActionOccurs) {
  for (int f = 1; f <= 7; ++f) {
    FishRecordingOptions o;
    o.frames = 3000;
    o.fish = f;
    o.seed = static_cast<std::uint64_t>(10 + f);
    o.noisy = false;
    const FishRecording r = generate_fish_recording(o);
    ASSERT_EQ(r.truth.size(), 3000);
    ASSERT_EQ(r.truth.times.size(), 3000u);
    EXPECT_EQ(r.truth.times.back(), 2999.0);
    const TankOverflow ov = tank_overflow(r.truth, o.tank);
    EXPECT_EQ(ov.frames_outside, 0) << "fish " << f << ": up to " << ov.max_mm << " mm outside";
    EXPECT_EQ(r.misfits, 0) << "fish " << f;
    EXPECT_GT(r.rejected_draws, 0) << "fish " << f << ": the walls never got in the way?";
    std::array<int, fish_action_count> frames{};
    for (const int l : r.labels) ++frames[static_cast<std::size_t>(l)];
    for (int a = 0; a < fish_action_count; ++a)
      EXPECT_GT(frames[static_cast<std::size_t>(a)], 0) << "fish " << f << ": no " << fish_action_name(static_cast<FishAction>(a));
    // The fish uses the tank: its head gets within 25 mm of a side wall and crosses the middle.
    double widest = 0.0, nearest_middle = 1e9;
    for (int k = 0; k < r.truth.size(); ++k) {
      const Eigen::Vector3d h = fish_head(r.truth, k);
      widest = std::max({widest, std::abs(h.x()), std::abs(h.y())});
      nearest_middle = std::min(nearest_middle, h.head<2>().norm());
    }
    std::printf("[ fish %d   ] head up to %.1f mm from the centre, %.1f mm from the middle at the closest\n", f, widest, nearest_middle);
    EXPECT_GT(widest, o.tank.half_width - 25.0) << "fish " << f;
    EXPECT_LT(nearest_middle, 20.0) << "fish " << f;
  }
}

TEST(FishRecording, TooSmallATankAndBadOptionsAreRefused) {
  FishRecordingOptions o;
  o.tank.half_width = 15.0;  // less than the ⅔ body length (18.4 mm for fish 6) the tail needs to swing round
  EXPECT_THROW(generate_fish_recording(o), std::invalid_argument);
  o = {};
  o.pivot = 1.5;
  EXPECT_THROW(generate_fish_recording(o), std::invalid_argument);
  o = {};
  o.lookahead = std::nan("");
  EXPECT_THROW(generate_fish_recording(o), std::invalid_argument);
}
