#include "task/grounder.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <deque>
#include <functional>
#include <limits>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <unordered_map>

#include "common/env_number.hpp"

namespace asymov::task {
namespace {

using pddl::Condition;
using pddl::Effect;
using pddl::Loc;
using pddl::Term;
using pddl::TypedName;
using CKind = pddl::Condition::Kind;

constexpr const char* kGoalPredicate = "__goal-reached";
constexpr const char* kGoalAction = "__goal__";
constexpr int kUnreachable = std::numeric_limits<int>::min();

struct Fail {
  Diagnostic diag;
  Budget::Stop stop = Budget::Stop::None;
};

/// An open-addressing hash index of dense ids whose keys live elsewhere (objects' names, atoms'
/// predicates and arguments): a slot holds an id and 32 bits of its key's hash, 8 bytes, with
/// no node and no copy of the key. Linear probing, at most half full. `eq(id)` says whether
/// id's key is the one looked for; ids are never removed.
class IdIndex {
 public:
  void reserve(std::size_t n) {
    if (2 * n > slots_.size()) rehash(capacity_for(n));
  }
  template <class Eq>
  int find(std::uint64_t hash, Eq&& eq) const {
    if (slots_.empty()) return -1;
    const std::uint32_t h = fold(hash);
    for (std::size_t i = h & mask_;; i = (i + 1) & mask_) {
      const Slot& s = slots_[i];
      if (s.id < 0) return -1;
      if (s.hash == h && eq(s.id)) return s.id;
    }
  }
  /// Adds `id`, whose key is not in the index yet.
  void insert(std::uint64_t hash, int id) {
    if (2 * (size_ + 1) > slots_.size()) rehash(capacity_for(size_ + 1));
    place(fold(hash), id);
    ++size_;
  }

 private:
  struct Slot {
    std::uint32_t hash = 0;
    int id = -1;
  };
  static std::uint32_t fold(std::uint64_t h) { return static_cast<std::uint32_t>(h ^ (h >> 32)); }
  static std::size_t capacity_for(std::size_t n) {
    std::size_t c = 16;
    while (c < 2 * n) c *= 2;
    return c;
  }
  void place(std::uint32_t h, int id) {
    std::size_t i = h & mask_;
    while (slots_[i].id >= 0) i = (i + 1) & mask_;
    slots_[i] = {h, id};
  }
  void rehash(std::size_t capacity) {
    std::vector<Slot> old = std::move(slots_);
    slots_.assign(capacity, Slot{});
    mask_ = capacity - 1;
    for (const Slot& s : old)
      if (s.id >= 0) place(s.hash, s.id);
  }
  std::vector<Slot> slots_;
  std::size_t mask_ = 0, size_ = 0;
};

inline std::uint64_t name_hash(std::string_view s) {
  return std::hash<std::string_view>{}(s);
}

/// A predicate (or function) and its arguments' object ids.
inline std::uint64_t atom_hash(int pred, const std::vector<int>& args) {
  std::uint64_t h = 0x9e3779b97f4a7c15ull * (static_cast<std::uint64_t>(pred) + 1);
  for (int a : args) {
    h ^= static_cast<std::uint32_t>(a);
    h *= 0xff51afd7ed558ccdull;
    h ^= h >> 29;
  }
  return h;
}

/// Terms in rules: >= 0 a variable index, < 0 the object -(t + 1).
inline int obj_term(int obj) {
  return -obj - 1;
}
inline bool is_var_term(int t) {
  return t >= 0;
}
inline int term_obj(int t) {
  return -t - 1;
}

struct RAtom {
  int pred = -1;
  std::vector<int> args;
};

/// A lifted literal of a conjunction, in the rule's variable space.
struct LLit {
  enum class Kind { Atom, Eq, Num } kind = Kind::Atom;
  bool neg = false;
  RAtom atom;                      // Atom
  int t1 = 0, t2 = 0;              // Eq
  const Condition* num = nullptr;  // Num: a Compare node (after substitution)
};

struct LConj {
  std::vector<LLit> lits;
  std::vector<std::string> var_names;  // params first, then existential variables
  std::vector<int> var_types;
};

struct LEffect {
  Effect::Kind kind = Effect::Kind::Add;  // Add, Delete or Numeric
  std::vector<std::string> extra_names;
  std::vector<int> extra_types;
  std::vector<LLit> cond;
  RAtom atom;                       // Add/Delete
  const Effect* numeric = nullptr;  // Numeric leaf (after substitution)
};

struct LAction {
  std::string name;
  int params = 0;
  Loc loc;
  std::vector<LConj> pre;                     // DNF disjuncts
  std::vector<std::vector<LEffect>> effects;  // per disjunct
};

struct Rule {
  int num_vars = 0;
  std::vector<int> var_types;
  std::vector<RAtom> atoms;
  std::vector<RAtom> neg_static;
  std::vector<std::pair<int, int>> eq, neq;
  int action = -1, disjunct = -1;
  int effect = -1;  // >= 0: an add-effect rule whose head is effects[disjunct][effect].atom
  /// Per variable: it appears in eq, neq or neg_static (then its value can filter bindings).
  std::vector<std::uint8_t> filtered;
  /// Per variable of an effect rule: it appears in the head atom.
  std::vector<std::uint8_t> in_head;
};

struct Instance {
  int action, disjunct;
  std::vector<int> binding;
};

struct Conj {
  std::vector<const Condition*> lits;
  std::vector<TypedName> vars;
};

struct Leaf {
  std::vector<TypedName> vars;
  std::vector<const Condition*> conds;
  const Effect* leaf;
};

class Grounder {
 public:
  Grounder(const pddl::Domain& d, const pddl::Problem& p, const GroundOptions& o)
      : dom_(d), prob_(p), opt_(o) {}

  GroundTask run() {
    build_symbols();
    read_init();
    build_actions();
    explore();
    return instantiate();
  }

 private:
  const pddl::Domain& dom_;
  const pddl::Problem& prob_;
  const GroundOptions& opt_;

  // Symbols.
  std::vector<std::string> obj_names_;
  IdIndex obj_index_;  // name -> index in obj_names_
  std::unordered_map<std::string, int> type_id_;
  std::vector<std::vector<int>> type_objs_;
  std::vector<std::vector<std::uint8_t>> is_type_;
  std::map<std::string, std::vector<std::string>> type_parents_;
  std::unordered_map<std::string, int> pred_id_;
  std::vector<std::string> pred_names_;
  std::vector<bool> pred_static_;
  std::unordered_map<std::string, bool> func_static_;
  std::unordered_map<std::string, int> func_id_;
  // The initial state's numeric values, the last one given of each fluent: (function, object
  // ids) -> value; the arguments of value v are value_args_[value_arg_begin_[v] ..
  // value_arg_begin_[v + 1]).
  IdIndex value_index_;
  std::vector<int> value_func_;
  std::vector<int> value_arg_begin_ = {0};
  std::vector<int> value_args_;
  std::vector<double> values_;

  // Lifted actions and rules.
  std::vector<pddl::Action> synthetic_;  // the goal action, when the goal needs one
  std::vector<LAction> actions_;
  std::vector<const pddl::Action*> action_src_;
  std::deque<Condition> cond_pool_;
  std::deque<Effect> eff_pool_;
  std::vector<Rule> rules_;
  std::vector<std::vector<std::pair<int, int>>> rules_by_pred_;
  int fresh_ = 0;
  std::size_t nnf_nodes_ = 0;
  std::size_t ground_size_ = 0;  // effects and conditions instantiated, for max_ground_size
  // What is being grounded, for the located budget stop.
  Loc where_loc_;
  const std::string* where_name_ = nullptr;
  const std::string* where_file_ = nullptr;
  std::uint64_t bytes_ = 0;  // an estimate of what has been built, against the budget
  std::uint32_t charges_ = 0;
  bool instantiating_ = false;  // enumerate_free's bound: operators/facts, or ground size

  // Atoms and reachability.
  IdIndex atom_index_;  // (predicate, arguments) -> atom
  std::vector<int> atom_pred_;
  std::vector<std::vector<int>> atom_args_;
  std::vector<std::uint8_t> atom_processed_;
  std::vector<std::uint8_t> atom_init_;
  std::vector<std::vector<int>> pred_atoms_;
  std::unordered_map<std::uint64_t, std::vector<int>> arg_index_;
  std::deque<int> queue_;
  const std::vector<int> empty_;
  // Scratch buffers, reused so that grounding does not allocate per literal, effect and
  // operator (tidybot: about a million small vectors, a third of grounding's instructions).
  // None is used by two calls at once: fire(), ground_lits() and instantiate()'s effects do
  // not nest.
  std::vector<int> fire_args_, lit_args_, inst_neg_, eff_binding_, eff_args_, eff_cneg_, free_args_;
  std::deque<std::vector<int>> trails_;  // join()'s, by depth
  std::vector<std::uint8_t> eff_done_;
  CondEffect eff_ce_;
  IdIndex instance_index_;  // (action, disjunct, binding) -> index in instances_ (until sorted)
  std::vector<Instance> instances_;
  bool goal_is_action_ = false;
  const std::string goal_name_ = kGoalAction;
  const std::string init_name_ = "(:init)";

  [[noreturn]] void fail(Loc loc, const std::string& msg, Diagnostic::Kind k,
                         const std::string& file) {
    throw Fail{Diagnostic{k, file, loc.line, loc.col, msg}};
  }

  void at(Loc loc, const std::string& name, const std::string& file) {
    where_loc_ = loc;
    where_name_ = &name;
    where_file_ = &file;
  }

