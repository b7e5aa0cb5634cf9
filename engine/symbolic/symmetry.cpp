#include "symbolic/symmetry.hpp"

#include <algorithm>
#include <unordered_map>

namespace asymov::symbolic {

namespace {

std::uint64_t mix(std::uint64_t x) {  // splitmix64's finaliser
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}
std::uint64_t mix(std::uint64_t a, std::uint64_t b) {
  return mix(a * 0x100000001b3ULL ^ mix(b));
}

/// Whitespace-separated tokens of `s` with every parenthesis dropped.
std::vector<std::string> tokens(const std::string& s) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : s) {
    if (c == '(' || c == ')' || c == ' ' || c == '\t') {
      if (!cur.empty()) out.push_back(std::move(cur));
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) out.push_back(std::move(cur));
  return out;
}

/// Transposition applied to an object id.
int swap_obj(int x, int a, int b) {
  return x == a ? b : x == b ? a : x;
}

}  // namespace

std::uint64_t Symmetry::key(int name, const std::vector<int>& args) {
  std::uint64_t h = mix(static_cast<std::uint64_t>(name) + 1);
  for (int a : args) h = mix(h, static_cast<std::uint64_t>(a) + 1);
  return h;
}

int Symmetry::find(const std::vector<std::pair<std::uint64_t, int>>& index,
                   const std::vector<Entry>& entries, int name,
                   const std::vector<int>& args) const {
  const std::uint64_t k = key(name, args);
  auto it = std::lower_bound(index.begin(), index.end(), std::make_pair(k, -1));
  for (; it != index.end() && it->first == k; ++it) {
    const Entry& e = entries[static_cast<std::size_t>(it->second)];
    if (e.name == name && e.args == args) return it->second;
  }
  return -1;
}

