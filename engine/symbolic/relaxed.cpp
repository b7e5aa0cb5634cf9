#include "symbolic/relaxed.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>

#include "common/pair_order.hpp"

namespace asymov::symbolic {
namespace {

using Iv = std::pair<double, double>;

double mul0(double a, double b) {
  return (a == 0 || b == 0) ? 0 : a * b;
}

}  // namespace

RelaxedHeuristic::RelaxedHeuristic(const Transitions& tr, Kind kind, bool cost_plus_one, bool unit)
    : tr_(tr), task_(tr.task()), kind_(kind), plus_one_(cost_plus_one), unit_(unit) {
  num_facts_ = static_cast<int>(task_.facts.size());
  num_nodes_ = num_facts_ + static_cast<int>(task_.num_conditions.size());
  auto add_rop = [&](int op, const std::vector<int>& pre1, const std::vector<int>& num1,
                     const std::vector<int>* pre2, const std::vector<int>* num2,
                     const std::vector<int>& adds, const std::vector<task::NumEffect>* num) {
    ROp r;
    r.op = op;
    r.pre_begin = static_cast<std::uint32_t>(pre_.size());
    std::vector<int> p(pre1.begin(), pre1.end());
    for (int c : num1) p.push_back(num_facts_ + c);
    if (pre2) p.insert(p.end(), pre2->begin(), pre2->end());
    if (num2) {
      for (int c : *num2) p.push_back(num_facts_ + c);
    }
    std::sort(p.begin(), p.end());
    p.erase(std::unique(p.begin(), p.end()), p.end());
    pre_.insert(pre_.end(), p.begin(), p.end());
    r.pre_end = static_cast<std::uint32_t>(pre_.size());
    r.add_begin = static_cast<std::uint32_t>(add_.size());
    // An add that is also a precondition can never lower that fact's cost (the operator fires
    // at no less than it): dropping it changes no value and no supporter, only saves work.
    for (int f : adds) {
      if (!std::binary_search(p.begin(), p.end(), f)) add_.push_back(f);
    }
    r.add_end = static_cast<std::uint32_t>(add_.size());
    r.num = num && !num->empty() ? num : nullptr;
    if (op >= 0 && r.add_begin == r.add_end && !r.num) {  // no relaxed effect left
      pre_.resize(r.pre_begin);
      return;
    }
    rops_.push_back(r);
  };
  for (std::size_t o = 0; o < task_.ops.size(); ++o) {
    const auto& op = task_.ops[o];
    const int oi = static_cast<int>(o);
    if (!op.add.empty() || !op.num.empty()) {
      add_rop(oi, op.pre, op.num_pre, nullptr, nullptr, op.add, &op.num);
    }
    for (const auto& ce : op.cond) {
      if (ce.add.empty() && ce.num.empty()) continue;
      add_rop(oi, op.pre, op.num_pre, &ce.cond, &ce.num_cond, ce.add, &ce.num);
    }
    if (!op.cost_is_const) var_cost_ops_.push_back(oi);
  }
  goal_rop_ = static_cast<int>(rops_.size());
  add_rop(-1, task_.goal, task_.goal_num, nullptr, nullptr, {}, nullptr);
  prune_irrelevant();

  // Watch lists: each relaxed op with preconditions watches one of them, first its first;
  // a node's list can hold at most the ops it is a precondition of.
  std::vector<std::uint32_t> count(num_nodes_ + 1, 0);
  for (const ROp& r : rops_) {
    for (std::uint32_t i = r.pre_begin; i < r.pre_end; ++i) ++count[pre_[i] + 1];
  }
  for (int n = 0; n < num_nodes_; ++n) count[n + 1] += count[n];
  watchers_begin_ = count;
  watchers_.assign(count[num_nodes_], 0);
  watchers_size_.assign(num_nodes_, 0);
  rec_begin_.resize(rops_.size());
  std::uint32_t max_pre = 0;
  for (std::size_t ri = 0; ri < rops_.size(); ++ri) {
    const ROp& r = rops_[ri];
    const auto o = static_cast<std::uint32_t>(rec_.size());
    rec_begin_[ri] = o;
    const std::uint32_t np = r.pre_end - r.pre_begin;
    max_pre = std::max(max_pre, np);
    rec_.resize(o + kHead);
    rec_[o + kPos] = 0;
    rec_[o + kNumPre] = np;
    rec_[o + kNumAdd] = r.add_end - r.add_begin;
    rec_[o + kId] = static_cast<std::uint32_t>(ri);
    rec_.insert(rec_.end(), pre_.begin() + r.pre_begin, pre_.begin() + r.pre_end);
    rec_.insert(rec_.end(), add_.begin() + r.add_begin, add_.begin() + r.add_end);
    if (np == 0) {
      no_pre_rops_.push_back(static_cast<int>(ri));
      continue;
    }
    const int n = pre_[r.pre_begin];
    watchers_[watchers_begin_[n] + watchers_size_[n]++] = o;
  }
  std::vector<int>().swap(add_);  // the records hold the adds now
  pre_costs_.reserve(max_pre);
  settled_.assign(num_nodes_, 0);
  event_.assign(num_nodes_, 0);
  positive_.assign(num_nodes_, 0);
  // CSR: numeric variable -> conditions reading it.
  const std::size_t nv = task_.num_vars.size();
  std::vector<std::vector<int>> by_var(nv);
  std::vector<int> vars;
  for (std::size_t c = 0; c < task_.num_conditions.size(); ++c) {
    vars.clear();
    task_.num_conditions[c].lhs.collect_vars(vars);
    task_.num_conditions[c].rhs.collect_vars(vars);
    std::sort(vars.begin(), vars.end());
    vars.erase(std::unique(vars.begin(), vars.end()), vars.end());
    for (int v : vars) by_var[v].push_back(num_facts_ + static_cast<int>(c));
  }
  cond_of_var_begin_.push_back(0);
  for (const auto& l : by_var) {
    cond_of_var_.insert(cond_of_var_.end(), l.begin(), l.end());
    cond_of_var_begin_.push_back(static_cast<std::uint32_t>(cond_of_var_.size()));
  }

  // CSR: numeric variable -> relaxed ops whose numeric effect values read it.
  {
    std::vector<std::vector<int>> rd(nv);
    for (std::size_t r = 0; r < rops_.size(); ++r) {
      if (!rops_[r].num) continue;
      vars.clear();
      for (const auto& e : *rops_[r].num) e.value.collect_vars(vars);
      std::sort(vars.begin(), vars.end());
      vars.erase(std::unique(vars.begin(), vars.end()), vars.end());
      for (int v : vars) rd[v].push_back(static_cast<int>(r));
    }
    readers_begin_.push_back(0);
    for (const auto& l : rd) {
      readers_.insert(readers_.end(), l.begin(), l.end());
      readers_begin_.push_back(static_cast<std::uint32_t>(readers_.size()));
    }
    fired_.assign(rops_.size(), 0);
    refired_.assign(rops_.size(), 0);
  }
  cost_.assign(num_nodes_, kInfinity);
  supporter_.assign(num_nodes_, -1);
  op_cost_.assign(task_.ops.size(), 0);
  for (std::size_t o = 0; o < task_.ops.size(); ++o) {
    const auto& op = task_.ops[o];
    double c = unit_ ? (op.is_goal_op ? 0 : 1) : op.cost;
    if (plus_one_ && !op.is_goal_op && !unit_) c += 1;
    op_cost_[o] = c;
  }
  for (std::size_t r = 0; r < rops_.size(); ++r) {
    const ROp& ro = rops_[r];
    set_rec_cost(static_cast<int>(r), op_cost(ro.op));
    if (ro.op >= 0 && !task_.ops[ro.op].cost_is_const)
      var_cost_rops_.push_back(static_cast<int>(r));
    if (ro.num) any_num_effects_ = true;
  }
  buckets_on_ = var_cost_ops_.empty();
  for (double c : op_cost_) {
    if (!(c >= 0 && c < 1e9 && c == std::floor(c))) buckets_on_ = false;
  }
  iv_.assign(nv, {0, 0});
  node_bits_.assign((static_cast<std::size_t>(num_nodes_) + 63) / 64 + 1, 0);
  mark_node_.assign(num_nodes_, 0);
  mark_op_.assign(task_.ops.size(), 0);
  heap_.reserve(1024);
  fast_ = buckets_on_ && kind_ != Kind::Max && !any_num_effects_;
}

void RelaxedHeuristic::prune_irrelevant() {
  // Backward relevance from the goal: a relaxed op is relevant when it adds a relevant fact,
  // and its preconditions are then relevant. The value of every relevant fact (the goal's
  // among them) depends only on relevant ops, which fire in the same order with or without
  // the others, and the relaxed plan and its helpful actions only ever hold supporters of
  // relevant facts: dropping the rest (and the irrelevant adds of relevant ops) changes no
  // value, supporter or preferred operator. Numeric tasks keep everything (conditions and
  // effects interact through intervals).
  if (num_nodes_ != num_facts_ || !task_.num_vars.empty()) return;
  for (const ROp& r : rops_) {
    if (r.num) return;
  }
  const std::size_t F = static_cast<std::size_t>(num_facts_);
  std::vector<std::uint32_t> adder_begin(F + 1, 0);
  for (const ROp& r : rops_) {
    for (std::uint32_t i = r.add_begin; i < r.add_end; ++i) ++adder_begin[add_[i] + 1];
  }
  for (std::size_t f = 0; f < F; ++f) adder_begin[f + 1] += adder_begin[f];
  std::vector<int> adders(adder_begin[F]);
  {
    std::vector<std::uint32_t> fill(adder_begin.begin(), adder_begin.end() - 1);
    for (std::size_t ri = 0; ri < rops_.size(); ++ri) {
      const ROp& r = rops_[ri];
      for (std::uint32_t i = r.add_begin; i < r.add_end; ++i)
        adders[fill[add_[i]]++] = static_cast<int>(ri);
    }
  }
  std::vector<std::uint8_t> fact_rel(F, 0), rop_rel(rops_.size(), 0);
  std::vector<int> stack;
  auto mark_rop = [&](int ri) {
    if (rop_rel[ri]) return;
    rop_rel[ri] = 1;
    const ROp& r = rops_[ri];
    for (std::uint32_t i = r.pre_begin; i < r.pre_end; ++i) {
      if (!fact_rel[pre_[i]]) {
        fact_rel[pre_[i]] = 1;
        stack.push_back(pre_[i]);
      }
    }
  };
  mark_rop(goal_rop_);
  while (!stack.empty()) {
    const int f = stack.back();
    stack.pop_back();
    for (std::uint32_t i = adder_begin[f]; i < adder_begin[f + 1]; ++i) mark_rop(adders[i]);
  }
  std::vector<ROp> rops;
  std::vector<int> pre, add;
  for (std::size_t ri = 0; ri < rops_.size(); ++ri) {
    if (!rop_rel[ri]) continue;
    ROp r = rops_[ri];
    if (static_cast<int>(ri) == goal_rop_) goal_rop_ = static_cast<int>(rops.size());
    const std::uint32_t pb = static_cast<std::uint32_t>(pre.size());
    pre.insert(pre.end(), pre_.begin() + r.pre_begin, pre_.begin() + r.pre_end);
    const std::uint32_t ab = static_cast<std::uint32_t>(add.size());
    for (std::uint32_t i = r.add_begin; i < r.add_end; ++i) {
      if (fact_rel[add_[i]]) add.push_back(add_[i]);
    }
    r.pre_begin = pb;
    r.pre_end = static_cast<std::uint32_t>(pre.size());
    r.add_begin = ab;
    r.add_end = static_cast<std::uint32_t>(add.size());
    rops.push_back(r);
  }
  rops_.swap(rops);
  pre_.swap(pre);
  add_.swap(add);
}

double RelaxedHeuristic::op_cost(int op) const {
  return op < 0 ? 0 : op_cost_[op];
}

void RelaxedHeuristic::push_to_bucket(std::size_t k, int node) {
  if (in_bucket_ && k <= cur_bucket_) {
    extra_.push_back(node);
    std::push_heap(extra_.begin(), extra_.end(), std::greater<>());
    return;
  }
  if (k >= buckets_.size()) buckets_.resize(k + 1);
  buckets_[k].push_back(node);
  if (k >= top_bucket_) top_bucket_ = k + 1;
}

[[gnu::always_inline]] inline void RelaxedHeuristic::push_bucket(double c, int node) {
  // (buckets_on_, c below kMaxBuckets) The common case inline, the rest in push_to_bucket.
  const auto k = static_cast<std::size_t>(c);
  if (!(in_bucket_ && k <= cur_bucket_) && k < buckets_.size()) {
    buckets_[k].push_back(node);
    if (k >= top_bucket_) top_bucket_ = k + 1;
    return;
  }
  push_to_bucket(k, node);
}

inline void RelaxedHeuristic::push(double c, int node) {
  if (buckets_on_ && c < static_cast<double>(kMaxBuckets)) {
    push_bucket(c, node);
    return;
  }
  heap_.emplace_back(c, node);
  std::push_heap(heap_.begin(), heap_.end(), PairAfter());
}

void RelaxedHeuristic::set_rec_cost(int r, double c) {
  std::memcpy(&rec_[rec_begin_[r] + kCost], &c, sizeof c);
}

void RelaxedHeuristic::tie(int f, int r, bool positive) {
  if (event_[f] == event_id_) {
    if (!ties_last_ || !positive) {
      if (!(ties_last_ && positive_[f]) && r < supporter_[f]) supporter_[f] = r;
    } else if (!positive_[f] || r > supporter_[f]) {
      supporter_[f] = r;
      positive_[f] = 1;
    }
  } else if (ties_last_ && positive) {
    supporter_[f] = r;  // its preconditions cost less than c: no cycle
    event_[f] = event_id_;
    positive_[f] = 1;
  }
}

template <bool kFast>
[[gnu::always_inline]] inline void RelaxedHeuristic::fire(std::uint32_t o, double acc) {
  const std::uint32_t* rec = &rec_[o];
  const int r = static_cast<int>(rec[kId]);
  if (r == goal_rop_) {
    goal_reached_ = true;
    return;
  }
  // Sums of integers below 2^53 are exact in any order; other sums are redone in the order a
  // running sum would have added the costs.
  if (kFast ? !(acc < 0x1p53) && rec[kNumPre] > 1
            : kind_ != Kind::Max && !(buckets_on_ && acc < 0x1p53) && rec[kNumPre] > 1)
    acc = settle_order_sum(rec);
  double cost;
  std::memcpy(&cost, rec + kCost, sizeof cost);
  const double c = acc + cost;
  const std::uint32_t* add = rec + kHead + rec[kNumPre];
  const std::uint32_t nadd = rec[kNumAdd];
  // The ops whose last precondition is the same node fire in the list's order, not in id
  // order: a tie within one such event goes as if they had fired in id order (the first to
  // fire, or with ties_last_ the last one of positive cost, else the first), across events to
  // the earlier one (to the later one of positive cost with ties_last_). Ties are rare: they
  // are settled out of line.
  const bool positive = cost > 0;
  for (std::uint32_t i = 0; i < nadd; ++i) {
    const auto f = static_cast<int>(add[i]);
    const double cf = cost_[f];
    if (c < cf) {
      cost_[f] = c;
      supporter_[f] = r;
      event_[f] = event_id_;
      positive_[f] = positive;
      if (kFast && c < static_cast<double>(kMaxBuckets)) {
        push_bucket(c, f);
      } else {
        push(c, f);
      }
    } else if (c == cf) {
      tie(f, r, positive);
    }
  }
  if (!kFast && any_num_effects_ && rops_[r].num) {
    fired_[r] = 1;
    push(c, num_nodes_ + r);  // numeric effects take effect at cost c
  }
}

template <bool kFast>
void RelaxedHeuristic::settle(double c, int node) {
  if (c > cost_[node] || settled_[node] == epoch_) return;  // stale
  settled_[node] = epoch_;
  next_event();
  // Every op watching `node` either moves its watch to a precondition not settled yet or, when
  // there is none, fires now: `node` was its last precondition to settle, the moment its
  // unsatisfied count would have reached zero. Watches stay valid across evaluations (no node
  // is settled when one starts), so they need no reset, and an op whose watched precondition
  // stays costly is not touched again while its cheap ones settle. The scan adds up (or takes
  // the max of) the costs of the settled preconditions it passes, for the op's firing cost.
  const bool is_max = !kFast && kind_ == Kind::Max;
  const std::uint32_t b = watchers_begin_[node], n = watchers_size_[node];
  std::uint32_t keep = 0;
  for (std::uint32_t i = 0; i < n; ++i) {
    const std::uint32_t o = watchers_[b + i];
    std::uint32_t* rec = &rec_[o];
    const std::uint32_t pos = rec[kPos], np = rec[kNumPre];
    const std::uint32_t* pre = rec + kHead;
    double acc = c;
    std::uint32_t j = pos + 1;
    for (; j < np; ++j) {
      const std::uint32_t m = pre[j];
      if (settled_[m] != epoch_) break;
      acc = is_max ? std::max(acc, cost_[m]) : acc + cost_[m];
    }
    if (j == np) {
      for (j = 0; j < pos; ++j) {
        const std::uint32_t m = pre[j];
        if (settled_[m] != epoch_) break;
        acc = is_max ? std::max(acc, cost_[m]) : acc + cost_[m];
      }
      if (j == pos) {
        watchers_[b + keep++] = o;
        fire<kFast>(o, acc);
        if (goal_reached_) {  // the rest keep their watches
          for (++i; i < n; ++i) watchers_[b + keep++] = watchers_[b + i];
          break;
        }
        continue;
      }
    }
    rec[kPos] = j;
    const std::uint32_t q = pre[j];
    watchers_[watchers_begin_[q] + watchers_size_[q]++] = o;
  }
  watchers_size_[node] = keep;
}

double RelaxedHeuristic::settle_order_sum(const std::uint32_t* rec) {
  // the sum as the preconditions settled, cost ascending: how a running sum would add them
  pre_costs_.clear();
  for (std::uint32_t j = 0; j < rec[kNumPre]; ++j) pre_costs_.push_back(cost_[rec[kHead + j]]);
  std::sort(pre_costs_.begin(), pre_costs_.end());
  double acc = 0;
  for (double v : pre_costs_) acc += v;
  return acc;
}

void RelaxedHeuristic::sort_nodes(std::vector<int>& b) {
  // A bucket holds distinct nodes (a node is pushed only when its cost strictly drops; only
  // numeric pseudo-nodes may repeat). A large one is ordered through a bitmap over the nodes
  // instead of a comparison sort: the same order, in time linear in the bucket and the span
  // of its words.
  if (any_num_effects_ || b.size() < 32) {
    std::sort(b.begin(), b.end());
    return;
  }
  int lo = b[0], hi = b[0];
  for (int n : b) {
    lo = std::min(lo, n);
    hi = std::max(hi, n);
  }
  const std::size_t wlo = static_cast<std::size_t>(lo) >> 6,
                    whi = static_cast<std::size_t>(hi) >> 6;
  if (whi - wlo > 4 * b.size()) {
    std::sort(b.begin(), b.end());
    return;
  }
  for (int n : b) node_bits_[static_cast<std::size_t>(n) >> 6] |= std::uint64_t{1} << (n & 63);
  std::size_t k = 0;
  for (std::size_t w = wlo; w <= whi; ++w) {
    std::uint64_t bits = node_bits_[w];
    node_bits_[w] = 0;
    while (bits) {
      b[k++] = static_cast<int>(w * 64 + static_cast<std::size_t>(__builtin_ctzll(bits)));
      bits &= bits - 1;
    }
  }
  b.resize(k);
}

template <bool kFast>
void RelaxedHeuristic::explore_buckets() {
  for (cur_bucket_ = 0; cur_bucket_ < top_bucket_ && !goal_reached_; ++cur_bucket_) {
    if (buckets_[cur_bucket_].empty()) continue;
    // the bucket in node order, merged with the nodes pushed at this cost while settling it
    // (zero-cost operators): exactly the heap's (cost, node) order
    sort_nodes(buckets_[cur_bucket_]);
    in_bucket_ = true;
    const double c = static_cast<double>(cur_bucket_);
    std::size_t pos = 0;
    while (!goal_reached_) {
      const std::vector<int>& b = buckets_[cur_bucket_];  // pushes may grow buckets_
      int node;
      if (!extra_.empty() && (pos == b.size() || extra_.front() < b[pos])) {
        std::pop_heap(extra_.begin(), extra_.end(), std::greater<>());
        node = extra_.back();
        extra_.pop_back();
      } else if (pos < b.size()) {
        node = b[pos++];
      } else {
        break;
      }
      if (!kFast && node >= num_nodes_) {
        widen(node - num_nodes_, c);  // numeric effects of a fired relaxed op (see fire)
      } else {
        settle<kFast>(c, node);
      }
    }
    in_bucket_ = false;
    buckets_[cur_bucket_].clear();
    extra_.clear();
  }
  for (std::size_t k = cur_bucket_; k < top_bucket_; ++k) buckets_[k].clear();
  top_bucket_ = 0;
}

RelaxedHeuristic::Interval RelaxedHeuristic::eval_interval(const task::NumExpr& e) const {
  Interval st[task::NumExpr::kMaxStack];
  int sp = 0;
  for (const auto& in : e.code) {
    switch (in.op) {
      case task::NumExpr::Op::Const:
        st[sp++] =
            std::isnan(in.value) ? Interval{kInfinity, -kInfinity} : Interval{in.value, in.value};
        break;
      case task::NumExpr::Op::Var:
        st[sp++] = iv_[in.var];
        break;
      case task::NumExpr::Op::Neg:
        st[sp - 1] = {-st[sp - 1].hi, -st[sp - 1].lo};
        break;
      default: {
        const Interval b = st[--sp];
        const Interval a = st[sp - 1];
        Interval r;
        if (a.lo > a.hi || b.lo > b.hi) {
          r = {kInfinity, -kInfinity};
        } else if (in.op == task::NumExpr::Op::Add) {
          r = {a.lo + b.lo, a.hi + b.hi};
        } else if (in.op == task::NumExpr::Op::Sub) {
          r = {a.lo - b.hi, a.hi - b.lo};
        } else {
          Interval bb = b;
          if (in.op == task::NumExpr::Op::Div) {
            if (b.lo <= 0 && b.hi >= 0) {
              st[sp - 1] = {-kInfinity, kInfinity};
              continue;
            }
            bb = {1.0 / b.hi, 1.0 / b.lo};
          }
          const double p[4] = {mul0(a.lo, bb.lo), mul0(a.lo, bb.hi), mul0(a.hi, bb.lo),
                               mul0(a.hi, bb.hi)};
          r = {*std::min_element(p, p + 4), *std::max_element(p, p + 4)};
        }
        st[sp - 1] = r;
      }
    }
  }
  return st[0];
}

bool RelaxedHeuristic::satisfiable(const task::NumCondition& c) const {
  const Interval a = eval_interval(c.lhs), b = eval_interval(c.rhs);
  if (a.lo > a.hi || b.lo > b.hi) return false;
  switch (c.cmp) {
    case pddl::CompareOp::Lt:
      return a.lo < b.hi;
    case pddl::CompareOp::Le:
      return a.lo <= b.hi;
    case pddl::CompareOp::Gt:
      return a.hi > b.lo;
    case pddl::CompareOp::Ge:
      return a.hi >= b.lo;
    case pddl::CompareOp::Eq:
      return a.lo <= b.hi && b.lo <= a.hi;
  }
  return false;
}

void RelaxedHeuristic::recheck(int var, int r, double c) {
  for (std::uint32_t i = cond_of_var_begin_[var]; i < cond_of_var_begin_[var + 1]; ++i) {
    const int node = cond_of_var_[i];
    if (cost_[node] <= c) continue;
    if (satisfiable(task_.num_conditions[node - num_facts_])) {
      cost_[node] = c;
      supporter_[node] = r;
      push(c, node);
    }
  }
}

void RelaxedHeuristic::widen(int r, double c) {
  for (const auto& e : *rops_[r].num) {
    Interval& v = iv_[e.var];
    const Interval old = v;
    const Interval x = eval_interval(e.value);
    if (x.lo > x.hi) continue;
    switch (e.op) {
      case pddl::AssignOp::Assign:
        v.lo = std::min(v.lo, x.lo);
        v.hi = std::max(v.hi, x.hi);
        break;
      case pddl::AssignOp::Increase:
      case pddl::AssignOp::Decrease: {
        if (v.lo > v.hi) break;  // undefined stays undefined
        const double up = e.op == pddl::AssignOp::Increase ? x.hi : -x.lo;
        const double down = e.op == pddl::AssignOp::Increase ? x.lo : -x.hi;
        if (up > 0) v.hi = kInfinity;
        if (down < 0) v.lo = -kInfinity;
        break;
      }
      case pddl::AssignOp::ScaleUp:
      case pddl::AssignOp::ScaleDown: {
        if (v.lo > v.hi) break;
        // the factor applied, repeatable: |f| > 1 grows towards ±inf, |f| < 1 shrinks
        // towards 0, f < 0 flips the sign
        Interval f = x;
        if (e.op == pddl::AssignOp::ScaleDown) {
          if (x.lo <= 0 && x.hi >= 0) {
            f = {-kInfinity, kInfinity};
          } else {
            f = {1.0 / x.hi, 1.0 / x.lo};
          }
        }
        const double p[4] = {mul0(v.lo, f.lo), mul0(v.lo, f.hi), mul0(v.hi, f.lo),
                             mul0(v.hi, f.hi)};
        v.lo = std::min(v.lo, *std::min_element(p, p + 4));
        v.hi = std::max(v.hi, *std::max_element(p, p + 4));
        const bool grows = f.hi > 1 || f.lo < -1;
        const bool shrinks = f.lo < 1 && f.hi > -1;
        if (grows) {
          if (v.hi > 0) v.hi = kInfinity;
          if (v.lo < 0) v.lo = -kInfinity;
        }
        if (shrinks) {
          v.lo = std::min(v.lo, 0.0);
          v.hi = std::max(v.hi, 0.0);
        }
        break;
      }
    }
    if (v.lo == old.lo && v.hi == old.hi) continue;
    // relaxed operators whose numeric effects read this variable apply again with the wider
    // interval; past a few rounds the variable is widened fully (cycles such as x := y + 1,
    // y := x + 1 would otherwise never settle)
    for (std::uint32_t i = readers_begin_[e.var]; i < readers_begin_[e.var + 1]; ++i) {
      const int r2 = readers_[i];
      if (!fired_[r2]) continue;
      if (refired_[r2] >= 8) {
        for (const auto& e2 : *rops_[r2].num) {
          if (iv_[e2.var].lo == -kInfinity && iv_[e2.var].hi == kInfinity) continue;
          iv_[e2.var] = {-kInfinity, kInfinity};
          recheck(e2.var, r2, c);
        }
        continue;
      }
      ++refired_[r2];
      push(c, num_nodes_ + r2);
    }
    recheck(e.var, r, c);
  }
}

double RelaxedHeuristic::evaluate(const std::uint64_t* s) {
  ++evaluations_;
  state_ = s;
  const StateLayout& lay = tr_.layout();
  std::fill(cost_.begin(), cost_.end(), kInfinity);
  std::fill(supporter_.begin(), supporter_.end(), -1);
  if (++epoch_ == 0) {  // wrapped: no mark may look current
    std::fill(settled_.begin(), settled_.end(), 0);
    std::fill(mark_node_.begin(), mark_node_.end(), 0);
    std::fill(mark_op_.begin(), mark_op_.end(), 0);
    epoch_ = 1;
  }
  for (int o : var_cost_ops_) {
    double c = unit_ ? 1 : tr_.cost(s, o);
    if (plus_one_ && !unit_) c += 1;
    op_cost_[o] = c;
  }
  for (int r : var_cost_rops_) set_rec_cost(r, op_cost_[rops_[r].op]);
  heap_.clear();
  top_bucket_ = 0;
  in_bucket_ = false;
  goal_reached_ = false;
  if (!readers_.empty()) {
    std::fill(fired_.begin(), fired_.end(), 0);
    std::fill(refired_.begin(), refired_.end(), 0);
  }
  for (std::size_t w = 0; w < lay.fact_words(); ++w) {
    std::uint64_t bits = s[w];
    while (bits) {
      const int f = static_cast<int>(w * 64 + static_cast<std::size_t>(__builtin_ctzll(bits)));
      bits &= bits - 1;
      cost_[f] = 0;
      push(0, f);
    }
  }
  if (!task_.num_vars.empty() || !task_.num_conditions.empty()) {
    const double* vals = lay.values(s);
    for (std::size_t v = 0; v < iv_.size(); ++v) {
      iv_[v] = std::isnan(vals[v]) ? Interval{kInfinity, -kInfinity} : Interval{vals[v], vals[v]};
    }
    for (std::size_t c = 0; c < task_.num_conditions.size(); ++c) {
      if (task_.num_conditions[c].holds(vals)) {
        const int node = num_facts_ + static_cast<int>(c);
        cost_[node] = 0;
        push(0, node);
      }
    }
  }
  next_event();  // they fire as if in one settle, in id order
  for (int r : no_pre_rops_) fire<false>(rec_begin_[r], 0);
  if (fast_) {
    explore_buckets<true>();
  } else if (buckets_on_) {
    explore_buckets<false>();
  }
  while (!heap_.empty() && !goal_reached_) {
    std::pop_heap(heap_.begin(), heap_.end(), PairAfter());
    const auto [c, node] = heap_.back();
    heap_.pop_back();
    if (node >= num_nodes_) {
      widen(node - num_nodes_, c);
      continue;
    }
    settle<false>(c, node);
  }
  preferred_.clear();
  plan_ops_.clear();
  plan_level_.clear();
  if (!goal_reached_) return kInfinity;
  const ROp& g = rops_[goal_rop_];
  if (kind_ == Kind::Max || kind_ == Kind::Add) {
    double h = 0;
    for (std::uint32_t i = g.pre_begin; i < g.pre_end; ++i) {
      h = kind_ == Kind::Max ? std::max(h, cost_[pre_[i]]) : h + cost_[pre_[i]];
    }
    return h;
  }
  // h_FF: the relaxed plan of best supporters.
  double h = 0;
  stack_.clear();
  for (std::uint32_t i = g.pre_begin; i < g.pre_end; ++i) stack_.push_back(pre_[i]);
  while (!stack_.empty()) {
    const int n = stack_.back();
    stack_.pop_back();
    if (mark_node_[n] == epoch_ || cost_[n] == 0) continue;
    mark_node_[n] = epoch_;
    const int r = supporter_[n];
    const ROp& ro = rops_[r];
    if (mark_op_[ro.op] != epoch_) {
      mark_op_[ro.op] = epoch_;
      h += op_cost(ro.op);
      plan_ops_.push_back(ro.op);
      plan_level_.push_back(cost_[n]);  // when it fires (its conditional effects may differ)
    }
    for (std::uint32_t i = ro.pre_begin; i < ro.pre_end; ++i) stack_.push_back(pre_[i]);
  }
  for (int o : plan_ops_) {
    if (tr_.applicable(s, o)) preferred_.push_back(o);
  }
  std::sort(preferred_.begin(), preferred_.end());
  return h;
}

std::vector<int> RelaxedHeuristic::relaxed_plan_by_cost() const {
  std::vector<std::size_t> idx(plan_ops_.size());
  for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = i;
  std::sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) {
    return plan_level_[a] < plan_level_[b] ||
           (plan_level_[a] == plan_level_[b] && plan_ops_[a] < plan_ops_[b]);
  });
  std::vector<int> out;
  out.reserve(idx.size());
  for (std::size_t i : idx) out.push_back(plan_ops_[i]);
  return out;
}

}  // namespace asymov::symbolic
