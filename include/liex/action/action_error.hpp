// ActionSequenceError: a sequence that the action pipeline cannot turn into a descriptor (too few
// frames, too few usable frames, malformed pose track). Dataset tools catch it to skip the sequence
// with a warning; everything else (I/O, bad options) throws the usual std exceptions.
#pragma once

#include <stdexcept>
#include <string>

namespace liex {

class ActionSequenceError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace liex
