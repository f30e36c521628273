// ActionDescriptor<M>: the fixed-length action descriptor of a pose sequence (paper, "Action
// Recognition Features"), for any KinematicModel (compile-time Skeleton or RuntimeSkeleton).
//
// Pipeline: pose track (≥ min_frames frames; estimated poses, or measured joints fitted with
// fit_pose_track) → resampled to `frames` = 32 frames on the joints' groups (resample.hpp) →
// forward kinematics → per-frame features (frame_features.hpp) → temporal pyramid {4, 2, 1}
// (7 segments, mean + std per segment; temporal_pyramid.hpp).
//
//   kind      per-frame D             descriptor                        fish (J = 21)
//   lie       12·J (full form)        14·D = 168·J                      3528
//             6·(1+G) (compact form)  14·6·(1+G)                        252 (G = 2, CompactLieForm::fish)
//   joints    3·J positions           14·3·J + 6 = 42·J + 6             888
//   both      lie then joints, concatenated
// The joint-position descriptor ends with 6 sequence-level values: the mean base location (3, mm)
// and the rotation vector of the Karcher mean of the base orientations (3) over the resampled
// frames. The paper gives only the totals (252, 888); docs/actions.md shows how they decompose.
//
// An ActionDescriptor owns scratch buffers (compute is not const): use one per thread. After the
// first call of a given track length nothing is allocated.
#pragma once

#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "liex/action/action_error.hpp"
#include "liex/action/frame_features.hpp"
#include "liex/action/pose_track.hpp"
#include "liex/action/resample.hpp"
#include "liex/action/temporal_pyramid.hpp"
#include "liex/kinematics/kinematic_model.hpp"
#include "liex/lie/mean.hpp"

namespace liex {

enum class ActionFeatureKind { lie, joints, both };

inline std::string_view to_string(ActionFeatureKind k) {
  switch (k) {
    case ActionFeatureKind::lie: return "lie";
    case ActionFeatureKind::joints: return "joints";
    case ActionFeatureKind::both: return "both";
  }
  return "?";
}

/// "lie", "joints" or "both"; throws std::invalid_argument otherwise.
inline ActionFeatureKind parse_action_feature_kind(std::string_view s) {
  if (s == "lie") return ActionFeatureKind::lie;
  if (s == "joints") return ActionFeatureKind::joints;
  if (s == "both") return ActionFeatureKind::both;
  throw std::invalid_argument("unknown action feature kind '" + std::string(s) + "' (expected lie, joints or both)");
}

struct ActionDescriptorOptions {
  int frames = 32;                     ///< every sequence is resampled to this many frames
  std::vector<int> levels{4, 2, 1};    ///< temporal pyramid levels
  int min_frames = 7;                  ///< shorter tracks throw ActionSequenceError (paper: 7–135 frames)
  std::optional<CompactLieForm> compact;  ///< set: compact Lie form (e.g. CompactLieForm::fish()); unset: full
};

/// Sequence-level values appended to the joint-position descriptor (mean base location, mean base
/// orientation).
inline constexpr int joint_sequence_dims = 6;

template <KinematicModel M>
class ActionDescriptor {
 public:
  using S = typename M::Scalar;

  explicit ActionDescriptor(const M& model, ActionDescriptorOptions options = {})
      : model_(model), options_(std::move(options)) {
    if (options_.frames < 2) throw std::invalid_argument("ActionDescriptor: frames must be ≥ 2");
    if (options_.min_frames < 1) throw std::invalid_argument("ActionDescriptor: min_frames must be ≥ 1");
    segments_ = pyramid_segments(options_.frames, options_.levels);
    if (options_.compact) options_.compact->validate(model_.num_joints());
    lie_frames_.setZero(liex::lie_frame_dims(model_, options_.compact), options_.frames);
    joint_frames_.setZero(liex::joint_frame_dims(model_), options_.frames);
    base_rotations_.resize(static_cast<std::size_t>(options_.frames));
  }

