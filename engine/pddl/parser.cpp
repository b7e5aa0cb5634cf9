#include "pddl/parser.hpp"
#include "pddl/types.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <unordered_map>
#include <unordered_set>
#include <utility>

namespace asymov::pddl {
namespace {

// ---------------------------------------------------------------------------------------------
// Stage 1: s-expressions.

class SNode;

/// A list's children: contiguous nodes of the forest (a span; std::span's size_t would make
/// SNode 8 bytes bigger).
class Kids {
 public:
  Kids() = default;
  Kids(const SNode* p, std::uint32_t n) : p_(p), n_(n) {}
  std::size_t size() const { return n_; }
  bool empty() const { return n_ == 0; }
  inline const SNode& operator[](std::size_t k) const;
  const SNode* begin() const { return p_; }
  inline const SNode* end() const;

 private:
  const SNode* p_ = nullptr;
  std::uint32_t n_ = 0;
};

/// An atom (a view of the lower-cased text) or a list (a view of its children in the forest):
/// 24 bytes, trivially copyable. A 20 MB problem is some 3 million nodes.
class SNode {
 public:
  static SNode make_atom(std::string_view text, Loc loc) {
    SNode n;
    n.chars_ = text.data();
    n.size_ = static_cast<std::uint32_t>(text.size());
    n.loc = loc;
    return n;
  }
  static SNode make_list(const SNode* kids, std::uint32_t n, Loc loc) {
    SNode s;
    s.kids_ = kids;
    s.size_ = n;
    s.list_ = true;
    s.loc = loc;
    return s;
  }
  bool is_list() const { return list_; }
  /// Empty for a list.
  std::string_view atom() const {
    return list_ ? std::string_view{} : std::string_view(chars_, size_);
  }
  Kids kids() const { return list_ ? Kids(kids_, size_) : Kids(); }

  Loc loc;

 private:
  union {
    const char* chars_ = nullptr;
    const SNode* kids_;
  };
  std::uint32_t size_ = 0;
  bool list_ = false;
};
const SNode& Kids::operator[](std::size_t k) const {
  return p_[k];
}
const SNode* Kids::end() const {
  return p_ + n_;
}

static_assert(sizeof(SNode) <= 24, "SNode is the parse's memory: keep it small");

/// The s-expressions of one file. Nodes point into `text` (the lower-cased copy, when the file
/// had upper case, else the caller's text, which must outlive the forest) and into `chunks`.
struct Forest {
  std::string lowered;
  std::vector<std::unique_ptr<SNode[]>> chunks;
  Kids top;
};

struct Fail {
  Diagnostic diag;
};

// std::string + std::string_view (C++26 has them): the messages quote the forest's atoms.
std::string operator+(std::string a, std::string_view b) {
  return a.append(b);
}
std::string operator+(const char* a, std::string_view b) {
  return std::string(a).append(b);
}

[[noreturn]] void fail(const std::string& file, Loc loc, const std::string& msg,
                       Diagnostic::Kind kind = Diagnostic::Kind::Syntax) {
  throw Fail{Diagnostic{kind, file, loc.line, loc.col, msg}};
}

std::string printable(unsigned char c) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "0x%02x", c);
  return buf;
}

/// Bump allocation of the lists' children, in chunks of at least 64 Ki nodes.
class NodeArena {
 public:
  explicit NodeArena(Forest& f) : f_(f) {}
  SNode* take(std::size_t n) {
    if (n > left_) {
      const std::size_t size = std::max<std::size_t>(n, std::size_t{1} << 16);
      f_.chunks.push_back(std::make_unique_for_overwrite<SNode[]>(size));
      next_ = f_.chunks.back().get();
      left_ = size;
    }
    SNode* p = next_;
    next_ += n;
    left_ -= n;
    return p;
  }

 private:
  Forest& f_;
  SNode* next_ = nullptr;
  std::size_t left_ = 0;
};

constexpr bool is_space(unsigned char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v';
}

/// Builds the s-expression forest of `text` without recursion, in one pass: a stack of the
/// finished nodes whose list is still open; a list's closing ')' moves its children into the
/// arena, contiguous. Locations are the line and the byte column (from the line's start).
void read_sexprs(std::string_view text, const std::string& file, const ParseLimits& limits,
                 Forest& forest) {
  if (std::any_of(text.begin(), text.end(), [](char c) { return c >= 'A' && c <= 'Z'; })) {
    forest.lowered.assign(text);
    for (char& c : forest.lowered)
      if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
    text = forest.lowered;
  }
  const int max_nesting = std::min(limits.max_nesting, 1000);
  NodeArena arena(forest);
  struct Open {
    std::size_t first;  // its first child in `done`
    Loc loc;
  };
  std::vector<SNode> done;
  std::vector<Open> open;
  const char* const base = text.data();
  const std::size_t n = text.size();
  int line = 1;
  std::size_t line_start = 0;  // offset of the current line's first byte
  auto loc_at = [&](std::size_t at) { return Loc{line, static_cast<int>(at - line_start) + 1}; };
  std::size_t i = 0;
  while (i < n) {
    const unsigned char c = static_cast<unsigned char>(base[i]);
    if (c == '\n') {
      ++line;
      line_start = ++i;
      continue;
    }
    if (is_space(c)) {
      ++i;
      continue;
    }
    if (c == '(') {
      if (static_cast<int>(open.size()) >= max_nesting) {
        fail(file, loc_at(i),
             "parentheses nested deeper than " + std::to_string(max_nesting) +
                 " levels (the documented limit); expected flatter PDDL",
             Diagnostic::Kind::Limit);
      }
      open.push_back({done.size(), loc_at(i)});
      ++i;
      continue;
    }
    if (c == ')') {
      if (open.empty()) fail(file, loc_at(i), "unbalanced ')': no '(' is open here");
      const Open o = open.back();
      open.pop_back();
      const std::size_t k = done.size() - o.first;
      if (k > std::numeric_limits<std::uint32_t>::max())
        fail(file, o.loc, "a list of more than 2^32 elements", Diagnostic::Kind::Limit);
      SNode* kids = k ? arena.take(k) : nullptr;
      std::copy(done.begin() + static_cast<std::ptrdiff_t>(o.first), done.end(), kids);
      done.resize(o.first);
      done.push_back(SNode::make_list(kids, static_cast<std::uint32_t>(k), o.loc));
      ++i;
      continue;
    }
    if (c == ';') {
      const void* nl = std::memchr(base + i, '\n', n - i);
      const std::size_t stop =
          nl ? static_cast<std::size_t>(static_cast<const char*>(nl) - base) : n;
      if (const void* z = std::memchr(base + i, '\0', stop - i)) {
        fail(file, loc_at(static_cast<std::size_t>(static_cast<const char*>(z) - base)),
             "binary data (a NUL byte) in a comment");
      }
      i = stop;
      continue;
    }
    if (c == '\0') fail(file, loc_at(i), "binary data (a NUL byte); expected PDDL text");
    if (c < 0x20 || c == 0x7f) {
      fail(file, loc_at(i), "binary data (control byte " + printable(c) + "); expected PDDL text");
    }
    if (c >= 0x80) {
      fail(file, loc_at(i),
           "non-ASCII byte " + printable(c) + " outside a comment; expected a PDDL name");
    }
    const std::size_t from = i;
    const bool variable = c == '?';
    ++i;
    while (i < n) {
      const unsigned char d = static_cast<unsigned char>(base[i]);
      if (d == '(' || d == ')' || d == ';' || d <= 0x20 || d == 0x7f) break;
      // `(aircraft?a)`: a '?' inside a name starts a variable, as in FF's and VAL's lexers
      if (d == '?' && !variable) break;
      if (d >= 0x80) {
        fail(file, loc_at(i),
             "non-ASCII byte " + printable(d) +
                 " in a name; expected ASCII letters, digits, "
                 "'-' or '_'");
      }
      ++i;
    }
    done.push_back(SNode::make_atom(text.substr(from, i - from), loc_at(from)));
  }
  if (!open.empty()) {
    fail(file, open.back().loc,
         "unclosed '(' (file ends inside it); expected ')' before the end of the file");
  }
  SNode* top = done.empty() ? nullptr : arena.take(done.size());
  std::copy(done.begin(), done.end(), top);
  forest.top = Kids(top, static_cast<std::uint32_t>(done.size()));
}

