// Train R_a on one feature set and evaluate it on another: the reusable back half of every
// action-recognition experiment (liex-actions' subject split, synthetic fish sets, …).
#pragma once

#include <chrono>
#include <stdexcept>
#include <string>
#include <vector>

#include "liex/action/classifier.hpp"
#include "liex/action/feature_set.hpp"
#include "liex/action/metrics.hpp"

namespace liex {

struct ActionEvaluation {
  ActionClassifier model;
  ActionMetrics metrics;
  int n_train = 0, n_test = 0;
  double train_seconds = 0.0, test_seconds = 0.0;
  std::vector<int> predicted;                    ///< per test sequence
  std::vector<std::vector<float>> probabilities; ///< per test sequence, per class
};

/// Trains ActionClassifier on `train` and scores `test` (both must share `classes` and dimensions).
inline ActionEvaluation train_and_evaluate(const ActionFeatureSet& train, const ActionFeatureSet& test,
                                           const ActionClassifierParams& params = {}, std::string descriptor = {}) {
  if (train.classes != test.classes)
    throw std::invalid_argument("train_and_evaluate: the training and test sets have different class lists");
  if (train.size() > 0 && test.size() > 0 && train.dims() != test.dims())
    throw std::invalid_argument("train_and_evaluate: training descriptors have " + std::to_string(train.dims()) +
                                " dimensions, test descriptors " + std::to_string(test.dims()));
  if (train.size() == 0) throw std::invalid_argument("train_and_evaluate: the training set is empty");
  ActionEvaluation ev;
  ev.n_train = train.size();
  ev.n_test = test.size();
  const auto t0 = std::chrono::steady_clock::now();
  ev.model = ActionClassifier::train(train.features, train.labels, train.classes, params, std::move(descriptor));
  const auto t1 = std::chrono::steady_clock::now();
  for (int i = 0; i < test.size(); ++i) {
    ev.probabilities.push_back(ev.model.predict_proba(test.features.col(i)));
    const auto& p = ev.probabilities.back();
    ev.predicted.push_back(static_cast<int>(std::max_element(p.begin(), p.end()) - p.begin()));
  }
  const auto t2 = std::chrono::steady_clock::now();
  ev.train_seconds = std::chrono::duration<double>(t1 - t0).count();
  ev.test_seconds = std::chrono::duration<double>(t2 - t1).count();
  ev.metrics = compute_action_metrics(test.labels, ev.predicted, test.classes);
  return ev;
}

}  // namespace liex
