#include "symbolic/validate.hpp"
#include "pddl/types.hpp"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <unordered_map>
#include <unordered_set>

#include "pddl/parser.hpp"

namespace asymov::symbolic {

using pddl::Condition;
using pddl::Effect;
using pddl::NumExpr;

PlanParse parse_plan_text(std::string_view text, const std::string& file) {
  PlanParse r;
  std::vector<PlanStep> steps;
  int line = 1;
  std::size_t i = 0;
  while (i <= text.size()) {
    std::size_t end = text.find('\n', i);
    if (end == std::string_view::npos) end = text.size();
    std::string_view ln = text.substr(i, end - i);
    const std::size_t semi = ln.find(';');
    if (semi != std::string_view::npos) ln = ln.substr(0, semi);
    std::size_t p = 0;
    auto skip_ws = [&] {
      while (p < ln.size() && std::isspace(static_cast<unsigned char>(ln[p]))) ++p;
    };
    skip_ws();
    // optional "N:" prefix
    std::size_t q = p;
    while (q < ln.size() && (std::isdigit(static_cast<unsigned char>(ln[q])) || ln[q] == '.')) ++q;
    if (q > p && q < ln.size() && ln[q] == ':') {
      p = q + 1;
      skip_ws();
    }
    if (p < ln.size()) {
      for (char c : ln) {
        if (c == '\0' || (static_cast<unsigned char>(c) < 0x20 && c != '\t' && c != '\r')) {
          r.error = {Diagnostic::Kind::Syntax, file, line, 1,
                     "binary data; expected a plan in IPC format"};
          return r;
        }
      }
      if (ln[p] != '(') {
        r.error = {Diagnostic::Kind::Syntax, file, line, static_cast<int>(p + 1),
                   "expected '(' starting a plan step (action arg ...)"};
        return r;
      }
      const std::size_t close = ln.find(')', p);
      if (close == std::string_view::npos) {
        r.error = {Diagnostic::Kind::Syntax, file, line, static_cast<int>(p + 1),
                   "unclosed '(' in plan step; expected ')' on the same line"};
        return r;
      }
      PlanStep st;
      st.line = line;
      st.col = static_cast<int>(p + 1);
      std::string_view inner = ln.substr(p + 1, close - p - 1);
      std::string tok;
      std::vector<std::string> toks;
      for (char c : inner) {
        if (std::isspace(static_cast<unsigned char>(c))) {
          if (!tok.empty()) toks.push_back(tok), tok.clear();
        } else if (c == '(') {
          r.error = {Diagnostic::Kind::Syntax, file, line, st.col,
                     "nested '(' in plan step; expected (action arg ...)"};
          return r;
        } else {
          tok.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
        }
      }
      if (!tok.empty()) toks.push_back(tok);
      if (toks.empty()) {
        r.error = {Diagnostic::Kind::Syntax, file, line, st.col,
                   "empty plan step (); expected (action arg ...)"};
        return r;
      }
      st.action = toks[0];
      st.args.assign(toks.begin() + 1, toks.end());
      std::size_t rest = close + 1;
      while (rest < ln.size() && std::isspace(static_cast<unsigned char>(ln[rest]))) ++rest;
      if (rest < ln.size() && ln[rest] == '[') {
        const std::size_t rb = ln.find(']', rest);
        rest = rb == std::string_view::npos ? ln.size() + 1 : rb + 1;
        while (rest < ln.size() && std::isspace(static_cast<unsigned char>(ln[rest]))) ++rest;
      }
      if (rest < ln.size()) {
        r.error = {Diagnostic::Kind::Syntax, file, line, static_cast<int>(rest + 1),
                   "unexpected text after the plan step; expected one step per line"};
        return r;
      }
      steps.push_back(std::move(st));
    }
    if (end == text.size()) break;
    i = end + 1;
    ++line;
  }
  r.steps = std::move(steps);
  return r;
}

PlanParse parse_plan_file(const std::string& path) {
  Diagnostic err;
  auto text = pddl::read_text_file(path, std::size_t{256} << 20, err);
  if (!text) return {std::nullopt, err};
  return parse_plan_text(*text, path);
}

namespace {

class Checker {
 public:
  Checker(const pddl::Domain& d, const pddl::Problem& p) : d_(d), p_(p) {
    for (const auto& t : d.types) parents_[t.name] = t.parents;
    for (const auto& c : d.constants) add_obj(c);
    for (const auto& o : p.objects) add_obj(o);
    for (const auto& a : p.init) facts_.insert(key(a.predicate, a.args));
    for (const auto& n : p.numeric_init) fluents_[key(n.function, n.args)] = n.value;
  }