// ---------------------------------------------------------------------------------------------
// Stage 2: domain and problem.

bool is_number(std::string_view sv, double* out) {
  if (sv.empty()) return false;
  const std::string s(sv);  // strtod's grammar needs a terminated string (numbers are short)
  const char c = s[0];
  if (!(std::isdigit(static_cast<unsigned char>(c)) || c == '-' || c == '+' || c == '.')) {
    return false;
  }
  if ((c == '-' || c == '+') && s.size() == 1) return false;
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size()) return false;
  if (out) *out = v;
  return true;
}

bool is_name(std::string_view s) {
  if (s.empty()) return false;
  if (!std::isalpha(static_cast<unsigned char>(s[0])) && s[0] != '_') return false;
  for (char c : s) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.' ||
          c == '@' || c == '!')) {
      return false;
    }
  }
  return true;
}

const std::set<std::string, std::less<>>& supported_requirements() {
  static const std::set<std::string, std::less<>> r = {":strips",
                                                       ":typing",
                                                       ":negative-preconditions",
                                                       ":disjunctive-preconditions",
                                                       ":equality",
                                                       ":existential-preconditions",
                                                       ":universal-preconditions",
                                                       ":quantified-preconditions",
                                                       ":conditional-effects",
                                                       ":adl",
                                                       ":numeric-fluents",
                                                       ":fluents",
                                                       ":action-costs"};
  return r;
}

const std::set<std::string, std::less<>>& unsupported_requirements() {
  static const std::set<std::string, std::less<>> r = {":durative-actions",
                                                       ":duration-inequalities",
                                                       ":continuous-effects",
                                                       ":derived-predicates",
                                                       ":timed-initial-literals",
                                                       ":preferences",
                                                       ":constraints",
                                                       ":object-fluents",
                                                       ":time",
                                                       ":numeric-fluents-in-durations"};
  return r;
}

/// Heterogeneous lookup (string_view keys into std::string maps).
struct SvHash {
  using is_transparent = void;
  std::size_t operator()(std::string_view s) const { return std::hash<std::string_view>{}(s); }
};

/// Names -> ids by open addressing (linear probing, load at most 1/2): a million objects' names
/// in 16 bytes a slot, mostly one probe (std::unordered_map: a node and a cache miss each, the
/// parse's hottest spot). Keys are views; what they view must outlive the map.
class NameTable {
 public:
  void reserve(std::size_t n) {
    std::size_t cap = 16;
    while (cap < 2 * n) cap *= 2;
    if (cap > slots_.size()) rehash(cap);
  }
  /// The id of `name`, or nullptr.
  const std::uint32_t* find(std::string_view name) const {
    if (slots_.empty()) return nullptr;
    for (std::size_t i = hash(name) & mask();; i = (i + 1) & mask()) {
      const Slot& s = slots_[i];
      if (s.len == 0) return nullptr;
      if (s.view() == name) return &s.id;
    }
  }
  /// Brings `name`'s first slot towards the cache: a table of a million names is far bigger
  /// than the cache, and a lookup is one miss; the lists are read a few names ahead.
  void prefetch(std::string_view name) const {
    if (!slots_.empty()) __builtin_prefetch(&slots_[hash(name) & mask()]);
  }
  /// Adds `name` -> `id` unless `name` is there; returns its id and whether it was added.
  std::pair<std::uint32_t, bool> insert(std::string_view name, std::uint32_t id) {
    if (2 * (size_ + 1) > slots_.size()) rehash(std::max<std::size_t>(16, 2 * slots_.size()));
    for (std::size_t i = hash(name) & mask();; i = (i + 1) & mask()) {
      Slot& s = slots_[i];
      if (s.len == 0) {
        s = {name.data(), static_cast<std::uint32_t>(name.size()), id};
        ++size_;
        return {id, true};
      }
      if (s.view() == name) return {s.id, false};
    }
  }

 private:
  struct Slot {
    const char* chars = nullptr;
    std::uint32_t len = 0;  // 0: empty (names are never empty)
    std::uint32_t id = 0;
    std::string_view view() const { return {chars, len}; }
  };
  static std::size_t hash(std::string_view s) { return std::hash<std::string_view>{}(s); }
  std::size_t mask() const { return slots_.size() - 1; }
  void rehash(std::size_t cap) {
    std::vector<Slot> old(cap);
    old.swap(slots_);
    for (const Slot& s : old) {
      if (s.len == 0) continue;
      std::size_t i = hash(s.view()) & mask();
      while (slots_[i].len != 0) i = (i + 1) & mask();
      slots_[i] = s;
    }
  }
  std::vector<Slot> slots_;
  std::size_t size_ = 0;
};

/// How far ahead a long list's names are prefetched from a NameTable.
constexpr std::size_t kAhead = 8;

struct Signature {
  std::vector<std::vector<std::string>> arg_types;
  Loc loc;
};

class Reader {
 public:
  Reader(std::string file) : file_(std::move(file)) {}

  Domain read_domain(Kids top) {
    const SNode& def = expect_single_define(top, "domain");
    Domain d;
    d.file = file_;
    d.name = read_header_name(def, "domain");
    // Sections may come in any order; read declarations before their users.
    std::map<std::string, const SNode*, std::less<>> seen;
    std::vector<const SNode*> actions;
    for (std::size_t k = 2; k < def.kids().size(); ++k) {
      const SNode& sec = def.kids()[k];
      if (!sec.is_list() || sec.kids().empty() || sec.kids()[0].is_list()) {
        fail(file_, sec.loc,
             "expected a domain section such as (:predicates ...) or (:action ...)");
      }
      const std::string_view key = sec.kids()[0].atom();
      if (key == ":durative-action") {
        fail(file_, sec.loc, "durative actions (:durative-action) are not supported",
             Diagnostic::Kind::Unsupported);
      }
      if (key == ":derived") {
        fail(file_, sec.loc, "derived predicates (:derived) are not supported",
             Diagnostic::Kind::Unsupported);
      }
      if (key == ":constraints") {
        fail(file_, sec.loc, "state-trajectory constraints (:constraints) are not supported",
             Diagnostic::Kind::Unsupported);
      }
      if (key == ":action") {
        actions.push_back(&sec);
        continue;
      }
      if (key != ":requirements" && key != ":types" && key != ":constants" &&
          key != ":predicates" && key != ":functions") {
        fail(file_, sec.kids()[0].loc,
             "unknown domain section '" + key +
                 "'; expected :requirements, :types, :constants, :predicates, :functions or "
                 ":action");
      }
      if (seen.count(key)) {
        fail(file_, sec.loc, "duplicate " + key + " section; expected it once");
      }
      seen.insert_or_assign(std::string(key), &sec);
    }
    if (auto it = seen.find(":requirements"); it != seen.end()) {
      d.requirements = read_requirements(*it->second);
    }
    types_.emplace("object");
    if (auto it = seen.find(":types"); it != seen.end()) read_types(*it->second, d);
    if (auto it = seen.find(":constants"); it != seen.end()) {
      d.constants = read_typed_list(*it->second, 1, false, "constant");
      for (const auto& c : d.constants) declare_object(c, "constant");
    }
    if (auto it = seen.find(":predicates"); it != seen.end()) read_predicates(*it->second, d);
    if (auto it = seen.find(":functions"); it != seen.end()) read_functions(*it->second, d);
    std::set<std::string> action_names;
    for (const SNode* a : actions) {
      Action act = read_action(*a);
      if (!action_names.insert(act.name).second) {
        fail(file_, a->loc, "duplicate action '" + act.name + "'; expected unique action names");
      }
      d.actions.push_back(std::move(act));
    }
    return d;
  }