  /// Counts `bytes` more of what was built; every 256 charges asks the budget (its clock is
  /// read every 256 of those).
  void charge(std::size_t bytes) {
    bytes_ += bytes;
    if (!opt_.budget || (++charges_ & 255u) != 0) return;
    const Budget::Stop stop = opt_.budget->check(0, bytes_);
    if (stop == Budget::Stop::None || stop == Budget::Stop::Work) return;
    std::string msg;
    const std::string what =
        !where_name_                  ? std::string(" while grounding")
        : *where_name_ == kGoalAction ? std::string(" while grounding the goal")
        : where_name_ == &init_name_  ? std::string(" while reading the initial state")
                                      : " while grounding action '" + *where_name_ + "'";
    if (stop == Budget::Stop::Memory)
      msg = "memory limit of " + std::to_string(opt_.budget->memory_limit() >> 20) + " MB reached" +
            what + " (about " + std::to_string(bytes_ >> 20) +
            " MB of ground facts, operators and formulas; --memory-limit); expected a smaller "
            "task";
    else if (stop == Budget::Stop::Time)
      msg = "time limit reached" + what;
    else
      msg = "cancelled" + what;
    throw Fail{Diagnostic{Diagnostic::Kind::Limit, where_file_ ? *where_file_ : dom_.file,
                          where_loc_.line, where_loc_.col, msg},
               stop};
  }

  // ------------------------------------------------------------------------------ symbols
  int type_index(const std::vector<std::string>& types) {
    std::string key;
    for (const auto& t : types) key += t + " ";
    auto it = type_id_.find(key);
    if (it != type_id_.end()) return it->second;
    const int id = static_cast<int>(type_objs_.size());
    type_id_[key] = id;
    std::vector<std::uint8_t> member(obj_names_.size(), 0);
    std::vector<int> objs;
    for (std::size_t o = 0; o < obj_names_.size(); ++o) {
      for (const auto& t : types) {
        if (obj_has_type(static_cast<int>(o), t)) {
          member[o] = 1;
          break;
        }
      }
      if (member[o]) objs.push_back(static_cast<int>(o));
    }
    type_objs_.push_back(std::move(objs));
    is_type_.push_back(std::move(member));
    return id;
  }

  std::vector<const std::vector<std::string>*> obj_declared_;  // the objects' declared types
  bool obj_has_type(int o, const std::string& t) {
    if (t == "object") return true;
    // The common cases without allocating (a million objects of one type): a declared type is
    // t, or no declared type has a parent but `object`.
    bool parents = false;
    for (const auto& d : *obj_declared_[o]) {
      if (d == t) return true;
      auto it = type_parents_.find(d);
      if (it != type_parents_.end())
        for (const auto& p : it->second) parents = parents || p != "object";
    }
    if (!parents) return false;
    std::vector<std::string> todo = *obj_declared_[o];
    std::set<std::string> seen;
    while (!todo.empty()) {
      std::string x = todo.back();
      todo.pop_back();
      if (x == t) return true;
      if (!seen.insert(x).second) continue;
      auto it = type_parents_.find(x);
      if (it != type_parents_.end()) {
        for (const auto& p : it->second) todo.push_back(p);
      }
    }
    return false;
  }

  int find_object(std::string_view name, std::uint64_t hash) const {
    return obj_index_.find(hash, [&](int id) { return obj_names_[id] == name; });
  }
  int find_object(std::string_view name) const { return find_object(name, name_hash(name)); }
  /// The id of an object the parser has checked is declared.
  int object_id(const std::string& name) const {
    const int id = find_object(name);
    if (id < 0) throw std::out_of_range("internal: undeclared object " + name);
    return id;
  }

  void add_object(const TypedName& o) {
    const std::uint64_t h = name_hash(o.name);
    if (find_object(o.name, h) >= 0) return;
    obj_index_.insert(h, static_cast<int>(obj_names_.size()));
    obj_names_.push_back(o.name);
    obj_declared_.push_back(&o.types);
  }

  static void collect_effect_preds(const Effect& e, std::set<std::string>& preds,
                                   std::set<std::string>& funcs) {
    switch (e.kind) {
      case Effect::Kind::Add:
      case Effect::Kind::Delete:
        preds.insert(e.predicate);
        break;
      case Effect::Kind::Numeric:
        funcs.insert(e.exprs[0].function);
        break;
      default:
        for (const auto& k : e.kids) collect_effect_preds(k, preds, funcs);
    }
  }

  int func_id(const std::string& f) const {
    auto it = func_id_.find(f);
    return it == func_id_.end() ? -1 : it->second;
  }
  int find_value(int func, const std::vector<int>& args, std::uint64_t hash) const {
    return value_index_.find(hash, [&](int v) {
      return value_func_[v] == func &&
             std::equal(args.begin(), args.end(), value_args_.begin() + value_arg_begin_[v],
                        value_args_.begin() + value_arg_begin_[v + 1]);
    });
  }
  /// The initial value of (func args), or -1 when the problem gives none.
  int find_value(int func, const std::vector<int>& args) const {
    return func < 0 ? -1 : find_value(func, args, atom_hash(func, args));
  }
  double value_or(int func, const std::vector<int>& args, double none) const {
    const int v = find_value(func, args);
    return v < 0 ? none : values_[v];
  }
  void read_numeric_init() {
    value_index_.reserve(prob_.numeric_init.size());
    std::vector<int> args;
    for (const auto& ni : prob_.numeric_init) {
      const int f = func_id(ni.function);
      bool known = f >= 0;
      args.clear();
      for (const auto& a : ni.args) {
        args.push_back(find_object(a));
        known = known && args.back() >= 0;
      }
      if (!known) continue;  // no fluent of the task can name it
      const std::uint64_t h = atom_hash(f, args);
      const int v = find_value(f, args, h);
      if (v >= 0) {
        values_[v] = ni.value;
        continue;
      }
      value_index_.insert(h, static_cast<int>(values_.size()));
      value_func_.push_back(f);
      value_args_.insert(value_args_.end(), args.begin(), args.end());
      value_arg_begin_.push_back(static_cast<int>(value_args_.size()));
      values_.push_back(ni.value);
    }
  }

  void build_symbols() {
    for (const auto& t : dom_.types) type_parents_[t.name] = t.parents;
    // Reserved: a million objects would otherwise rehash the table twenty times.
    obj_index_.reserve(dom_.constants.size() + prob_.objects.size());
    for (const auto& c : dom_.constants) add_object(c);
    for (const auto& o : prob_.objects) add_object(o);
    std::set<std::string> changed_preds, changed_funcs;
    for (const auto& a : dom_.actions) collect_effect_preds(a.effect, changed_preds, changed_funcs);
    for (const auto& p : dom_.predicates) {
      pred_id_[p.name] = static_cast<int>(pred_names_.size());
      pred_names_.push_back(p.name);
      pred_static_.push_back(!changed_preds.count(p.name));
    }
    pred_id_[kGoalPredicate] = static_cast<int>(pred_names_.size());
    pred_names_.push_back(kGoalPredicate);
    pred_static_.push_back(false);
    rules_by_pred_.resize(pred_names_.size());
    pred_atoms_.resize(pred_names_.size());
    for (const auto& f : dom_.functions) {
      func_static_[f.name] = !changed_funcs.count(f.name);
      func_id_.emplace(f.name, static_cast<int>(func_id_.size()));
    }
    read_numeric_init();
  }

  // ------------------------------------------------------------------------ normalisation
  using Subst = std::vector<std::pair<std::string, std::string>>;

  static std::string lookup(const Subst& s, const std::string& v) {
    for (auto it = s.rbegin(); it != s.rend(); ++it) {
      if (it->first == v) return it->second;
    }
    return v;
  }

  static Term subst_term(const Term& t, const Subst& s) {
    if (!t.is_var) return t;
    Term r = t;
    r.name = lookup(s, t.name);
    r.is_var = !r.name.empty() && r.name[0] == '?';
    return r;
  }

  static pddl::NumExpr subst_expr(const pddl::NumExpr& e, const Subst& s) {
    pddl::NumExpr r = e;
    for (auto& a : r.args) a = subst_term(a, s);
    for (auto& k : r.kids) k = subst_expr(k, s);
    return r;
  }

  [[noreturn]] void formula_fail(Loc loc) {
    fail(loc,
         "quantifier expansion exceeds " + std::to_string(opt_.max_formula_nodes) +
             " formula nodes (the limit; --max-formula-nodes); expected a smaller formula",
         Diagnostic::Kind::Limit, where_file_ ? *where_file_ : dom_.file);
  }

  Condition make(CKind k, Loc loc) {
    ++nnf_nodes_;
    if (nnf_nodes_ > opt_.max_formula_nodes) formula_fail(loc);
    charge(sizeof(Condition));
    Condition c;
    c.kind = k;
    c.loc = loc;
    return c;
  }

  /// Enumerates the object tuples of `vars`' types.
  template <class F>
  void for_tuples(const std::vector<TypedName>& vars, Subst& s, std::size_t i, F&& f) {
    if (i == vars.size()) {
      f();
      return;
    }
    const int t = type_index(vars[i].types);
    for (int o : type_objs_[t]) {
      s.emplace_back(vars[i].name, obj_names_[o]);
      for_tuples(vars, s, i + 1, f);
      s.pop_back();
    }
  }

  /// The number of object tuples of `vars`' types (a double: it may be astronomical).
  double tuples(const std::vector<TypedName>& vars) {
    double n = 1;
    for (const auto& v : vars) n *= static_cast<double>(type_objs_[type_index(v.types)].size());
    return n;
  }

  /// The fewest formula nodes nnf(c, neg) makes: one per node but `not`, each universal
  /// quantifier's body once per tuple (nnf visits every part of a formula).
  double min_nodes(const Condition& c, bool neg) {
    switch (c.kind) {
      case CKind::Not:
        return min_nodes(c.kids[0], !neg);
      case CKind::Exists:
      case CKind::Forall: {
        const bool universal = (c.kind == CKind::Forall) != neg;
        const double body = min_nodes(c.kids[0], neg);
        return 1 + (universal ? tuples(c.vars) * body : body);
      }
      case CKind::Imply:
        return 1 + min_nodes(c.kids[0], !neg) + min_nodes(c.kids[1], neg);
      default: {
        double n = 1;
        for (const auto& k : c.kids) n += min_nodes(k, neg);
        return n;
      }
    }
  }