Symmetry::Symmetry(const Transitions& tr) : tr_(tr), words_(tr.layout().words()) {
  const task::GroundTask& t = tr.task();
  if (tr.layout().num_vars() != 0 || !t.num_conditions.empty() || t.facts.empty()) return;
  for (const auto& op : t.ops) {
    if (!op.cond.empty() || !op.cost_is_const || !op.num_pre.empty() || !op.num.empty()) return;
  }
  // Names and objects of every fact and operator.
  std::unordered_map<std::string, int> name_id, obj_id;
  auto intern_in = [](std::unordered_map<std::string, int>& m, std::vector<std::string>& v,
                      const std::string& n) {
    auto [it, fresh] = m.emplace(n, static_cast<int>(v.size()));
    if (fresh) v.push_back(n);
    return it->second;
  };
  auto parse = [&](const std::string& s, bool fact, Entry& e) {
    std::vector<std::string> tk = tokens(s);
    if (tk.empty()) return false;
    std::size_t first = 0;
    std::string name = tk[0];
    if (fact && s.rfind("(not (", 0) == 0) {
      if (tk.size() < 2) return false;
      name = "not " + tk[1];
      first = 1;
    }
    e.name = intern_in(name_id, names_, (fact ? "f " : "o ") + name);
    e.args.clear();
    for (std::size_t i = first + 1; i < tk.size(); ++i)
      e.args.push_back(intern_in(obj_id, objects_, tk[i]));
    return true;
  };
  facts_.resize(t.facts.size());
  for (std::size_t f = 0; f < t.facts.size(); ++f) {
    if (!parse(t.facts[f], true, facts_[f])) return;
  }
  ops_.resize(t.ops.size());
  for (std::size_t o = 0; o < t.ops.size(); ++o) {
    if (!parse(t.ops[o].name, false, ops_[o])) return;
  }
  num_objects_ = static_cast<int>(objects_.size());
  auto build_index = [](const std::vector<Entry>& entries,
                        std::vector<std::pair<std::uint64_t, int>>& index) {
    index.clear();
    for (std::size_t i = 0; i < entries.size(); ++i)
      index.emplace_back(key(entries[i].name, entries[i].args), static_cast<int>(i));
    std::sort(index.begin(), index.end());
  };
  build_index(facts_, fact_index_);
  build_index(ops_, op_index_);
  // Where each object occurs, and its occurrence profile (kind, name, position), summed.
  const std::size_t N = static_cast<std::size_t>(num_objects_);
  std::vector<std::vector<int>> fact_occ(N), op_occ(N);
  std::vector<std::uint64_t> profile(N, 0);
  std::vector<char> in_goal(t.facts.size(), 0);
  for (int g : t.goal) in_goal[static_cast<std::size_t>(g)] = 1;
  for (std::size_t f = 0; f < facts_.size(); ++f) {
    const auto& a = facts_[f].args;
    for (std::size_t p = 0; p < a.size(); ++p) {
      const auto x = static_cast<std::size_t>(a[p]);
      if (fact_occ[x].empty() || fact_occ[x].back() != static_cast<int>(f))
        fact_occ[x].push_back(static_cast<int>(f));
      profile[x] += mix(mix(1 + in_goal[f], static_cast<std::uint64_t>(facts_[f].name)), p);
    }
  }
  // An operator concerns an object named in its arguments or in a fact it reads or changes
  // (a static fact folded away or a quantified precondition may name objects that are not
  // arguments: doors' move into the vault needs (has red)).
  for (std::size_t o = 0; o < ops_.size(); ++o) {
    auto note = [&](int x) {
      auto& occ = op_occ[static_cast<std::size_t>(x)];
      if (occ.empty() || occ.back() != static_cast<int>(o)) occ.push_back(static_cast<int>(o));
    };
    const auto& a = ops_[o].args;
    for (std::size_t p = 0; p < a.size(); ++p) {
      note(a[p]);
      profile[static_cast<std::size_t>(a[p])] +=
          mix(mix(3, static_cast<std::uint64_t>(ops_[o].name)), p);
    }
    const task::Operator& op = t.ops[o];
    for (const std::vector<int>* v : {&op.pre, &op.add, &op.del}) {
      for (int f : *v) {
        const Entry& fe = facts_[static_cast<std::size_t>(f)];
        for (std::size_t p = 0; p < fe.args.size(); ++p) {
          note(fe.args[p]);
          profile[static_cast<std::size_t>(fe.args[p])] +=
              mix(mix(4 + static_cast<std::uint64_t>(v == &op.pre   ? 0
                                                     : v == &op.add ? 1
                                                                    : 2),
                      static_cast<std::uint64_t>(fe.name)),
                  p);
        }
      }
    }
  }
  // The transposition (a b) maps the task onto itself: only facts and operators naming a or
  // b change, so only those are checked.
  std::vector<int> args, v1, v2;
  auto map_fact = [&](int f, int a, int b) {
    const Entry& e = facts_[static_cast<std::size_t>(f)];
    args.resize(e.args.size());
    for (std::size_t i = 0; i < e.args.size(); ++i) args[i] = swap_obj(e.args[i], a, b);
    return find(fact_index_, facts_, e.name, args);
  };
  auto same_mapped = [&](const std::vector<int>& from, const std::vector<int>& to, int a, int b) {
    if (from.size() != to.size()) return false;
    v1.clear();
    for (int f : from) {
      const int g = map_fact(f, a, b);
      if (g < 0) return false;
      v1.push_back(g);
    }
    v2.assign(to.begin(), to.end());
    std::sort(v1.begin(), v1.end());
    std::sort(v2.begin(), v2.end());
    return v1 == v2;
  };
  auto is_automorphism = [&](int a, int b) {
    for (int g : t.goal) {
      const int m = map_fact(g, a, b);
      if (m < 0 || !in_goal[static_cast<std::size_t>(m)]) return false;
    }
    for (int x : {a, b}) {
      for (int f : fact_occ[static_cast<std::size_t>(x)]) {
        if (map_fact(f, a, b) < 0) return false;
      }
    }
    std::vector<int> oargs;
    for (int x : {a, b}) {
      for (int o : op_occ[static_cast<std::size_t>(x)]) {
        const Entry& e = ops_[static_cast<std::size_t>(o)];
        oargs.resize(e.args.size());
        for (std::size_t i = 0; i < e.args.size(); ++i) oargs[i] = swap_obj(e.args[i], a, b);
        const task::Operator& op = t.ops[static_cast<std::size_t>(o)];
        const std::uint64_t k = key(e.name, oargs);
        bool found = false;
        for (auto it = std::lower_bound(op_index_.begin(), op_index_.end(), std::make_pair(k, -1));
             !found && it != op_index_.end() && it->first == k; ++it) {
          const Entry& e2 = ops_[static_cast<std::size_t>(it->second)];
          if (e2.name != e.name || e2.args != oargs) continue;
          const task::Operator& op2 = t.ops[static_cast<std::size_t>(it->second)];
          found = op2.cost == op.cost && op2.is_goal_op == op.is_goal_op &&
                  same_mapped(op.pre, op2.pre, a, b) && same_mapped(op.add, op2.add, a, b) &&
                  same_mapped(op.del, op2.del, a, b);
        }
        if (!found) return false;
      }
    }
    return true;
  };
  // Classes: objects of one profile, each tested against the first member of every class of
  // its profile so far. Bounded work: tasks with huge profiles give up on the rest.
  std::vector<std::size_t> by_profile(N);
  for (std::size_t i = 0; i < N; ++i) by_profile[i] = i;
  std::stable_sort(by_profile.begin(), by_profile.end(),
                   [&](std::size_t x, std::size_t y) { return profile[x] < profile[y]; });
  class_of_.assign(N, -1);
  std::vector<std::vector<int>> groups;
  std::size_t tests = 0;
  constexpr std::size_t kMaxTests = 20000;
  for (std::size_t i = 0; i < N;) {
    std::size_t j = i;
    while (j < N && profile[by_profile[j]] == profile[by_profile[i]]) ++j;
    if (j - i >= 2) {
      std::vector<int> members(by_profile.begin() + static_cast<std::ptrdiff_t>(i),
                               by_profile.begin() + static_cast<std::ptrdiff_t>(j));
      std::sort(members.begin(), members.end());
      std::vector<std::vector<int>> local;
      for (int x : members) {
        bool placed = false;
        for (auto& c : local) {
          if (tests++ >= kMaxTests) break;
          if (is_automorphism(c[0], x)) {
            c.push_back(x);
            placed = true;
            break;
          }
        }
        if (!placed) local.push_back({x});
      }
      for (auto& c : local) {
        if (c.size() >= 2) groups.push_back(std::move(c));
      }
    }
    i = j;
  }
  std::sort(groups.begin(), groups.end());
  classes_ = std::move(groups);
  for (std::size_t c = 0; c < classes_.size(); ++c) {
    for (int x : classes_[c]) class_of_[static_cast<std::size_t>(x)] = static_cast<int>(c);
  }
  if (classes_.empty()) return;
  incidence_.assign(N, {});
  untouched_mask_.assign(words_, ~std::uint64_t{0});
  for (std::size_t f = 0; f < facts_.size(); ++f) {
    const auto& a = facts_[f].args;
    bool touched = false;
    for (std::size_t p = 0; p < a.size(); ++p) {
      if (class_of_[static_cast<std::size_t>(a[p])] < 0) continue;
      touched = true;
      incidence_[static_cast<std::size_t>(a[p])].emplace_back(static_cast<int>(f),
                                                              static_cast<int>(p));
    }
    if (touched) {
      touched_facts_.push_back(static_cast<int>(f));
      StateLayout::reset(untouched_mask_.data(), static_cast<int>(f));
    }
  }
  color_.assign(N, 0);
  next_color_.assign(N, 0);
  for (std::size_t x = 0; x < N; ++x) color_[x] = mix(0xf1eedULL + x);  // fixed objects
  frozen_.assign(N, 0);
  perm_.resize(N);
  for (std::size_t x = 0; x < N; ++x) perm_[x] = static_cast<int>(x);
  tau_.resize(N);
  tmp_perm_.resize(N);
}