  Problem read_problem(Kids top, const Domain& dom) {
    load_domain(dom);
    const SNode& def = expect_single_define(top, "problem");
    Problem p;
    p.file = file_;
    p.name = read_header_name(def, "problem");
    std::map<std::string, const SNode*, std::less<>> seen;
    for (std::size_t k = 2; k < def.kids().size(); ++k) {
      const SNode& sec = def.kids()[k];
      if (!sec.is_list() || sec.kids().empty() || sec.kids()[0].is_list()) {
        fail(file_, sec.loc, "expected a problem section such as (:objects ...) or (:init ...)");
      }
      const std::string_view key = sec.kids()[0].atom();
      if (key == ":constraints") {
        fail(file_, sec.loc, "state-trajectory constraints (:constraints) are not supported",
             Diagnostic::Kind::Unsupported);
      }
      if (key != ":domain" && key != ":requirements" && key != ":objects" && key != ":init" &&
          key != ":goal" && key != ":metric") {
        fail(file_, sec.kids()[0].loc,
             "unknown problem section '" + key +
                 "'; expected :domain, :requirements, :objects, :init, :goal or :metric");
      }
      if (seen.count(key)) fail(file_, sec.loc, "duplicate " + key + " section; expected it once");
      seen.insert_or_assign(std::string(key), &sec);
    }
    auto dom_it = seen.find(":domain");
    if (dom_it == seen.end()) {
      fail(file_, def.loc, "missing (:domain NAME); expected it after (problem NAME)");
    }
    {
      const SNode& sec = *dom_it->second;
      if (sec.kids().size() != 2 || sec.kids()[1].is_list()) {
        fail(file_, sec.loc, "expected (:domain NAME)");
      }
      p.domain_name = sec.kids()[1].atom();
      if (p.domain_name != dom.name) {
        fail(file_, sec.kids()[1].loc,
             "problem is for domain '" + p.domain_name + "' but the domain file " + dom.file +
                 " defines domain '" + dom.name + "'; expected matching names");
      }
    }
    if (auto it = seen.find(":requirements"); it != seen.end()) read_requirements(*it->second);
    if (auto it = seen.find(":objects"); it != seen.end()) {
      // The duplicate check's table becomes the objects' table: one insertion per object.
      p.objects = read_typed_list(*it->second, 1, false, "object", false, &problem_objects_);
      problem_object_types_.reserve(p.objects.size());
      for (const auto& o : p.objects) {
        const std::uint32_t id = type_list_id(o.types);
        const std::uint32_t* constant = objects_.find(o.name);
        if (constant && *constant != id) fail_redeclared(o, "object");
        problem_object_types_.push_back(id);
      }
    }
    if (auto it = seen.find(":init"); it != seen.end()) read_init(*it->second, p);
    auto goal_it = seen.find(":goal");
    if (goal_it == seen.end()) fail(file_, def.loc, "missing (:goal ...); expected a goal");
    {
      const SNode& sec = *goal_it->second;
      if (sec.kids().size() != 2) fail(file_, sec.loc, "expected (:goal CONDITION)");
      p.goal = read_condition(sec.kids()[1]);
    }
    if (auto it = seen.find(":metric"); it != seen.end()) {
      const SNode& sec = *it->second;
      if (sec.kids().size() != 3 || sec.kids()[1].is_list()) {
        fail(file_, sec.loc, "expected (:metric minimize|maximize EXPRESSION)");
      }
      if (sec.kids()[1].atom() == "minimize") {
        p.metric.sense = Metric::Sense::Minimize;
      } else if (sec.kids()[1].atom() == "maximize") {
        p.metric.sense = Metric::Sense::Maximize;
      } else {
        fail(file_, sec.kids()[1].loc,
             "unknown metric direction '" + sec.kids()[1].atom() +
                 "'; expected minimize or maximize");
      }
      metric_context_ = true;
      p.metric.expr = read_num_expr(sec.kids()[2]);
      metric_context_ = false;
      p.metric.loc = sec.loc;
    }
    return p;
  }

 private:
  std::string file_;
  std::set<std::string, std::less<>> types_;
  pddl::TypeParents type_parents_;
  /// Object and constant names (views of the forest's atoms or of the domain's constants,
  /// which outlive the reader's use of them) -> their types, interned: a million objects of
  /// one type share one list.
  NameTable objects_;          // the domain's constants
  NameTable problem_objects_;  // the problem's objects -> their index (a constant may be too)
  std::vector<std::uint32_t> problem_object_types_;  // by index
  std::deque<std::vector<std::string>> type_lists_;  // stable references
  std::map<std::vector<std::string>, std::uint32_t> type_list_ids_;
  /// is_subtype() of a (type, wanted type) pair, "type\0want" -> answer: a fact's arguments
  /// are checked against subtypes without walking the hierarchy each time.
  std::unordered_map<std::string, bool> subtype_memo_;
  std::unordered_map<std::string, Signature, SvHash, std::equal_to<>> predicates_;
  std::unordered_map<std::string, Signature, SvHash, std::equal_to<>> functions_;
  std::vector<TypedName> scope_;  // variables in scope, innermost last
  bool metric_context_ = false;

  const SNode& expect_single_define(Kids top, const char* what) {
    if (top.empty()) {
      fail(file_, {1, 1}, std::string("empty file; expected (define (") + what + " NAME) ...)");
    }
    const SNode& def = top[0];
    if (!def.is_list() || def.kids().empty() || def.kids()[0].is_list() ||
        def.kids()[0].atom() != "define") {
      fail(file_, def.loc, std::string("expected (define (") + what + " NAME) ...)");
    }
    if (top.size() > 1) {
      fail(file_, top[1].loc,
           "text after the end of (define ...); expected nothing but comments here");
    }
    return def;
  }