  std::vector<TypedName> rename(const std::vector<TypedName>& vars, Subst& s) {
    std::vector<TypedName> out;
    for (const auto& v : vars) {
      TypedName r = v;
      r.name = v.name + "#" + std::to_string(++fresh_);
      s.emplace_back(v.name, r.name);
      out.push_back(r);
    }
    return out;
  }

  /// Truth of a ground atom of a static predicate, or -1 when not both static and ground.
  /// Before the exploration the only atoms are those of the initial state (read_init).
  int static_truth(const Condition& atom) {
    const int p = pred_id_.at(atom.predicate);
    if (!pred_static_[p]) return -1;
    for (const auto& a : atom.args) {
      if (a.is_var) return -1;
    }
    static_args_.clear();
    for (const auto& a : atom.args) {
      const int o = find_object(a.name);
      if (o < 0) return 0;
      static_args_.push_back(o);
    }
    const int id = find_atom(p, static_args_);
    return id >= 0 && atom_init_[id] ? 1 : 0;
  }
  std::vector<int> static_args_;

  Condition simplify_junction(Condition c) {
    const bool is_and = c.kind == CKind::And;
    std::vector<Condition> kids;
    for (auto& k : c.kids) {
      if (k.kind == (is_and ? CKind::True : CKind::False)) continue;
      if (k.kind == (is_and ? CKind::False : CKind::True)) return make(k.kind, c.loc);
      if (k.kind == c.kind) {
        for (auto& g : k.kids) kids.push_back(std::move(g));
      } else {
        kids.push_back(std::move(k));
      }
    }
    if (kids.empty()) return make(is_and ? CKind::True : CKind::False, c.loc);
    if (kids.size() == 1) return std::move(kids[0]);
    c.kids = std::move(kids);
    return c;
  }

  Condition nnf(const Condition& c, bool neg, Subst& s) {
    switch (c.kind) {
      case CKind::True:
      case CKind::False: {
        const bool val = (c.kind == CKind::True) != neg;
        return make(val ? CKind::True : CKind::False, c.loc);
      }
      case CKind::Atom: {
        Condition a = make(CKind::Atom, c.loc);
        a.predicate = c.predicate;
        for (const auto& t : c.args) a.args.push_back(subst_term(t, s));
        const int st = static_truth(a);
        if (st >= 0) return make((st == 1) != neg ? CKind::True : CKind::False, c.loc);
        if (!neg) return a;
        Condition n = make(CKind::Not, c.loc);
        n.kids.push_back(std::move(a));
        return n;
      }
      case CKind::Equals: {
        Condition a = make(CKind::Equals, c.loc);
        for (const auto& t : c.args) a.args.push_back(subst_term(t, s));
        if (!a.args[0].is_var && !a.args[1].is_var) {
          const bool eq = a.args[0].name == a.args[1].name;
          return make(eq != neg ? CKind::True : CKind::False, c.loc);
        }
        if (!neg) return a;
        Condition n = make(CKind::Not, c.loc);
        n.kids.push_back(std::move(a));
        return n;
      }
      case CKind::Compare: {
        Condition a = make(CKind::Compare, c.loc);
        a.exprs = {subst_expr(c.exprs[0], s), subst_expr(c.exprs[1], s)};
        a.cmp = c.cmp;
        if (!neg) return a;
        using pddl::CompareOp;
        switch (c.cmp) {
          case CompareOp::Lt:
            a.cmp = CompareOp::Ge;
            return a;
          case CompareOp::Le:
            a.cmp = CompareOp::Gt;
            return a;
          case CompareOp::Gt:
            a.cmp = CompareOp::Le;
            return a;
          case CompareOp::Ge:
            a.cmp = CompareOp::Lt;
            return a;
          case CompareOp::Eq: {
            Condition o = make(CKind::Or, c.loc);
            Condition lt = a, gt = a;
            lt.cmp = CompareOp::Lt;
            gt.cmp = CompareOp::Gt;
            o.kids.push_back(std::move(lt));
            o.kids.push_back(std::move(gt));
            return o;
          }
        }
        return a;
      }
      case CKind::Not:
        return nnf(c.kids[0], !neg, s);
      case CKind::And:
      case CKind::Or: {
        const bool is_and = (c.kind == CKind::And) != neg;
        Condition r = make(is_and ? CKind::And : CKind::Or, c.loc);
        for (const auto& k : c.kids) r.kids.push_back(nnf(k, neg, s));
        return simplify_junction(std::move(r));
      }
      case CKind::Imply: {
        // a -> b == !a | b ; negated: a & !b
        Condition r = make(neg ? CKind::And : CKind::Or, c.loc);
        r.kids.push_back(nnf(c.kids[0], !neg, s));
        r.kids.push_back(nnf(c.kids[1], neg, s));
        return simplify_junction(std::move(r));
      }
      case CKind::Exists:
      case CKind::Forall: {
        const bool universal = (c.kind == CKind::Forall) != neg;
        if (universal) {
          // Counted before anything is expanded: every tuple makes at least the body's nodes.
          const double need = tuples(c.vars) * min_nodes(c.kids[0], neg);
          if (need + static_cast<double>(nnf_nodes_) > static_cast<double>(opt_.max_formula_nodes))
            formula_fail(c.loc);
          Condition r = make(CKind::And, c.loc);
          for_tuples(c.vars, s, 0, [&] { r.kids.push_back(nnf(c.kids[0], neg, s)); });
          return simplify_junction(std::move(r));
        }
        const std::size_t mark = s.size();
        Condition r = make(CKind::Exists, c.loc);
        r.vars = rename(c.vars, s);
        r.kids.push_back(nnf(c.kids[0], neg, s));
        s.resize(mark);
        if (r.kids[0].kind == CKind::False || r.kids[0].kind == CKind::True) {
          // exists over an empty type is false; over a non-empty one, the body decides
          bool nonempty = true;
          for (const auto& v : r.vars)
            nonempty = nonempty && !type_objs_[type_index(v.types)].empty();
          if (!nonempty) return make(CKind::False, c.loc);
          return std::move(r.kids[0]);
        }
        return r;
      }
    }
    return make(CKind::True, c.loc);
  }

  std::vector<Conj> dnf(const Condition& c, const std::string& file) {
    switch (c.kind) {
      case CKind::True:
        return {Conj{}};
      case CKind::False:
        return {};
      case CKind::Or: {
        std::vector<Conj> out;
        for (const auto& k : c.kids) {
          auto sub = dnf(k, file);
          for (auto& x : sub) out.push_back(std::move(x));
          if (out.size() > opt_.max_dnf) dnf_fail(c.loc, file);
        }
        return out;
      }
      case CKind::And: {
        std::vector<Conj> acc = {Conj{}};
        for (const auto& k : c.kids) {
          auto sub = dnf(k, file);
          if (acc.size() * sub.size() > opt_.max_dnf) dnf_fail(c.loc, file);
          std::vector<Conj> next;
          for (const auto& a : acc) {
            for (const auto& b : sub) {
              Conj m = a;
              m.lits.insert(m.lits.end(), b.lits.begin(), b.lits.end());
              m.vars.insert(m.vars.end(), b.vars.begin(), b.vars.end());
              next.push_back(std::move(m));
            }
          }
          acc = std::move(next);
        }
        return acc;
      }
      case CKind::Exists: {
        auto sub = dnf(c.kids[0], file);
        for (auto& x : sub) x.vars.insert(x.vars.begin(), c.vars.begin(), c.vars.end());
        return sub;
      }
      default:
        return {Conj{{&c}, {}}};
    }
  }

  [[noreturn]] void dnf_fail(Loc loc, const std::string& file) {
    fail(loc,
         "disjunctive normal form of this formula has more than " + std::to_string(opt_.max_dnf) +
             " disjuncts (the limit); expected fewer disjunctions",
         Diagnostic::Kind::Limit, file);
  }

  const Condition* pool(Condition c) {
    cond_pool_.push_back(std::move(c));
    return &cond_pool_.back();
  }

  void flatten(const Effect& e, Subst& s, std::vector<TypedName>& vars,
               std::vector<const Condition*>& conds, std::vector<Leaf>& out) {
    switch (e.kind) {
      case Effect::Kind::And:
        for (const auto& k : e.kids) flatten(k, s, vars, conds, out);
        return;
      case Effect::Kind::Forall: {
        const std::size_t mark = s.size(), vmark = vars.size();
        for (auto& v : rename(e.vars, s)) vars.push_back(v);
        flatten(e.kids[0], s, vars, conds, out);
        s.resize(mark);
        vars.resize(vmark);
        return;
      }
      case Effect::Kind::When: {
        conds.push_back(pool(nnf(e.cond[0], false, s)));
        flatten(e.kids[0], s, vars, conds, out);
        conds.pop_back();
        return;
      }
      default: {
        Effect leaf = e;
        for (auto& t : leaf.args) t = subst_term(t, s);
        for (auto& x : leaf.exprs) x = subst_expr(x, s);
        eff_pool_.push_back(std::move(leaf));
        out.push_back(Leaf{vars, conds, &eff_pool_.back()});
      }
    }
  }

  int encode(const Term& t, const std::vector<std::string>& names) {
    if (!t.is_var) return obj_term(object_id(t.name));
    for (std::size_t i = names.size(); i-- > 0;) {
      if (names[i] == t.name) return static_cast<int>(i);
    }
    throw Fail{Diagnostic{Diagnostic::Kind::Syntax, dom_.file, t.loc.line, t.loc.col,
                          "internal: unbound variable " + t.name}};
  }

