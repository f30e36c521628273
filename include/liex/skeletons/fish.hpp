// The zebrafish skeleton of the paper: 21 joints in one chain along the midline, 25 DoF.
//
//   joint 0  head (base), 6 DoF (full SE(3))
//   joints 1..19  spine_1 .. spine_19, 1 DoF each: yaw (∂3, rotation about z = in-plane bend in the
//                 top view; z points toward the camera)
//   joint 20 tail_tip, end effector, 0 DoF
// All 20 bones are equal: 1.5 mm at scale 1, so the fish is 30 mm from head to tail tip (an adult
// zebrafish's spine). The home pose is straight along +y from the head at the origin.
// Real data (bii/fish/S*.txt) is in undocumented units: 20 bones = 1732 units, so one unit is
// fish_units_to_mm = 30/1732 mm. See docs/skeletons.md.
#pragma once

#include <array>
#include <string_view>

#include "liex/kinematics/dof_mask.hpp"
#include "liex/kinematics/pose.hpp"
#include "liex/kinematics/skeleton.hpp"

namespace liex {

struct FishTopology {
  static constexpr std::string_view skeleton_name = "fish";
  static constexpr int num_joints = 21;
  static constexpr int num_dofs = 25;
  static constexpr double bone_length_mm = 1.5;

  static constexpr std::array<int, num_joints> parents = [] {
    std::array<int, num_joints> p{};
    for (int j = 0; j < num_joints; ++j) p[static_cast<std::size_t>(j)] = j - 1;
    return p;
  }();
  static constexpr std::array<DofMask, num_joints> dofs = [] {
    std::array<DofMask, num_joints> d{};
    d[0] = dof::full;
    for (std::size_t j = 1; j + 1 < d.size(); ++j) d[j] = dof::yaw;
    d[num_joints - 1] = dof::fixed;
    return d;
  }();
  static constexpr std::array<std::string_view, num_joints> names{
      "head",     "spine_1",  "spine_2",  "spine_3",  "spine_4",  "spine_5",  "spine_6",
      "spine_7",  "spine_8",  "spine_9",  "spine_10", "spine_11", "spine_12", "spine_13",
      "spine_14", "spine_15", "spine_16", "spine_17", "spine_18", "spine_19", "tail_tip"};
  static constexpr std::array<std::array<double, 3>, num_joints> offsets = [] {
    std::array<std::array<double, 3>, num_joints> o{};
    for (std::size_t j = 1; j < o.size(); ++j) o[j] = {0.0, bone_length_mm, 0.0};
    return o;
  }();
};

template <class S = double>
using FishSkeletonT = Skeleton<FishTopology, S>;
using FishSkeleton = FishSkeletonT<double>;
template <class S = double>
using FishPoseT = Pose<FishTopology, S>;
using FishPose = FishPoseT<double>;

/// Millimetres per unit of the bii/fish data files (the fish is 30 mm = 1732 units long).
inline constexpr double fish_units_to_mm = 30.0 / 1732.0;

static_assert(FishTopology::num_joints == 21 && count_dofs<FishTopology>() == 25, "fish: 21 joints, 25 DoF");

}  // namespace liex
