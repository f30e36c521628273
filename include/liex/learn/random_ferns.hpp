// Random ferns for regression: a second learner with the same plug-in interface as the forest.
//
// A fern is a sequence of F binary tests applied to every sample (a depth-F tree whose nodes share
// one test per level), so its 2^F leaves are addressed by the F test bits. Each level's test is
// chosen greedily among m candidates by the variance reduction summed over the current cells; leaf
// values are shrunk means Σy/(n + β) (Özuysal et al.'s ferns, regression form as in cascaded pose
// regression). Deterministic per fern stream, like the forest.
#pragma once

#include <cstdint>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "liex/learn/concepts.hpp"
#include "liex/util/random.hpp"
#include "liex/util/thread_pool.hpp"

namespace liex::learn {

struct FernParams {
  int ferns = 50;
  int depth = 5;                  ///< F tests per fern (2^F leaves)
  int candidate_features = 100;
  int candidate_thresholds = 8;
  float shrinkage = 1.0f;         ///< β
  bool bagging = true;
  int threads = 0;
  std::uint64_t seed = 1;
  bool quiet = true;
  std::string name = "ferns";
};

template <class FeatureT>
class RandomFernRegressor {
 public:
  using Feature = FeatureT;
  using Params = FernParams;

  int output_dim() const { return dim_; }
  int num_ferns() const { return ferns_; }
  int depth() const { return depth_; }

  template <class Eval>
  void predict(Eval&& eval, float* out, std::size_t* visited = nullptr) const {
    for (int k = 0; k < dim_; ++k) out[k] = 0.0f;
    for (int f = 0; f < ferns_; ++f) {
      std::size_t cell = 0;
      for (int l = 0; l < depth_; ++l) {
        const std::size_t t = static_cast<std::size_t>(f * depth_ + l);
        cell = 2 * cell + (static_cast<float>(eval(features_[t])) > thresholds_[t] ? 0 : 1);
      }
      const float* leaf = leaves_.data() + ((static_cast<std::size_t>(f) << depth_) + cell) * static_cast<std::size_t>(dim_);
      for (int k = 0; k < dim_; ++k) out[k] += leaf[k];
    }
    if (visited) *visited += static_cast<std::size_t>(ferns_ * depth_);
    const float inv = ferns_ > 0 ? 1.0f / static_cast<float>(ferns_) : 0.0f;
    for (int k = 0; k < dim_; ++k) out[k] *= inv;
  }

  template <FeatureSpace FS>
    requires std::same_as<typename FS::Feature, Feature>
  static RandomFernRegressor train(const FS& fs, const Eigen::MatrixXf& labels, const Params& p) {
    const int n = fs.num_samples();
    if (labels.cols() != n) throw std::invalid_argument(p.name + ": label count does not match the samples");
    if (n == 0 || labels.rows() == 0) throw std::invalid_argument(p.name + ": empty training set");
    if (p.depth < 1 || p.depth > 16 || p.ferns < 1) throw std::invalid_argument(p.name + ": bad fern shape");
    RandomFernRegressor r;
    r.dim_ = static_cast<int>(labels.rows());
    r.ferns_ = p.ferns;
    r.depth_ = p.depth;
    ThreadPool pool(p.threads);
    for (int f = 0; f < p.ferns; ++f) {
      Rng rng = make_stream(p.seed, static_cast<std::uint64_t>(f));
      r.train_fern(fs, labels, p, rng, pool);
      if (!p.quiet && ((f + 1) % 10 == 0 || f + 1 == p.ferns))
        std::fprintf(stderr, "[%s] fern %d/%d\n", p.name.c_str(), f + 1, p.ferns);
    }
    return r;
  }

  const std::vector<Feature>& features() const { return features_; }
  const std::vector<float>& thresholds() const { return thresholds_; }
  const std::vector<float>& leaves() const { return leaves_; }