  LLit compile_lit(const Condition* c, const std::vector<std::string>& names) {
    LLit l;
    const Condition* x = c;
    if (x->kind == CKind::Not) {
      l.neg = true;
      x = &x->kids[0];
    }
    if (x->kind == CKind::Atom) {
      l.kind = LLit::Kind::Atom;
      l.atom.pred = pred_id_.at(x->predicate);
      for (const auto& t : x->args) l.atom.args.push_back(encode(t, names));
    } else if (x->kind == CKind::Equals) {
      l.kind = LLit::Kind::Eq;
      l.t1 = encode(x->args[0], names);
      l.t2 = encode(x->args[1], names);
    } else {
      l.kind = LLit::Kind::Num;
      l.num = x;
    }
    return l;
  }

  void build_actions() {
    // The goal as an artificial action when it is not a plain conjunction of literals.
    {
      at(prob_.goal.loc, goal_name_, prob_.file);
      Subst s;
      Condition g = nnf(prob_.goal, false, s);
      auto d = dnf(g, prob_.file);
      goal_is_action_ = d.size() != 1 || !d[0].vars.empty();
      pddl::Action ga;
      ga.name = kGoalAction;
      ga.precondition = prob_.goal;
      ga.loc = prob_.goal.loc;
      if (goal_is_action_) {
        Effect add;
        add.kind = Effect::Kind::Add;
        add.predicate = kGoalPredicate;
        ga.effect.kind = Effect::Kind::And;
        ga.effect.kids.push_back(add);
      }
      synthetic_.push_back(std::move(ga));
    }
    for (const auto& a : dom_.actions) action_src_.push_back(&a);
    if (goal_is_action_) action_src_.push_back(&synthetic_[0]);

    for (std::size_t ai = 0; ai < action_src_.size(); ++ai) {
      const pddl::Action& a = *action_src_[ai];
      const std::string& file =
          goal_is_action_ && ai + 1 == action_src_.size() ? prob_.file : dom_.file;
      at(a.loc, a.name, file);
      LAction la;
      la.name = a.name;
      la.params = static_cast<int>(a.params.size());
      la.loc = a.loc;
      Subst s;
      const Condition* pre = pool(nnf(a.precondition, false, s));
      std::vector<Leaf> leaves;
      {
        std::vector<TypedName> vars;
        std::vector<const Condition*> conds;
        flatten(a.effect, s, vars, conds, leaves);
      }
      for (Conj& conj : dnf(*pre, file)) {
        LConj lc;
        for (const auto& p : a.params) {
          lc.var_names.push_back(p.name);
          lc.var_types.push_back(type_index(p.types));
        }
        for (const auto& v : conj.vars) {
          lc.var_names.push_back(v.name);
          lc.var_types.push_back(type_index(v.types));
        }
        for (const Condition* l : conj.lits) lc.lits.push_back(compile_lit(l, lc.var_names));
        std::vector<LEffect> effs;
        for (const Leaf& leaf : leaves) {
          // the effect's condition: conjunction of its whens
          Condition all = make(CKind::And, leaf.leaf->loc);
          for (const Condition* c : leaf.conds) all.kids.push_back(*c);
          all = simplify_junction(std::move(all));
          const Condition* cp = pool(std::move(all));
          auto cd = dnf(*cp, file);
          if (leaf.leaf->kind == Effect::Kind::Numeric && cd.size() > 1) {
            fail(leaf.leaf->loc,
                 "a numeric effect under a disjunctive condition is not supported; expected a "
                 "conjunctive (when ...) condition",
                 Diagnostic::Kind::Unsupported, file);
          }
          for (Conj& ec : cd) {
            LEffect le;
            le.kind = leaf.leaf->kind;
            std::vector<std::string> names = lc.var_names;
            for (const auto& v : leaf.vars) {
              le.extra_names.push_back(v.name);
              le.extra_types.push_back(type_index(v.types));
            }
            for (const auto& v : ec.vars) {
              le.extra_names.push_back(v.name);
              le.extra_types.push_back(type_index(v.types));
            }
            names.insert(names.end(), le.extra_names.begin(), le.extra_names.end());
            for (const Condition* l : ec.lits) le.cond.push_back(compile_lit(l, names));
            if (le.kind == Effect::Kind::Numeric) {
              le.numeric = leaf.leaf;
              // variables in the numeric leaf are checked when it is grounded
            } else {
              le.atom.pred = pred_id_.at(leaf.leaf->predicate);
              for (const auto& t : leaf.leaf->args) le.atom.args.push_back(encode(t, names));
            }
            effs.push_back(std::move(le));
          }
        }
        la.pre.push_back(std::move(lc));
        la.effects.push_back(std::move(effs));
      }
      actions_.push_back(std::move(la));
    }
    // Rules.
    for (std::size_t ai = 0; ai < actions_.size(); ++ai) {
      const LAction& la = actions_[ai];
      for (std::size_t j = 0; j < la.pre.size(); ++j) {
        const LConj& lc = la.pre[j];
        Rule r = rule_from(lc.lits, lc.var_types);
        r.action = static_cast<int>(ai);
        r.disjunct = static_cast<int>(j);
        add_rule(std::move(r));
        for (std::size_t e = 0; e < la.effects[j].size(); ++e) {
          const LEffect& le = la.effects[j][e];
          if (le.kind != Effect::Kind::Add) continue;
          if (le.cond.empty() && le.extra_names.empty()) continue;  // fired by the action rule
          std::vector<LLit> lits = lc.lits;
          lits.insert(lits.end(), le.cond.begin(), le.cond.end());
          std::vector<int> types = lc.var_types;
          types.insert(types.end(), le.extra_types.begin(), le.extra_types.end());
          Rule er = rule_from(lits, types);
          er.action = static_cast<int>(ai);
          er.disjunct = static_cast<int>(j);
          er.effect = static_cast<int>(e);
          for (int t : le.atom.args)
            if (is_var_term(t)) er.in_head[t] = 1;
          add_rule(std::move(er));
        }
      }
    }
  }

  Rule rule_from(const std::vector<LLit>& lits, const std::vector<int>& types) {
    Rule r;
    r.num_vars = static_cast<int>(types.size());
    r.var_types = types;
    r.filtered.assign(types.size(), 0);
    r.in_head.assign(types.size(), 0);
    const auto filter = [&r](int t) {
      if (is_var_term(t)) r.filtered[t] = 1;
    };
    for (const LLit& l : lits) {
      if (l.kind == LLit::Kind::Atom) {
        if (!l.neg) {
          r.atoms.push_back(l.atom);
        } else if (pred_static_[l.atom.pred]) {
          r.neg_static.push_back(l.atom);
          for (int t : l.atom.args) filter(t);
        }
      } else if (l.kind == LLit::Kind::Eq) {
        (l.neg ? r.neq : r.eq).emplace_back(l.t1, l.t2);
        filter(l.t1);
        filter(l.t2);
      }
    }
    return r;
  }

  void add_rule(Rule r) {
    const int id = static_cast<int>(rules_.size());
    for (std::size_t i = 0; i < r.atoms.size(); ++i) {
      rules_by_pred_[r.atoms[i].pred].emplace_back(id, static_cast<int>(i));
    }
    rules_.push_back(std::move(r));
  }

  // --------------------------------------------------------------------------- atoms
  int find_atom(int pred, const std::vector<int>& args, std::uint64_t hash) const {
    return atom_index_.find(
        hash, [&](int id) { return atom_pred_[id] == pred && atom_args_[id] == args; });
  }
  int find_atom(int pred, const std::vector<int>& args) const {
    return find_atom(pred, args, atom_hash(pred, args));
  }

  int intern_atom(int pred, const std::vector<int>& args) {
    const std::uint64_t h = atom_hash(pred, args);
    int id = find_atom(pred, args, h);
    if (id >= 0) return id;
    id = static_cast<int>(atom_pred_.size());
    atom_index_.insert(h, id);
    atom_pred_.push_back(pred);
    atom_args_.push_back(args);
    atom_processed_.push_back(0);
    atom_init_.push_back(0);
    queue_.push_back(id);
    // The estimate of the string-keyed table this index replaced, so that --memory-limit
    // trips where it did: key, hash node, arguments, flags, queue, indexes.
    charge(128 + 16 * args.size());
    return id;
  }

  static std::uint64_t index_key(int pred, int pos, int obj) {
    return (static_cast<std::uint64_t>(pred) << 40) | (static_cast<std::uint64_t>(pos) << 32) |
           static_cast<std::uint32_t>(obj);
  }

  // ---------------------------------------------------------------------------- join
  static int value(int term, const std::vector<int>& b) {
    return is_var_term(term) ? b[term] : term_obj(term);
  }

  bool match(const Rule& r, const RAtom& a, int atom, std::vector<int>& b,
             std::vector<int>& trail) {
    const std::vector<int>& args = atom_args_[atom];
    for (std::size_t i = 0; i < a.args.size(); ++i) {
      const int t = a.args[i];
      if (!is_var_term(t)) {
        if (term_obj(t) != args[i]) return false;
      } else if (b[t] >= 0) {
        if (b[t] != args[i]) return false;
      } else {
        if (!is_type_[r.var_types[t]][args[i]]) return false;
        b[t] = args[i];
        trail.push_back(t);
      }
    }
    return true;
  }

