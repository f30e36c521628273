// A generic sequential-importance-resampling particle filter (paper §Tracking, Algorithm 3).
//
// One call of step(transition, likelihood) performs the paper's time-step update:
//   (1) select    — draw N ancestors from the CDF of the current weights (ResamplingScheme;
//                   multinomial by inverse CDF is the paper's), optionally only when the effective
//                   sample size has fallen below ess_threshold·N;
//   (2) propagate — sᵢ ← transition.propagate(s_ancestor(i)), x_t ~ p(x_t | x_{t-1});
//   (3) measure   — log πᵢ ← log π_prior,i + likelihood.log_likelihood(sᵢ), normalised with
//                   log-sum-exp (log_weights.hpp); the "all particles impossible" case is handled
//                   by AllImpossiblePolicy and flagged in the StepReport;
//   (4) estimate  — x*_t from the particles and normalised weights (Estimator; the weighted
//                   arithmetic mean by default, a group mean for Lie-group states).
//
// Determinism. The particles are split into fixed blocks of `block_size`; block b owns the random
// stream make_stream(seed, b), persistent across steps, and all draws for the particles of a block
// are made from that stream in index order. Resampling uses its own stream. The blocks are the
// units of parallel work, and every reduction (normalisation, ESS, estimate) runs serially in index
// order, so a given seed yields bit-identical tracks for any thread count. (block_size is part of
// the stream layout: changing it changes the track; the thread count does not.)
//
// Allocation. All buffers (two particle sets for double-buffering, log-weights, weights, CDF,
// ancestor indices, the random streams and the thread pool) are created by the constructor;
// step() allocates nothing, provided the models do not and the state's copy assignment does not
// (true for fixed-size Eigen types, and for dynamic ones once initialised, as sizes never change).
//
// Failure safety. If a model throws during step(), or the all-impossible policy is throw_error, the
// particles, weights, estimate and step count are those from before the step (only the random
// streams and ancestors() have advanced): the new set is built in the second buffer and swapped in
// at the end.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <concepts>
#include <limits>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "liex/tracking/concepts.hpp"
#include "liex/tracking/log_weights.hpp"
#include "liex/tracking/resampling.hpp"
#include "liex/tracking/weighted_mean.hpp"
#include "liex/util/random.hpp"
#include "liex/util/thread_pool.hpp"

namespace liex::tracking {

/// What to do when every particle has log-likelihood −inf (the measurement is impossible under all
/// hypotheses, e.g. the target left the field of view or the model is badly wrong).
enum class AllImpossiblePolicy {
  reset_to_uniform,  ///< keep the propagated particles with equal weights (ignores the measurement)
  keep_prior,        ///< keep the propagated particles with their pre-measurement weights
  throw_error,       ///< throw AllParticlesImpossible; the filter keeps its pre-step state
};

/// Thrown by step() under AllImpossiblePolicy::throw_error.
struct AllParticlesImpossible : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct ParticleFilterOptions {
  ResamplingScheme resampling = ResamplingScheme::multinomial;  ///< the paper's inverse-CDF sampling
  /// Resample at the start of a step when ESS < ess_threshold·N. Any value ≥ 1 resamples at every
  /// step (Algorithm 3, the default); 0 never resamples (plain sequential importance sampling).
  double ess_threshold = 1.0;
  std::uint64_t seed = 0;
  int threads = 1;  ///< threads used to propagate and score; ≤ 0 = hardware concurrency
  std::size_t block_size = 16;  ///< particles per random stream and per unit of parallel work
  AllImpossiblePolicy on_all_impossible = AllImpossiblePolicy::reset_to_uniform;
};

/// Summary of one step().
struct StepReport {
  std::size_t step = 0;         ///< 1-based index of the step
  bool resampled = false;       ///< whether (1) select resampled
  bool all_impossible = false;  ///< every particle had log-likelihood −inf (policy applied)
  std::size_t impossible = 0;   ///< particles scored −inf (or NaN), before any all-impossible policy
  double ess = 0.0;             ///< effective sample size after measuring (and after the policy)
  /// log p̂(y_t | y_{1:t−1}) = log Σᵢ w̄ᵢ p(y_t | sᵢ) with w̄ the predicted weights; −inf if all
  /// particles are impossible. Meaningful as an evidence only if the likelihood keeps its constants.
  double log_evidence = 0.0;
};

template <class State, class Est = WeightedMean>
  requires std::copyable<State> && std::default_initializable<State> && Estimator<Est, State>
class ParticleFilter {
 public:
  using state_type = State;
  using estimator_type = Est;

