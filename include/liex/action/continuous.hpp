// Continuous labelling of long recordings (beyond the paper; what behaviour labs need): a sliding
// window turns a long pose track into per-frame class probabilities; a threshold, a stitch gap and a
// minimum bout length turn those into bouts; CSV writers for the bouts and the per-frame labels.
//
// Sliding window (label_frames): windows of `window` frames (default 32 = 0.64 s at 50 FPS, the
// length every action is resampled to) start every `stride` frames (default 4) from frame 0; a last
// window ending at the last frame is added when the stride does not reach it, so every frame is
// covered. Each window is one action sequence for ActionDescriptor + R_a; a frame's probabilities
// are the mean of the probability vectors of all windows that contain it (uniform weights, or Hann
// weights centred on each window with `centre_weighted`). A track shorter than the window is one
// window. Windows are independent, so the result does not depend on the thread count.
//
// Bouts (extract_bouts), in this order:
//   1. frame label = argmax class when its probability ≥ threshold, else unlabelled (−1);
//   2. runs of one label are bouts;
//   3. stitching: a bout whose label equals that of an earlier bout ending at most `stitch_gap`
//      frames before it is merged with it, absorbing whatever lies in the gap (unlabelled frames or
//      short bouts of other labels: flicker);
//   4. bouts shorter than `min_bout` frames are dropped (their frames become unlabelled);
//   mean_probability = mean over the bout's frames of its label's probability.
// Frames are 0-based; end_frame is inclusive.
//
// Training a window classifier (window_training_set): R_a trained on whole segmented actions sees
// every action from its start to its end; a window of a long recording sees parts of actions and
// their transitions. window_training_set cuts the same windows from labelled recordings (labelled
// by their centre frame), so R_a can be trained on what it will be shown.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "liex/action/classifier.hpp"
#include "liex/action/descriptor.hpp"
#include "liex/action/feature_set.hpp"
#include "liex/action/metrics.hpp"
#include "liex/action/pose_track.hpp"
#include "liex/kinematics/kinematic_model.hpp"
#include "liex/learn/dense_features.hpp"
#include "liex/util/thread_pool.hpp"

