#include "symbolic/state.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace asymov::symbolic {

void StateLayout::set_value(std::uint64_t* s, int v, double d) const {
  if (std::isnan(d)) d = std::numeric_limits<double>::quiet_NaN();  // one NaN pattern
  if (d == 0) d = 0;                                                // -0 == +0
  std::memcpy(s + fact_words_ + v, &d, sizeof d);
}

StateRegistry::StateRegistry(std::size_t words) : words_(words) {
  table_.assign(1024, kNoState);
  mask_ = table_.size() - 1;
}

void StateRegistry::clear() {
  count_ = 0;
  data_.clear();
  std::fill(table_.begin(), table_.end(), kNoState);
}

std::uint64_t StateRegistry::hash(const std::uint64_t* s) const {
  std::uint64_t h = 0x9e3779b97f4a7c15ull;
  for (std::size_t i = 0; i < words_; ++i) {
    h ^= s[i] + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
    h *= 0xff51afd7ed558ccdull;
  }
  h ^= h >> 33;
  return h;
}

void StateRegistry::grow() {
  std::vector<StateId> t(table_.size() * 2, kNoState);
  const std::size_t m = t.size() - 1;
  for (StateId id = 0; id < count_; ++id) {
    std::size_t i = hash(get(id)) & m;
    while (t[i] != kNoState) i = (i + 1) & m;
    t[i] = id;
  }
  table_ = std::move(t);
  mask_ = m;
}

std::pair<StateId, bool> StateRegistry::insert(const std::uint64_t* s) {
  if ((count_ + 1) * 2 > table_.size()) grow();
  std::size_t i = hash(s) & mask_;
  while (table_[i] != kNoState) {
    if (std::memcmp(get(table_[i]), s, words_ * 8) == 0) return {table_[i], false};
    i = (i + 1) & mask_;
  }
  const StateId id = static_cast<StateId>(count_++);
  data_.insert(data_.end(), s, s + words_);
  table_[i] = id;
  return {id, true};
}

Transitions::Transitions(const task::GroundTask& t, bool walk_index) : task_(t), layout_(t) {
  // Index each operator under its rarest precondition (fewest operators share it so far).
  const std::size_t F = t.facts.size(), O = t.ops.size();
  std::vector<std::size_t> uses(F, 0);
  for (const auto& op : t.ops) {
    for (int f : op.pre) ++uses[f];
  }
  std::vector<int> key(O, -1);
  pre_begin_.reserve(O + 1);
  pre_begin_.push_back(0);
  has_num_pre_.assign(O, 0);
  std::vector<std::pair<std::uint32_t, std::uint64_t>> words;
  for (std::size_t o = 0; o < O; ++o) {
    const auto& op = t.ops[o];
    has_num_pre_[o] = op.num_pre.empty() ? 0 : 1;
    words.clear();
    for (int f : op.pre) {
      words.emplace_back(static_cast<std::uint32_t>(f >> 6), std::uint64_t{1} << (f & 63));
    }
    std::sort(words.begin(), words.end());
    for (std::size_t i = 0; i < words.size(); ++i) {
      if (!pre_word_.empty() && pre_word_.size() > pre_begin_.back() &&
          pre_word_.back() == words[i].first) {
        pre_mask_.back() |= words[i].second;
      } else {
        pre_word_.push_back(words[i].first);
        pre_mask_.push_back(words[i].second);
      }
    }
    pre_begin_.push_back(static_cast<std::uint32_t>(pre_word_.size()));
    if (op.pre.empty()) {
      no_fact_pre_.push_back(static_cast<int>(o));
      continue;
    }
    int best = op.pre[0];
    for (int f : op.pre) {
      if (uses[f] < uses[best]) best = f;
    }
    key[o] = best;
  }
  index_by(key);
  if (walk_index) walk_and_index(key, uses);
  goal_mask_.assign(layout_.fact_words(), 0);
  for (int f : t.goal) StateLayout::set(goal_mask_.data(), f);
}

void Transitions::walk_and_index(std::vector<int>& key, const std::vector<std::size_t>& uses) {
  const task::GroundTask& t = task_;
  const std::size_t F = t.facts.size(), O = t.ops.size();
  // Then under the precondition least often true along a short seeded random walk (a
  // precondition shared by few operators can still hold in most states: tidybot's ops keyed
  // that way made applicable_ops test 2 757 operators for 3 applicable ones). The applicable
  // set and its order do not depend on the key.
  std::vector<std::uint32_t> seen(F, 0);
  std::vector<std::uint64_t> s, next;
  initial_state(s);
  next.resize(s.size());
  Scratch scratch;
  std::vector<int> ops;
  std::uint64_t rng = 0x9e3779b97f4a7c15ull;
  const std::size_t steps = std::clamp<std::size_t>(4'000'000 / (O + 1), 16, 256);
  for (std::size_t step = 0; step < steps; ++step) {
    for (std::size_t w = 0; w < layout_.fact_words(); ++w) {
      for (std::uint64_t bits = s[w]; bits; bits &= bits - 1)
        ++seen[w * 64 + static_cast<std::size_t>(__builtin_ctzll(bits))];
    }
    ops.clear();
    applicable_ops(s.data(), ops);
    if (ops.empty()) {
      initial_state(s);
      continue;
    }
    rng ^= rng << 13;
    rng ^= rng >> 7;
    rng ^= rng << 17;
    apply(s.data(), ops[rng % ops.size()], next.data(), scratch);
    s.swap(next);
  }
  for (std::size_t o = 0; o < O; ++o) {
    if (key[o] < 0) continue;
    int best = key[o];
    for (int f : t.ops[o].pre) {
      if (seen[f] < seen[best] || (seen[f] == seen[best] && uses[f] < uses[best])) best = f;
    }
    if (2 * seen[best] < seen[key[o]]) key[o] = best;  // clearly rarer, not by noise
  }
  index_by(key);
}

