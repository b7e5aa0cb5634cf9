#include "symbolic/landmarks.hpp"

#include <algorithm>
#include <deque>

namespace asymov::symbolic {

Landmarks::Landmarks(const Transitions& tr, const std::uint64_t* start, std::size_t max_facts) {
  const task::GroundTask& t = tr.task();
  const std::size_t F = t.facts.size();
  if (F == 0 || F > max_facts) return;
  const std::size_t W = (F + 63) / 64;
  // Relaxed operators: (pre facts, add facts).
  struct R {
    const std::vector<int>* pre;
    const std::vector<int>* pre2;
    const std::vector<int>* add;
  };
  std::vector<R> rops;
  for (const auto& op : t.ops) {
    if (!op.add.empty()) rops.push_back({&op.pre, nullptr, &op.add});
    for (const auto& ce : op.cond) {
      if (!ce.add.empty()) rops.push_back({&op.pre, &ce.cond, &ce.add});
    }
  }
  std::vector<std::vector<int>> pre_of(F);
  for (std::size_t r = 0; r < rops.size(); ++r) {
    for (int p : *rops[r].pre) pre_of[p].push_back(static_cast<int>(r));
    if (rops[r].pre2) {
      for (int p : *rops[r].pre2) pre_of[p].push_back(static_cast<int>(r));
    }
  }
  std::vector<std::uint64_t> lm(F * W, 0);
  std::vector<char> reached(F, 0);
  auto row = [&](int f) { return lm.data() + static_cast<std::size_t>(f) * W; };
  std::deque<int> queue;
  std::vector<char> queued(rops.size(), 0);
  for (std::size_t f = 0; f < F; ++f) {
    if (StateLayout::test(start, static_cast<int>(f))) {
      reached[f] = 1;
      StateLayout::set(row(static_cast<int>(f)), static_cast<int>(f));
    }
  }
  auto all_reached = [&](const R& r) {
    for (int p : *r.pre) {
      if (!reached[p]) return false;
    }
    if (r.pre2) {
      for (int p : *r.pre2) {
        if (!reached[p]) return false;
      }
    }
    return true;
  };
  for (std::size_t r = 0; r < rops.size(); ++r) {
    if (all_reached(rops[r])) {
      queue.push_back(static_cast<int>(r));
      queued[r] = 1;
    }
  }
  std::vector<std::uint64_t> label(W);
  while (!queue.empty()) {
    const int r = queue.front();
    queue.pop_front();
    queued[r] = 0;
    std::fill(label.begin(), label.end(), 0);
    auto unite = [&](const std::vector<int>& v) {
      for (int p : v) {
        const std::uint64_t* x = row(p);
        for (std::size_t w = 0; w < W; ++w) label[w] |= x[w];
      }
    };
    unite(*rops[r].pre);
    if (rops[r].pre2) unite(*rops[r].pre2);
    for (int a : *rops[r].add) {
      std::uint64_t* x = row(a);
      bool changed = false;
      if (!reached[a]) {
        reached[a] = 1;
        for (std::size_t w = 0; w < W; ++w) x[w] = label[w];
        StateLayout::set(x, a);
        changed = true;
      } else if (!StateLayout::test(start, a)) {
        for (std::size_t w = 0; w < W; ++w) {
          std::uint64_t nv = x[w] & label[w];
          if (w == static_cast<std::size_t>(a >> 6)) nv |= std::uint64_t{1} << (a & 63);
          if (nv != x[w]) {
            x[w] = nv;
            changed = true;
          }
        }
      }
      if (!changed) continue;
      for (int r2 : pre_of[a]) {
        if (!queued[r2] && all_reached(rops[r2])) {
          queued[r2] = 1;
          queue.push_back(r2);
        }
      }
    }
  }
  std::vector<std::uint64_t> goal_lms(W, 0);
  for (int g : t.goal) {
    if (!reached[g]) {
      unreachable_ = true;
      return;
    }
    const std::uint64_t* x = row(g);
    for (std::size_t w = 0; w < W; ++w) goal_lms[w] |= x[w];
  }
  std::vector<char> goal(F, 0);
  for (int g : t.goal) goal[g] = 1;
  for (std::size_t f = 0; f < F; ++f) {
    if (StateLayout::test(goal_lms.data(), static_cast<int>(f))) {
      facts_.push_back(static_cast<int>(f));
      is_goal_.push_back(goal[f]);
    }
  }
}

void Landmarks::accept(const std::uint64_t* parent_acc, const std::uint64_t* s,
                       std::uint64_t* acc) const {
  const std::size_t W = words();
  for (std::size_t w = 0; w < W; ++w) acc[w] = parent_acc ? parent_acc[w] : 0;
  for (std::size_t i = 0; i < facts_.size(); ++i) {
    if (StateLayout::test(s, facts_[i])) StateLayout::set(acc, static_cast<int>(i));
  }
}

int Landmarks::count(const std::uint64_t* s, const std::uint64_t* acc) const {
  int h = 0;
  for (std::size_t i = 0; i < facts_.size(); ++i) {
    if (!StateLayout::test(acc, static_cast<int>(i))) {
      ++h;
    } else if (is_goal_[i] && !StateLayout::test(s, facts_[i])) {
      ++h;
    }
  }
  return h;
}

}  // namespace asymov::symbolic

