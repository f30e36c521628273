// The plug-in points of liex's learners.
//
// A *feature space* owns the training data and knows how to draw a random candidate feature (the
// parameters of one binary test) and evaluate it on a training sample. At prediction time a learner
// only needs a callable `eval(const Feature&) -> float` for the query, so the same trained model
// serves training instances, test images and anything else that can compute its features.
#pragma once

#include <concepts>
#include <cstddef>
#include <cstdint>
#include <span>
#include <type_traits>

#include <Eigen/Core>

#include "liex/util/random.hpp"

namespace liex::learn {

template <class F>
concept FeatureSpace = requires(const F& fs, const typename F::Feature& feature, int sample, Rng& rng) {
  typename F::Feature;
  requires std::is_trivially_copyable_v<typename F::Feature>;
  { fs.num_samples() } -> std::convertible_to<int>;
  { fs.sample_feature(rng) } -> std::same_as<typename F::Feature>;
  { fs.evaluate(feature, sample) } -> std::convertible_to<float>;
};

/// A callable that evaluates features of one query.
template <class E, class Feature>
concept FeatureEvaluator = requires(E& e, const Feature& f) {
  { e(f) } -> std::convertible_to<float>;
};

/// A trained regressor to a fixed-size vector: predict(eval, out) writes output_dim() floats.
template <class M>
concept Regressor = requires(const M& m, float* out) {
  typename M::Feature;
  typename M::Params;
  { m.output_dim() } -> std::convertible_to<int>;
  m.predict([](const typename M::Feature&) { return 0.0f; }, out);
};

/// How many queries (candidate poses, particles) the cascade, the learned metric and the tracker's
/// particle propagation pass to predict_many at once: enough for a forest to keep many tree walks
/// in flight, few enough for the queries' scratch arrays to live on the stack.
inline constexpr int kQueryBatch = 16;

/// Predicts `n` queries (query q: evals[q], outputs at out + q·output_dim()) through the learner's
/// predict_batch when it has one (forests walk all the queries' trees in lockstep), else one
/// predict per query. Either way the values are those of n predict calls.
template <Regressor M, class Eval>
void predict_many(const M& m, int n, const Eval* evals, float* out, std::size_t* visited = nullptr) {
  if constexpr (requires { m.predict_batch(n, evals, out, visited); }) {
    m.predict_batch(n, evals, out, visited);
  } else {
    const auto dim = static_cast<std::size_t>(m.output_dim());
    for (int q = 0; q < n; ++q) m.predict(evals[q], out + static_cast<std::size_t>(q) * dim, visited);
  }
}

/// A regressor that can be trained on any feature space with the same Feature type:
/// `M::train(fs, labels (output_dim × N), params)`.
template <class M, class FS>
concept TrainableRegressor = Regressor<M> && FeatureSpace<FS> &&
    std::same_as<typename M::Feature, typename FS::Feature> &&
    requires(const FS& fs, const Eigen::MatrixXf& labels, const typename M::Params& p) {
      { M::train(fs, labels, p) } -> std::same_as<M>;
    };

/// A trained classifier: predict_proba(eval, out) writes num_classes() probabilities.
template <class M>
concept Classifier = requires(const M& m, float* out) {
  typename M::Feature;
  { m.num_classes() } -> std::convertible_to<int>;
  m.predict_proba([](const typename M::Feature&) { return 0.0f; }, out);
};

}  // namespace liex::learn
