// The documented limits of the YAML/JSON readers (README "Limits"), shared by the world and
// scenario loaders, the links file and the plan file (which yaml-cpp reads too).
//
// yaml-cpp builds ~600-800 bytes of nodes per value and takes seconds per million, so the
// file size alone does not bound it: 8 MiB of commas is 8 million null nodes, gigabytes and
// minutes. Before yaml-cpp sees a text, yaml_over_limits() counts the characters that can start
// a node — `,` `[` `{` `:` `-` `?` and line breaks, also inside strings and comments (an
// over-estimate, never an under-estimate) — and refuses the text at the one that crosses
// kMaxYamlNodes, located. yaml-cpp's own nesting limit (500 levels) stops deep nesting.
#pragma once

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <system_error>

#include "common/diagnostic.hpp"

namespace asymov {

/// Largest YAML or JSON input file read (scenario, world, links, plan, OMPL.app .cfg).
inline constexpr std::uintmax_t kMaxYamlBytes = 16ull << 20;
/// Most node-starting characters in one YAML/JSON text (an upper estimate of its nodes).
inline constexpr std::size_t kMaxYamlNodes = 1'000'000;

/// A located Limit diagnostic when `text` may hold more than `max_nodes` nodes.
inline std::optional<Diagnostic> yaml_over_limits(std::string_view text, const std::string& file,
                                                  std::size_t max_nodes = kMaxYamlNodes) {
  std::size_t count = 0;
  int line = 1;
  std::size_t line_start = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    const bool starts =
        c == ',' || c == '[' || c == '{' || c == ':' || c == '-' || c == '?' || c == '\n';
    if (starts && ++count > max_nodes)
      return Diagnostic::at(Diagnostic::Kind::Limit, file, line,
                            static_cast<int>(i - line_start) + 1,
                            "more than " + std::to_string(max_nodes) +
                                " YAML nodes by here (the limit, counted as separators and line "
                                "breaks); expected a smaller file (put geometry in mesh files)");
    if (c == '\n') {
      ++line;
      line_start = i + 1;
    }
  }
  return std::nullopt;
}

/// Reads a whole text file of at most `max_bytes`; a Diagnostic (Io, or Limit naming the
/// limit) otherwise. The size is checked before anything is read, and again while reading (a
/// file that grows, or a pipe).
inline std::optional<std::string> read_text_limited(const std::string& path,
                                                    std::uintmax_t max_bytes, Diagnostic& error) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    error = Diagnostic::at(Diagnostic::Kind::Io, path, 0, 0, "is a directory, expected a file");
    return std::nullopt;
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    error = Diagnostic::at(Diagnostic::Kind::Io, path, 0, 0, "cannot open file");
    return std::nullopt;
  }
  const auto over = [&] {
    error = Diagnostic::at(Diagnostic::Kind::Limit, path, 0, 0,
                           "file is over the limit of " + std::to_string(max_bytes >> 20) + " MiB");
    return std::nullopt;
  };
  if (const auto size = std::filesystem::file_size(path, ec); !ec && size > max_bytes)
    return over();
  std::string text;
  char buf[1 << 16];
  while (in.read(buf, sizeof buf) || in.gcount() > 0) {
    text.append(buf, static_cast<std::size_t>(in.gcount()));
    if (text.size() > max_bytes) return over();
  }
  return text;
}

}  // namespace asymov