int Symmetry::distinct_colors(const std::vector<std::uint64_t>& col) {
  sorted_.clear();
  for (const auto& c : classes_) {
    for (int x : c) sorted_.push_back(col[static_cast<std::size_t>(x)]);
  }
  std::sort(sorted_.begin(), sorted_.end());
  return static_cast<int>(std::unique(sorted_.begin(), sorted_.end()) - sorted_.begin());
}

// Colour refinement: an object's next colour hashes its colour with, for every true fact it
// is an argument of, the fact's name, its position and the colours of the other arguments
// (summed: order-free). Rounds go on while they split colours; the last round that split
// nothing is dropped, so equal partitions have equal colours.
void Symmetry::refine() {
  int count = distinct_colors(color_);
  const int total = static_cast<int>(num_symmetric_objects());
  while (count < total) {
    for (const auto& c : classes_) {
      for (int x : c) {
        std::uint64_t acc = 0;
        for (const auto& [f, p] : incidence_[static_cast<std::size_t>(x)]) {
          if (!StateLayout::test(state_, f)) continue;
          const Entry& e = facts_[static_cast<std::size_t>(f)];
          std::uint64_t h =
              mix(static_cast<std::uint64_t>(e.name) + 1, static_cast<std::uint64_t>(p));
          for (std::size_t q = 0; q < e.args.size(); ++q) {
            h = mix(h, static_cast<int>(q) == p ? 0x5bd1e995ULL
                                                : color_[static_cast<std::size_t>(e.args[q])]);
          }
          acc += mix(h);
        }
        next_color_[static_cast<std::size_t>(x)] = mix(color_[static_cast<std::size_t>(x)], acc);
      }
    }
    const int next = distinct_colors(next_color_);
    if (next <= count) break;
    count = next;
    for (const auto& c : classes_) {
      for (int x : c)
        color_[static_cast<std::size_t>(x)] = next_color_[static_cast<std::size_t>(x)];
    }
  }
}

