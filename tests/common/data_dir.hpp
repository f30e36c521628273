// Locating the real datasets (../shared/data in CI) and the shipped skeleton files from tests and
// benchmarks (no GoogleTest here; test_data.hpp adds the skip macro).
#pragma once

#include <filesystem>

#include <liex/io/data_dir.hpp>

namespace liex_test {

/// The data folder: $LIEX_DATA_DIR if set, else the path configured at build time.
inline std::filesystem::path data_dir() { return liex::default_data_dir(); }

/// The folder of shipped skeleton JSON files (data/skeletons in the source tree).
inline std::filesystem::path skeleton_dir() {
#ifdef LIEX_DEFAULT_SKELETON_DIR
  return LIEX_DEFAULT_SKELETON_DIR;
#else
  return "data/skeletons";
#endif
}

}  // namespace liex_test