  /// Allocates everything for `n` particles. Throws std::invalid_argument for n = 0, block_size = 0
  /// or a negative / NaN ess_threshold. The filter must be initialised before the first step().
  explicit ParticleFilter(std::size_t n, ParticleFilterOptions options = {}, Est estimator = Est())
      : options_(options), estimator_(std::move(estimator)), n_(n) {
    if (n == 0) throw std::invalid_argument("ParticleFilter: need at least one particle");
    if (options_.block_size == 0) throw std::invalid_argument("ParticleFilter: block_size must be > 0");
    if (!(options_.ess_threshold >= 0.0))
      throw std::invalid_argument("ParticleFilter: ess_threshold must be >= 0");
    particles_.resize(n);
    next_.resize(n);
    log_w_.assign(n, uniform_log_weight());
    next_log_w_.assign(n, 0.0);
    w_.assign(n, 1.0 / static_cast<double>(n));
    next_w_.assign(n, 0.0);
    cdf_.assign(n, 0.0);
    ancestors_.assign(n, 0);
    streams_.resize((n + options_.block_size - 1) / options_.block_size);
    if (options_.threads != 1) pool_ = std::make_unique<ThreadPool>(options_.threads);
    if constexpr (requires(Est& e) { e.prepare(n); }) estimator_.prepare(n);
    reset(options_.seed);
  }

  /// Back to the just-constructed state: uninitialised, step count and evidence zeroed, all random
  /// streams re-seeded from `seed` (which becomes options().seed). Buffers are kept.
  void reset(std::uint64_t seed) {
    options_.seed = seed;
    for (std::size_t b = 0; b < streams_.size(); ++b) streams_[b] = make_stream(seed, b);
    resample_rng_ = make_stream(seed, kResampleStream);
    initialized_ = false;
    step_ = 0;
    log_evidence_ = 0.0;
    report_ = StepReport{};
    std::fill(log_w_.begin(), log_w_.end(), uniform_log_weight());
    std::fill(w_.begin(), w_.end(), 1.0 / static_cast<double>(n_));
    ess_ = static_cast<double>(n_);
    for (std::size_t i = 0; i < n_; ++i) ancestors_[i] = i;
  }
  void reset() { reset(options_.seed); }

  /// Starts from the given particles (exactly size() of them) with equal weights, or with the given
  /// non-negative weights (normalised here; throws std::invalid_argument if they sum to zero, and
  /// then leaves the filter as it was). Zeroes the step count and the evidence; the random streams
  /// continue (call reset() first to replay a track from the seed).
  void initialize(std::span<const State> particles, std::span<const double> weights = {}) {
    if (particles.size() != n_)
      throw std::invalid_argument("ParticleFilter::initialize: " + std::to_string(particles.size()) +
                                  " particles for a filter of " + std::to_string(n_));
    if (!weights.empty()) set_initial_weights(weights);  // validate before touching anything
    initialized_ = false;
    std::copy(particles.begin(), particles.end(), particles_.begin());
    if (weights.empty()) {
      std::fill(log_w_.begin(), log_w_.end(), uniform_log_weight());
      std::fill(w_.begin(), w_.end(), 1.0 / static_cast<double>(n_));
    } else {
      std::swap(log_w_, next_log_w_);
      std::swap(w_, next_w_);
    }
    finish_initialization();
  }

  /// Starts from particles drawn by `sampler` (sampler(out, rng) or sampler(rng) -> State), in
  /// parallel, block b drawing from its own stream; equal weights. The sampler must be callable
  /// concurrently. If it throws, the filter is left uninitialised.
  template <ParticleSampler<State> F>
  void initialize(const F& sampler) {
    initialized_ = false;
    for_each_block([&](std::size_t b, std::size_t begin, std::size_t end) {
      Rng& rng = streams_[b];
      for (std::size_t i = begin; i < end; ++i) {
        if constexpr (requires { sampler(particles_[i], rng); })
          sampler(particles_[i], rng);
        else
          particles_[i] = sampler(rng);
      }
    });
    std::fill(log_w_.begin(), log_w_.end(), uniform_log_weight());
    std::fill(w_.begin(), w_.end(), 1.0 / static_cast<double>(n_));
    finish_initialization();
  }

