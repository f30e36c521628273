// A stable identity string of a kinematic model, recorded in model files so that a model trained for
// one skeleton is not loaded for another:
//
//     "<name>:<J>j:<D>d:<16 hex digits>"      e.g. "mouse:5j:12d:3f0c…"
//
// <name> is the topology's `skeleton_name` (compile-time skeletons), RuntimeSkeleton::skeleton_name(),
// or "custom"; J and D are the joint and DoF counts; the hex digits are the FNV-1a 64-bit hash of,
// for every joint in order, its parent index (int32), its DoF mask bits (uint8) and its home offset at
// scale 1 (three int64 values, the offset in units of 0.1 µm, rounded). Rounding makes a float
// and a double skeleton with the same table hash alike, while any change of a bone length by more than
// 0.1 µm, of the structure or of a DoF mask changes the identity. The global scale is not part of
// the identity (it is a parameter of the estimator and recorded with it).
#pragma once

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>
#include <type_traits>

#include "liex/kinematics/kinematic_model.hpp"

namespace liex {

namespace identity_detail {

inline void fnv_bytes(std::uint64_t& h, const void* data, std::size_t n) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < n; ++i) {
    h ^= p[i];
    h *= 0x100000001b3ULL;
  }
}

/// Little-endian bytes of an integer, so the hash does not depend on the host's byte order.
template <class T>
void fnv_int(std::uint64_t& h, T v) {
  const auto u = static_cast<std::make_unsigned_t<T>>(v);
  for (std::size_t k = 0; k < sizeof(T); ++k) {
    const auto b = static_cast<unsigned char>((u >> (8 * k)) & 0xffu);
    fnv_bytes(h, &b, 1);
  }
}

/// The offset resolution of the identity hash: 1e4 units per millimetre (0.1 µm).
inline constexpr double kOffsetUnitsPerMm = 1e4;

}  // namespace identity_detail

/// The skeleton's name as recorded in model files.
template <KinematicModel M>
std::string skeleton_identity_name(const M& model) {
  if constexpr (requires { model.skeleton_name(); }) {
    const std::string n(model.skeleton_name());
    return n.empty() ? std::string("custom") : n;
  } else if constexpr (requires { M::TopologyType::skeleton_name; }) {
    return std::string(M::TopologyType::skeleton_name);
  } else {
    return "custom";
  }
}

/// The FNV-1a hash of the structure, DoF masks and scale-1 offsets (see the header comment).
template <KinematicModel M>
std::uint64_t skeleton_structure_hash(const M& model) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (int j = 0; j < model.num_joints(); ++j) {
    identity_detail::fnv_int<std::int32_t>(h, static_cast<std::int32_t>(model.parent(j)));
    identity_detail::fnv_int<std::uint8_t>(h, DofMask(model.dof(j)).bits());
    const auto& o = model.offset(j);
    for (int k = 0; k < 3; ++k)
      identity_detail::fnv_int<std::int64_t>(
          h, static_cast<std::int64_t>(std::llround(static_cast<double>(o[k]) * identity_detail::kOffsetUnitsPerMm)));
  }
  return h;
}

/// "<name>:<J>j:<D>d:<16 hex>" (see the header comment).
template <KinematicModel M>
std::string skeleton_identity(const M& model) {
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(skeleton_structure_hash(model)));
  return skeleton_identity_name(model) + ":" + std::to_string(model.num_joints()) + "j:" +
         std::to_string(model.num_dofs()) + "d:" + hex;
}

/// The name part of an identity string ("mouse" of "mouse:5j:12d:…"); the whole string if it has no ':'.
inline std::string_view skeleton_name_of_identity(std::string_view identity) {
  return identity.substr(0, identity.find(':'));
}

}  // namespace liex
