// Florence3D actions (Seidenari et al. 2013) → the generic action format (conversion.hpp).
//
// Input: Florence_dataset_WorldCoordinates.txt, per line a video id, an actor id, a class id, then 15
// joints × x y z in millimetres (head, neck, spine, L shoulder, L elbow, L wrist, R shoulder,
// R elbow, R wrist, L hip, L knee, L ankle, R hip, R knee, R ankle — the order in which
// data/skeletons/florence3d15.json lists its joints). The lines of one video form one sequence.
// Output: sequences/vVVV_aAA_<label>.txt; subject = the actor id; labels 1 … 9 = wave, drink,
// answer_phone, clap, tight_lace, sit_down, stand_up, read_watch, bow. The published release yields
// 215 sequences of 10 actors and 9 classes.
#pragma once

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "liex/action/datasets/conversion.hpp"

namespace liex {

inline constexpr std::array<const char*, 9> florence3d_classes{"wave",       "drink",    "answer_phone",
                                                               "clap",       "tight_lace", "sit_down",
                                                               "stand_up",   "read_watch", "bow"};

/// Converts the Florence3D folder `data_dir` into `out_dir` (manifest.csv + sequences/).
inline DatasetConversion convert_florence3d(const std::filesystem::path& data_dir, const std::filesystem::path& out_dir,
                                            const ConvertOptions& options = {}) {
  DatasetConversion c;
  c.dataset = "florence3d";
  const std::filesystem::path path = data_dir / "Florence_dataset_WorldCoordinates.txt";
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error("Florence3D: cannot open '" + path.string() + "'");
  struct Video {
    long long actor = 0, cls = 0;
    std::vector<double> values;  // 45 per frame
    int first_line = 0;
  };
  std::map<long long, Video> videos;
  std::vector<long long> order;
  std::string line;
  std::vector<double> v;
  int line_no = 0;
  while (std::getline(f, line)) {
    ++line_no;
    convert_detail::parse_numbers(line, v, path.string(), line_no);
    if (v.empty()) continue;
    if (v.size() != 48)
      throw std::runtime_error("Florence3D '" + path.string() + "', line " + std::to_string(line_no) + ": " +
                               std::to_string(v.size()) + " values, expected video, actor, class and 15 × 3 coordinates");
    const auto id = std::llround(v[0]), actor = std::llround(v[1]), cls = std::llround(v[2]);
    auto it = videos.find(id);
    if (it == videos.end()) {
      it = videos.emplace(id, Video{actor, cls, {}, line_no}).first;
      order.push_back(id);
    } else if (it->second.actor != actor || it->second.cls != cls) {
      throw std::runtime_error("Florence3D '" + path.string() + "', line " + std::to_string(line_no) + ": video " +
                               std::to_string(id) + " changes actor or class");
    }
    it->second.values.insert(it->second.values.end(), v.begin() + 3, v.end());
  }
  std::filesystem::create_directories(out_dir / "sequences");
  for (long long id : order) {
    const Video& vd = videos.at(id);
    if (vd.cls < 1 || vd.cls > static_cast<long long>(florence3d_classes.size())) {
      convert_detail::note(options, c, "video " + std::to_string(id) + ": unknown class " + std::to_string(vd.cls) + "; skipped");
      continue;
    }
    const std::string label = florence3d_classes[static_cast<std::size_t>(vd.cls - 1)];
    const int n = static_cast<int>(vd.values.size() / 45);
    PoseSequence seq = PoseSequence::zeros(n, 15);
    for (int k = 0; k < n; ++k)
      for (int j = 0; j < 15; ++j)
        for (int d = 0; d < 3; ++d)
          seq.points(d, static_cast<Eigen::Index>(k) * 15 + j) = vd.values[static_cast<std::size_t>(45 * k + 3 * j + d)];
    convert_detail::emit(out_dir,
                         "v" + convert_detail::zero_pad(id, 3) + "_a" + convert_detail::zero_pad(vd.actor, 2) + "_" + label + ".txt",
                         seq,
                         "Florence3D video " + std::to_string(id) + ", actor " + std::to_string(vd.actor) + ", class " +
                             std::to_string(vd.cls) + " (" + label + "), mm, dataset joint order (from line " +
                             std::to_string(vd.first_line) + ")",
                         label, std::to_string(vd.actor), c);
  }
  convert_detail::finish(out_dir, c);
  return c;
}

}  // namespace liex