void Symmetry::permutation(const std::uint64_t* s) {
  state_ = s;
  for (std::size_t c = 0; c < classes_.size(); ++c) {
    for (int x : classes_[c]) {
      color_[static_cast<std::size_t>(x)] = mix(0x51ed27ULL + c);
      frozen_[static_cast<std::size_t>(x)] = 0;
    }
  }
  refine();
  // Individualisation: while objects of one colour remain, the first of the smallest such
  // group gets a colour of its own and the colours are refined again. A group where that
  // splits nothing else is left to the id order (its members do not interact with others).
  while (true) {
    order_.clear();
    for (const auto& c : classes_) {
      for (int x : c) order_.emplace_back(color_[static_cast<std::size_t>(x)], x);
    }
    std::sort(order_.begin(), order_.end());
    std::size_t best = order_.size(), best_len = order_.size() + 1;
    for (std::size_t i = 0; i < order_.size();) {
      std::size_t j = i + 1;
      while (j < order_.size() && order_[j].first == order_[i].first) ++j;
      if (j - i >= 2 && j - i < best_len && !frozen_[static_cast<std::size_t>(order_[i].second)]) {
        best = i;
        best_len = j - i;
      }
      i = j;
    }
    if (best == order_.size()) break;
    const int before = distinct_colors(color_);
    const auto x = static_cast<std::size_t>(order_[best].second);
    color_[x] = mix(color_[x], 0xabcdef12345ULL);
    refine();
    if (distinct_colors(color_) == before + 1) {
      for (std::size_t k = best; k < best + best_len; ++k)
        frozen_[static_cast<std::size_t>(order_[k].second)] = 1;
    }
  }
  // Within each class, the objects in (colour, id) order take the class's slots in id order.
  for (std::size_t c = 0; c < classes_.size(); ++c) {
    const auto& members = classes_[c];
    order_.clear();
    for (int x : members) order_.emplace_back(color_[static_cast<std::size_t>(x)], x);
    std::sort(order_.begin(), order_.end());
    for (std::size_t j = 0; j < members.size(); ++j)
      perm_[static_cast<std::size_t>(order_[j].second)] = members[j];
  }
}

