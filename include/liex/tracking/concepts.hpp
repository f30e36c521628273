// The plug-in points of liex's particle filter (paper §Tracking, Algorithm 3).
//
// The filter is generic over the particle state; the model is supplied as three small objects
// checked by the concepts below (no virtual bases):
//
//   * a Transition samples x_t ~ p(x_t | x_{t-1}) ("propagate");
//   * a Likelihood scores a particle against the current observation, log p(y_t | x_t) ("measure");
//   * an Estimator turns the weighted particle set into one state ("estimate"), e.g. a weighted
//     arithmetic mean for vector states or a Karcher mean on a Lie group.
//
// Transition and Likelihood are called concurrently from several threads when the filter runs
// with threads > 1, so they are required to be callable through a const reference and must not
// mutate shared state. All randomness comes from the Rng handed in by the filter (one stream per
// block of particles, so that results do not depend on the thread count).
#pragma once

#include <concepts>
#include <span>

#include "liex/util/random.hpp"

namespace liex::tracking {

/// p(x_t | x_{t-1}): either writes the propagated state into `out` (preferred for states with
/// dynamic storage: `out` already has the right size, so nothing is allocated) or returns it.
/// `in` and `out` never alias.
template <class T, class State>
concept Transition =
    requires(const T& t, const State& in, State& out, Rng& rng) { t.propagate(in, out, rng); } ||
    requires(const T& t, const State& in, Rng& rng) {
      { t.propagate(in, rng) } -> std::convertible_to<State>;
    };

/// A Transition that can also propagate several particles in one call, `out[i]` from `in[i]`,
/// drawing from `rng` exactly as propagate would for in[0], in[1], … in turn (so both paths give
/// the same particles); the filter then uses it, in chunks of a block's particles. Lets a model
/// overlap the work of several particles (the Lie-X tracker walks their trees in lockstep).
template <class T, class State>
concept BlockTransition =
    Transition<T, State> && requires(const T& t, std::span<const State* const> in, std::span<State* const> out, Rng& rng) {
      t.propagate_block(in, out, rng);
    };

/// log p(y_t | x_t) up to an additive constant shared by all particles (include the constant if
/// the filter's log-evidence is wanted). −inf marks an impossible particle; NaN is treated as −inf.
template <class L, class State>
concept Likelihood = requires(const L& l, const State& s) {
  { l.log_likelihood(s) } -> std::convertible_to<double>;
};

/// A point estimate from the particles and their normalised weights (Σ w = 1, w ≥ 0), written into
/// `out` (which holds the previous estimate, so dynamic-size states keep their storage). Called
/// from one thread only, so the estimator may keep mutable scratch buffers; if it has
/// `prepare(std::size_t n)`, the filter's constructor calls it once so that those buffers are sized
/// before the first step.
template <class E, class State>
concept Estimator = requires(E& e, std::span<const State> particles, std::span<const double> weights,
                             State& out) { e.estimate(particles, weights, out); };

/// Draws one initial particle: `f(out, rng)` or `f(rng) -> State`.
template <class F, class State>
concept ParticleSampler =
    requires(const F& f, State& out, Rng& rng) { f(out, rng); } ||
    requires(const F& f, Rng& rng) {
      { f(rng) } -> std::convertible_to<State>;
    };

}  // namespace liex::tracking
