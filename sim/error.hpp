// The simulator's one exception type: a bad scenario (message starts "file:line:column:") or an
// I/O problem (message names the folder or file).
#pragma once

#include <stdexcept>

namespace lintel::sim {

class SimError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace lintel::sim