namespace liex {

struct SlidingWindowOptions {
  int window = 32;               ///< frames per window
  int stride = 4;                ///< frames between window starts
  bool centre_weighted = false;  ///< Hann weights instead of uniform ones
  ActionFeatureKind kind = ActionFeatureKind::lie;
  ActionDescriptorOptions descriptor;  ///< must match what the classifier was trained on
  int threads = 0;
};

/// Window start frames for a track of `frames` frames (see the header comment).
inline std::vector<int> window_starts(int frames, int window, int stride) {
  if (window < 1 || stride < 1) throw std::invalid_argument("sliding window: window and stride must be ≥ 1");
  std::vector<int> s;
  if (frames <= window) {
    if (frames > 0) s.push_back(0);
    return s;
  }
  for (int b = 0; b + window <= frames; b += stride) s.push_back(b);
  if (s.back() + window < frames) s.push_back(frames - window);
  return s;
}

/// Per-frame class probabilities (num_classes × frames) of `track` under R_a.
template <KinematicModel M>
Eigen::MatrixXf label_frames(const M& model, const PoseTrack<M>& track, const ActionClassifier& classifier,
                             const SlidingWindowOptions& o = {}) {
  validate_track(model, track);
  const int n = track.size();
  const int w = std::min(o.window, n);
  const std::vector<int> starts = window_starts(n, o.window, o.stride);
  const ActionDescriptor<M> prototype(model, o.descriptor);
  if (prototype.dims(o.kind) != classifier.dims())
    throw std::invalid_argument("label_frames: the descriptor has " + std::to_string(prototype.dims(o.kind)) +
                                " dimensions, the classifier was trained on " + std::to_string(classifier.dims()));
  if (w < o.descriptor.min_frames)
    throw ActionSequenceError("continuous labelling: the track has " + std::to_string(n) + " frames, fewer than " +
                              std::to_string(o.descriptor.min_frames) + " (min_frames)");
  const int k = classifier.num_classes();
  const auto nw = static_cast<std::ptrdiff_t>(starts.size());
  Eigen::MatrixXf window_p(k, nw);
  // Blocks of windows, one descriptor and one window track per block (no allocation per window).
  const std::ptrdiff_t block = 16, blocks = (nw + block - 1) / block;
  ThreadPool pool(o.threads);
  pool.parallel_for(0, blocks, [&](std::ptrdiff_t b) {
    ActionDescriptor<M> desc = prototype;
    PoseTrack<M> sub;
    sub.reserve(static_cast<std::size_t>(w));
    Eigen::VectorXf x(prototype.dims(o.kind));
    for (std::ptrdiff_t i = b * block; i < std::min(nw, (b + 1) * block); ++i) {
      const auto s = static_cast<std::size_t>(starts[static_cast<std::size_t>(i)]);
      sub.clear();
      for (std::size_t f = s; f < s + static_cast<std::size_t>(w); ++f)
        sub.push_back(track.params[f], track.scales[f], track.times[f]);
      desc.compute(sub, o.kind, x);
      classifier.forest().predict_proba(learn::DenseFeatureSpace::evaluator(x), window_p.col(i).data());
    }
  });
  Eigen::MatrixXf p = Eigen::MatrixXf::Zero(k, n);
  Eigen::VectorXf weight = Eigen::VectorXf::Zero(n);
  for (std::ptrdiff_t i = 0; i < nw; ++i) {
    const int s = starts[static_cast<std::size_t>(i)];
    for (int f = 0; f < w; ++f) {
      const float wt = o.centre_weighted
                           ? static_cast<float>(0.05 + std::sin(std::numbers::pi * (f + 0.5) / w) *
                                                           std::sin(std::numbers::pi * (f + 0.5) / w))
                           : 1.0f;
      p.col(s + f) += wt * window_p.col(i);
      weight(s + f) += wt;
    }
  }
  for (int f = 0; f < n; ++f) p.col(f) /= weight(f);
  return p;
}

/// Training windows for a sliding-window classifier: every window (window_starts with the same
/// window / stride) of each labelled recording, labelled with the class of its centre frame
/// (frame start + window/2). `recordings[r]` has per-frame labels `labels[r]` (indices into
/// `classes`); subjects[r] names its subject. Windows are described in parallel; the result does not
/// depend on the thread count.
template <KinematicModel M>
ActionFeatureSet window_training_set(const M& model, const std::vector<PoseTrack<M>>& recordings,
                                     const std::vector<std::vector<int>>& labels, const std::vector<std::string>& classes,
                                     const std::vector<std::string>& subjects, const SlidingWindowOptions& o) {
  if (labels.size() != recordings.size() || subjects.size() != recordings.size())
    throw std::invalid_argument("window_training_set: recordings, labels and subjects differ in number");
  struct Win {
    std::size_t rec;
    int start;
  };
  std::vector<Win> wins;
  for (std::size_t r = 0; r < recordings.size(); ++r) {
    validate_track(model, recordings[r]);
    if (static_cast<int>(labels[r].size()) != recordings[r].size())
      throw std::invalid_argument("window_training_set: recording " + std::to_string(r) + " has " +
                                  std::to_string(recordings[r].size()) + " frames but " + std::to_string(labels[r].size()) +
                                  " labels");
    if (recordings[r].size() < o.window) continue;
    for (int s : window_starts(recordings[r].size(), o.window, o.stride)) wins.push_back({r, s});
  }
  const ActionDescriptor<M> prototype(model, o.descriptor);
  ActionFeatureSet set;
  set.classes = classes;
  set.features.resize(prototype.dims(o.kind), static_cast<Eigen::Index>(wins.size()));
  set.labels.resize(wins.size());
  set.ids.resize(wins.size());
  set.subjects.resize(wins.size());
  const auto nw = static_cast<std::ptrdiff_t>(wins.size());
  const std::ptrdiff_t block = 16;
  ThreadPool pool(o.threads);
  pool.parallel_for(0, (nw + block - 1) / block, [&](std::ptrdiff_t b) {
    ActionDescriptor<M> desc = prototype;
    PoseTrack<M> sub;
    Eigen::VectorXf x(prototype.dims(o.kind));
    for (std::ptrdiff_t i = b * block; i < std::min(nw, (b + 1) * block); ++i) {
      const Win& w = wins[static_cast<std::size_t>(i)];
      const PoseTrack<M>& t = recordings[w.rec];
      sub.clear();
      for (auto f = static_cast<std::size_t>(w.start); f < static_cast<std::size_t>(w.start + o.window); ++f)
        sub.push_back(t.params[f], t.scales[f], t.times[f]);
      desc.compute(sub, o.kind, x);
      set.features.col(i) = x;
      const auto k = static_cast<std::size_t>(i);
      set.labels[k] = labels[w.rec][static_cast<std::size_t>(w.start + o.window / 2)];
      set.ids[k] = "recording" + std::to_string(w.rec) + "@" + std::to_string(w.start);
      set.subjects[k] = subjects[w.rec];
    }
  });
  return set;
}

struct BoutOptions {
  float threshold = 0.4f;  ///< minimum probability of the argmax class for a frame to be labelled
  int min_bout = 5;        ///< shorter bouts are dropped (frames)
  int stitch_gap = 4;      ///< same-label bouts at most this many frames apart are merged
};

struct Bout {
  int start_frame = 0, end_frame = 0;  ///< inclusive
  int label = 0;
  double mean_probability = 0.0;
  int frames() const { return end_frame - start_frame + 1; }
};

/// Argmax labels, −1 where the best probability is below `threshold`.
inline std::vector<int> threshold_labels(const Eigen::MatrixXf& p, float threshold) {
  std::vector<int> l(static_cast<std::size_t>(p.cols()), -1);
  for (Eigen::Index f = 0; f < p.cols(); ++f) {
    Eigen::Index best = 0;
    const float v = p.col(f).maxCoeff(&best);
    if (v >= threshold) l[static_cast<std::size_t>(f)] = static_cast<int>(best);
  }
  return l;
}

/// Bouts of the per-frame probabilities `p` (classes × frames); see the header comment.
inline std::vector<Bout> extract_bouts(const Eigen::MatrixXf& p, const BoutOptions& o = {}) {
  if (o.min_bout < 1 || o.stitch_gap < 0) throw std::invalid_argument("extract_bouts: min_bout ≥ 1, stitch_gap ≥ 0");
  const std::vector<int> l = threshold_labels(p, o.threshold);
  const int n = static_cast<int>(l.size());
  std::vector<Bout> out;
  for (int f = 0; f < n;) {
    if (l[static_cast<std::size_t>(f)] < 0) {
      ++f;
      continue;
    }
    int e = f;
    while (e + 1 < n && l[static_cast<std::size_t>(e + 1)] == l[static_cast<std::size_t>(f)]) ++e;
    Bout b{f, e, l[static_cast<std::size_t>(f)], 0.0};
    f = e + 1;
    // Stitch with the latest earlier bout of the same label when the gap is short.
    int i = static_cast<int>(out.size()) - 1;
    while (i >= 0 && out[static_cast<std::size_t>(i)].label != b.label &&
           b.start_frame - out[static_cast<std::size_t>(i)].end_frame - 1 <= o.stitch_gap)
      --i;
    if (i >= 0 && out[static_cast<std::size_t>(i)].label == b.label &&
        b.start_frame - out[static_cast<std::size_t>(i)].end_frame - 1 <= o.stitch_gap) {
      out.resize(static_cast<std::size_t>(i) + 1);
      out.back().end_frame = b.end_frame;
    } else {
      out.push_back(b);
    }
  }
  std::vector<Bout> kept;
  for (Bout b : out) {
    if (b.frames() < o.min_bout) continue;
    double s = 0.0;
    for (int f = b.start_frame; f <= b.end_frame; ++f) s += p(b.label, f);
    b.mean_probability = s / b.frames();
    kept.push_back(b);
  }
  return kept;
}

/// Per-frame labels of `bouts` over `frames` frames (−1 outside every bout).
inline std::vector<int> bouts_to_frame_labels(const std::vector<Bout>& bouts, int frames) {
  std::vector<int> l(static_cast<std::size_t>(frames), -1);
  for (const Bout& b : bouts)
    for (int f = std::max(0, b.start_frame); f <= std::min(frames - 1, b.end_frame); ++f)
      l[static_cast<std::size_t>(f)] = b.label;
  return l;
}

namespace continuous_detail {
inline std::string label_name(int l, const std::vector<std::string>& classes) {
  if (l < 0) return "none";
  if (l >= static_cast<int>(classes.size())) throw std::invalid_argument("label " + std::to_string(l) + " has no class name");
  return classes[static_cast<std::size_t>(l)];
}
}  // namespace continuous_detail

/// `start_frame,end_frame,label,mean_probability` (end inclusive, probability with 4 decimals).
inline void write_bouts_csv(const std::filesystem::path& path, const std::vector<Bout>& bouts,
                            const std::vector<std::string>& classes) {
  std::ofstream f(path);
  if (!f) throw std::runtime_error(path.string() + ": cannot open for writing");
  f << "start_frame,end_frame,label,mean_probability\n";
  char buf[64];
  for (const Bout& b : bouts) {
    std::snprintf(buf, sizeof buf, "%.4f", b.mean_probability);
    f << b.start_frame << ',' << b.end_frame << ',' << continuous_detail::label_name(b.label, classes) << ',' << buf << '\n';
  }
  if (!f) throw std::runtime_error(path.string() + ": write failed");
}

/// `frame,label,probability[,truth]`: the final label ("none" when unlabelled), the probability of
/// that label (of the best class when unlabelled) and, when `truth` is given, the true label.
inline void write_frame_labels_csv(const std::filesystem::path& path, const std::vector<int>& labels,
                                   const Eigen::MatrixXf& p, const std::vector<std::string>& classes,
                                   const std::vector<int>* truth = nullptr) {
  if (static_cast<Eigen::Index>(labels.size()) != p.cols() || (truth && truth->size() != labels.size()))
    throw std::invalid_argument(path.string() + ": labels, probabilities and truth differ in length");
  std::ofstream f(path);
  if (!f) throw std::runtime_error(path.string() + ": cannot open for writing");
  f << "frame,label,probability" << (truth ? ",truth" : "") << '\n';
  char buf[64];
  for (std::size_t k = 0; k < labels.size(); ++k) {
    const auto c = static_cast<Eigen::Index>(k);
    const float v = labels[k] >= 0 ? p(labels[k], c) : p.col(c).maxCoeff();
    std::snprintf(buf, sizeof buf, "%.4f", static_cast<double>(v));
    f << k << ',' << continuous_detail::label_name(labels[k], classes) << ',' << buf;
    if (truth) f << ',' << continuous_detail::label_name((*truth)[k], classes);
    f << '\n';
  }
  if (!f) throw std::runtime_error(path.string() + ": write failed");
}

/// Frame-level metrics of `predicted` against `truth` (class indices, −1 = unlabelled, counted as
/// an extra class "none" so that unlabelled frames count as errors).
inline ActionMetrics frame_metrics(const std::vector<int>& truth, const std::vector<int>& predicted,
                                   std::vector<std::string> classes) {
  const int none = static_cast<int>(classes.size());
  classes.push_back("none");
  std::vector<int> t(truth), q(predicted);
  for (int& x : t) x = x < 0 ? none : x;
  for (int& x : q) x = x < 0 ? none : x;
  return compute_action_metrics(t, q, classes);
}

}  // namespace liex