  const M& model() const { return model_; }
  const ActionDescriptorOptions& options() const { return options_; }
  const std::vector<PyramidSegment>& segments() const { return segments_; }

  int lie_frame_dims() const { return static_cast<int>(lie_frames_.rows()); }
  int joint_frame_dims() const { return static_cast<int>(joint_frames_.rows()); }
  int lie_dims() const { return 2 * lie_frame_dims() * static_cast<int>(segments_.size()); }
  int joint_dims() const { return 2 * joint_frame_dims() * static_cast<int>(segments_.size()) + joint_sequence_dims; }
  int dims(ActionFeatureKind kind) const {
    switch (kind) {
      case ActionFeatureKind::lie: return lie_dims();
      case ActionFeatureKind::joints: return joint_dims();
      case ActionFeatureKind::both: return lie_dims() + joint_dims();
    }
    return 0;
  }

  /// The descriptor of `track` into `out` (dims(kind) entries). Throws ActionSequenceError when the
  /// track has fewer than min_frames frames or is invalid (validate_track).
  void compute(const PoseTrack<M>& track, ActionFeatureKind kind, Eigen::Ref<Eigen::VectorXf> out) {
    if (out.size() != dims(kind))
      throw std::invalid_argument("ActionDescriptor::compute: output has " + std::to_string(out.size()) +
                                  " entries, expected " + std::to_string(dims(kind)));
    if (track.size() < options_.min_frames)
      throw ActionSequenceError(std::to_string(track.size()) + " frame" + (track.size() == 1 ? "" : "s") +
                                ", but an action needs at least " + std::to_string(options_.min_frames) +
                                " (min_frames)");
    resample_track(model_, track, options_.frames, resampled_);
    frames_.compute(model_, resampled_.params, resampled_.scales);
    const std::span<const PyramidSegment> segs(segments_);
    if (kind == ActionFeatureKind::lie || kind == ActionFeatureKind::both) {
      lie_frame_features(model_, frames_, options_.compact, lie_frames_);
      auto head = out.head(lie_dims());
      temporal_pyramid(lie_frames_, segs, head);
    }
    if (kind == ActionFeatureKind::joints || kind == ActionFeatureKind::both) {
      joint_frame_features(model_, frames_, joint_frames_);
      auto tail = out.tail(joint_dims());
      auto pyr = tail.head(joint_dims() - joint_sequence_dims);
      temporal_pyramid(joint_frames_, segs, pyr);
      Eigen::Matrix<S, 3, 1> loc = Eigen::Matrix<S, 3, 1>::Zero();
      for (int k = 0; k < options_.frames; ++k) {
        loc += frames_.F(k, 0).translation();
        base_rotations_[static_cast<std::size_t>(k)] = frames_.F(k, 0).so3();
      }
      loc /= S(options_.frames);
      const SO3<S> mean_rot = karcher_mean<SO3<S>>(std::span<const SO3<S>>(base_rotations_));
      tail.template segment<3>(joint_dims() - 6) = loc.template cast<float>();
      tail.template segment<3>(joint_dims() - 3) = mean_rot.log().template cast<float>();
    }
  }

  Eigen::VectorXf compute(const PoseTrack<M>& track, ActionFeatureKind kind) {
    Eigen::VectorXf v(dims(kind));
    compute(track, kind, v);
    return v;
  }

  /// After compute(): the resampled track, its joint frames and the per-frame feature matrices
  /// (D × frames; joint_frames only for kinds that include joints).
  const PoseTrack<M>& resampled() const { return resampled_; }
  const TrackFrames<M>& track_frames() const { return frames_; }
  const Eigen::MatrixXd& lie_frames() const { return lie_frames_; }
  const Eigen::MatrixXd& joint_frames() const { return joint_frames_; }

 private:
  M model_;
  ActionDescriptorOptions options_;
  std::vector<PyramidSegment> segments_;
  PoseTrack<M> resampled_;
  TrackFrames<M> frames_;
  Eigen::MatrixXd lie_frames_, joint_frames_;
  std::vector<SO3<S>> base_rotations_;
};

}  // namespace liex
