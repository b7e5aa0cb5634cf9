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
