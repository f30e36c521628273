// liex-hand: the hand pose-estimation pipeline of the paper's tables — renders training and test
// frames with the hand set-up, trains Lie-X, evaluates it and its ablations, and writes the results
// (see examples/common/species_pipeline.hpp and docs/pipelines.md).
//
//   liex-hand --preset quick --out out/hand --json out/hand.json
#include <liex/skeletons/hand.hpp>

#include "common/species_pipeline.hpp"

int main(int argc, char** argv) {
  return liex_cli::run_species_pipeline("liex-hand", liex::render::Species::hand, liex::HandSkeleton{}, argc, argv);
}