  Validation run(const std::vector<PlanStep>& plan, const std::string& file) {
    Validation v;
    std::unordered_map<std::string, const pddl::Action*> acts;
    for (const auto& a : d_.actions) acts[a.name] = &a;
    for (std::size_t i = 0; i < plan.size(); ++i) {
      const PlanStep& st = plan[i];
      auto it = acts.find(st.action);
      if (it == acts.end()) {
        v.error = {Diagnostic::Kind::Syntax, file, st.line, st.col,
                   "unknown action '" + st.action + "'; expected an action of domain " + d_.name};
        return v;
      }
      const pddl::Action& a = *it->second;
      if (st.args.size() != a.params.size()) {
        v.error = {Diagnostic::Kind::Syntax, file, st.line, st.col,
                   "action '" + a.name + "' takes " + std::to_string(a.params.size()) +
                       " arguments but the plan gives " + std::to_string(st.args.size())};
        return v;
      }
      Binding b;
      for (std::size_t k = 0; k < st.args.size(); ++k) {
        if (!objs_.count(st.args[k])) {
          v.error = {Diagnostic::Kind::Syntax, file, st.line, st.col,
                     "unknown object '" + st.args[k] + "' in step " + std::to_string(i + 1)};
          return v;
        }
        if (!has_any_type(st.args[k], a.params[k].types)) {
          v.error = {Diagnostic::Kind::Syntax, file, st.line, st.col,
                     "object '" + st.args[k] + "' is not of type " + join(a.params[k].types) +
                         " required by parameter " + a.params[k].name + " of " + a.name};
          return v;
        }
        b.emplace_back(a.params[k].name, st.args[k]);
      }
      std::string why;
      if (!holds(a.precondition, b, &why)) {
        v.failed_step = static_cast<int>(i);
        v.message = "step " + std::to_string(i + 1) + " " + step_str(st) + ": precondition " + why;
        return v;
      }
      Updates u;
      if (!collect(a.effect, b, u, &why)) {
        v.failed_step = static_cast<int>(i);
        v.message = "step " + std::to_string(i + 1) + " " + step_str(st) + ": " + why;
        return v;
      }
      for (const auto& f : u.del) facts_.erase(f);
      for (const auto& f : u.add) facts_.insert(f);
      for (const auto& [k, val] : u.num) fluents_[k] = val;
      ++steps_;
    }
    std::string why;
    Binding none;
    if (!holds(p_.goal, none, &why)) {
      v.failed_step = static_cast<int>(plan.size());
      v.message = "the goal does not hold after the plan: " + why;
      return v;
    }
    v.valid = true;
    if (p_.metric.sense != pddl::Metric::Sense::None) {
      v.has_metric = true;
      v.metric = eval(p_.metric.expr, {});
    } else {
      v.metric = static_cast<double>(plan.size());
    }
    return v;
  }

 private:
  using Binding = std::vector<std::pair<std::string, std::string>>;
  struct Updates {
    std::vector<std::string> add, del;
    std::vector<std::pair<std::string, double>> num;
  };

  const pddl::Domain& d_;
  const pddl::Problem& p_;
  pddl::TypeParents parents_;
  std::map<std::string, std::vector<std::string>> objs_;
  std::vector<std::string> obj_order_;
  std::unordered_set<std::string> facts_;
  std::unordered_map<std::string, double> fluents_;
  std::size_t steps_ = 0;

  void add_obj(const pddl::TypedName& o) {
    if (!objs_.count(o.name)) obj_order_.push_back(o.name);
    objs_[o.name] = o.types;
  }

  static std::string join(const std::vector<std::string>& v) {
    if (v.size() == 1) return v[0];
    std::string s = "(either";
    for (const auto& x : v) s += " " + x;
    return s + ")";
  }

  static std::string step_str(const PlanStep& st) {
    std::string s = "(" + st.action;
    for (const auto& a : st.args) s += " " + a;
    return s + ")";
  }

  bool is_subtype(const std::string& t, const std::string& want) const {
    return pddl::is_subtype(parents_, t, want);
  }

  bool has_any_type(const std::string& obj, const std::vector<std::string>& types) const {
    const auto& decl = objs_.at(obj);
    for (const auto& w : types) {
      for (const auto& t : decl) {
        if (is_subtype(t, w)) return true;
      }
    }
    return false;
  }

  static std::string key(const std::string& p, const std::vector<std::string>& args) {
    std::string k = p;
    for (const auto& a : args) k += " " + a;
    return k;
  }