namespace asymov::symbolic {

LmCut::LmCut(const Transitions& tr) {
  const task::GroundTask& t = tr.task();
  if (!t.num_conditions.empty()) supported_ = false;
  for (const auto& op : t.ops) {
    if (!op.cond.empty() || !op.cost_is_const || !op.num_pre.empty()) supported_ = false;
  }
  if (!supported_) return;
  const int F = static_cast<int>(t.facts.size());
  goal_fact_ = F;
  start_fact_ = F + 1;
  num_facts_ = F + 2;
  const std::size_t n = t.ops.size() + 1;  // the goal operator last
  std::vector<int> p;
  for (std::size_t o = 0; o < n; ++o) {
    const bool goal_op = o + 1 == n;
    p.assign(goal_op ? t.goal.begin() : t.ops[o].pre.begin(),
             goal_op ? t.goal.end() : t.ops[o].pre.end());
    if (p.empty()) p.push_back(start_fact_);
    std::sort(p.begin(), p.end());
    p.erase(std::unique(p.begin(), p.end()), p.end());
    pre_begin_.push_back(static_cast<std::uint32_t>(pre_.size()));
    pre_.insert(pre_.end(), p.begin(), p.end());
    add_begin_.push_back(static_cast<std::uint32_t>(add_.size()));
    if (goal_op) {
      add_.push_back(goal_fact_);
    } else {
      for (int f : t.ops[o].add) {
        if (!std::binary_search(p.begin(), p.end(), f)) add_.push_back(f);
      }
    }
    base_cost_.push_back(goal_op ? 0.0 : std::max(0.0, t.ops[o].cost));
  }
  pre_begin_.push_back(static_cast<std::uint32_t>(pre_.size()));
  add_begin_.push_back(static_cast<std::uint32_t>(add_.size()));
  std::vector<char> relevant_op(n, 1);
  auto csr = [&](const std::vector<std::uint32_t>& begin, const std::vector<int>& items,
                 std::vector<std::uint32_t>& out_begin, std::vector<int>& out) {
    out_begin.assign(static_cast<std::size_t>(num_facts_) + 1, 0);
    for (std::size_t o = 0; o < n; ++o) {
      if (!relevant_op[o]) continue;
      for (std::uint32_t i = begin[o]; i < begin[o + 1]; ++i)
        ++out_begin[static_cast<std::size_t>(items[i]) + 1];
    }
    for (int f = 0; f < num_facts_; ++f) out_begin[f + 1] += out_begin[f];
    out.assign(out_begin.back(), 0);
    std::vector<std::uint32_t> fill(out_begin.begin(), out_begin.end() - 1);
    for (std::size_t o = 0; o < n; ++o) {
      if (!relevant_op[o]) continue;
      for (std::uint32_t i = begin[o]; i < begin[o + 1]; ++i)
        out[fill[items[i]]++] = static_cast<int>(o);
    }
  };
  // Only operators that can contribute to the goal (they add a goal fact or a precondition of
  // such an operator, transitively) matter: the others change neither h_max of those facts
  // nor any cut, whose operators all add facts of the goal zone. They are left out.
  csr(add_begin_, add_, adder_begin_, adder_);
  std::fill(relevant_op.begin(), relevant_op.end(), 0);
  std::vector<char> relevant_fact(static_cast<std::size_t>(num_facts_), 0);
  relevant_fact[static_cast<std::size_t>(goal_fact_)] = 1;
  std::vector<int> work{goal_fact_};
  while (!work.empty()) {
    const int f = work.back();
    work.pop_back();
    for (std::uint32_t i = adder_begin_[f]; i < adder_begin_[f + 1]; ++i) {
      const int o = adder_[i];
      if (relevant_op[static_cast<std::size_t>(o)]) continue;
      relevant_op[static_cast<std::size_t>(o)] = 1;
      for (std::uint32_t k = pre_begin_[o]; k < pre_begin_[o + 1]; ++k) {
        const int q = pre_[k];
        if (!relevant_fact[static_cast<std::size_t>(q)]) {
          relevant_fact[static_cast<std::size_t>(q)] = 1;
          work.push_back(q);
        }
      }
    }
  }
  csr(pre_begin_, pre_, pre_of_begin_, pre_of_);
  csr(add_begin_, add_, adder_begin_, adder_);
  cost_.assign(n, 0);
  op_hmax_.assign(n, 0);
  unsat_.assign(n, 0);
  pcf_.assign(n, -1);
  in_cut_.assign(n, 0);
  hmax_.assign(static_cast<std::size_t>(num_facts_), kInfinity);
  zone_.assign(static_cast<std::size_t>(num_facts_), 0);
  reached_.assign(static_cast<std::size_t>(num_facts_), 0);
}

void LmCut::hmax(const std::uint64_t* s) {
  std::fill(hmax_.begin(), hmax_.end(), kInfinity);
  std::fill(pcf_.begin(), pcf_.end(), -1);
  for (std::size_t o = 0; o < unsat_.size(); ++o) {
    unsat_[o] = static_cast<int>(pre_begin_[o + 1] - pre_begin_[o]);
  }
  heap_.clear();
  auto push = [&](double c, int f) {
    heap_.emplace_back(c, f);
    std::push_heap(heap_.begin(), heap_.end(), std::greater<>());
  };
  for (int f = 0; f < goal_fact_; ++f) {
    if (StateLayout::test(s, f)) {
      hmax_[f] = 0;
      push(0, f);
    }
  }
  hmax_[start_fact_] = 0;
  push(0, start_fact_);
  while (!heap_.empty()) {
    std::pop_heap(heap_.begin(), heap_.end(), std::greater<>());
    const auto [c, f] = heap_.back();
    heap_.pop_back();
    if (c > hmax_[f]) continue;
    for (std::uint32_t i = pre_of_begin_[f]; i < pre_of_begin_[f + 1]; ++i) {
      const int o = pre_of_[i];
      if (--unsat_[o] != 0) continue;
      // preconditions are popped in order of h_max: the last one is a precondition of highest
      // h_max, the operator's supporter in the justification graph
      pcf_[o] = f;
      op_hmax_[o] = c;
      const double c2 = c + cost_[o];
      for (std::uint32_t k = add_begin_[o]; k < add_begin_[o + 1]; ++k) {
        const int a = add_[k];
        if (c2 < hmax_[a]) {
          hmax_[a] = c2;
          push(c2, a);
        }
      }
    }
  }
}

double LmCut::evaluate(const std::uint64_t* s) {
  std::copy(base_cost_.begin(), base_cost_.end(), cost_.begin());
  hmax(s);
  if (hmax_[goal_fact_] == kInfinity) return kInfinity;
  constexpr double kEps = 1e-9;
  double h = 0;
  while (hmax_[goal_fact_] > kEps) {
    // the goal zone: facts reaching the goal through zero-cost supporter edges
    std::fill(zone_.begin(), zone_.end(), 0);
    zone_[goal_fact_] = 1;
    stack_.assign(1, goal_fact_);
    while (!stack_.empty()) {
      const int f = stack_.back();
      stack_.pop_back();
      for (std::uint32_t i = adder_begin_[f]; i < adder_begin_[f + 1]; ++i) {
        const int o = adder_[i];
        const int p = pcf_[o];
        if (p < 0 || cost_[o] > kEps || zone_[p]) continue;
        zone_[p] = 1;
        stack_.push_back(p);
      }
    }
    // forward from the state without entering the zone: the edges into it are the cut
    std::fill(reached_.begin(), reached_.end(), 0);
    stack_.clear();
    for (int f = 0; f < goal_fact_; ++f) {
      if (StateLayout::test(s, f)) {
        reached_[f] = 1;
        stack_.push_back(f);
      }
    }
    reached_[start_fact_] = 1;
    stack_.push_back(start_fact_);
    cut_.clear();
    while (!stack_.empty()) {
      const int f = stack_.back();
      stack_.pop_back();
      for (std::uint32_t i = pre_of_begin_[f]; i < pre_of_begin_[f + 1]; ++i) {
        const int o = pre_of_[i];
        if (pcf_[o] != f) continue;
        for (std::uint32_t k = add_begin_[o]; k < add_begin_[o + 1]; ++k) {
          const int a = add_[k];
          if (zone_[a]) {
            if (!in_cut_[o]) {
              in_cut_[o] = 1;
              cut_.push_back(o);
            }
          } else if (!reached_[a]) {
            reached_[a] = 1;
            stack_.push_back(a);
          }
        }
      }
    }
    double m = kInfinity;
    for (int o : cut_) m = std::min(m, cost_[o]);
    if (cut_.empty() || m == kInfinity) break;  // cannot happen with h_max(goal) > 0
    h += m;
    for (int o : cut_) {
      cost_[o] -= m;
      in_cut_[o] = 0;
    }
    hmax_decrease();
  }
  return h;
}

// Only the cut's operators became cheaper, so h_max can only fall, and only downstream of
// them: a Dijkstra from their effects at their new costs, where an operator is re-examined
// when a precondition that was its supporter falls (its h_max is then the new maximum over
// its preconditions, the supporter the last of highest value). Costs never rise, so nothing
// else changes, and the result is the h_max of the reduced costs, as a full exploration
// would give (supporters may break ties differently, which any LM-cut may do; the last of
// highest value, like the full exploration's last popped, gave the fewest expansions over
// the suite's optima: 63 s of CPU for the 89 against 81 s with the first).
void LmCut::hmax_decrease() {
  heap_.clear();
  auto push = [&](double c, int f) {
    heap_.emplace_back(c, f);
    std::push_heap(heap_.begin(), heap_.end(), std::greater<>());
  };
  auto relax = [&](int o) {
    const double c2 = op_hmax_[o] + cost_[o];
    for (std::uint32_t k = add_begin_[o]; k < add_begin_[o + 1]; ++k) {
      const int a = add_[k];
      if (c2 < hmax_[a]) {
        hmax_[a] = c2;
        push(c2, a);
      }
    }
  };
  for (int o : cut_) relax(o);
  while (!heap_.empty()) {
    std::pop_heap(heap_.begin(), heap_.end(), std::greater<>());
    const auto [c, f] = heap_.back();
    heap_.pop_back();
    if (c > hmax_[f]) continue;
    for (std::uint32_t i = pre_of_begin_[f]; i < pre_of_begin_[f + 1]; ++i) {
      const int o = pre_of_[i];
      if (pcf_[o] != f) continue;
      int best = -1;
      double v = -1;
      for (std::uint32_t k = pre_begin_[o]; k < pre_begin_[o + 1]; ++k) {
        const int p = pre_[k];
        if (hmax_[p] >= v) {
          v = hmax_[p];
          best = p;
        }
      }
      if (v >= op_hmax_[o]) {
        pcf_[o] = best;  // another precondition as high as before: same h_max
        continue;
      }
      pcf_[o] = best;
      op_hmax_[o] = v;
      relax(o);
    }
  }
}

}  // namespace asymov::symbolic