  static RandomFernRegressor from_arrays(int dim, int ferns, int depth, std::vector<Feature> features,
                                         std::vector<float> thresholds, std::vector<float> leaves) {
    RandomFernRegressor r;
    r.dim_ = dim, r.ferns_ = ferns, r.depth_ = depth;
    const auto tests = static_cast<std::size_t>(ferns) * static_cast<std::size_t>(depth);
    // Leaf count (ferns · 2^depth · dim) computed without wrapping: a crafted file must not make a
    // huge shape look like a small one.
    const bool shape_ok = dim > 0 && ferns > 0 && depth >= 1 && depth <= 16;
    const std::size_t cells = shape_ok ? static_cast<std::size_t>(ferns) << depth : 0;
    const bool leaves_ok = shape_ok && static_cast<std::size_t>(dim) <= leaves.size() / cells &&
                           leaves.size() == cells * static_cast<std::size_t>(dim);
    if (!leaves_ok || features.size() != tests || thresholds.size() != tests)
      throw std::runtime_error("ferns: array sizes do not match the fern shape");
    r.features_ = std::move(features);
    r.thresholds_ = std::move(thresholds);
    r.leaves_ = std::move(leaves);
    return r;
  }

 private:
  template <class FS>
  void train_fern(const FS& fs, const Eigen::MatrixXf& labels, const Params& p, Rng& rng, ThreadPool& pool) {
    const int n = fs.num_samples();
    std::vector<int> idx(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i)
      idx[static_cast<std::size_t>(i)] = p.bagging ? static_cast<int>(uniform_index(rng, static_cast<std::uint64_t>(n))) : i;
    const int stride = 1 + dim_;
    const int m = std::max(1, p.candidate_features), nt = std::max(1, p.candidate_thresholds);
    std::vector<std::uint32_t> cell(idx.size(), 0);
    std::vector<Feature> cands(static_cast<std::size_t>(m));
    std::vector<float> uniforms(static_cast<std::size_t>(m * nt));
    const int chunks = std::max(1, std::min(m, pool.size() * 4));
    struct Best {
      double gain = -std::numeric_limits<double>::infinity();
      int cand = -1;
      float threshold = 0;
    };
    std::vector<Best> chunk_best(static_cast<std::size_t>(chunks));
    std::vector<std::vector<float>> values(static_cast<std::size_t>(chunks), std::vector<float>(idx.size()));
    std::vector<std::vector<double>> bins(static_cast<std::size_t>(chunks));
    for (int level = 0; level < depth_; ++level) {
      const std::size_t cells = std::size_t{1} << level;
      for (auto& c : cands) c = fs.sample_feature(rng);
      for (auto& u : uniforms) u = static_cast<float>(uniform01(rng));
      const int per_chunk = (m + chunks - 1) / chunks;
      pool.parallel_for(0, chunks, [&](std::ptrdiff_t c) {
        auto& v = values[static_cast<std::size_t>(c)];
        auto& b = bins[static_cast<std::size_t>(c)];
        b.assign(cells * static_cast<std::size_t>((nt + 1) * stride), 0.0);
        Best best;
        std::vector<float> th(static_cast<std::size_t>(nt));
        for (int cand = static_cast<int>(c) * per_chunk; cand < std::min(m, (static_cast<int>(c) + 1) * per_chunk); ++cand) {
          float lo = std::numeric_limits<float>::infinity(), hi = -lo;
          for (std::size_t i = 0; i < idx.size(); ++i) {
            v[i] = static_cast<float>(fs.evaluate(cands[static_cast<std::size_t>(cand)], idx[i]));
            lo = std::min(lo, v[i]), hi = std::max(hi, v[i]);
          }
          if (!(hi > lo)) continue;
          for (int k = 0; k < nt; ++k) th[static_cast<std::size_t>(k)] = lo + uniforms[static_cast<std::size_t>(cand * nt + k)] * (hi - lo);
          std::sort(th.begin(), th.end());
          std::fill(b.begin(), b.end(), 0.0);
          for (std::size_t i = 0; i < idx.size(); ++i) {
            const auto bin = std::lower_bound(th.begin(), th.end(), v[i]) - th.begin();
            double* s = b.data() + (cell[i] * static_cast<std::size_t>(nt + 1) + static_cast<std::size_t>(bin)) * static_cast<std::size_t>(stride);
            s[0] += 1;
            for (int d = 0; d < dim_; ++d) s[1 + d] += labels(d, idx[i]);
          }
          // Per threshold k: Σ over cells of ‖Σ_l‖²/n_l + ‖Σ_r‖²/n_r (the parent terms are constant).
          std::vector<double> score(static_cast<std::size_t>(nt), 0.0), left(static_cast<std::size_t>(stride)), tot(static_cast<std::size_t>(stride));
          for (std::size_t cl = 0; cl < cells; ++cl) {
            const double* base = b.data() + cl * static_cast<std::size_t>(nt + 1) * static_cast<std::size_t>(stride);
            std::fill(tot.begin(), tot.end(), 0.0);
            for (int bb = 0; bb <= nt; ++bb)
              for (int d = 0; d < stride; ++d) tot[static_cast<std::size_t>(d)] += base[bb * stride + d];
            std::fill(left.begin(), left.end(), 0.0);
            for (int k = nt - 1; k >= 0; --k) {  // left of threshold k = bins k+1 … nt
              for (int d = 0; d < stride; ++d) left[static_cast<std::size_t>(d)] += base[(k + 1) * stride + d];
              const double nl = left[0], nr = tot[0] - nl;
              double sl = 0, sr = 0;
              for (int d = 1; d < stride; ++d) {
                const double r = tot[static_cast<std::size_t>(d)] - left[static_cast<std::size_t>(d)];
                sl += left[static_cast<std::size_t>(d)] * left[static_cast<std::size_t>(d)];
                sr += r * r;
              }
              score[static_cast<std::size_t>(k)] += (nl > 0 ? sl / nl : 0.0) + (nr > 0 ? sr / nr : 0.0);
            }
          }
          for (int k = 0; k < nt; ++k)
            if (score[static_cast<std::size_t>(k)] > best.gain) best = {score[static_cast<std::size_t>(k)], cand, th[static_cast<std::size_t>(k)]};
        }
        chunk_best[static_cast<std::size_t>(c)] = best;
      });
      Best best;
      for (const auto& b : chunk_best)
        if (b.cand >= 0 && b.gain > best.gain) best = b;
      const Feature chosen = best.cand >= 0 ? cands[static_cast<std::size_t>(best.cand)] : cands[0];
      const float threshold = best.cand >= 0 ? best.threshold : std::numeric_limits<float>::infinity();
      features_.push_back(chosen);
      thresholds_.push_back(threshold);
      for (std::size_t i = 0; i < idx.size(); ++i)
        cell[i] = 2 * cell[i] + (static_cast<float>(fs.evaluate(chosen, idx[i])) > threshold ? 0u : 1u);
    }
    const std::size_t cells = std::size_t{1} << depth_;
    std::vector<double> sums(cells * static_cast<std::size_t>(stride), 0.0);
    for (std::size_t i = 0; i < idx.size(); ++i) {
      double* s = sums.data() + cell[i] * static_cast<std::size_t>(stride);
      s[0] += 1;
      for (int d = 0; d < dim_; ++d) s[1 + d] += labels(d, idx[i]);
    }
    for (std::size_t cl = 0; cl < cells; ++cl)
      for (int d = 0; d < dim_; ++d)
        leaves_.push_back(static_cast<float>(sums[cl * static_cast<std::size_t>(stride) + 1 + static_cast<std::size_t>(d)] /
                                             (sums[cl * static_cast<std::size_t>(stride)] + p.shrinkage)));
  }

  int dim_ = 0, ferns_ = 0, depth_ = 0;
  std::vector<Feature> features_;
  std::vector<float> thresholds_;
  std::vector<float> leaves_;
};

}  // namespace liex::learn
