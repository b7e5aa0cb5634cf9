// Limits that environment variables may override (README "Limits"): ASYMOV_GROUND_MAX_*,
// ASYMOV_MESH_*. A value that is not a plain finite number within [min, 1e15] is ignored, so a
// typo leaves the documented default in place.
#pragma once

#include <cerrno>
#include <cmath>
#include <cstdlib>

namespace asymov {

/// Sets `out` from environment variable `name` when it holds a number in [min, 1e15].
template <class T>
void env_number(const char* name, T& out, double min) {
  const char* s = std::getenv(name);
  if (!s || !*s) return;
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(s, &end);
  if (errno != 0 || *end != '\0' || !std::isfinite(v) || v < min || v > 1e15) return;
  out = static_cast<T>(v);
}

}  // namespace asymov
