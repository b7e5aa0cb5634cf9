// Atomic file output: write a temporary file beside the target, then rename over it, so a
// failure never leaves a half-written file and never destroys the previous one. One writer for
// the CLI (plans, traces, PNGs), the editor (saved files, settings) and the tests.
#pragma once

#include <unistd.h>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>

namespace asymov {

inline bool write_file_atomic(const std::string& path, const std::string& content,
                              std::string& error) {
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) {
    error = path + ": cannot write (" + std::string(std::strerror(errno)) + ")";
    return false;
  }
  const bool ok = std::fwrite(content.data(), 1, content.size(), f) == content.size() &&
                  std::fflush(f) == 0 && ::fsync(fileno(f)) == 0;
  if (std::fclose(f) != 0 || !ok || std::rename(tmp.c_str(), path.c_str()) != 0) {
    error = path + ": cannot write (" + std::string(std::strerror(errno)) + ")";
    std::remove(tmp.c_str());
    return false;
  }
  return true;
}

}  // namespace asymov
