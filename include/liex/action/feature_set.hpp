// Descriptors of many labelled sequences: the reusable front half of every action-recognition
// experiment (the manifest tool liex-actions and any synthetic generator feed it).
//
//   samples[i] = {id, label, subject};  source(i) → the i-th sequence, either measured joint positions
//   (a PoseSequence in the model's joint order, mm, NaN = missing; fitted with fit_pose_track) or
//   poses (a PoseTrack<M>, used as is)
//   → ActionFeatureSet: one descriptor column per usable sequence, the label as an index into
//     `classes` (the labels in order of first appearance over all samples), ids and subjects.
// Sequences the pipeline cannot use (ActionSequenceError: too short, too few usable frames, no
// measured joint) are skipped and listed, or rethrown with skip_unusable = false; any other error
// is rethrown naming the sequence. Sequences are processed in parallel (`threads`); `source` must be
// safe to call concurrently. The result does not depend on the thread count.
#pragma once

#include <algorithm>
#include <charconv>
#include <cstddef>
#include <exception>
#include <functional>
#include <mutex>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "liex/action/action_error.hpp"
#include "liex/action/descriptor.hpp"
#include "liex/action/fit_sequence.hpp"
#include "liex/action/pose_track.hpp"
#include "liex/io/pose_sequence.hpp"
#include "liex/kinematics/kinematic_model.hpp"
#include "liex/util/thread_pool.hpp"

namespace liex {

struct ActionSample {
  std::string id;       ///< names the sequence in messages and outputs (e.g. its file)
  std::string label;
  std::string subject;
};

struct ActionFeatureSet {
  Eigen::MatrixXf features;          ///< D × N, one descriptor per column
  std::vector<int> labels;           ///< class indices into `classes`
  std::vector<std::string> classes;
  std::vector<std::string> ids, subjects;

  int size() const { return static_cast<int>(labels.size()); }
  int dims() const { return static_cast<int>(features.rows()); }