  std::string read_header_name(const SNode& def, const char* what) {
    if (def.kids().size() < 2 || !def.kids()[1].is_list() || def.kids()[1].kids().size() != 2 ||
        def.kids()[1].kids()[0].is_list() || def.kids()[1].kids()[0].atom() != what ||
        def.kids()[1].kids()[1].is_list()) {
      const Loc loc = def.kids().size() >= 2 ? def.kids()[1].loc : def.loc;
      std::string other = std::string(what) == "domain" ? "problem" : "domain";
      if (def.kids().size() >= 2 && def.kids()[1].is_list() && !def.kids()[1].kids().empty() &&
          !def.kids()[1].kids()[0].is_list() && def.kids()[1].kids()[0].atom() == other) {
        fail(file_, loc, "this file defines a " + other + "; expected a " + what + " file here");
      }
      fail(file_, loc, std::string("expected (") + what + " NAME) after define");
    }
    return std::string(def.kids()[1].kids()[1].atom());
  }

  std::vector<std::string> read_requirements(const SNode& sec) {
    std::vector<std::string> reqs;
    for (std::size_t k = 1; k < sec.kids().size(); ++k) {
      const SNode& r = sec.kids()[k];
      if (r.is_list()) fail(file_, r.loc, "expected a requirement keyword such as :strips");
      if (unsupported_requirements().count(r.atom())) {
        fail(file_, r.loc, "requirement " + r.atom() + " is not supported",
             Diagnostic::Kind::Unsupported);
      }
      if (!supported_requirements().count(r.atom())) {
        fail(file_, r.loc,
             "unknown requirement '" + r.atom() + "'; expected a PDDL 2.1 requirement keyword");
      }
      reqs.emplace_back(r.atom());
    }
    return reqs;
  }

  // A typed list of names (kind 1) or variables (kind 2) from kids[start...].
  /// `names`, when given, is the duplicate check's table, left with every name -> its index.
  std::vector<TypedName> read_typed_list(const SNode& list, std::size_t start, bool variables,
                                         const char* what, bool allow_duplicates = false,
                                         NameTable* names = nullptr) {
    std::vector<TypedName> out;
    out.reserve(list.kids().size());
    NameTable local;
    NameTable& seen = names ? *names : local;
    if (!allow_duplicates) seen.reserve(list.kids().size());
    std::size_t pending_from = 0;
    for (std::size_t k = start; k < list.kids().size(); ++k) {
      const SNode& item = list.kids()[k];
      if (!allow_duplicates && k + kAhead < list.kids().size())
        seen.prefetch(list.kids()[k + kAhead].atom());
      if (!item.is_list() && item.atom() == "-") {
        if (out.size() == pending_from) {
          fail(file_, item.loc,
               std::string("'-' with no ") + what + " before it; expected NAME - TYPE");
        }
        if (k + 1 >= list.kids().size()) {
          fail(file_, item.loc, "'-' at the end of a typed list; expected a type after it");
        }
        std::vector<std::string> types = read_type_spec(list.kids()[k + 1]);
        for (std::size_t j = pending_from; j < out.size(); ++j) out[j].types = types;
        pending_from = out.size();
        ++k;
        continue;
      }
      if (item.is_list()) {
        fail(file_, item.loc,
             std::string("unexpected list; expected a ") + what +
                 (variables ? " variable (?name)" : " name"));
      }
      if (variables) {
        if (item.atom().size() < 2 || item.atom()[0] != '?' || !is_name(item.atom().substr(1))) {
          fail(file_, item.loc, "'" + item.atom() + "' is not a variable; expected ?name");
        }
      } else if (!is_name(item.atom())) {
        fail(file_, item.loc,
             "'" + item.atom() + "' is not a valid " + what +
                 " name; expected a name starting "
                 "with a letter");
      }
      // A set, not a scan of `out`: a problem may list a million objects.
      if (!allow_duplicates &&
          !seen.insert(item.atom(), static_cast<std::uint32_t>(out.size())).second) {
        fail(file_, item.loc,
             std::string("duplicate ") + (variables ? "parameter '" : std::string(what) + " '") +
                 item.atom() + "'; expected distinct names");
      }
      out.push_back({std::string(item.atom()), {"object"}, item.loc});
    }
    return out;
  }

  std::vector<std::string> read_type_spec(const SNode& spec) {
    std::vector<std::string> types;
    if (spec.is_list()) {
      if (spec.kids().size() < 2 || spec.kids()[0].is_list() || spec.kids()[0].atom() != "either") {
        fail(file_, spec.loc, "expected a type name or (either TYPE ...)");
      }
      for (std::size_t j = 1; j < spec.kids().size(); ++j) {
        if (spec.kids()[j].is_list()) fail(file_, spec.kids()[j].loc, "expected a type name");
        types.push_back(check_type(spec.kids()[j]));
      }
    } else {
      types.push_back(check_type(spec));
    }
    return types;
  }

  std::string check_type(const SNode& t) {
    if (!types_.count(t.atom())) {
      fail(file_, t.loc, "unknown type '" + t.atom() + "'; expected a type declared in :types");
    }
    return std::string(t.atom());
  }

  void read_types(const SNode& sec, Domain& d) {
    // Declare all names first so a type may be used as a parent before its own entry.
    for (std::size_t k = 1; k < sec.kids().size(); ++k) {
      const SNode& item = sec.kids()[k];
      if (!item.is_list() && item.atom() != "-") {
        if (!is_name(item.atom())) {
          fail(file_, item.loc, "'" + item.atom() + "' is not a valid type name");
        }
        types_.emplace(item.atom());
      } else if (!item.is_list()) {
        ++k;  // skip the parent spec; checked below
        if (k < sec.kids().size() && !sec.kids()[k].is_list()) types_.emplace(sec.kids()[k].atom());
        if (k < sec.kids().size() && sec.kids()[k].is_list()) {
          for (std::size_t j = 1; j < sec.kids()[k].kids().size(); ++j) {
            if (!sec.kids()[k].kids()[j].is_list()) types_.emplace(sec.kids()[k].kids()[j].atom());
          }
        }
      }
    }
    // A type listed twice gets both parents (`area - object ... area - surface`).
    std::vector<TypedName> list = read_typed_list(sec, 1, false, "type", true);
    std::map<std::string, std::vector<std::string>> parents;
    std::map<std::string, std::size_t> index;
    for (auto& t : list) {
      if (t.name == "object") continue;
      if (t.name == "number")
        fail(file_, t.loc, "'number' is reserved; expected another type name");
      auto it = index.find(t.name);
      if (it != index.end()) {
        auto& ps = d.types[it->second].parents;
        for (const auto& p : t.types) {
          if (std::find(ps.begin(), ps.end(), p) == ps.end()) ps.push_back(p);
        }
        parents[t.name] = ps;
        continue;
      }
      index[t.name] = d.types.size();
      d.types.push_back({t.name, t.types, t.loc});
      parents[t.name] = t.types;
    }
    // Parents named only as parents are roots under object.
    for (const auto& [name, ps] : std::map<std::string, std::vector<std::string>>(parents)) {
      for (const auto& p : ps) {
        if (p != "object" && !parents.count(p)) {
          parents[p] = {"object"};
          d.types.push_back({p, {"object"}, {}});
        }
      }
    }
    type_parents_ = parents;
    // Reject cycles.
    for (const auto& td : d.types) {
      std::set<std::string> seen;
      std::vector<std::string> todo = {td.name};
      while (!todo.empty()) {
        std::string t = todo.back();
        todo.pop_back();
        auto it = parents.find(t);
        if (it == parents.end()) continue;
        for (const auto& p : it->second) {
          if (p == td.name) {
            fail(file_, td.loc,
                 "type '" + td.name +
                     "' is its own ancestor; expected a hierarchy "
                     "without cycles");
          }
          if (seen.insert(p).second) todo.push_back(p);
        }
      }
    }
  }

