// ActionClassifier: the action-recognition predictor R_a — a classification random forest over dense
// action descriptors (paper: 50 trees, depth 20), with the class names and the descriptor layout it
// was trained on, saved in the versioned model format (io/model_file.hpp, kind "action-classifier").
//
// It models learn::Classifier (predict_proba(eval, out) over DenseFeature evaluators), so it plugs in
// wherever a learner is expected; the vector overloads are the everyday interface.
// Training is deterministic: the same data, parameters and seed give the same model (byte for byte
// in the model file) for any thread count.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "liex/io/binary.hpp"
#include "liex/io/model_file.hpp"
#include "liex/learn/concepts.hpp"
#include "liex/learn/dense_features.hpp"
#include "liex/learn/random_forest.hpp"
#include "liex/learn/serialize.hpp"

namespace liex {

struct ActionClassifierParams {
  int trees = 50;                ///< paper, R_a
  int max_depth = 20;            ///< paper, R_a
  int min_samples = 5;           ///< l_n: nodes with fewer training sequences become leaves (paper: 5)
  int candidate_features = 0;    ///< dimensions tried per split; 0 = ⌈√D⌉ (Breiman's default)
  int candidate_thresholds = 16; ///< thresholds per candidate dimension
  bool bagging = true;           ///< bootstrap sample per tree
  int threads = 0;               ///< 0 = all hardware threads (the model does not depend on it)
  std::uint64_t seed = 1;
  bool quiet = true;             ///< false: one progress line per tree on stderr
};

class ActionClassifier {
 public:
  using Feature = learn::DenseFeature;
  using Forest = learn::RandomForestClassifier<Feature>;
  static constexpr const char* kind = "action-classifier";
  static constexpr std::uint32_t payload_version = 1;

  ActionClassifier() = default;
  ActionClassifier(Forest forest, std::vector<std::string> classes, int dims, std::string descriptor)
      : forest_(std::move(forest)), classes_(std::move(classes)), dims_(dims), descriptor_(std::move(descriptor)) {
    if (forest_.num_classes() != static_cast<int>(classes_.size()))
      throw std::invalid_argument("ActionClassifier: the forest has " + std::to_string(forest_.num_classes()) +
                                  " classes but " + std::to_string(classes_.size()) + " names were given");
  }

  /// Trains R_a on `features` (D × N, one descriptor per column) with labels[i] ∈ [0, classes.size()).
  /// `descriptor` is a free-form tag of the descriptor layout (e.g. "lie:3360"), checked by callers.
  static ActionClassifier train(const Eigen::MatrixXf& features, const std::vector<int>& labels,
                                std::vector<std::string> classes, const ActionClassifierParams& p = {},
                                std::string descriptor = {}) {
    if (features.cols() == 0) throw std::invalid_argument("ActionClassifier::train: no training sequences");
    if (!features.allFinite()) throw std::invalid_argument("ActionClassifier::train: descriptors contain NaN or infinity");
    learn::ForestParams fp;
    fp.trees = p.trees;
    fp.tree.max_depth = p.max_depth;
    fp.tree.min_samples = p.min_samples;
    fp.tree.candidate_features =
        p.candidate_features > 0 ? p.candidate_features
                                 : std::max(1, static_cast<int>(std::ceil(std::sqrt(static_cast<double>(features.rows())))));
    fp.tree.candidate_thresholds = p.candidate_thresholds;
    fp.bagging = p.bagging;
    fp.threads = p.threads;
    fp.seed = p.seed;
    fp.quiet = p.quiet;
    fp.name = "R_a";
    const learn::DenseFeatureSpace fs(features);
    Forest forest = Forest::train(fs, labels, static_cast<int>(classes.size()), fp);
    return ActionClassifier(std::move(forest), std::move(classes), static_cast<int>(features.rows()), std::move(descriptor));
  }

