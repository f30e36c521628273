// liex-fish: the fish pose-estimation pipeline of the paper's tables — renders training and test
// frames with the fish set-up, trains Lie-X, evaluates it and its ablations, and writes the results
// (see examples/common/species_pipeline.hpp and docs/pipelines.md).
//
//   liex-fish --preset quick --out out/fish --json out/fish.json
#include <liex/skeletons/fish.hpp>

#include "common/species_pipeline.hpp"

int main(int argc, char** argv) {
  return liex_cli::run_species_pipeline("liex-fish", liex::render::Species::fish, liex::FishSkeleton{}, argc, argv);
}
