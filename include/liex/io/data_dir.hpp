// Where the real datasets live (nyu/, bii/, utkinect/, florence3d/): $LIEX_DATA_DIR when set, else
// the folder liex's own programs were configured with (the LIEX_DEFAULT_DATA_DIR definition of
// their build), else ../shared/data.
#pragma once

#include <cstdlib>
#include <filesystem>

namespace liex {

inline std::filesystem::path default_data_dir() {
  if (const char* env = std::getenv("LIEX_DATA_DIR"); env && *env) return env;
#ifdef LIEX_DEFAULT_DATA_DIR
  return LIEX_DEFAULT_DATA_DIR;
#else
  return "../shared/data";
#endif
}

}  // namespace liex
