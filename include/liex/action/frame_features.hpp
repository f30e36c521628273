// Per-frame action features (paper, "Action Recognition Features"), computed from the joint frames
// of a (resampled) pose track. Frame k, joint j: F_j(k) = frame_j in world coordinates (forward
// kinematics), L_j(k) = frame_parent(j)⁻¹·frame_j = T(s·offset_j)·exp(θ̂_j) its transform from the
// previous joint. "From this frame to the next" is the body-frame motion F_j(k)⁻¹·F_j(k+1); the last
// frame, which has no next one, repeats the motion into it (F_j(T−2)⁻¹·F_j(T−1)).
//
// Full Lie form (any KinematicModel; 12·J values per frame):
//   [0, 6)    base (joint 0) frame-to-frame twist   log(F_0(k)⁻¹ F_0(k+1))          ξ = (ω, ν)
//   [6, 9)    base location                          translation of F_0(k)           (mm)
//   [9, 12)   base orientation                       log of the rotation of F_0(k)   (rotation vector)
//   then for every joint j = 1 … J−1, 12 values:
//             previous joint → joint twist           log(L_j(k))
//             frame-to-frame twist                   log(F_j(k)⁻¹ F_j(k+1))
// Compact Lie form (the paper's fish form; CompactLieForm): the base frame-to-frame twist, then for
// every joint group the mean over its joints of one twist per joint (default the previous joint →
// joint twist) — 6·(1 + groups) values per frame; fish: 6 + 6 + 6 = 18.
// Joint-position form: the 3·J joint positions (frame origins, mm) per frame.
//
// Invariance: every twist above is unchanged when one rigid motion A is applied to all frames of the
// sequence (F → A·F: (A F)⁻¹(A F') = F⁻¹F', and L does not involve the world at all); only the base
// location and orientation (and the joint positions) see A.
#pragma once

#include <cstddef>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "liex/kinematics/forward_kinematics.hpp"
#include "liex/kinematics/kinematic_model.hpp"
#include "liex/lie/se3.hpp"

namespace liex {

/// Which twist of a joint the compact form averages over a group.
enum class GroupTwist {
  relative,  ///< previous joint → joint, log(L_j)
  temporal,  ///< frame to frame, log(F_j(k)⁻¹ F_j(k+1))
};

/// The compact Lie form: base frame-to-frame twist + the mean twist of each joint group.
struct CompactLieForm {
  std::vector<std::vector<int>> groups;  ///< 0-based joint indices (skeleton order), none of them the base
  GroupTwist twist = GroupTwist::relative;

  /// The paper's fish form: joints 2–10 and 11–21 (1-based, joint 1 = the head / base), i.e. indices
  /// 1…9 and 10…20 of the 21-joint fish. 7 segments × (mean, std) × (6 + 6 + 6) = 252 dimensions.
  static CompactLieForm fish() {
    CompactLieForm f;
    f.groups.resize(2);
    for (int j = 1; j <= 9; ++j) f.groups[0].push_back(j);
    for (int j = 10; j <= 20; ++j) f.groups[1].push_back(j);
    return f;
  }

  /// Throws std::invalid_argument unless every group is non-empty and holds joints 1 … J−1.
  void validate(int num_joints) const {
    if (groups.empty()) throw std::invalid_argument("compact Lie form: no joint groups");
    for (std::size_t g = 0; g < groups.size(); ++g) {
      if (groups[g].empty()) throw std::invalid_argument("compact Lie form: group " + std::to_string(g + 1) + " is empty");
      for (int j : groups[g])
        if (j < 1 || j >= num_joints)
          throw std::invalid_argument("compact Lie form: group " + std::to_string(g + 1) + " names joint index " +
                                      std::to_string(j) + "; joints 1.." + std::to_string(num_joints - 1) +
                                      " are allowed (0 is the base)");
    }
  }
};

/// Per-frame size of the Lie features: 12·J (full) or 6·(1 + groups) (compact).
template <KinematicModel M>
int lie_frame_dims(const M& model, const std::optional<CompactLieForm>& compact = std::nullopt) {
  return compact ? 6 * (1 + static_cast<int>(compact->groups.size())) : 12 * model.num_joints();
}

/// Per-frame size of the joint-position features: 3·J.
template <KinematicModel M>
int joint_frame_dims(const M& model) {
  return 3 * model.num_joints();
}

/// Joint frames F_j(k) and local transforms L_j(k) of a run of poses, stored frame-major
/// (index k·J + j). The buffers are reused: no allocation once sized.
template <KinematicModel M>
struct TrackFrames {
  using S = typename M::Scalar;
  int frames = 0, joints = 0;
  std::vector<SE3<S>> world, local;

