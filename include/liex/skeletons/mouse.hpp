// The mouse skeleton of the paper (main spine only): 5 joints in one chain, 12 DoF.
//
//   joint 0  base, 6 DoF (full SE(3))
//   joints 1..3  spine_1 .. spine_3, 2 DoF each: yaw (∂3, in-plane) + pitch (∂1, out of plane)
//   joint 4  end, end effector, 0 DoF
// Scale-1 bone lengths are the mean bone lengths (mm) of all 5185 frames of the real data
// bii/mouse/S1–S3 (13.251, 11.350, 12.252, 17.456; proportions 1 : 0.857 : 0.925 : 1.317, which every
// frame keeps to 1e-4; only the overall size varies, fitted as the global scale). Home pose: straight
// along +y from the base at the origin, z toward the camera. See docs/skeletons.md.
#pragma once

#include <array>
#include <string_view>

#include "liex/kinematics/dof_mask.hpp"
#include "liex/kinematics/pose.hpp"
#include "liex/kinematics/skeleton.hpp"

namespace liex {

struct MouseTopology {
  static constexpr std::string_view skeleton_name = "mouse";
  static constexpr int num_joints = 5;
  static constexpr int num_dofs = 12;
  static constexpr std::array<int, num_joints> parents{-1, 0, 1, 2, 3};
  static constexpr std::array<DofMask, num_joints> dofs{dof::full, dof::yaw_pitch, dof::yaw_pitch, dof::yaw_pitch,
                                                         dof::fixed};
  static constexpr std::array<std::string_view, num_joints> names{"base", "spine_1", "spine_2", "spine_3", "end"};
  static constexpr std::array<std::array<double, 3>, num_joints> offsets{
      {{0.0, 0.0, 0.0}, {0.0, 13.251, 0.0}, {0.0, 11.350, 0.0}, {0.0, 12.252, 0.0}, {0.0, 17.456, 0.0}}};
};

template <class S = double>
using MouseSkeletonT = Skeleton<MouseTopology, S>;
using MouseSkeleton = MouseSkeletonT<double>;
template <class S = double>
using MousePoseT = Pose<MouseTopology, S>;
using MousePose = MousePoseT<double>;

static_assert(MouseTopology::num_joints == 5 && count_dofs<MouseTopology>() == 12, "mouse: 5 joints, 12 DoF");

}  // namespace liex
