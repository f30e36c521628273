// Shared plumbing of the liex-* example programs: error reporting, JSON output, data paths.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <type_traits>
#include <vector>

#include <CLI/CLI.hpp>
#include <liex/io/data_dir.hpp>
#include <nlohmann/json.hpp>

namespace liex_cli {

/// Runs `body` and turns any exception into "<program>: error: <message>" on stderr and exit code 1,
/// and CLI11 parse errors into its usual message and exit code.
template <class Body>
int guarded_main(const char* program, Body&& body) {
  try {
    return body();
  } catch (const CLI::ParseError&) {
    throw;  // handled by CLI11_PARSE in the caller
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: error: %s\n", program, e.what());
    return 1;
  }
}

/// Writes a JSON document (pretty-printed); throws naming the file when it cannot.
inline void write_json(const std::filesystem::path& path, const nlohmann::ordered_json& doc) {
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
  std::ofstream f(path);
  if (!f) throw std::runtime_error(path.string() + ": cannot open for writing");
  f << doc.dump(2) << '\n';
  if (!f) throw std::runtime_error(path.string() + ": write failed");
}

/// The real-data folder: $LIEX_DATA_DIR, else the one configured at build time (../shared/data).
inline std::filesystem::path data_dir() { return liex::default_data_dir(); }

/// Parses "a,b,c" into numbers; throws with the option name on malformed input.
template <class T>
std::vector<T> parse_list(const std::string& text, const std::string& option) {
  std::vector<T> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t end = std::min(text.find(',', start), text.size());
    const std::string item = text.substr(start, end - start);
    try {
      std::size_t used = 0;
      if constexpr (std::is_integral_v<T>) {
        out.push_back(static_cast<T>(std::stoll(item, &used)));
      } else {
        out.push_back(static_cast<T>(std::stod(item, &used)));
      }
      if (used != item.size()) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      throw std::invalid_argument(option + ": '" + item + "' is not a number in '" + text + "'");
    }
    start = end + 1;
  }
  return out;
}

}  // namespace liex_cli
