// Skipping tests whose real data is absent (../shared/data in CI); the folders: data_dir.hpp.
#pragma once

#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "data_dir.hpp"

/// Skips the current test with a clear message when a real-data file is absent (a user's clone
/// has no ../shared/data; CI always has it).
#define LIEX_REQUIRE_DATA(relative_path)                                                           \
  do {                                                                                             \
    const auto liex_data_path_ = liex_test::data_dir() / (relative_path);                          \
    if (!std::filesystem::exists(liex_data_path_))                                                 \
      GTEST_SKIP() << "real data not found: " << liex_data_path_.string()                          \
                   << " (set LIEX_DATA_DIR to the folder holding nyu/, bii/, utkinect/, florence3d/)"; \
  } while (0)