  template <class Emit>
  void join(const Rule& r, std::vector<int>& b, std::vector<std::uint8_t>& done, int remaining,
            Emit& emit) {
    if (remaining == 0) {
      enumerate_free(r, b, 0, emit);
      return;
    }
    // choose the pending atom with the fewest candidates
    int best = -1;
    const std::vector<int>* best_list = nullptr;
    for (std::size_t i = 0; i < r.atoms.size(); ++i) {
      if (done[i]) continue;
      const RAtom& a = r.atoms[i];
      const std::vector<int>* list = &pred_atoms_[a.pred];
      for (std::size_t p = 0; p < a.args.size(); ++p) {
        const int v = value(a.args[p], b);
        if (v < 0) continue;
        auto it = arg_index_.find(index_key(a.pred, static_cast<int>(p), v));
        const std::vector<int>* l = it == arg_index_.end() ? &empty_ : &it->second;
        if (l->size() < list->size()) list = l;
      }
      if (!best_list || list->size() < best_list->size()) {
        best = static_cast<int>(i);
        best_list = list;
      }
    }
    if (!best_list) return;
    done[best] = 1;
    // one trail per depth of the recursion (a deque: deeper ones do not move it)
    const std::size_t depth = r.atoms.size() - static_cast<std::size_t>(remaining);
    while (trails_.size() <= depth) trails_.emplace_back();
    std::vector<int>& trail = trails_[depth];
    for (int atom : *best_list) {
      trail.clear();
      if (match(r, r.atoms[best], atom, b, trail)) join(r, b, done, remaining - 1, emit);
      for (int t : trail) b[t] = -1;
    }
    done[best] = 0;
  }

  /// The bindings of the variables `b` leaves free: first those a filter (eq, neq, a negated
  /// static atom) reads, then — once the filters pass — the others, whose number is known
  /// before they are enumerated and checked against the limit they feed (free_bound).
  template <class Emit>
  void enumerate_free(const Rule& r, std::vector<int>& b, int from, Emit& emit) {
    for (int v = from; v < r.num_vars; ++v) {
      if (b[v] >= 0 || !r.filtered[v]) continue;
      for (int o : type_objs_[r.var_types[v]]) {
        b[v] = o;
        enumerate_free(r, b, v + 1, emit);
      }
      b[v] = -1;
      return;
    }
    for (const auto& [x, y] : r.eq) {
      if (value(x, b) != value(y, b)) return;
    }
    for (const auto& [x, y] : r.neq) {
      if (value(x, b) == value(y, b)) return;
    }
    std::vector<int>& args = free_args_;
    for (const RAtom& a : r.neg_static) {
      args.clear();
      for (int t : a.args) args.push_back(value(t, b));
      const int id = find_atom(a.pred, args);
      if (id >= 0 && atom_init_[id]) return;
    }
    free_bound(r, b);
    enumerate_plain(r, b, 0, emit);
  }

  /// The free variables no filter reads: every combination is emitted (an effect rule's
  /// variables that are not in its head take one value: the others give the same atom).
  template <class Emit>
  void enumerate_plain(const Rule& r, std::vector<int>& b, int from, Emit& emit) {
    for (int v = from; v < r.num_vars; ++v) {
      if (b[v] >= 0) continue;
      const std::vector<int>& dom = type_objs_[r.var_types[v]];
      const std::size_t n =
          r.effect >= 0 && !r.in_head[v] ? std::min<std::size_t>(1, dom.size()) : dom.size();
      for (std::size_t i = 0; i < n; ++i) {
        b[v] = dom[i];
        enumerate_plain(r, b, v + 1, emit);
      }
      b[v] = -1;
      return;
    }
    emit(b);
  }

  /// Before the free variables no filter reads are enumerated: how many bindings (or, for an
  /// effect rule, distinct head atoms) they will give, against the limit those feed. Exact
  /// for an action rule with at most one atom (each of its bindings is found once); a lower
  /// bound otherwise (the bindings of one call are distinct).
  void free_bound(const Rule& r, const std::vector<int>& b) {
    double n = 1, head = 1;
    for (int v = 0; v < r.num_vars; ++v) {
      if (b[v] >= 0) continue;
      const auto size = static_cast<double>(type_objs_[r.var_types[v]].size());
      n *= size;
      if (r.in_head[v]) head *= size;
    }
    if (n <= 1) return;
    if (instantiating_) {
      if (static_cast<double>(ground_size_) + n > static_cast<double>(opt_.max_ground_size))
        ground_size_fail();
    } else if (r.effect >= 0) {
      if (head > static_cast<double>(opt_.max_facts)) facts_fail(actions_[r.action]);
    } else if (r.action >= 0) {
      const double before = r.atoms.size() <= 1 ? static_cast<double>(instances_.size()) : 0.0;
      if (before + n > static_cast<double>(opt_.max_operators)) operators_fail(actions_[r.action]);
    }
  }

  [[noreturn]] void operators_fail(const LAction& la) {
    fail(la.loc,
         "more than " + std::to_string(opt_.max_operators) +
             " reachable ground operators (the limit; --max-ground-operators); expected a "
             "smaller task",
         Diagnostic::Kind::Limit, la.name == kGoalAction ? prob_.file : dom_.file);
  }

  [[noreturn]] void facts_fail(const LAction& la) {
    fail(la.loc,
         "more than " + std::to_string(opt_.max_facts) +
             " reachable ground facts (the limit; --max-ground-facts); expected a smaller task",
         Diagnostic::Kind::Limit, la.name == kGoalAction ? prob_.file : dom_.file);
  }

  [[noreturn]] void ground_size_fail() {
    fail(where_loc_,
         "the ground operators have more than " + std::to_string(opt_.max_ground_size) +
             " effects and conditions in all (the limit; --max-ground-size); expected a "
             "smaller task",
         Diagnostic::Kind::Limit, where_file_ ? *where_file_ : dom_.file);
  }

  void fire(const Rule& r, const std::vector<int>& b) {
    const LAction& la = actions_[r.action];
    at(la.loc, la.name, la.name == kGoalAction ? prob_.file : dom_.file);
    if (r.effect >= 0) {
      const LEffect& le = la.effects[r.disjunct][r.effect];
      std::vector<int>& args = fire_args_;
      args.clear();
      for (int t : le.atom.args) args.push_back(value(t, b));
      intern_atom(le.atom.pred, args);
      check_facts(la);
      return;
    }
    const std::uint64_t h = atom_hash(r.action, b) ^
                            (0xc2b2ae3d27d4eb4full * (static_cast<std::uint64_t>(r.disjunct) + 1));
    const auto same = [&](int i) {
      const Instance& x = instances_[static_cast<std::size_t>(i)];
      return x.action == r.action && x.disjunct == r.disjunct && x.binding == b;
    };
    if (instance_index_.find(h, same) >= 0) return;
    instance_index_.insert(h, static_cast<int>(instances_.size()));
    instances_.push_back({r.action, r.disjunct, b});
    if (instances_.size() > opt_.max_operators) operators_fail(la);
    charge(160 +
           8 * b.size());  // the estimate of the string set this replaced: key, node, instance
    for (const LEffect& le : la.effects[r.disjunct]) {
      if (le.kind != Effect::Kind::Add || !le.cond.empty() || !le.extra_names.empty()) continue;
      std::vector<int>& args = fire_args_;
      args.clear();
      for (int t : le.atom.args) args.push_back(value(t, b));
      intern_atom(le.atom.pred, args);
    }
    check_facts(la);
  }

  void check_facts(const LAction& la) {
    if (atom_pred_.size() > opt_.max_facts) facts_fail(la);
  }

  /// Before the fixpoint, counted on the initial facts: a rule whose atoms are all static (so
  /// their facts are initial ones) and share no variable, without filters, has exactly the
  /// product of its atoms' matches and its free variables' domains as bindings — ground
  /// operators, or for an effect rule whose head names every variable, distinct facts. Over
  /// the limit they feed, grounding stops here, before any is built.
  void static_bounds() {
    std::vector<std::vector<int>> by_pred(pred_names_.size());
    for (std::size_t a = 0; a < atom_pred_.size(); ++a)
      if (pred_static_[atom_pred_[a]]) by_pred[atom_pred_[a]].push_back(static_cast<int>(a));
    double operators = 0;
    for (const Rule& r : rules_) {
      if (r.atoms.empty() || !r.eq.empty() || !r.neq.empty() || !r.neg_static.empty()) continue;
      std::vector<std::size_t> owner(r.num_vars, 0);  // 1 + the atom that names the variable
      bool independent = true;
      double n = 1;
      for (std::size_t i = 0; i < r.atoms.size() && independent; ++i) {
        const RAtom& a = r.atoms[i];
        independent = pred_static_[a.pred];
        for (int t : a.args) {
          if (!is_var_term(t)) continue;
          if (owner[t] != 0 && owner[t] != i + 1) independent = false;
          owner[t] = i + 1;
        }
        if (independent) n *= static_cast<double>(count_matches(r, a, by_pred[a.pred]));
      }
      if (!independent) continue;
      bool all_in_head = true;
      for (int v = 0; v < r.num_vars; ++v) {
        if (!owner[v]) n *= static_cast<double>(type_objs_[r.var_types[v]].size());
        all_in_head = all_in_head && r.in_head[v];
      }
      if (r.effect >= 0) {
        if (all_in_head && n > static_cast<double>(opt_.max_facts)) facts_fail(actions_[r.action]);
      } else if (r.action >= 0) {
        operators += n;  // one rule per action and disjunct: their instances are distinct
        if (operators > static_cast<double>(opt_.max_operators)) operators_fail(actions_[r.action]);
      }
    }
  }

  /// The facts of `atoms` that `a` matches (constants, types, a variable named twice).
  std::size_t count_matches(const Rule& r, const RAtom& a, const std::vector<int>& atoms) const {
    std::size_t n = 0;
    for (int id : atoms) {
      const std::vector<int>& args = atom_args_[id];
      bool ok = args.size() == a.args.size();
      for (std::size_t i = 0; ok && i < a.args.size(); ++i) {
        const int t = a.args[i];
        if (!is_var_term(t)) {
          ok = term_obj(t) == args[i];
        } else {
          ok = is_type_[r.var_types[t]][args[i]] != 0;
          for (std::size_t j = 0; ok && j < i; ++j)
            if (a.args[j] == t) ok = args[j] == args[i];
        }
      }
      n += ok ? 1 : 0;
    }
    return n;
  }