  /// The sequences `index` (same classes).
  ActionFeatureSet subset(const std::vector<int>& index) const {
    ActionFeatureSet s;
    s.classes = classes;
    s.features.resize(features.rows(), static_cast<Eigen::Index>(index.size()));
    for (std::size_t i = 0; i < index.size(); ++i) {
      const auto k = static_cast<std::size_t>(index[i]);
      s.features.col(static_cast<Eigen::Index>(i)) = features.col(index[i]);
      s.labels.push_back(labels[k]);
      s.ids.push_back(ids[k]);
      s.subjects.push_back(subjects[k]);
    }
    return s;
  }
  /// Descriptor rows [begin, begin + count) of every sequence (e.g. the Lie part of a "both" set).
  ActionFeatureSet rows(int begin, int count) const {
    if (begin < 0 || count < 0 || begin + count > dims())
      throw std::invalid_argument("ActionFeatureSet::rows: rows [" + std::to_string(begin) + ", " +
                                  std::to_string(begin + count) + ") outside " + std::to_string(dims()));
    ActionFeatureSet s;
    s.features = features.middleRows(begin, count);
    s.labels = labels;
    s.classes = classes;
    s.ids = ids;
    s.subjects = subjects;
    return s;
  }
};

struct SkippedSequence {
  std::string id;
  std::string reason;
};

template <class S = double>
struct ActionExtractionOptions {
  ActionDescriptorOptions descriptor;
  TrackFitOptions<S> fit;
  int threads = 0;             ///< 0 = all hardware threads
  bool skip_unusable = true;   ///< false: an unusable sequence throws
  /// Called after each sequence with (done, total), under a lock (never concurrently).
  std::function<void(int, int)> progress;
};

/// Whether two subject names are the same subject: equal text, or both integers of equal value
/// ("01" = "1").
inline bool same_subject(const std::string& a, const std::string& b) {
  if (a == b) return true;
  auto as_int = [](const std::string& s, long long& v) {
    const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
    return r.ec == std::errc() && r.ptr == s.data() + s.size() && !s.empty();
  };
  long long x = 0, y = 0;
  return as_int(a, x) && as_int(b, y) && x == y;
}

/// Splits by subject: sequences of a subject in `train_subjects` → first, the others → second.
inline std::pair<ActionFeatureSet, ActionFeatureSet> split_by_subject(const ActionFeatureSet& set,
                                                                      const std::vector<std::string>& train_subjects) {
  std::vector<int> tr, te;
  for (int i = 0; i < set.size(); ++i) {
    const std::string& s = set.subjects[static_cast<std::size_t>(i)];
    const bool train = std::any_of(train_subjects.begin(), train_subjects.end(),
                                   [&](const std::string& t) { return same_subject(s, t); });
    (train ? tr : te).push_back(i);
  }
  return {set.subset(tr), set.subset(te)};
}

/// Descriptors of `samples` (see the header comment). `skipped` receives the unusable sequences and
/// `fit_reports` (when given) one report per sample (default-constructed for pose-track sources).
template <KinematicModel M, class Source>
ActionFeatureSet extract_action_features(const M& model, const std::vector<ActionSample>& samples, Source&& source,
                                         ActionFeatureKind kind,
                                         const ActionExtractionOptions<typename M::Scalar>& options = {},
                                         std::vector<SkippedSequence>* skipped = nullptr,
                                         std::vector<TrackFitReport>* fit_reports = nullptr) {
  const int n = static_cast<int>(samples.size());
  ActionFeatureSet set;
  for (const auto& s : samples)
    if (std::find(set.classes.begin(), set.classes.end(), s.label) == set.classes.end()) set.classes.push_back(s.label);

  const ActionDescriptor<M> prototype(model, options.descriptor);  // validates the options once
  const int dims = prototype.dims(kind);
  Eigen::MatrixXf all(dims, n);
  enum class Status { ok, unusable, failed };
  std::vector<Status> status(static_cast<std::size_t>(n), Status::ok);
  std::vector<std::string> message(static_cast<std::size_t>(n));
  std::vector<TrackFitReport> reports(static_cast<std::size_t>(n));
  std::mutex progress_mutex;
  int done = 0;

  ThreadPool pool(options.threads);
  pool.parallel_for(0, n, [&](std::ptrdiff_t ii) {
    const auto i = static_cast<std::size_t>(ii);
    try {
      ActionDescriptor<M> descriptor = prototype;
      auto data = source(static_cast<int>(ii));
      using Data = std::decay_t<decltype(data)>;
      if constexpr (std::is_same_v<Data, PoseTrack<M>>) {
        descriptor.compute(data, kind, all.col(ii));
      } else {
        static_assert(std::is_same_v<Data, PoseSequence>, "source(i) must return a PoseSequence or a PoseTrack<M>");
        const PoseTrack<M> track = fit_pose_track(model, data, options.fit, &reports[i]);
        if (track.size() < data.frames && track.size() < options.descriptor.min_frames)
          throw ActionSequenceError(std::to_string(data.frames) + " frames of which " + std::to_string(track.size()) +
                                    " are usable (a frame needs " + std::to_string(reports[i].min_measured) +
                                    " measured joints), but an action needs at least " +
                                    std::to_string(options.descriptor.min_frames) + " (min_frames)");
        descriptor.compute(track, kind, all.col(ii));
      }
    } catch (const ActionSequenceError& e) {
      status[i] = options.skip_unusable ? Status::unusable : Status::failed;
      message[i] = e.what();
    } catch (const std::exception& e) {
      status[i] = Status::failed;
      message[i] = e.what();
    }
    if (options.progress) {
      const std::lock_guard<std::mutex> lock(progress_mutex);
      options.progress(++done, n);
    }
  });

  for (int i = 0; i < n; ++i)
    if (status[static_cast<std::size_t>(i)] == Status::failed)
      throw std::runtime_error("action sequence '" + samples[static_cast<std::size_t>(i)].id +
                               "': " + message[static_cast<std::size_t>(i)]);
  std::vector<int> keep;
  for (int i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    if (status[k] == Status::unusable) {
      if (skipped) skipped->push_back({samples[k].id, message[k]});
      continue;
    }
    keep.push_back(i);
  }
  set.features.resize(dims, static_cast<Eigen::Index>(keep.size()));
  for (std::size_t c = 0; c < keep.size(); ++c) {
    const auto k = static_cast<std::size_t>(keep[c]);
    set.features.col(static_cast<Eigen::Index>(c)) = all.col(keep[c]);
    set.labels.push_back(static_cast<int>(std::find(set.classes.begin(), set.classes.end(), samples[k].label) -
                                          set.classes.begin()));
    set.ids.push_back(samples[k].id);
    set.subjects.push_back(samples[k].subject);
  }
  if (fit_reports) *fit_reports = std::move(reports);
  return set;
}

}  // namespace liex