void Transitions::index_by(const std::vector<int>& key) {
  const std::size_t F = task_.facts.size();
  std::vector<std::uint32_t> count(F + 1, 0);
  for (int f : key) {
    if (f >= 0) ++count[f + 1];
  }
  for (std::size_t f = 0; f < F; ++f) count[f + 1] += count[f];
  by_fact_begin_ = count;
  by_fact_.assign(count[F], 0);
  for (std::size_t o = 0; o < key.size(); ++o) {
    if (key[o] >= 0) by_fact_[count[key[o]]++] = static_cast<int>(o);
  }
}

void Transitions::initial_state(std::vector<std::uint64_t>& out) const {
  out.assign(layout_.words(), 0);
  for (int f : task_.init) StateLayout::set(out.data(), f);
  for (std::size_t v = 0; v < task_.init_values.size(); ++v) {
    layout_.set_value(out.data(), static_cast<int>(v), task_.init_values[v]);
  }
}

bool Transitions::is_goal(const std::uint64_t* s) const {
  for (std::size_t w = 0; w < goal_mask_.size(); ++w) {
    if ((s[w] & goal_mask_[w]) != goal_mask_[w]) return false;
  }
  const double* vals = layout_.values(s);
  for (int c : task_.goal_num) {
    if (!task_.num_conditions[c].holds(vals)) return false;
  }
  return true;
}

bool Transitions::numeric_hold(const std::uint64_t* s, int o) const {
  const double* vals = layout_.values(s);
  for (int c : task_.ops[o].num_pre) {
    if (!task_.num_conditions[c].holds(vals)) return false;
  }
  return true;
}

bool Transitions::applicable(const std::uint64_t* s, int o) const {
  return facts_hold(s, o) && (!has_num_pre_[o] || numeric_hold(s, o));
}

void Transitions::applicable_ops(const std::uint64_t* s, std::vector<int>& out) const {
  const std::size_t start = out.size();
  for (int o : no_fact_pre_) {
    if (applicable(s, o)) out.push_back(o);
  }
  for (std::size_t w = 0; w < layout_.fact_words(); ++w) {
    std::uint64_t bits = s[w];
    while (bits) {
      const int f = static_cast<int>(w * 64 + static_cast<std::size_t>(__builtin_ctzll(bits)));
      bits &= bits - 1;
      for (std::uint32_t i = by_fact_begin_[f]; i < by_fact_begin_[f + 1]; ++i) {
        const int o = by_fact_[i];
        if (applicable(s, o)) out.push_back(o);
      }
    }
  }
  std::sort(out.begin() + static_cast<std::ptrdiff_t>(start), out.end());
}

namespace {
double apply_num(pddl::AssignOp op, double cur, double v) {
  switch (op) {
    case pddl::AssignOp::Assign:
      return v;
    case pddl::AssignOp::Increase:
      return cur + v;
    case pddl::AssignOp::Decrease:
      return cur - v;
    case pddl::AssignOp::ScaleUp:
      return cur * v;
    case pddl::AssignOp::ScaleDown:
      return v == 0 ? std::nan("") : cur / v;
  }
  return cur;
}
}  // namespace

void Transitions::apply(const std::uint64_t* s, int o, std::uint64_t* out, Scratch& sc) const {
  const auto& op = task_.ops[o];
  std::memcpy(out, s, layout_.words() * 8);
  const double* vals = layout_.values(s);
  if (op.cond.empty()) {
    for (int f : op.del) StateLayout::reset(out, f);
    for (int f : op.add) StateLayout::set(out, f);
    for (const auto& e : op.num) {
      layout_.set_value(out, e.var, apply_num(e.op, vals[e.var], e.value.eval(vals)));
    }
    return;
  }
  sc.add.assign(op.add.begin(), op.add.end());
  sc.del.assign(op.del.begin(), op.del.end());
  sc.num.clear();
  for (const auto& e : op.num)
    sc.num.emplace_back(e.var, apply_num(e.op, vals[e.var], e.value.eval(vals)));
  for (const auto& ce : op.cond) {
    bool fires = true;
    for (int f : ce.cond) fires = fires && StateLayout::test(s, f);
    for (int c : ce.num_cond) fires = fires && task_.num_conditions[c].holds(vals);
    if (!fires) continue;
    sc.add.insert(sc.add.end(), ce.add.begin(), ce.add.end());
    sc.del.insert(sc.del.end(), ce.del.begin(), ce.del.end());
    for (const auto& e : ce.num)
      sc.num.emplace_back(e.var, apply_num(e.op, vals[e.var], e.value.eval(vals)));
  }
  for (int f : sc.del) StateLayout::reset(out, f);
  for (int f : sc.add) StateLayout::set(out, f);
  for (const auto& [v, d] : sc.num) layout_.set_value(out, v, d);
  // Effects from different conditional effects may add a fact and delete it: the add wins,
  // and a compiled complement must then follow its fact.
  for (int f : sc.add) {
    const int c = task_.complement[f];
    if (c < 0) continue;
    const bool positive = f < c;  // complements are numbered after their facts
    const int fact = positive ? f : c, comp = positive ? c : f;
    if (StateLayout::test(out, fact)) {
      StateLayout::reset(out, comp);
    } else {
      StateLayout::set(out, comp);
    }
  }
}

double Transitions::cost(const std::uint64_t* s, int o) const {
  const auto& op = task_.ops[o];
  if (op.cost_is_const) return op.cost;
  const double c = op.cost_expr.eval(layout_.values(s));
  return std::isnan(c) || c < 0 ? 0 : c;
}

}  // namespace asymov::symbolic