  static std::string resolve(const pddl::Term& t, const Binding& b) {
    if (!t.is_var) return t.name;
    for (auto it = b.rbegin(); it != b.rend(); ++it) {
      if (it->first == t.name) return it->second;
    }
    return t.name;
  }

  std::string atom_key(const std::string& pred, const std::vector<pddl::Term>& args,
                       const Binding& b) const {
    std::string k = pred;
    for (const auto& a : args) k += " " + resolve(a, b);
    return k;
  }

  double eval(const NumExpr& e, const Binding& b) const {
    switch (e.kind) {
      case NumExpr::Kind::Const:
        return e.value;
      case NumExpr::Kind::TotalTime:
        return static_cast<double>(steps_);
      case NumExpr::Kind::Fluent: {
        auto it = fluents_.find(atom_key(e.function, e.args, b));
        return it == fluents_.end() ? std::nan("") : it->second;
      }
      case NumExpr::Kind::Neg:
        return -eval(e.kids[0], b);
      case NumExpr::Kind::Add:
        return eval(e.kids[0], b) + eval(e.kids[1], b);
      case NumExpr::Kind::Sub:
        return eval(e.kids[0], b) - eval(e.kids[1], b);
      case NumExpr::Kind::Mul:
        return eval(e.kids[0], b) * eval(e.kids[1], b);
      case NumExpr::Kind::Div: {
        const double den = eval(e.kids[1], b);
        return den == 0 ? std::nan("") : eval(e.kids[0], b) / den;
      }
    }
    return std::nan("");
  }

  std::string expr_str(const NumExpr& e, const Binding& b) const {
    char buf[32];
    switch (e.kind) {
      case NumExpr::Kind::Const:
        std::snprintf(buf, sizeof buf, "%g", e.value);
        return buf;
      case NumExpr::Kind::TotalTime:
        return "(total-time)";
      case NumExpr::Kind::Fluent:
        return "(" + atom_key(e.function, e.args, b) + ")";
      case NumExpr::Kind::Neg:
        return "(- " + expr_str(e.kids[0], b) + ")";
      default: {
        const char* op = e.kind == NumExpr::Kind::Add   ? "+"
                         : e.kind == NumExpr::Kind::Sub ? "-"
                         : e.kind == NumExpr::Kind::Mul ? "*"
                                                        : "/";
        return std::string("(") + op + " " + expr_str(e.kids[0], b) + " " + expr_str(e.kids[1], b) +
               ")";
      }
    }
  }

  std::string cond_str(const Condition& c, const Binding& b) const {
    switch (c.kind) {
      case Condition::Kind::True:
        return "()";
      case Condition::Kind::False:
        return "(false)";
      case Condition::Kind::Atom:
        return "(" + atom_key(c.predicate, c.args, b) + ")";
      case Condition::Kind::Equals:
        return "(= " + resolve(c.args[0], b) + " " + resolve(c.args[1], b) + ")";
      case Condition::Kind::Not:
        return "(not " + cond_str(c.kids[0], b) + ")";
      case Condition::Kind::Compare: {
        static const char* ops[] = {"<", "<=", "=", ">=", ">"};
        return std::string("(") + ops[static_cast<int>(c.cmp)] + " " + expr_str(c.exprs[0], b) +
               " " + expr_str(c.exprs[1], b) + ")";
      }
      default: {
        const char* k = c.kind == Condition::Kind::And      ? "and"
                        : c.kind == Condition::Kind::Or     ? "or"
                        : c.kind == Condition::Kind::Imply  ? "imply"
                        : c.kind == Condition::Kind::Exists ? "exists"
                                                            : "forall";
        std::string s = std::string("(") + k;
        for (const auto& x : c.kids) s += " " + cond_str(x, b);
        return s + ")";
      }
    }
  }

  template <class F>
  bool for_all_objects(const std::vector<pddl::TypedName>& vars, Binding& b, std::size_t i, F&& f) {
    if (i == vars.size()) return f();
    for (const auto& o : obj_order_) {
      if (!has_any_type(o, vars[i].types)) continue;
      b.emplace_back(vars[i].name, o);
      const bool go_on = for_all_objects(vars, b, i + 1, f);
      b.pop_back();
      if (!go_on) return false;
    }
    return true;
  }