  /// The initial state's atoms are the first ones, in the order of the problem file; those of
  /// static predicates decide static_truth during normalisation.
  void read_init() {
    where_name_ = &init_name_;
    where_file_ = &prob_.file;
    atom_index_.reserve(prob_.init.size());
    std::vector<int> args;
    for (const auto& a : prob_.init) {
      where_loc_ = a.loc;
      args.clear();
      for (const auto& o : a.args) args.push_back(object_id(o));
      const int id = intern_atom(pred_id_.at(a.predicate), args);
      atom_init_[id] = 1;
    }
    init_end_loc_ = where_loc_;
    where_loc_ = Loc{};
    where_name_ = nullptr;
    where_file_ = nullptr;
  }
  Loc init_end_loc_;

  void explore() {
    where_loc_ = init_end_loc_;
    where_name_ = &init_name_;
    where_file_ = &prob_.file;
    static_bounds();
    std::vector<int> b;
    std::vector<std::uint8_t> done;
    for (const Rule& r : rules_) {
      if (!r.atoms.empty()) continue;
      b.assign(r.num_vars, -1);
      done.assign(0, 0);
      auto emit = [&](const std::vector<int>& bb) { fire(r, bb); };
      join(r, b, done, 0, emit);
    }
    while (!queue_.empty()) {
      const int f = queue_.front();
      queue_.pop_front();
      atom_processed_[f] = 1;
      const int pred = atom_pred_[f];
      pred_atoms_[pred].push_back(f);
      for (std::size_t p = 0; p < atom_args_[f].size(); ++p) {
        arg_index_[index_key(pred, static_cast<int>(p), atom_args_[f][p])].push_back(f);
      }
      for (const auto& [ri, ai] : rules_by_pred_[pred]) {
        const Rule& r = rules_[ri];
        b.assign(r.num_vars, -1);
        std::vector<int> trail;
        if (!match(r, r.atoms[ai], f, b, trail)) continue;
        done.assign(r.atoms.size(), 0);
        done[ai] = 1;
        auto emit = [&](const std::vector<int>& bb) { fire(r, bb); };
        join(r, b, done, static_cast<int>(r.atoms.size()) - 1, emit);
      }
    }
  }

  // ------------------------------------------------------------------------ instantiation
  GroundTask task_;
  std::unordered_map<int, int> fact_of_atom_;  // atom -> fact id
  std::unordered_map<std::string, int> num_var_id_;
  std::unordered_map<std::string, int> num_cond_id_;
  // What the current binding binds and where it comes from, for obj_id_of and its errors:
  // pointers, not copies (they are set once per ground operator and effect).
  const std::vector<std::string> no_names_;
  const std::string no_file_;
  const std::vector<std::string>* cur_names_ = &no_names_;
  const std::vector<int>* cur_binding_ = nullptr;
  const std::string* cur_file_ = &no_file_;
  std::set<int> negated_facts_;

  // numeric metric
  bool metric_linear_ = false;
  double metric_time_weight_ = 0;
  double metric_offset_ = 0;
  std::unordered_map<std::string, double> metric_weights_;
  std::unordered_map<std::string, int> metric_value_of_;  // key of metric_weights_ -> value

  int fact(int atom) {
    auto it = fact_of_atom_.find(atom);
    if (it != fact_of_atom_.end()) return it->second;
    const int id = static_cast<int>(task_.facts.size());
    std::string name = "(" + pred_names_[atom_pred_[atom]];
    for (int o : atom_args_[atom]) name += " " + obj_names_[o];
    name += ")";
    charge(64 + name.size());
    task_.facts.push_back(std::move(name));
    fact_of_atom_[atom] = id;
    return id;
  }

  std::string ground_fluent_key(const pddl::NumExpr& e) {
    std::string k = e.function;
    for (const auto& t : e.args) k += " " + obj_name_of(t);
    return k;
  }

  std::string obj_name_of(const Term& t) {
    if (!t.is_var) return t.name;
    return obj_names_[static_cast<std::size_t>(obj_id_of(t))];
  }
  /// The object of a term under the current binding (-1: a constant that is no object).
  int obj_id_of(const Term& t) {
    if (!t.is_var) return find_object(t.name);
    for (std::size_t i = cur_names_->size(); i-- > 0;) {
      if ((*cur_names_)[i] == t.name) return (*cur_binding_)[i];
    }
    throw Fail{Diagnostic{Diagnostic::Kind::Syntax, *cur_file_, t.loc.line, t.loc.col,
                          "internal: unbound variable " + t.name}};
  }
  /// The initial value of a fluent under the current binding, or `none`.
  double initial_value(const pddl::NumExpr& e, double none) {
    fluent_args_.clear();
    for (const auto& t : e.args) fluent_args_.push_back(obj_id_of(t));
    return value_or(func_id(e.function), fluent_args_, none);
  }
  std::vector<int> fluent_args_;

  /// `key` is ground_fluent_key(e).
  int num_var(const std::string& key, const pddl::NumExpr& e) {
    auto [it, inserted] = num_var_id_.emplace(key, static_cast<int>(task_.num_vars.size()));
    if (inserted) {
      task_.num_vars.push_back("(" + key + ")");
      task_.init_values.push_back(initial_value(e, std::nan("")));
    }
    return it->second;
  }

  void ground_expr(const pddl::NumExpr& e, NumExpr& out) {
    using K = pddl::NumExpr::Kind;
    using Op = NumExpr::Op;
    switch (e.kind) {
      case K::Const:
        out.code.push_back({Op::Const, -1, e.value});
        return;
      case K::TotalTime:
        out.code.push_back({Op::Const, -1, 0});
        return;
      case K::Fluent: {
        if (func_static_.at(e.function)) {
          out.code.push_back({Op::Const, -1, initial_value(e, std::nan(""))});
        } else {
          out.code.push_back({Op::Var, num_var(ground_fluent_key(e), e), 0});
        }
        return;
      }
      case K::Neg: {
        ground_expr(e.kids[0], out);
        if (out.code.back().op == Op::Const) {
          out.code.back().value = -out.code.back().value;
        } else {
          out.code.push_back({Op::Neg, -1, 0});
        }
        return;
      }
      default: {
        const std::size_t start = out.code.size();
        ground_expr(e.kids[0], out);
        const std::size_t mid = out.code.size();
        ground_expr(e.kids[1], out);
        const Op op = e.kind == K::Add   ? Op::Add
                      : e.kind == K::Sub ? Op::Sub
                      : e.kind == K::Mul ? Op::Mul
                                         : Op::Div;
        if (mid == start + 1 && out.code.size() == mid + 1 && out.code[start].op == Op::Const &&
            out.code[mid].op == Op::Const) {
          NumExpr tmp;
          tmp.code = {out.code[start], out.code[mid], {op, -1, 0}};
          const double v = tmp.eval(nullptr);
          out.code.resize(start);
          out.code.push_back({Op::Const, -1, v});
        } else {
          out.code.push_back({op, -1, 0});
        }
      }
    }
  }

  static int stack_depth(const NumExpr& e) {
    int sp = 0, mx = 0;
    for (const auto& in : e.code) {
      if (in.op == NumExpr::Op::Const || in.op == NumExpr::Op::Var) {
        mx = std::max(mx, ++sp);
      } else if (in.op != NumExpr::Op::Neg) {
        --sp;
      }
    }
    return mx;
  }

  NumExpr ground_num(const pddl::NumExpr& e, Loc loc) {
    NumExpr out;
    ground_expr(e, out);
    if (stack_depth(out) >= NumExpr::kMaxStack) {
      fail(loc,
           "numeric expression too deeply nested; expected fewer than " +
               std::to_string(NumExpr::kMaxStack) + " pending operands",
           Diagnostic::Kind::Limit, *cur_file_);
    }
    return out;
  }

  /// Grounds a conjunction's literals into facts / numeric conditions. Returns false when the
  /// conjunction can never hold. Negative fluent facts go to `neg`.
  bool ground_lits(const std::vector<LLit>& lits, const std::vector<int>& b, std::vector<int>& pos,
                   std::vector<int>& neg, std::vector<int>& num) {
    std::vector<int>& args = lit_args_;
    for (const LLit& l : lits) {
      if (l.kind == LLit::Kind::Eq) {
        const bool eq = value(l.t1, b) == value(l.t2, b);
        if (eq == l.neg) return false;
        continue;
      }
      if (l.kind == LLit::Kind::Num) {
        NumCondition c;
        c.cmp = l.num->cmp;
        c.lhs = ground_num(l.num->exprs[0], l.num->loc);
        c.rhs = ground_num(l.num->exprs[1], l.num->loc);
        if (c.lhs.is_const() && c.rhs.is_const()) {
          if (!c.holds(nullptr)) return false;
          continue;
        }
        num.push_back(intern_num_cond(std::move(c)));
        continue;
      }
      args.clear();
      for (int t : l.atom.args) args.push_back(value(t, b));
      const int atom = find_atom(l.atom.pred, args);
      const bool reached = atom >= 0 && atom_processed_[atom];
      if (pred_static_[l.atom.pred]) {
        const bool truth = atom >= 0 && atom_init_[atom];
        if (truth == l.neg) return false;
        continue;
      }
      if (!l.neg) {
        if (!reached) return false;
        pos.push_back(fact(atom));
      } else if (reached) {
        const int f = fact(atom);
        neg.push_back(f);
        negated_facts_.insert(f);
      }
    }
    return true;
  }

  int intern_num_cond(NumCondition c) {
    const std::string key = c.str(task_.num_vars) + "#" + std::to_string(static_cast<int>(c.cmp));
    auto [it, inserted] = num_cond_id_.emplace(key, static_cast<int>(task_.num_conditions.size()));
    if (inserted) task_.num_conditions.push_back(std::move(c));
    return it->second;
  }

  static void sort_unique(std::vector<int>& v) {
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end()), v.end());
  }