  std::uint32_t type_list_id(const std::vector<std::string>& types) {
    auto [it, added] =
        type_list_ids_.try_emplace(types, static_cast<std::uint32_t>(type_lists_.size()));
    if (added) type_lists_.push_back(types);
    return it->second;
  }

  /// `o.name` must outlive the reader's lookups (a domain's constant, a problem's object).
  void declare_object(const TypedName& o, const char* what) {
    const std::uint32_t id = type_list_id(o.types);
    const auto [had, added] = objects_.insert(o.name, id);
    if (added || had == id) return;  // re-declared as it was (common in IPC problems)
    fail_redeclared(o, what);
  }

  [[noreturn]] void fail_redeclared(const TypedName& o, const char* what) {
    fail(file_, o.loc,
         std::string(what) + " '" + o.name +
             "' is already declared with another type; "
             "expected one declaration");
  }

  /// The type list id of an object or constant, or nullptr.
  const std::uint32_t* find_object(std::string_view name) const {
    if (const std::uint32_t* id = objects_.find(name)) return id;
    const std::uint32_t* index = problem_objects_.find(name);
    return index && *index < problem_object_types_.size() ? &problem_object_types_[*index]
                                                          : nullptr;
  }

  void read_predicates(const SNode& sec, Domain& d) {
    for (std::size_t k = 1; k < sec.kids().size(); ++k) {
      const SNode& p = sec.kids()[k];
      if (!p.is_list() || p.kids().empty() || p.kids()[0].is_list()) {
        fail(file_, p.loc, "expected a predicate declaration (NAME ?param ...)");
      }
      Predicate pred;
      pred.name = p.kids()[0].atom();
      pred.loc = p.loc;
      if (!is_name(pred.name))
        fail(file_, p.kids()[0].loc, "'" + pred.name + "' is not a valid predicate name");
      if (predicates_.count(pred.name)) {
        fail(file_, p.loc,
             "duplicate predicate '" + pred.name + "'; expected unique predicate names");
      }
      // parameter names of a declaration are placeholders: `(in ?obj ?obj)` is accepted
      pred.params = read_typed_list(p, 1, true, "parameter", true);
      Signature sig;
      for (const auto& a : pred.params) sig.arg_types.push_back(a.types);
      sig.loc = p.loc;
      predicates_[pred.name] = sig;
      d.predicates.push_back(std::move(pred));
    }
  }

  void read_functions(const SNode& sec, Domain& d) {
    for (std::size_t k = 1; k < sec.kids().size(); ++k) {
      const SNode& f = sec.kids()[k];
      if (!f.is_list() && f.atom() == "-") {
        if (k + 1 >= sec.kids().size() || sec.kids()[k + 1].is_list()) {
          fail(file_, f.loc, "expected a function type (number) after '-'");
        }
        if (sec.kids()[k + 1].atom() != "number") {
          fail(file_, sec.kids()[k + 1].loc,
               "function type '" + sec.kids()[k + 1].atom() +
                   "' is not supported (object fluents); expected number",
               Diagnostic::Kind::Unsupported);
        }
        ++k;
        continue;
      }
      if (!f.is_list() || f.kids().empty() || f.kids()[0].is_list()) {
        fail(file_, f.loc, "expected a function declaration (NAME ?param ...)");
      }
      Function fn;
      fn.name = f.kids()[0].atom();
      fn.loc = f.loc;
      if (!is_name(fn.name))
        fail(file_, f.kids()[0].loc, "'" + fn.name + "' is not a valid function name");
      if (functions_.count(fn.name)) {
        fail(file_, f.loc, "duplicate function '" + fn.name + "'; expected unique function names");
      }
      fn.params = read_typed_list(f, 1, true, "parameter", true);
      Signature sig;
      for (const auto& a : fn.params) sig.arg_types.push_back(a.types);
      sig.loc = f.loc;
      functions_[fn.name] = sig;
      d.functions.push_back(std::move(fn));
    }
  }

  Action read_action(const SNode& sec) {
    Action a;
    a.loc = sec.loc;
    if (sec.kids().size() < 2 || sec.kids()[1].is_list()) {
      fail(file_, sec.loc,
           "expected (:action NAME :parameters (...) :precondition ... :effect ...)");
    }
    a.name = sec.kids()[1].atom();
    if (!is_name(a.name))
      fail(file_, sec.kids()[1].loc, "'" + a.name + "' is not a valid action name");
    a.precondition.kind = Condition::Kind::True;
    a.effect.kind = Effect::Kind::And;
    bool have_params = false, have_pre = false, have_eff = false;
    const SNode* pre = nullptr;
    const SNode* eff = nullptr;
    for (std::size_t k = 2; k < sec.kids().size(); k += 2) {
      const SNode& key = sec.kids()[k];
      if (key.is_list()) {
        fail(file_, key.loc, "expected :parameters, :precondition or :effect before this list");
      }
      if (k + 1 >= sec.kids().size()) {
        fail(file_, key.loc, "'" + key.atom() + "' has no value; expected a list after it");
      }
      const SNode& val = sec.kids()[k + 1];
      if (key.atom() == ":parameters") {
        if (have_params) fail(file_, key.loc, "duplicate :parameters");
        have_params = true;
        if (!val.is_list()) fail(file_, val.loc, "expected a parameter list (?x - type ...)");
        a.params = read_typed_list(val, 0, true, "parameter");
      } else if (key.atom() == ":precondition") {
        if (have_pre) fail(file_, key.loc, "duplicate :precondition");
        have_pre = true;
        pre = &val;
      } else if (key.atom() == ":effect") {
        if (have_eff) fail(file_, key.loc, "duplicate :effect");
        have_eff = true;
        eff = &val;
      } else if (key.atom() == ":duration") {
        fail(file_, key.loc, ":duration belongs to durative actions, which are not supported",
             Diagnostic::Kind::Unsupported);
      } else {
        fail(file_, key.loc,
             "unknown action keyword '" + key.atom() +
                 "'; expected :parameters, :precondition or "
                 ":effect");
      }
    }
    scope_ = a.params;
    if (pre) a.precondition = read_condition(*pre);
    if (eff) a.effect = read_effect(*eff);
    scope_.clear();
    return a;
  }

  Term read_term(const SNode& n) {
    if (n.is_list()) {
      fail(file_, n.loc,
           "unexpected list; expected a variable or an object name "
           "(object fluents are not supported)");
    }
    Term t;
    t.name = n.atom();
    t.loc = n.loc;
    if (!n.atom().empty() && n.atom()[0] == '?') {
      t.is_var = true;
      bool found = false;
      for (const auto& v : scope_) found = found || v.name == n.atom();
      if (!found)
        fail(file_, n.loc,
             "unbound variable '" + n.atom() +
                 "'; expected a parameter or a "
                 "quantified variable in scope");
    } else if (!find_object(n.atom())) {
      fail(file_, n.loc,
           "unknown object or constant '" + n.atom() +
               "'; expected one declared in "
               ":constants or :objects");
    }
    return t;
  }

  const std::vector<std::string>& term_types(const Term& t) {
    if (t.is_var) {
      for (auto it = scope_.rbegin(); it != scope_.rend(); ++it) {
        if (it->name == t.name) return it->types;
      }
    }
    return object_types(t.name);
  }