  const SE3<S>& F(int k, int j) const { return world[idx(k, j)]; }
  const SE3<S>& L(int k, int j) const { return local[idx(k, j)]; }
  std::size_t idx(int k, int j) const { return static_cast<std::size_t>(k) * static_cast<std::size_t>(joints) + static_cast<std::size_t>(j); }

  /// Forward kinematics of every pose (params[k] at scale scales[k]).
  template <class ParamsVec, class ScaleVec>
  void compute(const M& model, const ParamsVec& params, const ScaleVec& scales) {
    frames = static_cast<int>(params.size());
    joints = model.num_joints();
    world.resize(static_cast<std::size_t>(frames) * static_cast<std::size_t>(joints));
    local.resize(world.size());
    for (int k = 0; k < frames; ++k) {
      const auto& p = params[static_cast<std::size_t>(k)];
      const S s = scales[static_cast<std::size_t>(k)];
      for (int j = 0; j < joints; ++j) {
        const SE3<S> l = kinematics_detail::local_transform(model, p, j, s);
        const int par = model.parent(j);
        local[idx(k, j)] = l;
        world[idx(k, j)] = par < 0 ? l : world[idx(k, par)] * l;
      }
    }
  }

  /// log(F_j(k)⁻¹ F_j(k+1)), the last frame repeating the motion into it.
  Twist<S> temporal_twist(int k, int j) const {
    const int a = frames < 2 ? 0 : (k + 1 < frames ? k : frames - 2);
    const int b = frames < 2 ? 0 : a + 1;
    return (F(a, j).inverse() * F(b, j)).log();
  }
};

/// Full or compact Lie features (see the header comment) into `out` (lie_frame_dims × frames).
template <KinematicModel M, class Derived>
void lie_frame_features(const M& model, const TrackFrames<M>& tf, const std::optional<CompactLieForm>& compact,
                        Eigen::MatrixBase<Derived>& out) {
  using S = typename M::Scalar;
  const int nj = model.num_joints();
  if (out.rows() != lie_frame_dims(model, compact) || out.cols() != tf.frames)
    throw std::invalid_argument("lie_frame_features: output is " + std::to_string(out.rows()) + " × " +
                                std::to_string(out.cols()) + ", expected " + std::to_string(lie_frame_dims(model, compact)) +
                                " × " + std::to_string(tf.frames));
  for (int k = 0; k < tf.frames; ++k) {
    auto col = out.col(k);
    col.template segment<6>(0) = tf.temporal_twist(k, 0).template cast<typename Derived::Scalar>();
    if (!compact) {
      const SE3<S>& base = tf.F(k, 0);
      col.template segment<3>(6) = base.translation().template cast<typename Derived::Scalar>();
      col.template segment<3>(9) = base.so3().log().template cast<typename Derived::Scalar>();
      for (int j = 1; j < nj; ++j) {
        col.template segment<6>(12 * j) = tf.L(k, j).log().template cast<typename Derived::Scalar>();
        col.template segment<6>(12 * j + 6) = tf.temporal_twist(k, j).template cast<typename Derived::Scalar>();
      }
      continue;
    }
    for (std::size_t g = 0; g < compact->groups.size(); ++g) {
      Twist<S> sum = Twist<S>::Zero();
      for (int j : compact->groups[g])
        sum += compact->twist == GroupTwist::relative ? tf.L(k, j).log() : tf.temporal_twist(k, j);
      col.template segment<6>(6 * (1 + static_cast<Eigen::Index>(g))) =
          (sum / S(static_cast<double>(compact->groups[g].size()))).template cast<typename Derived::Scalar>();
    }
  }
}

/// Joint positions (3·J × frames): rows 3j … 3j+2 are joint j's x, y, z.
template <KinematicModel M, class Derived>
void joint_frame_features(const M& model, const TrackFrames<M>& tf, Eigen::MatrixBase<Derived>& out) {
  const int nj = model.num_joints();
  if (out.rows() != 3 * nj || out.cols() != tf.frames)
    throw std::invalid_argument("joint_frame_features: output has the wrong shape");
  for (int k = 0; k < tf.frames; ++k)
    for (int j = 0; j < nj; ++j)
      out.col(k).template segment<3>(3 * j) = tf.F(k, j).translation().template cast<typename Derived::Scalar>();
}

}  // namespace liex
