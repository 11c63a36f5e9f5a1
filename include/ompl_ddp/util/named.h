// The entry of a name in a table of named entries (each with a `name` member): parameters,
// presets. One lookup, and one error that lists what there is.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace ompl_ddp::util {

/// Throws std::invalid_argument "unknown <what> \"<name>\" (known: a, b, c)".
template <typename T>
const T& findNamed(const std::vector<T>& table, const std::string& name, const std::string& what) {
  std::string known;
  for (const T& entry : table) {
    if (name == entry.name) return entry;
    known += (known.empty() ? "" : ", ") + std::string(entry.name);
  }
  throw std::invalid_argument("unknown " + what + " \"" + name + "\" (known: " + known + ")");
}

}  // namespace ompl_ddp::util