bool Symmetry::apply_perm(const std::uint64_t* s, std::uint64_t* out) {
  for (std::size_t w = 0; w < words_; ++w) out[w] = s[w] & untouched_mask_[w];
  for (std::size_t w = 0; w < words_; ++w) {
    std::uint64_t bits = s[w] & ~untouched_mask_[w];
    while (bits) {
      const int f = static_cast<int>(w * 64) + __builtin_ctzll(bits);
      bits &= bits - 1;
      const Entry& e = facts_[static_cast<std::size_t>(f)];
      args_.resize(e.args.size());
      for (std::size_t i = 0; i < e.args.size(); ++i)
        args_[i] = perm_[static_cast<std::size_t>(e.args[i])];
      const int g = find(fact_index_, facts_, e.name, args_);
      if (g < 0) return false;
      StateLayout::set(out, g);
    }
  }
  return true;
}

void Symmetry::canonicalize(const std::uint64_t* s, std::uint64_t* out) {
  permutation(s);
  if (!apply_perm(s, out)) {  // cannot happen: the permutation lies in the group
    for (std::size_t x = 0; x < perm_.size(); ++x) perm_[x] = static_cast<int>(x);
    std::copy(s, s + words_, out);
  }
}

int Symmetry::image_op(int o, const std::vector<int>& perm) {
  const task::GroundTask& t = tr_.task();
  const Entry& e = ops_[static_cast<std::size_t>(o)];
  std::vector<int> oargs(e.args.size());
  for (std::size_t i = 0; i < e.args.size(); ++i)
    oargs[i] = perm[static_cast<std::size_t>(e.args[i])];
  auto same = [&](const std::vector<int>& from, const std::vector<int>& to) {
    if (from.size() != to.size()) return false;
    v1_.clear();
    for (int f : from) {
      const Entry& fe = facts_[static_cast<std::size_t>(f)];
      args_.resize(fe.args.size());
      for (std::size_t i = 0; i < fe.args.size(); ++i)
        args_[i] = perm[static_cast<std::size_t>(fe.args[i])];
      const int g = find(fact_index_, facts_, fe.name, args_);
      if (g < 0) return false;
      v1_.push_back(g);
    }
    v2_.assign(to.begin(), to.end());
    std::sort(v1_.begin(), v1_.end());
    std::sort(v2_.begin(), v2_.end());
    return v1_ == v2_;
  };
  const task::Operator& op = t.ops[static_cast<std::size_t>(o)];
  const std::uint64_t k = key(e.name, oargs);
  for (auto it = std::lower_bound(op_index_.begin(), op_index_.end(), std::make_pair(k, -1));
       it != op_index_.end() && it->first == k; ++it) {
    const Entry& e2 = ops_[static_cast<std::size_t>(it->second)];
    if (e2.name != e.name || e2.args != oargs) continue;
    const task::Operator& op2 = t.ops[static_cast<std::size_t>(it->second)];
    if (op2.cost == op.cost && same(op.pre, op2.pre) && same(op.add, op2.add) &&
        same(op.del, op2.del))
      return it->second;
  }
  return -1;
}

std::vector<int> Symmetry::real_plan(const std::uint64_t* start, const std::vector<int>& plan) {
  std::vector<int> out;
  rep_.assign(words_, 0);
  succ_.assign(words_, 0);
  canonicalize(start, rep_.data());
  for (std::size_t x = 0; x < perm_.size(); ++x)
    tau_[static_cast<std::size_t>(perm_[x])] = static_cast<int>(x);
  for (int o : plan) {
    // the real state is tau(rep): the real operator is tau(o)
    const int r = image_op(o, tau_);
    if (r < 0) return {};
    out.push_back(r);
    tr_.apply(rep_.data(), o, succ_.data(), scratch_);
    canonicalize(succ_.data(), rep_.data());
    // rep = perm(succ) and the real successor is tau(succ): the new tau is tau o perm^-1
    for (std::size_t x = 0; x < perm_.size(); ++x)
      tmp_perm_[static_cast<std::size_t>(perm_[x])] = tau_[x];
    std::swap(tau_, tmp_perm_);
  }
  return out;
}

std::size_t Symmetry::num_symmetric_objects() const {
  std::size_t n = 0;
  for (const auto& c : classes_) n += c.size();
  return n;
}

}  // namespace asymov::symbolic
