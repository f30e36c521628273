// The hand skeleton of the paper: 23 joints, 26 DoF; five finger chains share the palm (base).
//
//   0 palm (base, 6 DoF)        1 wrist_1, 2 wrist_2 (fixed to the palm; wrist_1 on the thumb side)
//   3 thumb_cmc  4 thumb_mcp  5 thumb_ip  6 thumb_tip
//   7 index_mcp  8 index_pip  9 index_dip 10 index_tip
//  11 middle_mcp 12 middle_pip 13 middle_dip 14 middle_tip
//  15 ring_mcp  16 ring_pip  17 ring_dip  18 ring_tip
//  19 pinky_mcp 20 pinky_pip 21 pinky_dip 22 pinky_tip
// Finger roots (cmc / mcp, parent: palm): yaw_pitch (∂1 flexion toward the palm + ∂3 abduction); the
// next two joints pitch (∂1); tips fixed. The renderer relies on this order.
//
// Home pose: a flat hand, palm at the origin, fingers (and the thumb) straight along +y, the palm side
// facing +z (so positive ∂1 flexes toward the palm), thumb on the −x side. That is the chirality of
// the NYU labels: fitting the 200 NYU ground-truth frames gives positive mean flexion (toward the
// palm) and a palm facing the camera, where the mirror-image layout needs hyperextended fingers.
// Proportions (mm) are medians over the 200 NYU ground-truth frames
// (nyu/nyu_test_groundtruth_label_first200.txt, back-projected with the community intrinsics):
// palm → wrist points 81.3 with 35.3 between them; the five roots placed in the palm plane by a
// least-squares embedding of the median distances palm/wrist_1/wrist_2/root–root (residual ≈ 1 mm);
// root → tip lengths split 0.5 : 0.3 : 0.2 into the proximal, middle and distal phalanges, and thumb
// mcp → ip, ip → tip (NYU R1 → R2 → tip); these use the largest distance over the 200 frames (index
// 51.3, middle 57.2, ring 50.4, pinky 43.5; thumb 50.4 and 24.7; the medians are only 0.1–0.7 mm
// shorter) so that no labelled tip lies beyond the straight finger's reach (an IK singularity);
// thumb metacarpal (cmc → mcp) 40 mm, a typical adult value (NYU has no cmc point).
// See docs/skeletons.md.
#pragma once

#include <array>
#include <string_view>

#include "liex/kinematics/dof_mask.hpp"
#include "liex/kinematics/pose.hpp"
#include "liex/kinematics/skeleton.hpp"

namespace liex {

struct HandTopology {
  static constexpr std::string_view skeleton_name = "hand";
  static constexpr int num_joints = 23;
  static constexpr int num_dofs = 26;
  static constexpr std::array<int, num_joints> parents{-1, 0, 0,            //
                                                       0, 3, 4, 5,          // thumb
                                                       0, 7, 8, 9,          // index
                                                       0, 11, 12, 13,       // middle
                                                       0, 15, 16, 17,       // ring
                                                       0, 19, 20, 21};      // pinky
  static constexpr std::array<DofMask, num_joints> dofs{
      dof::full,      dof::fixed, dof::fixed,                            //
      dof::yaw_pitch, dof::pitch, dof::pitch, dof::fixed,               //
      dof::yaw_pitch, dof::pitch, dof::pitch, dof::fixed,               //
      dof::yaw_pitch, dof::pitch, dof::pitch, dof::fixed,               //
      dof::yaw_pitch, dof::pitch, dof::pitch, dof::fixed,               //
      dof::yaw_pitch, dof::pitch, dof::pitch, dof::fixed};
  static constexpr std::array<std::string_view, num_joints> names{
      "palm",       "wrist_1",    "wrist_2",                                   //
      "thumb_cmc",  "thumb_mcp",  "thumb_ip",   "thumb_tip",                   //
      "index_mcp",  "index_pip",  "index_dip",  "index_tip",                   //
      "middle_mcp", "middle_pip", "middle_dip", "middle_tip",                  //
      "ring_mcp",   "ring_pip",   "ring_dip",   "ring_tip",                    //
      "pinky_mcp",  "pinky_pip",  "pinky_dip",  "pinky_tip"};
  static constexpr std::array<std::array<double, 3>, num_joints> offsets{{
      {0.0, 0.0, 0.0},      {-17.7, -79.4, 0.0},  {17.7, -79.4, 0.0},                         //
      {-62.5, -50.8, 0.0},   {0.0, 40.0, 0.0},    {0.0, 50.4, 0.0},    {0.0, 24.7, 0.0},       // thumb
      {-36.4, 67.7, 0.0},    {0.0, 25.7, 0.0},    {0.0, 15.4, 0.0},    {0.0, 10.3, 0.0},       // index
      {-2.6, 80.2, 0.0},     {0.0, 28.6, 0.0},    {0.0, 17.2, 0.0},    {0.0, 11.4, 0.0},       // middle
      {25.7, 68.8, 0.0},   {0.0, 25.2, 0.0},    {0.0, 15.1, 0.0},    {0.0, 10.1, 0.0},       // ring
      {50.3, 45.4, 0.0},   {0.0, 21.8, 0.0},    {0.0, 13.1, 0.0},    {0.0, 8.7, 0.0}}};      // pinky

  /// The NYU 14-joint evaluation order (pinky tip, pinky root, ring tip, ring root, middle tip,
  /// middle root, index tip, index root, thumb tip, thumb R2, thumb R1, wrist 2, wrist 1, palm) as
  /// indices of this skeleton (thumb R1 = thumb_mcp, R2 = thumb_ip; finger roots = mcp).
  static constexpr std::array<int, 14> nyu14{22, 19, 18, 15, 14, 11, 10, 7, 6, 5, 4, 2, 1, 0};
  static constexpr std::array<std::string_view, 14> nyu14_names{
      "pinky tip",   "pinky root", "ring tip", "ring root", "middle tip", "middle root", "index tip",
      "index root",  "thumb tip",  "thumb R2", "thumb R1",  "wrist 2",    "wrist 1",     "palm"};
};

template <class S = double>
using HandSkeletonT = Skeleton<HandTopology, S>;
using HandSkeleton = HandSkeletonT<double>;
template <class S = double>
using HandPoseT = Pose<HandTopology, S>;
using HandPose = HandPoseT<double>;

static_assert(HandTopology::num_joints == 23 && count_dofs<HandTopology>() == 26, "hand: 23 joints, 26 DoF");

}  // namespace liex
