// Classification metrics of an action-recognition test set: accuracy, mean per-class accuracy, and
// per-class precision / recall / F1 from the confusion matrix.
//
// confusion(t, p) counts test sequences of true class t predicted as p (rows = truth). For class k:
// precision = C(k,k) / Σ_t C(t,k), recall = C(k,k) / Σ_p C(k,p), F1 = 2PR/(P+R); a ratio with a zero
// denominator (a class never predicted, or absent from the test set) is reported as 0, and
// `support` (test sequences of the class) tells the two cases apart.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace liex {

struct ClassScores {
  double precision = 0.0, recall = 0.0, f1 = 0.0;
  int support = 0;    ///< test sequences of this class
  int predicted = 0;  ///< test sequences predicted as this class
};

struct ActionMetrics {
  std::vector<std::string> classes;
  Eigen::MatrixXi confusion;        ///< rows: true class, columns: predicted class
  int total = 0;
  int correct = 0;
  double accuracy = 0.0;            ///< correct / total
  double mean_class_accuracy = 0.0; ///< mean recall over the classes present in the test set
  double macro_f1 = 0.0;            ///< mean F1 over the classes present in the test set
  std::vector<ClassScores> per_class;
};

/// Metrics of predictions `predicted` against `truth` (class indices into `classes`).
inline ActionMetrics compute_action_metrics(const std::vector<int>& truth, const std::vector<int>& predicted,
                                            const std::vector<std::string>& classes) {
  if (truth.size() != predicted.size())
    throw std::invalid_argument("compute_action_metrics: " + std::to_string(truth.size()) + " true labels but " +
                                std::to_string(predicted.size()) + " predictions");
  const int k = static_cast<int>(classes.size());
  ActionMetrics m;
  m.classes = classes;
  m.confusion.setZero(k, k);
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const int t = truth[i], p = predicted[i];
    if (t < 0 || t >= k || p < 0 || p >= k)
      throw std::invalid_argument("compute_action_metrics: class index outside 0.." + std::to_string(k - 1));
    ++m.confusion(t, p);
  }
  m.total = static_cast<int>(truth.size());
  m.correct = static_cast<int>(m.confusion.trace());
  m.accuracy = m.total > 0 ? static_cast<double>(m.correct) / m.total : 0.0;
  m.per_class.resize(static_cast<std::size_t>(k));
  int present = 0;
  double recall_sum = 0.0, f1_sum = 0.0;
  for (int c = 0; c < k; ++c) {
    ClassScores& s = m.per_class[static_cast<std::size_t>(c)];
    s.support = m.confusion.row(c).sum();
    s.predicted = m.confusion.col(c).sum();
    const double tp = m.confusion(c, c);
    s.precision = s.predicted > 0 ? tp / s.predicted : 0.0;
    s.recall = s.support > 0 ? tp / s.support : 0.0;
    s.f1 = s.precision + s.recall > 0.0 ? 2.0 * s.precision * s.recall / (s.precision + s.recall) : 0.0;
    if (s.support > 0) {
      ++present;
      recall_sum += s.recall;
      f1_sum += s.f1;
    }
  }
  m.mean_class_accuracy = present > 0 ? recall_sum / present : 0.0;
  m.macro_f1 = present > 0 ? f1_sum / present : 0.0;
  return m;
}

}  // namespace liex
