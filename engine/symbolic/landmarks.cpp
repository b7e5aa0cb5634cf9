#include "symbolic/landmarks.hpp"

#include <algorithm>
#include <deque>
#include <iterator>
#include <map>
#include <string>

#include "common/pair_order.hpp"

namespace asymov::symbolic {

// The greatest set of pairs that the initial state satisfies and every operator preserves
// when applied in a state satisfying them all: for an operator adding p, q must be deleted by
// it or be mutex with one of its preconditions (or its effect's conditions), and not be added
// by it. By induction over any path, every reachable state satisfies the set. Numeric
// conditions and conditional deletes are left out (fewer pairs, still sound).
std::vector<std::uint64_t> mutex_pairs(const task::GroundTask& t) {
  const std::size_t F = t.facts.size();
  const std::size_t W = (F + 63) / 64;
  std::size_t work = 0;
  for (const auto& op : t.ops) {
    work += op.pre.size() + op.add.size() + 1;
    for (const auto& ce : op.cond) work += ce.cond.size() + ce.add.size() + 1;
  }
  if (F > 8192 || work * W > 20'000'000) return {};
  std::vector<std::uint64_t> m(F * W, ~std::uint64_t{0});
  auto row = [&](int f) { return m.data() + static_cast<std::size_t>(f) * W; };
  for (std::size_t f = 0; f < F; ++f) {
    std::uint64_t* r = row(static_cast<int>(f));
    if (F % 64) r[W - 1] = (std::uint64_t{1} << (F % 64)) - 1;
    StateLayout::reset(r, static_cast<int>(f));
  }
  for (int p : t.init) {
    for (int q : t.init) StateLayout::reset(row(p), q);
  }
  std::vector<std::uint64_t> keep(W), adds(W);
  bool changed = true;
  // Restricts row p to `keep` (and its column with it); true if a pair went.
  auto restrict_row = [&](int p) {
    std::uint64_t* r = row(p);
    bool any = false;
    for (std::size_t w = 0; w < W; ++w) {
      std::uint64_t gone = r[w] & ~keep[w];
      if (!gone) continue;
      any = true;
      r[w] &= keep[w];
      while (gone) {
        const int q = static_cast<int>(w * 64) + __builtin_ctzll(gone);
        gone &= gone - 1;
        StateLayout::reset(row(q), p);
      }
    }
    return any;
  };
  while (changed) {
    changed = false;
    for (const auto& op : t.ops) {
      std::fill(adds.begin(), adds.end(), 0);
      for (int a : op.add) StateLayout::set(adds.data(), a);
      for (const auto& ce : op.cond) {
        for (int a : ce.add) StateLayout::set(adds.data(), a);
      }
      auto effect = [&](const std::vector<int>* cond, const std::vector<int>* cdel,
                        const std::vector<int>& add) {
        if (add.empty()) return;
        std::fill(keep.begin(), keep.end(), 0);
        for (int d : op.del) StateLayout::set(keep.data(), d);
        if (cdel) {
          for (int d : *cdel) StateLayout::set(keep.data(), d);
        }
        auto unite = [&](const std::vector<int>& v) {
          for (int r : v) {
            const std::uint64_t* x = row(r);
            for (std::size_t w = 0; w < W; ++w) keep[w] |= x[w];
          }
        };
        unite(op.pre);
        if (cond) unite(*cond);
        for (std::size_t w = 0; w < W; ++w) keep[w] &= ~adds[w];
        for (int p : add) changed = restrict_row(p) || changed;
      };
      effect(nullptr, nullptr, op.add);
      for (const auto& ce : op.cond) effect(&ce.cond, &ce.del, ce.add);
    }
  }
  return m;
}

Landmarks::Landmarks(const Transitions& tr, const std::uint64_t* start, std::size_t max_facts,
                     bool reasonable) {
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
  // Fact landmarks first (index = rank among the facts), then disjunctive ones.
  std::vector<int> lm_fact(F, -1);  // fact -> its fact landmark
  for (std::size_t f = 0; f < F; ++f) {
    if (!StateLayout::test(goal_lms.data(), static_cast<int>(f))) continue;
    lm_fact[f] = static_cast<int>(is_goal_.size());
    lm_begin_.push_back(static_cast<std::uint32_t>(lm_facts_.size()));
    lm_facts_.push_back(static_cast<int>(f));
    is_goal_.push_back(goal[f]);
  }
  const std::size_t num_fact_lms = is_goal_.size();
  std::vector<std::vector<int>> parents(num_fact_lms);  // natural and greedy-necessary
  std::vector<std::vector<int>> gn_parents(num_fact_lms);
  // Natural orderings: p before l when p is in LM(l) (every relaxed path, hence every real
  // path from the start, makes p true before l first becomes true).
  for (std::size_t i = 0; i < num_fact_lms; ++i) {
    const std::uint64_t* x = row(lm_facts_[i]);
    for (std::size_t j = 0; j < num_fact_lms; ++j) {
      if (j != i && StateLayout::test(x, lm_facts_[j])) parents[i].push_back(static_cast<int>(j));
    }
  }
  // The predicate of each fact ("(p a b)" and "(not (p a b))" are different ones), for grouping
  // preconditions into disjunctive landmarks as LAMA does.
  std::vector<int> pred(F, 0);
  {
    std::vector<std::string> names;
    for (std::size_t f = 0; f < F; ++f) {
      const std::string& n = t.facts[f];
      const std::size_t skip = n.rfind("(not (", 0) == 0 ? 6 : 1;
      const std::size_t end = n.find_first_of(" )", skip);
      const std::string key = n.substr(0, end == std::string::npos ? n.size() : end);
      auto it = std::find(names.begin(), names.end(), key);
      pred[f] = static_cast<int>(it - names.begin());
      if (it == names.end()) names.push_back(key);
    }
  }
  // Backchaining (Richter, Helmert & Westphal 2008) from every landmark l not true at the
  // start, over its first achievers (relaxed operators adding a fact of l, reachable without
  // any): a fact shared by all their preconditions is p ->gn l (a fact landmark already: the
  // labels are complete for those); preconditions of one predicate that every first achiever
  // has form a disjunctive landmark d ->gn l (at most 4 facts, none true at the start, none a
  // fact landmark), which is backchained in turn.
  constexpr std::size_t kMaxDisjunction = 4;
  const std::size_t max_lms = std::max<std::size_t>(num_fact_lms * 4, 200);
  std::map<std::vector<int>, int> disj_index;
  std::vector<char> in_lm(F, 0), reach(F, 0);
  std::vector<int> achievers, pre, shared, stack;
  for (std::size_t i = 0; i < is_goal_.size(); ++i) {
    const std::uint32_t b0 = lm_begin_[i];
    const std::uint32_t b1 =
        i + 1 < lm_begin_.size() ? lm_begin_[i + 1] : static_cast<std::uint32_t>(lm_facts_.size());
    bool at_start = false;
    for (std::uint32_t k = b0; k < b1; ++k) {
      at_start = at_start || StateLayout::test(start, lm_facts_[k]);
      in_lm[lm_facts_[k]] = 1;
    }
    achievers.clear();
    if (!at_start) {
      const bool single = b1 - b0 == 1;
      if (!single) {
        // relaxed reachability without the achievers of the disjunction
        std::fill(reach.begin(), reach.end(), 0);
        stack.clear();
        for (std::size_t f = 0; f < F; ++f) {
          if (StateLayout::test(start, static_cast<int>(f))) {
            reach[f] = 1;
            stack.push_back(static_cast<int>(f));
          }
        }
        std::vector<int> unsat(rops.size());
        for (std::size_t r = 0; r < rops.size(); ++r) {
          unsat[r] =
              static_cast<int>(rops[r].pre->size() + (rops[r].pre2 ? rops[r].pre2->size() : 0));
        }
        auto fire = [&](std::size_t r) {
          for (int a : *rops[r].add) {
            if (in_lm[a]) return;
          }
          for (int a : *rops[r].add) {
            if (!reach[a]) {
              reach[a] = 1;
              stack.push_back(a);
            }
          }
        };
        for (std::size_t r = 0; r < rops.size(); ++r) {
          if (unsat[r] == 0) fire(r);
        }
        while (!stack.empty()) {
          const int f = stack.back();
          stack.pop_back();
          for (int r : pre_of[f]) {
            if (--unsat[r] == 0) fire(static_cast<std::size_t>(r));
          }
        }
      }
      for (std::size_t r = 0; r < rops.size(); ++r) {
        const R& op = rops[r];
        bool adds = false;
        for (int a : *op.add) adds = adds || in_lm[a];
        if (!adds || !all_reached(op)) continue;
        bool first = true;
        auto check = [&](const std::vector<int>& v) {
          for (int p : v) {
            if (single ? StateLayout::test(row(p), lm_facts_[b0]) : !reach[p]) first = false;
          }
        };
        check(*op.pre);
        if (op.pre2) check(*op.pre2);
        if (first) achievers.push_back(static_cast<int>(r));
      }
    }
    for (std::uint32_t k = b0; k < b1; ++k) in_lm[lm_facts_[k]] = 0;
    if (achievers.empty()) continue;
    // shared preconditions: greedy-necessary orderings
    bool first = true;
    shared.clear();
    std::vector<std::vector<int>> disj;  // per predicate: union of the achievers' preconditions
    std::vector<int> seen_by;            // per predicate: achievers having one (count)
    for (int r : achievers) {
      pre.assign(rops[r].pre->begin(), rops[r].pre->end());
      if (rops[r].pre2) pre.insert(pre.end(), rops[r].pre2->begin(), rops[r].pre2->end());
      std::sort(pre.begin(), pre.end());
      pre.erase(std::unique(pre.begin(), pre.end()), pre.end());
      if (first) {
        shared = pre;
      } else {
        std::vector<int> both;
        std::set_intersection(shared.begin(), shared.end(), pre.begin(), pre.end(),
                              std::back_inserter(both));
        shared.swap(both);
      }
      std::vector<int> preds;
      for (int p : pre) {
        const std::size_t k = static_cast<std::size_t>(pred[p]);
        if (k >= disj.size()) {
          disj.resize(k + 1);
          seen_by.resize(k + 1, 0);
        }
        // distinct facts, kMaxDisjunction + 1 at most (then too large)
        std::vector<int>& d = disj[k];
        if (d.size() <= kMaxDisjunction && std::find(d.begin(), d.end(), p) == d.end())
          d.push_back(p);
        if (std::find(preds.begin(), preds.end(), pred[p]) == preds.end()) preds.push_back(pred[p]);
      }
      for (int k : preds) ++seen_by[static_cast<std::size_t>(k)];
      first = false;
    }
    for (int p : shared) {
      if (lm_fact[p] >= 0 && static_cast<std::size_t>(lm_fact[p]) != i) {
        if (i < num_fact_lms) gn_parents[i].push_back(lm_fact[p]);
      }
    }
    if (i >= num_fact_lms) {
      // a disjunctive landmark: its shared preconditions are ordered before it
      for (int p : shared) {
        if (lm_fact[p] >= 0) {
          parents[i].push_back(lm_fact[p]);
          gn_parents[i].push_back(lm_fact[p]);
        }
      }
    }
    for (std::size_t k = 0; k < disj.size(); ++k) {
      if (seen_by[k] != static_cast<int>(achievers.size())) continue;
      std::vector<int>& d = disj[k];
      std::sort(d.begin(), d.end());
      if (d.size() < 2 || d.size() > kMaxDisjunction) continue;
      bool ok = true;
      for (int f : d) ok = ok && !StateLayout::test(start, f) && lm_fact[f] < 0 && reached[f];
      if (!ok) continue;
      auto it = disj_index.find(d);
      int di;
      if (it != disj_index.end()) {
        di = it->second;
      } else {
        if (is_goal_.size() >= max_lms) continue;
        di = static_cast<int>(is_goal_.size());
        disj_index.emplace(d, di);
        lm_begin_.push_back(static_cast<std::uint32_t>(lm_facts_.size()));
        lm_facts_.insert(lm_facts_.end(), d.begin(), d.end());
        is_goal_.push_back(0);
        parents.emplace_back();
        gn_parents.emplace_back();
      }
      parents[i].push_back(di);
      gn_parents[i].push_back(di);
    }
  }
  lm_begin_.push_back(static_cast<std::uint32_t>(lm_facts_.size()));
  const std::size_t L = is_goal_.size();
  const std::size_t LW = acc_words();
  r_parent_begin_.assign(L + 1, 0);
  if (reasonable) {
    add_reasonable_orderings(t, start, num_fact_lms, lm_fact, parents, gn_parents);
  }
  parents_.assign(L * LW, 0);
  for (std::size_t i = 0; i < L; ++i) {
    for (int p : parents[i]) StateLayout::set(parents_.data() + i * LW, p);
  }
  // The leaf test of preferred() also waits for reasonable predecessors, except those that
  // come after the landmark on every path (B naturally before A, A ->r B: B is achieved first
  // and again after A; waiting for A would make neither a leaf).
  for (std::size_t b = 0; b < L; ++b) {
    for (std::uint32_t k = r_parent_begin_[b]; k < r_parent_begin_[b + 1]; ++k) {
      const int a = r_parent_[k];
      const auto& pa = parents[static_cast<std::size_t>(a)];
      if (std::find(pa.begin(), pa.end(), static_cast<int>(b)) == pa.end())
        StateLayout::set(parents_.data() + b * LW, a);
    }
  }
  gn_child_begin_.assign(L + 1, 0);
  for (std::size_t i = 0; i < L; ++i) {
    std::sort(gn_parents[i].begin(), gn_parents[i].end());
    gn_parents[i].erase(std::unique(gn_parents[i].begin(), gn_parents[i].end()),
                        gn_parents[i].end());
    for (int p : gn_parents[i]) ++gn_child_begin_[static_cast<std::size_t>(p) + 1];
  }
  for (std::size_t i = 0; i < L; ++i) gn_child_begin_[i + 1] += gn_child_begin_[i];
  gn_child_.assign(gn_child_begin_.back(), 0);
  {
    std::vector<std::uint32_t> fill(gn_child_begin_.begin(), gn_child_begin_.end() - 1);
    for (std::size_t i = 0; i < L; ++i) {
      for (int p : gn_parents[i]) gn_child_[fill[p]++] = static_cast<int>(i);
    }
  }
  fact_lm_begin_.assign(F + 1, 0);
  for (int f : lm_facts_) ++fact_lm_begin_[static_cast<std::size_t>(f) + 1];
  for (std::size_t f = 0; f < F; ++f) fact_lm_begin_[f + 1] += fact_lm_begin_[f];
  fact_lm_.assign(lm_facts_.size(), 0);
  {
    std::vector<std::uint32_t> fill(fact_lm_begin_.begin(), fact_lm_begin_.end() - 1);
    for (std::size_t i = 0; i < L; ++i) {
      for (std::uint32_t k = lm_begin_[i]; k < lm_begin_[i + 1]; ++k)
        fact_lm_[fill[lm_facts_[k]]++] = static_cast<int>(i);
    }
  }
  num_disjunctive_ = L - num_fact_lms;
  interesting_.assign(L, 0);
}

void Landmarks::add_reasonable_orderings(const task::GroundTask& t, const std::uint64_t* start,
                                         std::size_t num_fact_lms, const std::vector<int>& lm_fact,
                                         const std::vector<std::vector<int>>& parents,
                                         const std::vector<std::vector<int>>& gn_parents) {
  const std::size_t F = t.facts.size();
  const std::size_t FW = (F + 63) / 64;
  const std::size_t L = is_goal_.size();
  const std::vector<std::uint64_t> mutex = mutex_pairs(t);
  auto is_mutex = [&](int a, int b) {
    return !mutex.empty() && StateLayout::test(mutex.data() + static_cast<std::size_t>(a) * FW, b);
  };
  // Per fact landmark: the effects every operator achieving it has (sorted), adds and deletes.
  std::vector<std::vector<int>> shared_add(num_fact_lms), shared_del(num_fact_lms);
  std::vector<char> has_achiever(num_fact_lms, 0);
  auto intersect = [](std::vector<int>& acc, std::vector<int> v, bool first) {
    std::sort(v.begin(), v.end());
    if (first) {
      acc = std::move(v);
      return;
    }
    std::vector<int> both;
    std::set_intersection(acc.begin(), acc.end(), v.begin(), v.end(), std::back_inserter(both));
    acc.swap(both);
  };
  auto achieves = [&](const std::vector<int>& add, const std::vector<int>& add2,
                      const std::vector<int>& del2) {
    for (const std::vector<int>* v : {&add, &add2}) {
      for (int f : *v) {
        const int l = lm_fact[static_cast<std::size_t>(f)];
        if (l < 0) continue;
        const auto i = static_cast<std::size_t>(l);
        std::vector<int> a(add), d;
        a.insert(a.end(), add2.begin(), add2.end());
        d.insert(d.end(), del2.begin(), del2.end());
        const bool first = !has_achiever[i];
        has_achiever[i] = 1;
        intersect(shared_add[i], std::move(a), first);
        intersect(shared_del[i], std::move(d), first);
      }
    }
  };
  static const std::vector<int> kNone;
  for (const auto& op : t.ops) {
    achieves(op.add, kNone, op.del);
    for (const auto& ce : op.cond) {
      std::vector<int> del(op.del);
      del.insert(del.end(), ce.del.begin(), ce.del.end());
      achieves(kNone, ce.add, del);
    }
  }
  // A interferes with B when B cannot hold while A is achieved: A and B are mutex, every
  // achiever of A deletes B, or every achiever of A adds some E mutex with B (Hoffmann,
  // Porteous & Sebastia 2004, as Fast Downward approximates them).
  auto interferes = [&](std::size_t a, std::size_t b) {
    const int fa = lm_facts_[lm_begin_[a]], fb = lm_facts_[lm_begin_[b]];
    if (is_mutex(fa, fb)) return true;
    if (!has_achiever[a]) return false;
    const auto& del = shared_del[a];
    if (std::binary_search(del.begin(), del.end(), fb)) return true;
    for (int e : shared_add[a]) {
      if (e != fa && e != fb && is_mutex(e, fb)) return true;
    }
    return false;
  };
  std::vector<std::vector<int>> r_parents(L);
  std::vector<std::vector<int>> gn_children(L);
  for (std::size_t c = 0; c < L; ++c) {
    for (int p : gn_parents[c])
      gn_children[static_cast<std::size_t>(p)].push_back(static_cast<int>(c));
  }
  std::vector<char> candidate(L, 0);
  std::vector<int> cands, stack;
  auto has = [](const std::vector<int>& v, std::size_t x) {
    return std::find(v.begin(), v.end(), static_cast<int>(x)) != v.end();
  };
  auto order = [&](std::size_t a, std::size_t b) {
    if (a == b || a >= num_fact_lms || StateLayout::test(start, lm_facts_[lm_begin_[a]])) return;
    if (has(parents[b], a) || has(r_parents[a], b)) return;  // stronger, or a 2-cycle
    if (interferes(a, b)) r_parents[b].push_back(static_cast<int>(a));
  };
  for (std::size_t b = 0; b < num_fact_lms; ++b) {
    if (is_goal_[b]) {
      for (std::size_t a = 0; a < num_fact_lms; ++a) order(a, b);
      continue;
    }
    // B ->gn C, P another predecessor of C: P and its ancestors are the candidates.
    cands.clear();
    for (int c : gn_children[b]) {
      for (int p : parents[static_cast<std::size_t>(c)]) {
        if (static_cast<std::size_t>(p) == b || static_cast<std::size_t>(p) >= num_fact_lms)
          continue;
        stack.push_back(p);
        while (!stack.empty()) {
          const int x = stack.back();
          stack.pop_back();
          if (candidate[static_cast<std::size_t>(x)]) continue;
          candidate[static_cast<std::size_t>(x)] = 1;
          cands.push_back(x);
          for (int y : parents[static_cast<std::size_t>(x)]) {
            if (!candidate[static_cast<std::size_t>(y)]) stack.push_back(y);
          }
        }
      }
    }
    std::sort(cands.begin(), cands.end());
    for (int a : cands) {
      candidate[static_cast<std::size_t>(a)] = 0;
      order(static_cast<std::size_t>(a), b);
    }
  }
  r_parent_begin_.assign(L + 1, 0);
  r_parent_.clear();
  for (std::size_t b = 0; b < L; ++b) {
    std::sort(r_parents[b].begin(), r_parents[b].end());
    r_parent_.insert(r_parent_.end(), r_parents[b].begin(), r_parents[b].end());
    r_parent_begin_[b + 1] = static_cast<std::uint32_t>(r_parent_.size());
  }
  has_mutexes_ = !mutex.empty();
}

bool Landmarks::holds(std::size_t i, const std::uint64_t* s) const {
  for (std::uint32_t k = lm_begin_[i]; k < lm_begin_[i + 1]; ++k) {
    if (StateLayout::test(s, lm_facts_[k])) return true;
  }
  return false;
}

bool Landmarks::required_again(std::size_t i, const std::uint64_t* acc) const {
  if (is_goal_[i]) return true;
  // Disjunctive landmarks are not required again: over the shared suite that made plateaus
  // (satellite p20: 119 000 expansions instead of 3 300).
  if (i + num_disjunctive_ >= is_goal_.size()) return false;
  for (std::uint32_t k = gn_child_begin_[i]; k < gn_child_begin_[i + 1]; ++k) {
    if (!StateLayout::test(acc, gn_child_[k])) return true;
  }
  return false;
}

void Landmarks::accept(const std::uint64_t* parent_acc, const std::uint64_t* s,
                       std::uint64_t* acc) const {
  const std::size_t LW = acc_words();
  const std::size_t L = is_goal_.size();
  for (std::size_t w = 0; w < LW; ++w) acc[w] = parent_acc ? parent_acc[w] : 0;
  for (std::size_t i = 0; i < L; ++i) {
    if (holds(i, s)) StateLayout::set(acc, static_cast<int>(i));
  }
  if (r_parent_.empty()) return;
  // Pending: B has a reasonable predecessor not accepted yet, or had one and is still false
  // (it must be achieved again after it); as Fast Downward's future landmarks.
  std::uint64_t* pend = acc + LW;
  const std::uint64_t* parent_pend = parent_acc ? parent_acc + LW : nullptr;
  for (std::size_t w = 0; w < LW; ++w) pend[w] = 0;
  for (std::size_t b = 0; b < L; ++b) {
    const std::uint32_t k0 = r_parent_begin_[b], k1 = r_parent_begin_[b + 1];
    if (k0 == k1) continue;
    bool p = parent_pend && StateLayout::test(parent_pend, static_cast<int>(b)) && !holds(b, s);
    for (std::uint32_t k = k0; k < k1 && !p; ++k) p = !StateLayout::test(acc, r_parent_[k]);
    if (p) StateLayout::set(pend, static_cast<int>(b));
  }
}

int Landmarks::count(const std::uint64_t* s, const std::uint64_t* acc) const {
  const std::uint64_t* pend = r_parent_.empty() ? nullptr : acc + acc_words();
  int h = 0;
  for (std::size_t i = 0; i < is_goal_.size(); ++i) {
    if (!StateLayout::test(acc, static_cast<int>(i))) {
      ++h;
    } else if (pend && StateLayout::test(pend, static_cast<int>(i))) {
      ++h;
    } else if (!holds(i, s) && required_again(i, acc)) {
      ++h;
    }
  }
  return h;
}

void Landmarks::preferred(const task::GroundTask& t, const std::uint64_t* s,
                          const std::uint64_t* acc, const std::vector<int>& ops,
                          std::vector<int>& out) const {
  out.clear();
  const std::size_t L = is_goal_.size();
  const std::size_t LW = acc_words();
  const std::uint64_t* pend = r_parent_.empty() ? nullptr : acc + LW;
  bool any = false;
  for (std::size_t i = 0; i < L; ++i) {
    char in = 0;
    if (!StateLayout::test(acc, static_cast<int>(i))) {
      // a leaf of what is left: every landmark ordered before it is accepted
      in = 1;
      const std::uint64_t* par = parents_.data() + i * LW;
      for (std::size_t w = 0; w < LW && in; ++w) in = (par[w] & ~acc[w]) == 0;
    } else if (!holds(i, s)) {
      in = required_again(i, acc) ? 1 : 0;
      if (!in && pend && StateLayout::test(pend, static_cast<int>(i))) {
        // pending, and all its reasonable predecessors accepted: achieve it again now
        in = 1;
        for (std::uint32_t k = r_parent_begin_[i]; k < r_parent_begin_[i + 1] && in; ++k)
          in = StateLayout::test(acc, r_parent_[k]) ? 1 : 0;
      }
    }
    interesting_[i] = in;
    any = any || in;
  }
  if (!any) return;
  auto hits = [&](const std::vector<int>& add) {
    for (int f : add) {
      for (std::uint32_t k = fact_lm_begin_[f]; k < fact_lm_begin_[f + 1]; ++k) {
        if (interesting_[fact_lm_[k]]) return true;
      }
    }
    return false;
  };
  for (int o : ops) {
    const task::Operator& op = t.ops[o];
    bool pref = hits(op.add);
    for (std::size_t c = 0; c < op.cond.size() && !pref; ++c) {
      const task::CondEffect& ce = op.cond[c];
      bool holds = true;
      for (int f : ce.cond) holds = holds && StateLayout::test(s, f);
      pref = holds && hits(ce.add);
    }
    if (pref) out.push_back(o);
  }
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
    std::push_heap(heap_.begin(), heap_.end(), PairAfter());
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
    std::pop_heap(heap_.begin(), heap_.end(), PairAfter());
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
    std::push_heap(heap_.begin(), heap_.end(), PairAfter());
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
    std::pop_heap(heap_.begin(), heap_.end(), PairAfter());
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