  // negative preconditions are kept as "-(f+1)" until complements exist
  static int neg_mark(int f) { return -f - 1; }

  static bool has_total_time(const pddl::NumExpr& e) {
    if (e.kind == pddl::NumExpr::Kind::TotalTime) return true;
    for (const auto& k : e.kids) {
      if (has_total_time(k)) return true;
    }
    return false;
  }

  bool linearize(const pddl::NumExpr& e, double scale) {
    using K = pddl::NumExpr::Kind;
    switch (e.kind) {
      case K::Const:
        metric_offset_ += scale * e.value;
        return true;
      case K::TotalTime:
        metric_time_weight_ += scale;
        return true;
      case K::Fluent: {
        // The metric's fluents are ground: their arguments are objects, by name.
        std::vector<int> args;
        for (const auto& t : e.args) args.push_back(find_object(t.name));
        const int v = find_value(func_id(e.function), args);
        if (func_static_.at(e.function)) {
          metric_offset_ += scale * (v < 0 ? 0 : values_[v]);
        } else {
          std::string k = e.function;
          for (const auto& t : e.args) k += " " + t.name;
          metric_weights_[k] += scale;
          metric_value_of_[k] = v;
        }
        return true;
      }
      case K::Neg:
        return linearize(e.kids[0], -scale);
      case K::Add:
        return linearize(e.kids[0], scale) && linearize(e.kids[1], scale);
      case K::Sub:
        return linearize(e.kids[0], scale) && linearize(e.kids[1], -scale);
      case K::Mul:
      case K::Div: {
        if (has_total_time(e.kids[0]) && has_total_time(e.kids[1])) return false;
        cur_names_ = &no_names_;
        NumExpr a, b;
        ground_expr(e.kids[0], a);
        ground_expr(e.kids[1], b);
        if (b.is_const() && !has_total_time(e.kids[1])) {
          const double k = e.kind == K::Mul ? b.const_value() : 1.0 / b.const_value();
          return linearize(e.kids[0], scale * k);
        }
        if (a.is_const() && !has_total_time(e.kids[0]) && e.kind == K::Mul) {
          return linearize(e.kids[1], scale * a.const_value());
        }
        return false;
      }
    }
    return false;
  }

  GroundTask instantiate() {
    std::sort(instances_.begin(), instances_.end(), [](const Instance& x, const Instance& y) {
      if (x.action != y.action) return x.action < y.action;
      if (x.disjunct != y.disjunct) return x.disjunct < y.disjunct;
      return x.binding < y.binding;
    });
    // Metric: linear combination of total-time and fluents only increased / decreased.
    if (prob_.metric.sense == pddl::Metric::Sense::Minimize) {
      metric_linear_ = linearize(prob_.metric.expr, 1.0);
    }
    std::set<std::string> metric_funcs;
    for (const auto& [k, w] : metric_weights_) metric_funcs.insert(k.substr(0, k.find(' ')));
    if (metric_linear_) {
      for (const auto& [k, w] : metric_weights_) {
        const int v = metric_value_of_.at(k);
        if (v >= 0) metric_offset_ += w * values_[v];
      }
    }
    bool metric_ok = metric_linear_;
    std::vector<std::pair<int, std::vector<NumEffect>>> metric_deltas;  // per op

    // Per action, disjunct and effect: the join rule over the effect's condition and the names
    // of its variables (the action's, then the effect's own), built once, not per instance.
    struct EffectPrep {
      Rule rule;
      std::vector<std::string> names;
    };
    std::vector<std::vector<std::vector<EffectPrep>>> prep(actions_.size());
    for (std::size_t a = 0; a < actions_.size(); ++a) {
      const LAction& la = actions_[a];
      prep[a].resize(la.effects.size());
      for (std::size_t d = 0; d < la.effects.size() && d < la.pre.size(); ++d) {
        const LConj& lc = la.pre[d];
        for (const LEffect& le : la.effects[d]) {
          std::vector<int> types = lc.var_types;
          types.insert(types.end(), le.extra_types.begin(), le.extra_types.end());
          EffectPrep ep{rule_from(le.cond, types), lc.var_names};
          ep.names.insert(ep.names.end(), le.extra_names.begin(), le.extra_names.end());
          prep[a][d].push_back(std::move(ep));
        }
      }
    }

    instantiating_ = true;
    for (const Instance& inst : instances_) {
      const LAction& la = actions_[inst.action];
      const LConj& lc = la.pre[inst.disjunct];
      const bool is_goal = la.name == kGoalAction;
      cur_file_ = is_goal ? &prob_.file : &dom_.file;
      at(la.loc, la.name, is_goal ? prob_.file : dom_.file);
      cur_names_ = &lc.var_names;
      cur_binding_ = &inst.binding;
      Operator op;
      op.schema = inst.action;
      op.is_goal_op = is_goal;
      std::vector<int>& neg = inst_neg_;
      neg.clear();
      op.pre.reserve(lc.lits.size());  // one allocation, not one per doubling
      if (!ground_lits(lc.lits, inst.binding, op.pre, neg, op.num_pre)) continue;
      ground_size_ += op.pre.size() + neg.size();
      charge(sizeof(Operator) + 8 * (op.pre.size() + neg.size()));
      for (int f : neg) op.pre.push_back(neg_mark(f));
      op.name = "(" + la.name;
      for (int i = 0; i < la.params; ++i) {
        op.name += ' ';
        op.name += obj_names_[inst.binding[i]];
      }
      op.name += ')';
      std::vector<NumEffect> metric_eff;
      const std::vector<LEffect>& effects = la.effects[inst.disjunct];
      std::size_t n_add = 0, n_del = 0;
      for (const LEffect& le : effects) {
        n_add += le.kind == Effect::Kind::Add;
        n_del += le.kind == Effect::Kind::Delete;
      }
      op.add.reserve(n_add);
      op.del.reserve(n_del);
      for (std::size_t ei = 0; ei < effects.size(); ++ei) {
        // the effect's own variables are enumerated by a join over its condition, with the
        // operator's binding fixed
        const LEffect& le = effects[ei];
        const EffectPrep& ep = prep[inst.action][inst.disjunct][ei];
        const Rule& cr = ep.rule;
        std::vector<int>& b = eff_binding_;
        b.assign(inst.binding.begin(), inst.binding.end());
        b.resize(cr.num_vars, -1);
        std::vector<std::uint8_t>& done = eff_done_;
        done.assign(cr.atoms.size(), 0);
        auto emit = [&](const std::vector<int>& bb) {
          if (++ground_size_ > opt_.max_ground_size) ground_size_fail();
          charge(16);
          cur_names_ = &ep.names;
          cur_binding_ = &bb;
          CondEffect& ce = eff_ce_;
          ce.cond.clear();
          ce.num_cond.clear();
          ce.add.clear();
          ce.del.clear();
          ce.num.clear();
          std::vector<int>& cneg = eff_cneg_;
          cneg.clear();
          if (!ground_lits(le.cond, bb, ce.cond, cneg, ce.num_cond)) return;
          for (int f : cneg) ce.cond.push_back(neg_mark(f));
          if (le.kind == Effect::Kind::Numeric) {
            const pddl::NumExpr& lhs = le.numeric->exprs[0];
            const std::string key = ground_fluent_key(lhs);
            NumEffect ne;
            ne.op = le.numeric->op;
            ne.value = ground_num(le.numeric->exprs[1], le.numeric->loc);
            if (metric_funcs.count(lhs.function) && metric_weights_.count(key)) {
              if (!ce.cond.empty() || !ce.num_cond.empty() ||
                  (ne.op != pddl::AssignOp::Increase && ne.op != pddl::AssignOp::Decrease)) {
                metric_ok = false;
              }
              NumEffect me = ne;
              me.var = -1;
              metric_eff.push_back(me);
              metric_eff.back().value.code.push_back(
                  {NumExpr::Op::Const, -1, metric_weights_[key]});
              metric_eff.back().value.code.push_back({NumExpr::Op::Mul, -1, 0});
            }
            ne.var = num_var(key, lhs);
            ce.num.push_back(std::move(ne));
          } else {
            std::vector<int>& args = eff_args_;
            args.clear();
            for (int t : le.atom.args) args.push_back(value(t, bb));
            const int atom = find_atom(le.atom.pred, args);
            if (atom < 0 || !atom_processed_[atom]) return;  // delete of a never-true fact
            (le.kind == Effect::Kind::Add ? ce.add : ce.del).push_back(fact(atom));
          }
          if (ce.cond.empty() && ce.num_cond.empty()) {
            op.add.insert(op.add.end(), ce.add.begin(), ce.add.end());
            op.del.insert(op.del.end(), ce.del.begin(), ce.del.end());
            for (auto& n : ce.num) op.num.push_back(std::move(n));
          } else {
            op.cond.push_back(ce);
          }
        };
        if (cr.atoms.empty() && cr.eq.empty() && cr.neq.empty() && cr.neg_static.empty() &&
            static_cast<std::size_t>(cr.num_vars) == inst.binding.size()) {
          emit(b);  // no condition, no variable of its own: join() would emit b once
        } else {
          join(cr, b, done, static_cast<int>(cr.atoms.size()), emit);
        }
        cur_names_ = &lc.var_names;
        cur_binding_ = &inst.binding;
      }
      sort_unique(op.add);
      sort_unique(op.del);
      op.del.erase(std::remove_if(
                       op.del.begin(), op.del.end(),
                       [&](int f) { return std::binary_search(op.add.begin(), op.add.end(), f); }),
                   op.del.end());
      op.cost = is_goal ? 0 : 1;
      metric_deltas.emplace_back(static_cast<int>(task_.ops.size()), std::move(metric_eff));
      task_.ops.push_back(std::move(op));
    }

    // Goal.
    if (goal_is_action_) {
      const int gp = pred_id_.at(kGoalPredicate);
      const int atom = find_atom(gp, {});
      if (atom >= 0 && atom_processed_[atom]) {
        task_.goal.push_back(fact(atom));
      } else {
        task_.goal.push_back(kUnreachable);
      }
    } else {
      Subst s;
      Condition g = nnf(prob_.goal, false, s);
      auto d = dnf(g, prob_.file);
      cur_file_ = &prob_.file;
      cur_names_ = &no_names_;
      std::vector<int> none;
      cur_binding_ = &none;
      std::vector<LLit> lits;
      for (const Condition* l : d[0].lits) lits.push_back(compile_lit(l, {}));
      std::vector<int> pos, neg;
      if (!ground_lits(lits, {}, pos, neg, task_.goal_num)) {
        task_.goal.push_back(kUnreachable);
      } else {
        task_.goal = pos;
        for (int f : neg) task_.goal.push_back(neg_mark(f));
      }
    }

    // Action costs from the metric.
    if (metric_ok && metric_linear_) {
      bool negative = false;
      for (auto& [oi, effs] : metric_deltas) {
        Operator& op = task_.ops[oi];
        if (op.is_goal_op) continue;
        NumExpr cost;
        cost.code.push_back({NumExpr::Op::Const, -1, metric_time_weight_});
        for (const NumEffect& me : effs) {
          for (const auto& in : me.value.code) cost.code.push_back(in);
          if (me.op == pddl::AssignOp::Decrease) cost.code.push_back({NumExpr::Op::Neg, -1, 0});
          cost.code.push_back({NumExpr::Op::Add, -1, 0});
        }
        bool has_var = false;
        for (const auto& in : cost.code) has_var = has_var || in.op == NumExpr::Op::Var;
        if (!has_var) {
          op.cost = cost.eval(nullptr);
          op.cost_is_const = true;
          if (std::isnan(op.cost) || op.cost < 0) negative = true;
        } else {
          op.cost_is_const = false;
          op.cost_expr = std::move(cost);
          op.cost = 0;
        }
      }
      if (negative) {
        for (auto& op : task_.ops) {
          op.cost = op.is_goal_op ? 0 : 1;
          op.cost_is_const = true;
        }
        task_.metric_description =
            "plan length (the metric gives some action a negative or "
            "undefined cost)";
      } else {
        task_.metric_description = "metric";
      }
    } else {
      task_.metric_description =
          prob_.metric.sense == pddl::Metric::Sense::None
              ? "plan length"
              : "plan length (the metric is not a minimised linear sum of increased fluents)";
    }

    finish();
    return std::move(task_);
  }