  /// One time step of Algorithm 3 (select, propagate, measure, estimate); see the file comment.
  /// Throws std::logic_error before initialize(), AllParticlesImpossible under throw_error, and
  /// whatever the models throw (the filter then keeps its pre-step state).
  template <Transition<State> T, Likelihood<State> L>
  const StepReport& step(const T& transition, const L& likelihood) {
    constexpr double kNegInf = -std::numeric_limits<double>::infinity();
    if (!initialized_) throw std::logic_error("ParticleFilter::step: initialize() first");
    StepReport report;
    report.step = step_ + 1;

    // (1) Select.
    report.resampled = options_.ess_threshold >= 1.0 || ess_ < options_.ess_threshold * static_cast<double>(n_);
    if (report.resampled) {
      resample(options_.resampling, w_, cdf_, ancestors_, resample_rng_);
    } else {
      for (std::size_t i = 0; i < n_; ++i) ancestors_[i] = i;
    }
    const double uniform_log_w = uniform_log_weight();

    // (2) Propagate and (3) score, fused per block so each particle is touched once. A transition
    // with propagate_block gets the block's live particles in chunks (in index order, so the draws
    // are the same as one by one).
    for_each_block([&](std::size_t b, std::size_t begin, std::size_t end) {
      Rng& rng = streams_[b];
      [[maybe_unused]] const State* from[kChunk];
      [[maybe_unused]] State* to[kChunk];
      [[maybe_unused]] std::size_t index[kChunk];
      [[maybe_unused]] std::size_t pending = 0;
      const auto score = [&](std::size_t i) {
        const double prior = report.resampled ? uniform_log_w : log_w_[ancestors_[i]];
        const double ll = static_cast<double>(likelihood.log_likelihood(next_[i]));
        next_log_w_[i] = std::isnan(ll) ? kNegInf : prior + ll;
      };
      [[maybe_unused]] const auto flush = [&]() {
        if constexpr (BlockTransition<T, State>) {
          transition.propagate_block(std::span<const State* const>(from, pending), std::span<State* const>(to, pending), rng);
          for (std::size_t k = 0; k < pending; ++k) score(index[k]);
          pending = 0;
        }
      };
      for (std::size_t i = begin; i < end; ++i) {
        const std::size_t a = ancestors_[i];
        const double prior = report.resampled ? uniform_log_w : log_w_[a];
        if (prior == kNegInf) {
          // A dead particle (weight 0, only without resampling) stays dead: skip the models.
          next_[i] = particles_[a];
          next_log_w_[i] = kNegInf;
          continue;
        }
        if constexpr (BlockTransition<T, State>) {
          from[pending] = &particles_[a];
          to[pending] = &next_[i];
          index[pending] = i;
          if (++pending == kChunk) flush();
        } else {
          if constexpr (requires { transition.propagate(particles_[a], next_[i], rng); })
            transition.propagate(particles_[a], next_[i], rng);
          else
            next_[i] = transition.propagate(particles_[a], rng);
          score(i);
        }
      }
      flush();
    });

    // (3) Normalise (serially, in index order: deterministic for any thread count).
    const LogNormalization norm = normalize_log_weights(next_log_w_, next_w_);
    report.log_evidence = norm.log_sum;
    report.impossible = n_ - norm.possible;
    if (norm.all_impossible()) {
      report.all_impossible = true;
      switch (options_.on_all_impossible) {
        case AllImpossiblePolicy::throw_error:
          throw AllParticlesImpossible("ParticleFilter::step " + std::to_string(report.step) +
                                       ": every particle has log-likelihood -inf");
        case AllImpossiblePolicy::reset_to_uniform:
          std::fill(next_log_w_.begin(), next_log_w_.end(), uniform_log_w);
          std::fill(next_w_.begin(), next_w_.end(), 1.0 / static_cast<double>(n_));
          break;
        case AllImpossiblePolicy::keep_prior:
          for (std::size_t i = 0; i < n_; ++i) {
            next_log_w_[i] = report.resampled ? uniform_log_w : log_w_[i];
            next_w_[i] = report.resampled ? 1.0 / static_cast<double>(n_) : w_[i];
          }
          break;
      }
    }

    // Commit: swap the new set in.
    std::swap(particles_, next_);
    std::swap(log_w_, next_log_w_);
    std::swap(w_, next_w_);
    ess_ = tracking::effective_sample_size(std::span<const double>(w_));
    report.ess = ess_;
    ++step_;
    log_evidence_ += report.log_evidence;
    report_ = report;

    // (4) Estimate.
    estimator_.estimate(std::span<const State>(particles_), std::span<const double>(w_), estimate_);
    return report_;
  }