  /// Whether `c` holds; when not and `why` is given, names the first failing part.
  /// `b` is extended and restored by the quantifiers; it is unchanged on return.
  bool holds(const Condition& c, Binding& b, std::string* why) {
    switch (c.kind) {
      case Condition::Kind::True:
        return true;
      case Condition::Kind::False:
        if (why) *why = "(false) never holds";
        return false;
      case Condition::Kind::Atom:
        if (facts_.count(atom_key(c.predicate, c.args, b))) return true;
        if (why) *why = cond_str(c, b) + " is false";
        return false;
      case Condition::Kind::Equals:
        if (resolve(c.args[0], b) == resolve(c.args[1], b)) return true;
        if (why) *why = cond_str(c, b) + " is false";
        return false;
      case Condition::Kind::Compare: {
        const double x = eval(c.exprs[0], b), y = eval(c.exprs[1], b);
        bool ok = false;
        switch (c.cmp) {
          case pddl::CompareOp::Lt:
            ok = x < y;
            break;
          case pddl::CompareOp::Le:
            ok = x <= y;
            break;
          case pddl::CompareOp::Eq:
            ok = x == y;
            break;
          case pddl::CompareOp::Ge:
            ok = x >= y;
            break;
          case pddl::CompareOp::Gt:
            ok = x > y;
            break;
        }
        if (!ok && why) {
          char buf[96];
          std::snprintf(buf, sizeof buf, " is false (%g vs %g%s)", x, y,
                        std::isnan(x) || std::isnan(y) ? ", a fluent is undefined" : "");
          *why = cond_str(c, b) + buf;
        }
        return ok;
      }
      case Condition::Kind::Not:
        if (!holds(c.kids[0], b, nullptr)) return true;
        if (why) *why = cond_str(c, b) + " is false";
        return false;
      case Condition::Kind::And:
        for (const auto& k : c.kids) {
          if (!holds(k, b, why)) return false;
        }
        return true;
      case Condition::Kind::Or:
        for (const auto& k : c.kids) {
          if (holds(k, b, nullptr)) return true;
        }
        if (why) *why = cond_str(c, b) + " is false (no disjunct holds)";
        return false;
      case Condition::Kind::Imply:
        if (!holds(c.kids[0], b, nullptr)) return true;
        return holds(c.kids[1], b, why);
      case Condition::Kind::Exists: {
        bool found = false;
        for_all_objects(c.vars, b, 0, [&] {
          found = holds(c.kids[0], b, nullptr);
          return !found;
        });
        if (!found && why) *why = cond_str(c, b) + " is false (no witness)";
        return found;
      }
      case Condition::Kind::Forall: {
        bool all = true;
        for_all_objects(c.vars, b, 0, [&] {
          if (!holds(c.kids[0], b, why)) all = false;
          return all;
        });
        return all;
      }
    }
    return false;
  }

  bool collect(const Effect& e, Binding& b, Updates& u, std::string* why) {
    switch (e.kind) {
      case Effect::Kind::And:
        for (const auto& k : e.kids) {
          if (!collect(k, b, u, why)) return false;
        }
        return true;
      case Effect::Kind::Add:
        u.add.push_back(atom_key(e.predicate, e.args, b));
        return true;
      case Effect::Kind::Delete:
        u.del.push_back(atom_key(e.predicate, e.args, b));
        return true;
      case Effect::Kind::When:
        if (holds(e.cond[0], b, nullptr)) return collect(e.kids[0], b, u, why);
        return true;
      case Effect::Kind::Forall: {
        bool ok = true;
        for_all_objects(e.vars, b, 0, [&] {
          ok = collect(e.kids[0], b, u, why);
          return ok;
        });
        return ok;
      }
      case Effect::Kind::Numeric: {
        const std::string k = atom_key(e.exprs[0].function, e.exprs[0].args, b);
        const double v = eval(e.exprs[1], b);
        auto it = fluents_.find(k);
        const double cur = it == fluents_.end() ? std::nan("") : it->second;
        double nv = v;
        switch (e.op) {
          case pddl::AssignOp::Assign:
            nv = v;
            break;
          case pddl::AssignOp::Increase:
            nv = cur + v;
            break;
          case pddl::AssignOp::Decrease:
            nv = cur - v;
            break;
          case pddl::AssignOp::ScaleUp:
            nv = cur * v;
            break;
          case pddl::AssignOp::ScaleDown:
            nv = v == 0 ? std::nan("") : cur / v;
            break;
        }
        if (std::isnan(nv)) {
          if (why) *why = "numeric effect on (" + k + ") uses an undefined value";
          return false;
        }
        u.num.emplace_back(k, nv);
        return true;
      }
    }
    return true;
  }
};

}  // namespace

Validation validate_plan(const pddl::Domain& domain, const pddl::Problem& problem,
                         const std::vector<PlanStep>& plan, const std::string& plan_file) {
  Checker c(domain, problem);
  return c.run(plan, plan_file);
}

}  // namespace asymov::symbolic
