// A small rendered data set for estimation tests: depth frames of random poses of one species, their
// object views and ground truth.
#pragma once

#include <deque>
#include <vector>

#include <liex/estimation/cascade.hpp>
#include <liex/estimation/object_view.hpp>
#include <liex/render/setups.hpp>

namespace liex_test {

/// The mouse set-up's preprocessing: the floor (880 mm) and everything behind it is background.
inline liex::ObjectViewOptions mouse_view() {
  liex::ObjectViewOptions o;
  o.foreground.far = static_cast<float>(liex::render::setups::mouse_floor_mm - 4.0);
  return o;
}

template <liex::KinematicModel M>
struct RenderedSet {
  std::deque<liex::DepthImage> crops;  // deque: views keep pointing at their crops
  std::vector<liex::TrainingExample<M>> examples;
  std::vector<Eigen::Vector3d> starts;
};

template <liex::KinematicModel M>
RenderedSet<M> render_set(const M& model, liex::render::Species species, int frames, std::uint64_t seed,
                          const liex::ObjectViewOptions& view_options) {
  auto setup = liex::render::setups::for_species(species);
  auto renderer = liex::render::make_renderer(setup);
  auto source = liex::render::make_pose_source(setup);
  liex::Rng rng(seed);
  RenderedSet<M> set;
  liex::DepthImage depth;
  liex::ObjectViewWorkspace ws;
  for (int f = 0; f < frames; ++f) {
    const auto& sample = source.sample(rng);
    renderer.render(sample.frame_span(), rng, depth);
    Eigen::Vector3d start;
    liex::DepthView view = liex::make_object_view(depth, setup.camera, view_options, ws, start);
    set.crops.push_back(ws.crop);
    view.depth = &set.crops.back();
    liex::TrainingExample<M> ex;
    ex.view = view;
    ex.truth_params = sample.params;
    ex.truth_scale = sample.scale;
    liex::PoseCandidate<M> truth(model, ex.truth_params, ex.truth_scale);
    ex.truth = truth.frames;
    set.examples.push_back(ex);
    set.starts.push_back(start);
  }
  return set;
}

}  // namespace liex_test
