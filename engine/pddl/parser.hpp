// PDDL 2.1 reader: text -> AST (ast.hpp), with every error located.
//
// Reading happens in two stages. A lexer + iterative s-expression builder turns the text into
// a tree, rejecting binary data, unbalanced parentheses and nesting deeper than
// `ParseLimits::max_nesting` (so no input can overflow the stack of the recursive second
// stage). The second stage reads the tree as a domain or problem and checks names, arities,
// types, scopes and the domain/problem match. Failures come back as a Diagnostic
// `FILE:LINE:COL: what is wrong, and what was expected`; nothing is ever half-returned.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

#include "common/diagnostic.hpp"
#include "pddl/ast.hpp"

namespace asymov::pddl {

struct ParseLimits {
  /// Deepest parenthesis nesting accepted; deeper input is an error located at the '(' that
  /// crosses it. Real IPC domains stay under 20.
  int max_nesting = 256;  ///< values above 1000 are treated as 1000 (stack safety)
  /// Largest file read, in bytes.
  std::size_t max_file_bytes = std::size_t{512} << 20;
};

template <class T>
struct ParseResult {
  std::optional<T> value;
  Diagnostic error;  ///< meaningful when !value
  bool ok() const { return value.has_value(); }
};

ParseResult<Domain> parse_domain_text(std::string_view text, const std::string& file,
                                      const ParseLimits& limits = {});
ParseResult<Domain> parse_domain_file(const std::string& path, const ParseLimits& limits = {});

/// The problem is checked against `domain` (objects, predicates, functions, types, name).
ParseResult<Problem> parse_problem_text(std::string_view text, const std::string& file,
                                        const Domain& domain, const ParseLimits& limits = {});
ParseResult<Problem> parse_problem_file(const std::string& path, const Domain& domain,
                                        const ParseLimits& limits = {});

/// Reads a whole file; on failure returns nullopt and fills `error` (Kind::Io or Limit).
std::optional<std::string> read_text_file(const std::string& path, std::size_t max_bytes,
                                          Diagnostic& error);

}  // namespace asymov::pddl
