// Diagnostics and the exit-code table shared by every face of the product.
//
// Loaders and parsers report problems as values: a Diagnostic names the file, the line and
// column (1-based; 0 when unknown) and says what is wrong and what was expected. The faces
// print it as `FILE:LINE:COL: message` and map its Kind to an exit code from the table below.
#pragma once

#include <string>
#include <utility>

namespace asymov {

/// The documented exit codes (README "Exit codes"). Ranges are the contract; single values
/// inside a range name the precise reason.
enum class ExitCode : int {
  Ok = 0,
  Unsolvable = 10,     ///< proven unsolvable (goal relaxed-unreachable from the start)
  Exhausted = 11,      ///< search space exhausted without a plan
  TimeLimit = 20,      ///< --timeout reached
  MemoryLimit = 21,    ///< --memory-limit reached
  StepLimit = 22,      ///< expansion / step budget reached
  Cancelled = 23,      ///< cancelled by the caller
  BadInput = 30,       ///< syntax or semantic error in an input file
  Unsupported = 31,    ///< valid PDDL construct this product does not support
  MissingFile = 32,    ///< a file could not be opened or read
  InvalidPlan = 33,    ///< `validate`: the plan is not valid
  InputTooLarge = 34,  ///< an input exceeds a documented limit (nesting, size, DNF width)
  Usage = 35,          ///< bad command line
  Internal = 40,       ///< a bug: please report it
};

struct Diagnostic {
  enum class Kind { Syntax, Unsupported, Io, Limit };
  Kind kind = Kind::Syntax;
  std::string file;
  int line = 0;
  int col = 0;
  std::string message;

  static Diagnostic at(Kind kind, std::string file, int line, int col, std::string message) {
    Diagnostic d;
    d.kind = kind;
    d.file = std::move(file);
    d.line = line;
    d.col = col;
    d.message = std::move(message);
    return d;
  }

  /// `FILE:LINE:COL: message` (line/col omitted when unknown).
  std::string str() const {
    std::string s = file;
    if (line > 0) {
      s += ':' + std::to_string(line);
      if (col > 0) s += ':' + std::to_string(col);
    }
    s += ": " + message;
    return s;
  }

  ExitCode exit_code() const {
    switch (kind) {
      case Kind::Syntax:
        return ExitCode::BadInput;
      case Kind::Unsupported:
        return ExitCode::Unsupported;
      case Kind::Io:
        return ExitCode::MissingFile;
      case Kind::Limit:
        return ExitCode::InputTooLarge;
    }
    return ExitCode::Internal;
  }
};

}  // namespace asymov
