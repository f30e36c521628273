// liex-mouse: the mouse pose-estimation pipeline of the paper's tables — renders training and test
// frames with the mouse set-up, trains Lie-X, evaluates it and its ablations, and writes the results
// (see examples/common/species_pipeline.hpp and docs/pipelines.md).
//
//   liex-mouse --preset quick --out out/mouse --json out/mouse.json
#include <liex/skeletons/mouse.hpp>

#include "common/species_pipeline.hpp"

int main(int argc, char** argv) {
  return liex_cli::run_species_pipeline("liex-mouse", liex::render::Species::mouse, liex::MouseSkeleton{}, argc, argv);
}