  const std::vector<std::string>& object_types(std::string_view name) {
    static const std::vector<std::string> none;
    const std::uint32_t* id = find_object(name);
    return id ? type_lists_[*id] : none;
  }

  void check_arity(const SNode& list, std::string_view name, const Signature& sig,
                   const char* what) {
    const std::size_t n = list.kids().size() - 1;
    if (n != sig.arg_types.size()) {
      fail(file_, list.loc,
           std::string(what) + " '" + name + "' takes " + std::to_string(sig.arg_types.size()) +
               " argument" + (sig.arg_types.size() == 1 ? "" : "s") + " but is given " +
               std::to_string(n) + "; expected the declared arity");
    }
  }

  std::vector<Term> read_args(const SNode& list, std::string_view name, const Signature& sig,
                              const char* what) {
    check_arity(list, name, sig, what);
    std::vector<Term> args;
    args.reserve(sig.arg_types.size());
    for (std::size_t k = 1; k < list.kids().size(); ++k) {
      args.push_back(read_term(list.kids()[k]));
      check_arg_type(args.back(), sig.arg_types[k - 1], name, k, what);
    }
    return args;
  }

  Condition read_condition(const SNode& n) {
    Condition c;
    c.loc = n.loc;
    if (!n.is_list()) {
      fail(file_, n.loc,
           "'" + n.atom() +
               "' is not a condition; expected (PREDICATE ...), (and ...), "
               "(not ...) or another goal description");
    }
    if (n.kids().empty()) {
      c.kind = Condition::Kind::True;
      return c;
    }
    if (n.kids()[0].is_list())
      fail(file_, n.kids()[0].loc, "expected a predicate name or a connective");
    const std::string_view head = n.kids()[0].atom();
    if (head == "and" || head == "or") {
      c.kind = head == "and" ? Condition::Kind::And : Condition::Kind::Or;
      for (std::size_t k = 1; k < n.kids().size(); ++k) {
        c.kids.push_back(read_condition(n.kids()[k]));
      }
      return c;
    }
    if (head == "not") {
      if (n.kids().size() != 2) fail(file_, n.loc, "expected (not CONDITION) with one argument");
      c.kind = Condition::Kind::Not;
      c.kids.push_back(read_condition(n.kids()[1]));
      return c;
    }
    if (head == "imply") {
      if (n.kids().size() != 3) fail(file_, n.loc, "expected (imply CONDITION CONDITION)");
      c.kind = Condition::Kind::Imply;
      c.kids.push_back(read_condition(n.kids()[1]));
      c.kids.push_back(read_condition(n.kids()[2]));
      return c;
    }
    if (head == "exists" || head == "forall") {
      if (n.kids().size() != 3 || !n.kids()[1].is_list()) {
        fail(file_, n.loc, "expected (" + head + " (?x - type ...) CONDITION)");
      }
      c.kind = head == "exists" ? Condition::Kind::Exists : Condition::Kind::Forall;
      c.vars = read_typed_list(n.kids()[1], 0, true, "variable");
      const std::size_t mark = scope_.size();
      for (const auto& v : c.vars) scope_.push_back(v);
      c.kids.push_back(read_condition(n.kids()[2]));
      scope_.resize(mark);
      return c;
    }
    if (head == "<" || head == "<=" || head == ">" || head == ">=" || head == "=") {
      if (n.kids().size() != 3)
        fail(file_, n.loc, "expected (" + head + " ARG ARG) with two arguments");
      const bool numeric =
          head != "=" || is_numeric_operand(n.kids()[1]) || is_numeric_operand(n.kids()[2]);
      if (!numeric) {
        c.kind = Condition::Kind::Equals;
        c.args.push_back(read_term(n.kids()[1]));
        c.args.push_back(read_term(n.kids()[2]));
        return c;
      }
      c.kind = Condition::Kind::Compare;
      c.cmp = head == "<"    ? CompareOp::Lt
              : head == "<=" ? CompareOp::Le
              : head == ">"  ? CompareOp::Gt
              : head == ">=" ? CompareOp::Ge
                             : CompareOp::Eq;
      c.exprs.push_back(read_num_expr(n.kids()[1]));
      c.exprs.push_back(read_num_expr(n.kids()[2]));
      return c;
    }
    if (head == "at" || head == "over" || head == "preference" || head == "always" ||
        head == "sometime" || head == "within" || head == "at-most-once" ||
        head == "sometime-after" || head == "sometime-before" || head == "always-within" ||
        head == "hold-during" || head == "hold-after") {
      if (!predicates_.count(head)) {
        fail(file_, n.loc, "'" + head + "' (temporal / preference construct) is not supported",
             Diagnostic::Kind::Unsupported);
      }
    }
    auto it = predicates_.find(head);
    if (it == predicates_.end()) {
      fail(file_, n.kids()[0].loc,
           "unknown predicate '" + head +
               "'; expected one declared in "
               ":predicates");
    }
    c.kind = Condition::Kind::Atom;
    c.predicate = head;
    c.args = read_args(n, head, it->second, "predicate");
    return c;
  }

  bool is_subtype(const std::string& t, const std::string& want) {
    if (want == "object" || t == want) return true;
    std::string key = t;
    key += '\0';
    key += want;
    auto it = subtype_memo_.find(key);
    if (it == subtype_memo_.end())
      it = subtype_memo_.emplace(std::move(key), pddl::is_subtype(type_parents_, t, want)).first;
    return it->second;
  }

  static std::string type_str(const std::vector<std::string>& ts) {
    if (ts.size() == 1) return ts[0];
    std::string s = "(either";
    for (const auto& t : ts) s += " " + t;
    return s + ")";
  }

  /// An object must be of the parameter's type; a variable's type must be related to it
  /// (either way: IPC domains often pass a supertype-typed variable, which grounding narrows).
  bool arg_type_ok(const std::vector<std::string>& have, const std::vector<std::string>& want,
                   bool is_var) {
    for (const auto& h : have) {
      for (const auto& w : want) {
        if (is_subtype(h, w) || (is_var && is_subtype(w, h))) return true;
      }
    }
    return false;
  }

  void check_arg_type(const Term& t, const std::vector<std::string>& want, std::string_view name,
                      std::size_t pos, const char* what) {
    const std::vector<std::string>& have = term_types(t);
    if (arg_type_ok(have, want, t.is_var)) return;
    fail(file_, t.loc,
         std::string(t.is_var ? "variable '" : "object '") + t.name + "' is of type " +
             type_str(have) + " but argument " + std::to_string(pos) + " of " + what + " '" + name +
             "' expects " + type_str(want));
  }

  bool is_numeric_operand(const SNode& n) const {
    if (!n.is_list()) {
      return is_number(n.atom(), nullptr) || (functions_.count(n.atom()) && !find_object(n.atom()));
    }
    if (n.kids().empty() || n.kids()[0].is_list()) return false;
    const std::string_view h = n.kids()[0].atom();
    return functions_.count(h) || h == "+" || h == "-" || h == "*" || h == "/";
  }