  std::size_t size() const { return n_; }
  bool initialized() const { return initialized_; }
  /// Number of completed steps since initialisation.
  std::size_t step_count() const { return step_; }
  const ParticleFilterOptions& options() const { return options_; }
  int threads() const { return pool_ ? pool_->size() : 1; }

  std::span<const State> particles() const { return particles_; }
  /// Normalised weights (Σ = 1).
  std::span<const double> weights() const { return w_; }
  /// Normalised log-weights (log-sum-exp = 0; −inf for impossible particles).
  std::span<const double> log_weights() const { return log_w_; }
  /// The ancestor of each particle in the last step (the identity when it did not resample).
  std::span<const std::size_t> ancestors() const { return ancestors_; }
  double effective_sample_size() const { return ess_; }
  /// The last estimate x*_t (from initialize() before the first step).
  const State& estimate() const { return estimate_; }
  const StepReport& last_report() const { return report_; }
  /// Σ_t log p̂(y_t | y_{1:t−1}) = log p̂(y_{1:t}) since initialisation.
  double log_evidence() const { return log_evidence_; }

  Est& estimator() { return estimator_; }
  const Est& estimator() const { return estimator_; }

 private:
  static constexpr std::uint64_t kResampleStream = ~std::uint64_t{0};
  static constexpr std::size_t kChunk = 16;  ///< particles per propagate_block call (at most)

  double uniform_log_weight() const { return -std::log(static_cast<double>(n_)); }

  // Validates and normalises initial weights into next_log_w_ / next_w_.
  void set_initial_weights(std::span<const double> weights) {
    if (weights.size() != n_)
      throw std::invalid_argument("ParticleFilter::initialize: " + std::to_string(weights.size()) +
                                  " weights for " + std::to_string(n_) + " particles");
    for (std::size_t i = 0; i < n_; ++i) {
      if (!(weights[i] >= 0.0) || !std::isfinite(weights[i]))
        throw std::invalid_argument("ParticleFilter::initialize: weight " + std::to_string(i) +
                                    " is negative or not finite");
      next_log_w_[i] = std::log(weights[i]);
    }
    if (normalize_log_weights(next_log_w_, next_w_).all_impossible())
      throw std::invalid_argument("ParticleFilter::initialize: weights sum to zero");
  }

  void finish_initialization() {
    // Give the second buffer the particles' sizes, so that dynamic-size states never reallocate.
    std::copy(particles_.begin(), particles_.end(), next_.begin());
    for (std::size_t i = 0; i < n_; ++i) ancestors_[i] = i;
    ess_ = tracking::effective_sample_size(std::span<const double>(w_));
    step_ = 0;
    log_evidence_ = 0.0;
    report_ = StepReport{};
    report_.ess = ess_;
    estimate_ = particles_[0];
    estimator_.estimate(std::span<const State>(particles_), std::span<const double>(w_), estimate_);
    initialized_ = true;
  }

  // body(block, begin, end) for every block, on the pool if there is one.
  template <class Body>
  void for_each_block(Body&& body) {
    const std::size_t bs = options_.block_size, blocks = streams_.size();
    auto run = [&](std::ptrdiff_t b) {
      const auto ub = static_cast<std::size_t>(b);
      body(ub, ub * bs, std::min(n_, (ub + 1) * bs));
    };
    if (pool_)
      pool_->parallel_for(0, static_cast<std::ptrdiff_t>(blocks), run, 1);
    else
      for (std::size_t b = 0; b < blocks; ++b) run(static_cast<std::ptrdiff_t>(b));
  }

  ParticleFilterOptions options_;
  Est estimator_;
  std::size_t n_;
  std::vector<State> particles_, next_;
  std::vector<double> log_w_, next_log_w_, w_, next_w_, cdf_;
  std::vector<std::size_t> ancestors_;
  std::vector<Rng> streams_;
  Rng resample_rng_;
  std::unique_ptr<ThreadPool> pool_;
  State estimate_{};
  double ess_ = 0.0;
  double log_evidence_ = 0.0;
  std::size_t step_ = 0;
  bool initialized_ = false;
  StepReport report_;
};

}  // namespace liex::tracking