  void finish() {
    GroundTask& t = task_;
    // Relevant numeric variables: those conditions read, closed under effect dependencies.
    const std::size_t nv = t.num_vars.size();
    std::vector<std::uint8_t> relevant(nv, 0);
    std::vector<int> vars;
    for (const auto& c : t.num_conditions) {
      vars.clear();
      c.lhs.collect_vars(vars);
      c.rhs.collect_vars(vars);
      for (int v : vars) relevant[v] = 1;
    }
    for (const auto& op : t.ops) {
      if (!op.cost_is_const) {
        vars.clear();
        op.cost_expr.collect_vars(vars);
        for (int v : vars) relevant[v] = 1;
      }
    }
    for (bool changed = true; changed;) {
      changed = false;
      auto visit = [&](const std::vector<NumEffect>& effs) {
        for (const auto& e : effs) {
          if (!relevant[e.var]) continue;
          vars.clear();
          e.value.collect_vars(vars);
          for (int v : vars) {
            if (!relevant[v]) relevant[v] = 1, changed = true;
          }
        }
      };
      for (const auto& op : t.ops) {
        visit(op.num);
        for (const auto& ce : op.cond) visit(ce.num);
      }
    }
    std::vector<int> remap(nv, -1);
    std::vector<std::string> names;
    std::vector<double> values;
    for (std::size_t v = 0; v < nv; ++v) {
      if (!relevant[v]) continue;
      remap[v] = static_cast<int>(names.size());
      names.push_back(t.num_vars[v]);
      values.push_back(t.init_values[v]);
    }
    auto remap_expr = [&](NumExpr& e) {
      for (auto& in : e.code) {
        if (in.op == NumExpr::Op::Var) in.var = remap[in.var];
      }
    };
    for (auto& c : t.num_conditions) {
      remap_expr(c.lhs);
      remap_expr(c.rhs);
    }
    auto prune_effs = [&](std::vector<NumEffect>& effs) {
      std::vector<NumEffect> kept;
      for (auto& e : effs) {
        if (!relevant[e.var]) continue;
        e.var = remap[e.var];
        remap_expr(e.value);
        kept.push_back(std::move(e));
      }
      effs = std::move(kept);
    };
    for (auto& op : t.ops) {
      prune_effs(op.num);
      for (auto& ce : op.cond) prune_effs(ce.num);
      if (!op.cost_is_const) remap_expr(op.cost_expr);
    }
    t.stats.dropped_numeric = nv - names.size();
    t.num_vars = std::move(names);
    t.init_values = std::move(values);
    t.has_numeric = !t.num_vars.empty() || !t.num_conditions.empty();

    // Initial state.
    for (std::size_t a = 0; a < atom_pred_.size(); ++a) {
      if (atom_init_[a] && !pred_static_[atom_pred_[a]])
        t.init.push_back(fact(static_cast<int>(a)));
    }
    // Complement facts for negated conditions.
    const int base = static_cast<int>(t.facts.size());
    t.complement.assign(base, -1);
    for (int f : negated_facts_) {
      const int c = static_cast<int>(t.facts.size());
      t.facts.push_back("(not " + t.facts[f] + ")");
      t.complement.push_back(f);
      t.complement[f] = c;
    }
    std::vector<std::uint8_t> init_true(t.facts.size(), 0);
    for (int f : t.init) init_true[f] = 1;
    for (int f : negated_facts_) {
      if (!init_true[f]) t.init.push_back(t.complement[f]);
    }
    auto fix = [&](std::vector<int>& v) {
      for (int& f : v) {
        if (f < 0) f = t.complement[-f - 1];
      }
    };
    auto fix_goal = [&](std::vector<int>& v) {
      for (int& f : v) {
        if (f < 0 && f != kUnreachable) f = t.complement[-f - 1];
      }
    };
    auto complement_effects = [&](std::vector<int>& add, std::vector<int>& del) {
      const std::vector<int> a0 = add, d0 = del;
      for (int f : a0) {
        if (f < base && t.complement[f] >= 0) del.push_back(t.complement[f]);
      }
      for (int f : d0) {
        if (f < base && t.complement[f] >= 0) add.push_back(t.complement[f]);
      }
      sort_unique(add);
      sort_unique(del);
    };
    for (auto& op : t.ops) {
      fix(op.pre);
      sort_unique(op.pre);
      complement_effects(op.add, op.del);
      for (auto& ce : op.cond) {
        fix(ce.cond);
        sort_unique(ce.cond);
        complement_effects(ce.add, ce.del);
      }
    }
    fix_goal(t.goal);
    std::sort(t.init.begin(), t.init.end());
    // A goal fact that is never reachable: keep a fact that can never become true.
    bool goal_unreachable = false;
    for (int f : t.goal) goal_unreachable = goal_unreachable || f == kUnreachable;
    if (goal_unreachable) {
      t.goal.clear();
      t.goal.push_back(static_cast<int>(t.facts.size()));
      t.facts.push_back("(" + std::string(kGoalPredicate) + "-unreachable)");
      t.complement.push_back(-1);
    } else {
      sort_unique(t.goal);
    }
    sort_unique(t.goal_num);

    t.unit_cost = true;
    for (const auto& op : t.ops) {
      if (!op.is_goal_op && (!op.cost_is_const || op.cost != 1)) t.unit_cost = false;
    }
    t.stats.lifted_actions = dom_.actions.size();
    t.stats.ground_operators = t.ops.size();
    double possible = 0;
    for (const auto& a : dom_.actions) {
      double n = 1;
      for (const auto& p : a.params)
        n *= static_cast<double>(type_objs_[type_index(p.types)].size());
      possible += n;
    }
    const double pruned = possible - static_cast<double>(t.ops.size());
    t.stats.pruned_unreachable_ops =
        pruned > 0 ? static_cast<std::size_t>(std::min(pruned, 1e18)) : 0;
    t.stats.facts = t.facts.size();
    std::size_t statics = 0;
    for (std::size_t a = 0; a < atom_pred_.size(); ++a)
      statics += pred_static_[atom_pred_[a]] ? 1 : 0;
    t.stats.static_facts = statics;
    t.stats.complement_facts = negated_facts_.size();
    t.stats.numeric_vars = t.num_vars.size();
    std::size_t static_num = 0;
    for (const auto& ni : prob_.numeric_init) static_num += func_static_.at(ni.function) ? 1 : 0;
    t.stats.static_numeric = static_num;
    t.stats.num_conditions = t.num_conditions.size();
  }
};

}  // namespace

GroundResult ground(const pddl::Domain& domain, const pddl::Problem& problem,
                    const GroundOptions& options) {
  GroundResult r;
  try {
    Grounder g(domain, problem, options);
    r.task = g.run();
  } catch (const Fail& f) {
    r.task.reset();
    r.error = f.diag;
    r.stop = f.stop;
  }
  return r;
}

GroundOptions default_ground_options() {
  GroundOptions o;
  env_number("ASYMOV_GROUND_MAX_FACTS", o.max_facts, 1);
  env_number("ASYMOV_GROUND_MAX_OPERATORS", o.max_operators, 1);
  env_number("ASYMOV_GROUND_MAX_FORMULA_NODES", o.max_formula_nodes, 1);
  env_number("ASYMOV_GROUND_MAX_SIZE", o.max_ground_size, 1);
  return o;
}

}  // namespace asymov::task