  NumExpr read_num_expr(const SNode& n) {
    NumExpr e;
    e.loc = n.loc;
    if (!n.is_list()) {
      double v = 0;
      if (is_number(n.atom(), &v)) {
        e.kind = NumExpr::Kind::Const;
        e.value = v;
        return e;
      }
      if (n.atom() == "total-time" && metric_context_) {
        e.kind = NumExpr::Kind::TotalTime;
        return e;
      }
      if (n.atom() == "?duration") {
        fail(file_, n.loc, "?duration belongs to durative actions, which are not supported",
             Diagnostic::Kind::Unsupported);
      }
      auto it = functions_.find(n.atom());
      if (it != functions_.end() && it->second.arg_types.empty()) {
        e.kind = NumExpr::Kind::Fluent;
        e.function = n.atom();
        return e;
      }
      fail(file_, n.loc,
           "'" + n.atom() +
               "' is not a number or a function; expected a numeric "
               "expression");
    }
    if (n.kids().empty() || n.kids()[0].is_list()) {
      fail(file_, n.loc,
           "expected a numeric expression: a number, (FUNCTION ...) or (+ - * / ...)");
    }
    const std::string_view h = n.kids()[0].atom();
    if (h == "+" || h == "*" || h == "-" || h == "/") {
      if (h == "-" && n.kids().size() == 2) {
        e.kind = NumExpr::Kind::Neg;
        e.kids.push_back(read_num_expr(n.kids()[1]));
        return e;
      }
      if (n.kids().size() < 3 || ((h == "-" || h == "/") && n.kids().size() != 3)) {
        fail(file_, n.loc, "'" + h + "' needs two arguments here; expected (" + h + " A B)");
      }
      const NumExpr::Kind k = h == "+"   ? NumExpr::Kind::Add
                              : h == "*" ? NumExpr::Kind::Mul
                              : h == "-" ? NumExpr::Kind::Sub
                                         : NumExpr::Kind::Div;
      // n-ary + and * fold left into binary nodes
      NumExpr acc = read_num_expr(n.kids()[1]);
      for (std::size_t k2 = 2; k2 < n.kids().size(); ++k2) {
        NumExpr node;
        node.kind = k;
        node.loc = n.loc;
        node.kids.push_back(std::move(acc));
        node.kids.push_back(read_num_expr(n.kids()[k2]));
        acc = std::move(node);
      }
      return acc;
    }
    if (h == "total-time" && metric_context_ && n.kids().size() == 1) {
      e.kind = NumExpr::Kind::TotalTime;
      return e;
    }
    auto it = functions_.find(h);
    if (it == functions_.end()) {
      if (predicates_.count(h)) {
        fail(file_, n.kids()[0].loc,
             "'" + h +
                 "' is a predicate, not a function; expected a "
                 "numeric expression");
      }
      fail(file_, n.kids()[0].loc,
           "unknown function '" + h + "'; expected one declared in :functions");
    }
    e.kind = NumExpr::Kind::Fluent;
    e.function = h;
    e.args = read_args(n, h, it->second, "function");
    return e;
  }

  Effect read_effect(const SNode& n) {
    Effect e;
    e.loc = n.loc;
    if (!n.is_list()) {
      fail(file_, n.loc,
           "'" + n.atom() +
               "' is not an effect; expected (PREDICATE ...), (not ...), "
               "(and ...), (forall ...), (when ...) or a numeric effect");
    }
    if (n.kids().empty()) {
      e.kind = Effect::Kind::And;
      return e;
    }
    if (n.kids()[0].is_list())
      fail(file_, n.kids()[0].loc, "expected a predicate name or an effect keyword");
    const std::string_view head = n.kids()[0].atom();
    if (head == "and") {
      e.kind = Effect::Kind::And;
      for (std::size_t k = 1; k < n.kids().size(); ++k) e.kids.push_back(read_effect(n.kids()[k]));
      return e;
    }
    if (head == "not") {
      if (n.kids().size() != 2 || !n.kids()[1].is_list() || n.kids()[1].kids().empty() ||
          n.kids()[1].kids()[0].is_list()) {
        fail(file_, n.loc, "expected (not (PREDICATE ARGS...)) in an effect");
      }
      const SNode& atom = n.kids()[1];
      auto it = predicates_.find(atom.kids()[0].atom());
      if (it == predicates_.end()) {
        fail(file_, atom.kids()[0].loc,
             "unknown predicate '" + atom.kids()[0].atom() +
                 "'; expected one declared in :predicates");
      }
      e.kind = Effect::Kind::Delete;
      e.predicate = atom.kids()[0].atom();
      e.args = read_args(atom, e.predicate, it->second, "predicate");
      return e;
    }
    if (head == "forall") {
      if (n.kids().size() != 3 || !n.kids()[1].is_list()) {
        fail(file_, n.loc, "expected (forall (?x - type ...) EFFECT)");
      }
      e.kind = Effect::Kind::Forall;
      e.vars = read_typed_list(n.kids()[1], 0, true, "variable");
      const std::size_t mark = scope_.size();
      for (const auto& v : e.vars) scope_.push_back(v);
      e.kids.push_back(read_effect(n.kids()[2]));
      scope_.resize(mark);
      return e;
    }
    if (head == "when") {
      if (n.kids().size() != 3) fail(file_, n.loc, "expected (when CONDITION EFFECT)");
      e.kind = Effect::Kind::When;
      e.cond.push_back(read_condition(n.kids()[1]));
      e.kids.push_back(read_effect(n.kids()[2]));
      return e;
    }
    if (head == "assign" || head == "increase" || head == "decrease" || head == "scale-up" ||
        head == "scale-down") {
      if (n.kids().size() != 3)
        fail(file_, n.loc, "expected (" + head + " (FUNCTION ...) EXPRESSION)");
      e.kind = Effect::Kind::Numeric;
      e.op = head == "assign"     ? AssignOp::Assign
             : head == "increase" ? AssignOp::Increase
             : head == "decrease" ? AssignOp::Decrease
             : head == "scale-up" ? AssignOp::ScaleUp
                                  : AssignOp::ScaleDown;
      NumExpr lhs = read_num_expr(n.kids()[1]);
      if (lhs.kind != NumExpr::Kind::Fluent) {
        fail(file_, n.kids()[1].loc,
             "the target of " + head + " must be a function (FUNCTION ARGS...)");
      }
      e.exprs.push_back(std::move(lhs));
      const SNode& rhs = n.kids()[2];
      if (!rhs.is_list() && rhs.atom() == "#t") {
        fail(file_, rhs.loc, "#t (continuous effects) is not supported",
             Diagnostic::Kind::Unsupported);
      }
      e.exprs.push_back(read_num_expr(rhs));
      return e;
    }
    if (head == "at" && !predicates_.count("at")) {
      fail(file_, n.loc, "timed effects (at ...) are not supported", Diagnostic::Kind::Unsupported);
    }
    auto it = predicates_.find(head);
    if (it == predicates_.end()) {
      fail(file_, n.kids()[0].loc,
           "unknown predicate '" + head +
               "'; expected one declared in "
               ":predicates or an effect keyword");
    }
    e.kind = Effect::Kind::Add;
    e.predicate = head;
    e.args = read_args(n, head, it->second, "predicate");
    return e;
  }

