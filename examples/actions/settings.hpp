// liex-actions' settings and the helpers its modes share (examples/actions.cpp).
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include <liex/action.hpp>
#include <liex/action/continuous.hpp>
#include <liex/action/fish_actions.hpp>
#include <liex/action/fish_pipeline.hpp>
#include <liex/action/fish_recording.hpp>
#include <liex/io/pose_sequence.hpp>
#include <liex/kinematics.hpp>

#include "common/cli.hpp"
#include "common/species_pipeline.hpp"

namespace liex_actions {

namespace fs = std::filesystem;
using Model = liex::RuntimeSkeleton<double>;

struct Settings {
  // Convert mode.
  std::string convert, data, labels_file = "actionLabel.txt";
  // Experiment mode.
  std::string manifest, skeleton, unit = "mm", train_subjects, features = "both", json_path, out_dir, mapping;
  std::string compact_groups, group_twist = "relative";
  int frames = 32, min_frames = 7, fit_iterations = 20, threads = 0, repeats = 1;
  bool per_frame_scale = false, quiet = false;
  // --fish-synthetic mode.
  bool fish_synthetic = false;
  std::string fish_noise = "tracker";
  std::string fish_model, fish_pipeline = "estimate";  // --fish-noise pipeline
  int fish_candidates = 0, fish_particles = 200;
  int fish_train = 426, fish_test = 173, fish_max_frames = 135, continuous = 0, window = 32, stride = 4;
  int min_bout = 5, stitch_gap = 4;
  float threshold = 0.4f;
  liex::ActionClassifierParams forest;
};

// The long recording's seed, derived from --seed (a different stream from the sequence set's).
inline std::uint64_t mix_recording_seed(std::uint64_t seed) { return liex::mix_seed(seed ^ 0x636f6e74ULL); }

inline void log(const Settings& st, const std::string& line) {
  if (!st.quiet) std::fprintf(stderr, "[liex-actions] %s\n", line.c_str());
}
// Warnings are printed even with --quiet.
inline void warn(const std::string& line) { std::fprintf(stderr, "[liex-actions] warning: %s\n", line.c_str()); }

inline fs::path resolve_skeleton(const std::string& s) {
  if (fs::exists(s)) return s;
  const fs::path shipped = fs::path(LIEX_DEFAULT_SKELETON_DIR) / (s + ".json");
  if (fs::exists(shipped)) return shipped;
  throw std::invalid_argument("--skeleton: no file '" + s + "' (nor a shipped skeleton " + shipped.string() + ")");
}

// "fish", or joint groups separated by ';', each a ','-list of 0-based joint indices or inclusive
// ranges "a-b" (e.g. "1-9;10-20", the fish's groups).
inline liex::CompactLieForm parse_groups(const std::string& text, const std::string& twist) {
  liex::CompactLieForm f;
  auto split = [](const std::string& s, char sep) {
    std::vector<std::string> parts;
    std::size_t b = 0;
    for (;;) {
      const std::size_t e = s.find(sep, b);
      parts.push_back(s.substr(b, e == std::string::npos ? std::string::npos : e - b));
      if (e == std::string::npos) return parts;
      b = e + 1;
    }
  };
  if (text == "fish") {
    f = liex::CompactLieForm::fish();
  } else {
    for (const std::string& group : split(text, ';')) {
      std::vector<int> joints;
      for (const std::string& item : split(group, ',')) {
        const auto ends = split(item, '-');
        if (ends.size() > 2) throw std::invalid_argument("--compact-groups: bad range '" + item + "' in '" + text + "'");
        const int a = liex_cli::parse_list<int>(ends.front(), "--compact-groups").front();
        const int b = liex_cli::parse_list<int>(ends.back(), "--compact-groups").front();
        for (int j = a; j <= b; ++j) joints.push_back(j);
      }
      f.groups.push_back(joints);
    }
  }
  if (twist == "temporal") f.twist = liex::GroupTwist::temporal;
  return f;
}

inline nlohmann::ordered_json evaluation_json(const liex::ActionEvaluation& ev, const std::string& kind, int dims) {
  nlohmann::ordered_json j;
  j["accuracy"] = ev.metrics.accuracy;
  j["n_train"] = ev.n_train;
  j["n_test"] = ev.n_test;
  j["features"] = kind;
  nlohmann::ordered_json pc = nlohmann::ordered_json::object();
  for (std::size_t c = 0; c < ev.metrics.classes.size(); ++c) {
    const auto& s = ev.metrics.per_class[c];
    pc[ev.metrics.classes[c]] = {{"precision", s.precision}, {"recall", s.recall}, {"f1", s.f1}, {"support", s.support}};
  }
  j["per_class"] = pc;
  j["mean_class_accuracy"] = ev.metrics.mean_class_accuracy;
  j["macro_f1"] = ev.metrics.macro_f1;
  j["dims"] = dims;
  j["classes"] = ev.metrics.classes;
  nlohmann::ordered_json conf = nlohmann::ordered_json::array();
  for (Eigen::Index r = 0; r < ev.metrics.confusion.rows(); ++r) {
    std::vector<int> row;
    for (Eigen::Index c = 0; c < ev.metrics.confusion.cols(); ++c) row.push_back(ev.metrics.confusion(r, c));
    conf.push_back(row);
  }
  j["confusion"] = conf;
  j["train_seconds"] = ev.train_seconds;
  return j;
}

inline void write_outputs(const Settings& st, const liex::ActionEvaluation& ev, const liex::ActionFeatureSet& test,
                   const std::string& kind, const std::string& dataset, const std::string& skeleton_name) {
  if (st.out_dir.empty()) return;
  const fs::path out(st.out_dir);
  fs::create_directories(out);
  {
    std::ofstream f(out / ("confusion_" + kind + ".txt"));
    f << liex::format_confusion_text(ev.metrics);
    if (!f) throw std::runtime_error((out / ("confusion_" + kind + ".txt")).string() + ": write failed");
  }
  liex::write_confusion_svg(out / ("confusion_" + kind + ".svg"), ev.metrics, dataset + " — " + kind + " features");
  std::ofstream p(out / ("predictions_" + kind + ".csv"));
  p << "sequence,subject,label,predicted,probability\n";
  for (int i = 0; i < test.size(); ++i) {
    const auto k = static_cast<std::size_t>(i);
    p << test.ids[k] << ',' << test.subjects[k] << ',' << test.classes[static_cast<std::size_t>(test.labels[k])] << ','
      << test.classes[static_cast<std::size_t>(ev.predicted[k])] << ','
      << ev.probabilities[k][static_cast<std::size_t>(ev.predicted[k])] << '\n';
  }
  if (!p) throw std::runtime_error((out / ("predictions_" + kind + ".csv")).string() + ": write failed");
  ev.model.save(out / ("model_" + kind + ".liex"), skeleton_name);
}


/// One kind of descriptor within the extracted feature rows: rows [begin, begin + dims).
struct FeaturePart {
  std::string kind;  ///< "lie", "joints" or "both"
  int begin = 0, dims = 0;
  std::string tag() const { return kind + ":" + std::to_string(dims); }
};

/// Trains R_a on one part's training rows and evaluates it on the test rows; prints the accuracy and
/// the confusion matrix and writes the outputs (--out).
inline liex::ActionEvaluation evaluate_part(const Settings& st, const FeaturePart& part, const liex::ActionFeatureSet& train,
                                            const liex::ActionFeatureSet& test, const std::string& dataset,
                                            const std::string& skeleton_name) {
  liex::ActionEvaluation ev = liex::train_and_evaluate(train, test, st.forest, part.tag());
  std::printf("\n== %s features (%d dims): accuracy %.2f%% (%d / %d), mean class accuracy %.2f%%, R_a training %.2f s\n",
              part.kind.c_str(), part.dims, 100.0 * ev.metrics.accuracy, ev.metrics.correct, ev.metrics.total,
              100.0 * ev.metrics.mean_class_accuracy, ev.train_seconds);
  std::printf("%s", liex::format_confusion_text(ev.metrics).c_str());
  write_outputs(st, ev, test, part.kind, dataset, skeleton_name);
  return ev;
}

/// Mean, standard deviation (over the n values, as printed since the first --repeats), the half-width
/// of a 95 % interval of the mean (normal approximation: 1.96 · std / √(n − 1), i.e. 1.96 times the
/// standard error; 0 for one value), min and max of accuracies (or gaps) over seeds.
struct AccuracySpread {
  double mean = 0, std = 0, ci95 = 0, min = 0, max = 0;
};

inline AccuracySpread accuracy_spread(const std::vector<double>& v) {
  AccuracySpread s;
  if (v.empty()) return s;
  const double n = static_cast<double>(v.size());
  for (double a : v) s.mean += a / n;
  double ss = 0.0;
  for (double a : v) ss += (a - s.mean) * (a - s.mean);
  s.std = std::sqrt(ss / n);
  s.ci95 = v.size() > 1 ? 1.96 * s.std / std::sqrt(n - 1.0) : 0.0;
  const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
  s.min = *lo;
  s.max = *hi;
  return s;
}

inline nlohmann::ordered_json spread_json(const AccuracySpread& s, const std::vector<double>& values,
                                         const std::string& key = "accuracy") {
  return {{key, values}, {"mean", s.mean}, {"std", s.std}, {"ci95", s.ci95}, {"min", s.min}, {"max", s.max}};
}

/// R_a's parameters for the JSON reports.
inline nlohmann::ordered_json forest_json(const Settings& st) {
  return {{"trees", st.forest.trees}, {"max_depth", st.forest.max_depth}, {"min_samples", st.forest.min_samples},
          {"candidate_features", st.forest.candidate_features}, {"seed", st.forest.seed}};
}

}  // namespace liex_actions