  int num_classes() const { return static_cast<int>(classes_.size()); }
  int dims() const { return dims_; }
  const std::vector<std::string>& classes() const { return classes_; }
  const std::string& descriptor() const { return descriptor_; }
  const Forest& forest() const { return forest_; }

  /// learn::Classifier interface: class probabilities (the mean of the trees' leaf histograms).
  template <class Eval>
  void predict_proba(Eval&& eval, float* out) const {
    forest_.predict_proba(eval, out);
  }

  /// Class probabilities of one descriptor (dims() entries).
  void predict_proba(const Eigen::Ref<const Eigen::VectorXf>& x, float* out) const {
    check(x);
    forest_.predict_proba(learn::DenseFeatureSpace::evaluator(x), out);
  }
  std::vector<float> predict_proba(const Eigen::Ref<const Eigen::VectorXf>& x) const {
    std::vector<float> p(static_cast<std::size_t>(num_classes()));
    predict_proba(x, p.data());
    return p;
  }
  /// The most probable class (ties: the lowest index).
  int predict(const Eigen::Ref<const Eigen::VectorXf>& x) const {
    const std::vector<float> p = predict_proba(x);
    return static_cast<int>(std::max_element(p.begin(), p.end()) - p.begin());
  }

  /// Model file (kind "action-classifier"); `skeleton` is recorded and checked on load.
  void save(const std::filesystem::path& path, const std::string& skeleton = {}) const {
    ByteWriter w;
    w.put<std::uint32_t>(payload_version);
    w.put_string(descriptor_);
    w.put<std::int32_t>(dims_);
    w.put<std::uint64_t>(classes_.size());
    for (const auto& c : classes_) w.put_string(c);
    learn::write_flat_forest(w, forest_.forest());
    save_model_file(path, {kModelFormatVersion, kind, skeleton, w.take()});
  }

  /// Loads a model file; `skeleton` non-empty: it must have been saved for that skeleton.
  static ActionClassifier load(const std::filesystem::path& path, const std::string& skeleton = {}) {
    const ModelContainer c = load_model_file(path, kind, skeleton);
    ByteReader r(c.payload, "model file '" + path.string() + "'");
    const auto version = r.get<std::uint32_t>("action classifier layout version");
    if (version != payload_version)
      r.fail("action classifier layout version " + std::to_string(version) + " is not supported (this build reads " +
             std::to_string(payload_version) + ")");
    std::string descriptor = r.get_string("descriptor tag");
    const auto dims = r.get<std::int32_t>("descriptor dimensions");
    const std::size_t n = r.get_count("class count", 8);
    std::vector<std::string> classes;
    classes.reserve(n);
    for (std::size_t i = 0; i < n; ++i) classes.push_back(r.get_string("class name"));
    Forest forest(learn::read_flat_forest<Feature>(r));
    r.expect_end();
    if (forest.num_classes() != static_cast<int>(classes.size()))
      r.fail("the forest has " + std::to_string(forest.num_classes()) + " classes but " + std::to_string(classes.size()) +
             " class names");
    if (dims <= 0) r.fail("descriptor dimensions must be positive");
    for (const auto& node : forest.forest().nodes())
      if (!node.is_leaf() && (node.feature.dim < 0 || node.feature.dim >= dims))
        r.fail("a split tests dimension " + std::to_string(node.feature.dim) + " of a " + std::to_string(dims) +
               "-dimensional descriptor");
    return ActionClassifier(std::move(forest), std::move(classes), dims, std::move(descriptor));
  }

 private:
  void check(const Eigen::Ref<const Eigen::VectorXf>& x) const {
    if (x.size() != dims_)
      throw std::invalid_argument("ActionClassifier: descriptor has " + std::to_string(x.size()) +
                                  " dimensions, the model was trained on " + std::to_string(dims_));
  }

  Forest forest_;
  std::vector<std::string> classes_;
  int dims_ = 0;
  std::string descriptor_;
};

static_assert(learn::Classifier<ActionClassifier>, "R_a models the learner concept");

}  // namespace liex