  void load_domain(const Domain& dom) {
    types_ = {"object"};
    for (const auto& t : dom.types) {
      types_.emplace(t.name);
      type_parents_[t.name] = t.parents;
    }
    objects_.reserve(dom.constants.size());
    for (const auto& c : dom.constants) objects_.insert(c.name, type_list_id(c.types));
    for (const auto& p : dom.predicates) {
      Signature s;
      for (const auto& a : p.params) s.arg_types.push_back(a.types);
      predicates_[p.name] = s;
    }
    for (const auto& f : dom.functions) {
      Signature s;
      for (const auto& a : f.params) s.arg_types.push_back(a.types);
      functions_[f.name] = s;
    }
  }

  /// read_args() for the initial state, where a million facts name objects: no Term made.
  std::vector<std::string> ground_args(const SNode& list, const Signature& sig,
                                       std::string_view name, const char* what) {
    check_arity(list, name, sig, what);
    std::vector<std::string> out;
    out.reserve(sig.arg_types.size());
    for (std::size_t k = 1; k < list.kids().size(); ++k) {
      const SNode& a = list.kids()[k];
      const std::uint32_t* id = a.is_list() || a.atom()[0] == '?' ? nullptr : find_object(a.atom());
      if (!id) {
        const Term t = read_term(a);  // fails with the message a formula would get
        if (t.is_var) fail(file_, t.loc, "variable '" + t.name + "' in :init; expected an object");
        id = find_object(a.atom());
      }
      if (!arg_type_ok(type_lists_[*id], sig.arg_types[k - 1], false))
        check_arg_type(Term{std::string(a.atom()), false, a.loc}, sig.arg_types[k - 1], name, k,
                       what);
      out.emplace_back(a.atom());
    }
    return out;
  }

  void read_init(const SNode& sec, Problem& p) {
    std::size_t numeric = 0;  // exact reservations: a million facts grow no vector twice
    for (const SNode& f : sec.kids())
      numeric += f.is_list() && !f.kids().empty() && f.kids()[0].atom() == "=";
    p.init.reserve(sec.kids().size() - 1 - numeric);
    p.numeric_init.reserve(numeric);
    for (std::size_t k = 1; k < sec.kids().size(); ++k) {
      if (k + kAhead < sec.kids().size()) {
        // the first object of a later fact, or of its fluent: (p o ...), (= (f o ...) v)
        const SNode* later = &sec.kids()[k + kAhead];
        if (later->kids().size() > 1 && later->kids()[1].is_list()) later = &later->kids()[1];
        if (later->kids().size() > 1) problem_objects_.prefetch(later->kids()[1].atom());
      }
      const SNode& f = sec.kids()[k];
      if (!f.is_list() || f.kids().empty() || f.kids()[0].is_list()) {
        fail(file_, f.loc,
             "expected an initial fact (PREDICATE OBJECT...) or (= (FUNCTION ...) NUMBER)");
      }
      const std::string_view head = f.kids()[0].atom();
      if (head == "=") {
        if (f.kids().size() != 3) fail(file_, f.loc, "expected (= (FUNCTION ARGS...) NUMBER)");
        NumericInit ni;
        ni.loc = f.loc;
        const SNode& lhs = f.kids()[1];
        if (lhs.is_list()) {
          if (lhs.kids().empty() || lhs.kids()[0].is_list())
            fail(file_, lhs.loc, "expected (FUNCTION ARGS...)");
          auto it = functions_.find(lhs.kids()[0].atom());
          if (it == functions_.end()) {
            fail(file_, lhs.kids()[0].loc,
                 "unknown function '" + lhs.kids()[0].atom() +
                     "'; expected one declared in :functions");
          }
          ni.function = lhs.kids()[0].atom();
          ni.args = ground_args(lhs, it->second, ni.function, "function");
        } else {
          auto it = functions_.find(lhs.atom());
          if (it == functions_.end() || !it->second.arg_types.empty()) {
            fail(file_, lhs.loc,
                 "unknown function '" + lhs.atom() + "'; expected (FUNCTION ARGS...)");
          }
          ni.function = lhs.atom();
        }
        if (f.kids()[2].is_list() || !is_number(f.kids()[2].atom(), &ni.value)) {
          fail(file_, f.kids()[2].loc, "expected a number as the initial value of " + ni.function);
        }
        p.numeric_init.push_back(std::move(ni));
        continue;
      }
      if (head == "at" && !predicates_.count("at")) {
        fail(file_, f.loc, "timed initial literals (at ...) are not supported",
             Diagnostic::Kind::Unsupported);
      }
      if (head == "not") continue;  // closed world: a negative initial fact says nothing new
      auto it = predicates_.find(head);
      if (it == predicates_.end()) {
        fail(file_, f.kids()[0].loc,
             "unknown predicate '" + head +
                 "'; expected one declared in "
                 "the domain's :predicates");
      }
      GroundAtom a;
      a.predicate = head;
      a.loc = f.loc;
      a.args = ground_args(f, it->second, head, "predicate");
      p.init.push_back(std::move(a));
    }
  }
};

template <class T, class F>
ParseResult<T> guarded(F&& f) {
  ParseResult<T> r;
  try {
    r.value = f();
  } catch (const Fail& e) {
    r.value.reset();
    r.error = e.diag;
  }
  return r;
}

}  // namespace

std::optional<std::string> read_text_file(const std::string& path, std::size_t max_bytes,
                                          Diagnostic& error) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    error = {Diagnostic::Kind::Io, path, 0, 0, "cannot read: it is a directory; expected a file"};
    return std::nullopt;
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    error = {Diagnostic::Kind::Io, path, 0, 0, "cannot open file; expected a readable file"};
    return std::nullopt;
  }
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size < 0) {
    error = {Diagnostic::Kind::Io, path, 0, 0, "cannot read file (is it a directory?)"};
    return std::nullopt;
  }
  if (static_cast<std::size_t>(size) > max_bytes) {
    error = {Diagnostic::Kind::Limit, path, 0, 0,
             "file is " + std::to_string(size) + " bytes, over the limit of " +
                 std::to_string(max_bytes)};
    return std::nullopt;
  }
  in.seekg(0, std::ios::beg);
  std::string text(static_cast<std::size_t>(size), '\0');
  if (size > 0 && !in.read(text.data(), size)) {
    error = {Diagnostic::Kind::Io, path, 0, 0, "cannot read file"};
    return std::nullopt;
  }
  return text;
}

ParseResult<Domain> parse_domain_text(std::string_view text, const std::string& file,
                                      const ParseLimits& limits) {
  return guarded<Domain>([&] {
    Forest forest;
    read_sexprs(text, file, limits, forest);
    Reader r(file);
    return r.read_domain(forest.top);
  });
}

ParseResult<Problem> parse_problem_text(std::string_view text, const std::string& file,
                                        const Domain& domain, const ParseLimits& limits) {
  return guarded<Problem>([&] {
    Forest forest;
    read_sexprs(text, file, limits, forest);
    Reader r(file);
    return r.read_problem(forest.top, domain);
  });
}

ParseResult<Domain> parse_domain_file(const std::string& path, const ParseLimits& limits) {
  Diagnostic err;
  auto text = read_text_file(path, limits.max_file_bytes, err);
  if (!text) return {std::nullopt, err};
  return parse_domain_text(*text, path, limits);
}

ParseResult<Problem> parse_problem_file(const std::string& path, const Domain& domain,
                                        const ParseLimits& limits) {
  Diagnostic err;
  auto text = read_text_file(path, limits.max_file_bytes, err);
  if (!text) return {std::nullopt, err};
  return parse_problem_text(*text, path, domain, limits);
}

}  // namespace asymov::pddl
