#include "symbolic/search.hpp"

#include "symbolic/landmarks.hpp"
#include "symbolic/symmetry.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <functional>
#include <iterator>
#include <limits>
#include <random>
#include <system_error>
#include <thread>
#include <unordered_map>
#include <utility>

namespace asymov::symbolic {

const char* to_string(SearchStatus s) {
  switch (s) {
    case SearchStatus::Solved:
      return "solved";
    case SearchStatus::Unsolvable:
      return "unsolvable";
    case SearchStatus::Exhausted:
      return "exhausted";
    case SearchStatus::TimeLimit:
      return "timeout";
    case SearchStatus::MemoryLimit:
      return "memory-limit";
    case SearchStatus::StepLimit:
      return "step-limit";
    case SearchStatus::Cancelled:
      return "cancelled";
  }
  return "?";
}

const char* to_string(Algorithm a) {
  switch (a) {
    case Algorithm::Gbfs:
      return "gbfs";
    case Algorithm::Ehc:
      return "ehc";
    case Algorithm::Astar:
      return "astar";
    case Algorithm::Wastar:
      return "wastar";
  }
  return "?";
}

const char* to_string(HeuristicKind h) {
  switch (h) {
    case HeuristicKind::FF:
      return "ff";
    case HeuristicKind::Add:
      return "add";
    case HeuristicKind::Max:
      return "max";
    case HeuristicKind::Blind:
      return "blind";
    case HeuristicKind::LmCut:
      return "lmcut";
  }
  return "?";
}

namespace {

SearchStatus from_stop(Budget::Stop s) {
  switch (s) {
    case Budget::Stop::Time:
      return SearchStatus::TimeLimit;
    case Budget::Stop::Memory:
      return SearchStatus::MemoryLimit;
    case Budget::Stop::Work:
      return SearchStatus::StepLimit;
    case Budget::Stop::Cancelled:
      return SearchStatus::Cancelled;
    case Budget::Stop::None:
      break;
  }
  return SearchStatus::Exhausted;
}

/// An entry of the lazy search's open lists: a parent state and an operator applicable in it.
struct QueueItem {
  StateId parent;
  int op;
};

/// The lazy search's h-ordered open lists: FIFO buckets indexed by the (integral) key, over
/// runs of entries. A run is one parent's successors (or preferred successors) in operator
/// order, all pushed with the parent's key, held as a range of a pool of operator ids that the
/// queues of one search share; pops come out entry by entry, in the order of a FIFO bucket
/// queue of single entries. 12 bytes per run and queue plus 4 per operator, once, instead of
/// 8 per entry and queue (satellite p20 generates 900 000 entries into three such queues).
class RunQueue {
 public:
  explicit RunQueue(const std::vector<int>& pool) : pool_(pool) {}
  bool empty() const { return size_ == 0; }
  std::size_t bytes() const { return bytes_; }
  /// Queues (parent, pool[begin]), ..., (parent, pool[end - 1]) under key h.
  void push_run(double h, StateId parent, std::uint32_t begin, std::uint32_t end) {
    if (begin == end) return;
    const std::size_t k = h >= 1e8 ? 100'000'000 : static_cast<std::size_t>(h < 0 ? 0 : h);
    if (k >= buckets_.size()) {
      buckets_.resize(k + 1);
      heads_.resize(k + 1, 0);
    }
    auto& b = buckets_[k];
    const std::size_t cap = b.capacity();
    if (cap == 0) b.reserve(kFirstRuns);
    b.push_back({parent, begin, end});
    bytes_ += (b.capacity() - cap) * sizeof(Run);
    if (k < min_) min_ = k;
    size_ += end - begin;
  }
  QueueItem pop() {
    while (heads_[min_] == buckets_[min_].size()) ++min_;
    auto& b = buckets_[min_];
    Run& r = b[heads_[min_]];
    const QueueItem it{r.parent, pool_[r.begin++]};
    if (r.begin == r.end && ++heads_[min_] == b.size()) {
      // A drained bucket keeps a small storage (the next run of that key reuses it).
      if (b.capacity() > kFirstRuns) {
        bytes_ -= b.capacity() * sizeof(Run);
        std::vector<Run>().swap(b);
      } else {
        b.clear();
      }
      heads_[min_] = 0;
    }
    --size_;
    return it;
  }

 private:
  struct Run {
    StateId parent;
    std::uint32_t begin, end;
  };
  /// A bucket's first storage, in runs (a few hundred bytes: most buckets hold a handful).
  static constexpr std::size_t kFirstRuns = 16;
  const std::vector<int>& pool_;
  std::vector<std::vector<Run>> buckets_;
  std::vector<std::size_t> heads_;
  std::size_t min_ = ~std::size_t{0};
  std::size_t size_ = 0;
  std::size_t bytes_ = 0;
};

struct EagerEntry {
  double f, h;
  std::uint64_t seq;
  double g;
  StateId id;
  bool operator>(const EagerEntry& o) const {
    if (f != o.f) return f > o.f;
    if (h != o.h) return h > o.h;
    return seq > o.seq;
  }
};

template <class T>
void heap_push(std::vector<T>& h, T e) {
  h.push_back(e);
  std::push_heap(h.begin(), h.end(), std::greater<>());
}
template <class T>
T heap_pop(std::vector<T>& h) {
  std::pop_heap(h.begin(), h.end(), std::greater<>());
  T e = h.back();
  h.pop_back();
  return e;
}

enum : std::uint8_t { kNew = 0, kOpen = 1, kClosed = 2, kDead = 3 };

/// Novelty 1 per heuristic value: the facts seen in evaluated states, one bitset per h value.
class NoveltyTable {
 public:
  explicit NoveltyTable(std::size_t fact_words) : words_(fact_words) {}
  /// Whether `s` has a fact no earlier state of value `h` had; records its facts.
  bool novel(const std::uint64_t* s, double h) {
    const std::size_t k = h >= 1e6 ? 1'000'000 : static_cast<std::size_t>(h < 0 ? 0 : h);
    auto it = index_.find(k);
    if (it == index_.end()) {
      it = index_.emplace(k, bits_.size()).first;
      bits_.resize(bits_.size() + words_, 0);
    }
    std::uint64_t* b = bits_.data() + it->second;
    bool is_new = false;
    for (std::size_t w = 0; w < words_; ++w) {
      if (s[w] & ~b[w]) {
        is_new = true;
        b[w] |= s[w];
      }
    }
    return is_new;
  }
  std::size_t bytes() const { return bits_.capacity() * 8 + index_.size() * 32; }

 private:
  std::size_t words_;
  std::unordered_map<std::size_t, std::size_t> index_;  // h value -> offset into bits_
  std::vector<std::uint64_t> bits_;
};

/// Type-based exploration (Xie, Mueller & Holte 2014): entries bucketed by (h, g) of their
/// parent; a pop takes a uniformly random bucket, then a uniformly random entry of it. It
/// escapes the plateaus and local minima where the h-ordered queues get stuck. Seeded: runs
/// stay deterministic.
class TypeQueue {
 public:
  /// `seeded`: the engine as seeded (copied: seeding a 64-bit Mersenne twister runs through
  /// its 312 words, at every search).
  explicit TypeQueue(const std::mt19937_64& seeded) : rng_(seeded) {}
  bool empty() const { return buckets_.empty(); }
  std::size_t size() const { return size_; }
  void push(double h, double g, const QueueItem& e) {
    const auto key = std::make_pair(h, g);
    auto it = index_.find(key);
    if (it == index_.end()) {
      it = index_.emplace(key, buckets_.size()).first;
      buckets_.push_back({key, {}});
    }
    buckets_[it->second].second.push_back(e);
    ++size_;
  }
  QueueItem pop() {
    const std::size_t b = std::uniform_int_distribution<std::size_t>(0, buckets_.size() - 1)(rng_);
    auto& entries = buckets_[b].second;
    const std::size_t i = std::uniform_int_distribution<std::size_t>(0, entries.size() - 1)(rng_);
    const QueueItem e = entries[i];
    entries[i] = entries.back();
    entries.pop_back();
    --size_;
    if (entries.empty()) {
      index_.erase(buckets_[b].first);
      if (b + 1 != buckets_.size()) {
        buckets_[b] = std::move(buckets_.back());
        index_[buckets_[b].first] = b;
      }
      buckets_.pop_back();
    }
    return e;
  }

 private:
  struct KeyHash {
    std::size_t operator()(const std::pair<double, double>& k) const {
      return std::hash<double>()(k.first) * 31 + std::hash<double>()(k.second);
    }
  };
  std::mt19937_64 rng_;
  std::vector<std::pair<std::pair<double, double>, std::vector<QueueItem>>> buckets_;
  std::unordered_map<std::pair<double, double>, std::size_t, KeyHash> index_;
  std::size_t size_ = 0;
};

}  // namespace

struct Searcher::Impl {
  const Transitions& tr;
  const task::GroundTask& task;
  std::size_t W;
  StateRegistry reg;
  std::vector<double> g, h;
  std::vector<StateId> parent;
  std::vector<int> pop;
  /// Lazy GBFS with lookahead: the operators that led to each lookahead state; such a state's
  /// pop is kMacro - (its index here).
  std::vector<std::vector<int>> macros;
  static constexpr int kMacro = -2;
  /// Lazy GBFS's landmarks, of the start state landmarks_start.
  std::unique_ptr<Landmarks> landmarks;
  std::vector<std::uint64_t> landmarks_start;
  bool landmarks_reasonable = false;
  std::vector<std::uint8_t> status;
  Transitions::Scratch scratch;
  std::vector<std::uint64_t> buf;
  std::vector<int> ops, pref;
  std::unique_ptr<RelaxedHeuristic> hff, hff1, hadd, hmax;
  std::unique_ptr<RelaxedHeuristic> hff_unit;  // h_FF counting every action as 1
  std::unique_ptr<LmCut> lmcut;
  std::unique_ptr<Symmetry> symmetry;
  LmCut* lc = nullptr;  // evaluates instead of the relaxed heuristic, when the search's is LM-cut
  SearchStats stats;
  std::uint64_t peak = 0;
  /// SearchOptions::race: lazy_gbfs stops (outpaced) once it has expanded more states than
  /// this, the fewest the other configuration needed for a plan so far.
  const std::atomic<std::uint64_t>* race_bound = nullptr;
  bool outpaced = false;
  /// ... and calls race_start (once) when it has expanded race_start_at states.
  std::function<void()> race_start;
  std::uint64_t race_start_at = 0;
  /// SearchOptions::keep_evaluations: the states evaluated so far by the relaxed heuristic
  /// kept_slot names (slot(); with its supporter ties), each one's h in kept_h, helpful
  /// actions kept_pref[kept_begin[id] .. kept_begin[id + 1]) and relaxed plan
  /// kept_plan[kept_plan_begin[id] .. kept_plan_begin[id + 1]) (for adopt_kept()), and its
  /// applicable operators once expanded, kept_ops[kept_ops_at[id].first ..
  /// kept_ops_at[id].second) (kUnknown: not yet). kept_last: the state evaluated last.
  StateRegistry kept;
  static constexpr std::uint32_t kUnknown = ~std::uint32_t{0};
  std::vector<std::pair<std::uint32_t, std::uint32_t>> kept_ops_at;
  std::vector<int> kept_ops;
  StateId kept_last = 0;
  int kept_slot = -1;
  bool kept_ties_last = false;
  std::vector<double> kept_h;
  std::vector<std::uint32_t> kept_begin{0}, kept_plan_begin{0};
  std::vector<int> kept_pref, kept_plan;

  explicit Impl(const Transitions& t)
      : tr(t), task(t.task()), W(t.layout().words()), reg(W), kept(W) {
    buf.resize(W);
  }

  void forget_kept() {
    kept.clear();
    kept_h.clear();
    kept_begin.assign(1, 0);
    kept_plan_begin.assign(1, 0);
    kept_pref.clear();
    kept_plan.clear();
    kept_ops_at.clear();
    kept_ops.clear();
  }
  std::size_t kept_bytes() const {
    return kept.bytes() + kept_h.capacity() * sizeof(double) +
           (kept_begin.capacity() + kept_plan_begin.capacity()) * sizeof(std::uint32_t) +
           (kept_pref.capacity() + kept_plan.capacity() + kept_ops.capacity()) * sizeof(int) +
           kept_ops_at.capacity() * sizeof(kept_ops_at[0]);
  }
  void keep_evaluation(double value, const std::vector<int>& preferred,
                       const std::vector<int>& plan) {
    kept_h.push_back(value);
    kept_pref.insert(kept_pref.end(), preferred.begin(), preferred.end());
    kept_begin.push_back(static_cast<std::uint32_t>(kept_pref.size()));
    kept_plan.insert(kept_plan.end(), plan.begin(), plan.end());
    kept_plan_begin.push_back(static_cast<std::uint32_t>(kept_plan.size()));
    kept_ops_at.emplace_back(0, kUnknown);
  }
  /// The operators applicable in kept state `id` (found once).
  void kept_applicable(StateId id, std::vector<int>& out) {
    auto& at = kept_ops_at[id];
    if (at.second == kUnknown) {
      out.clear();
      tr.applicable_ops(kept.get(id), out);
      at = {static_cast<std::uint32_t>(kept_ops.size()),
            static_cast<std::uint32_t>(kept_ops.size() + out.size())};
      kept_ops.insert(kept_ops.end(), out.begin(), out.end());
      return;
    }
    out.assign(kept_ops.begin() + at.first, kept_ops.begin() + at.second);
  }
  /// Which of the relaxed heuristics `rh` is (the same in every Searcher of tasks with the
  /// same cost model).
  int slot(const RelaxedHeuristic* rh) const {
    const RelaxedHeuristic* all[] = {hff.get(), hff1.get(), hadd.get(), hmax.get(), hff_unit.get()};
    for (int k = 0; k < 5; ++k)
      if (all[k] == rh) return k;
    return -1;
  }
  /// evaluate(rh, s) through the kept evaluations; `pref_out` gets the state's helpful actions.
  double evaluate_kept(RelaxedHeuristic* rh, const std::uint64_t* s, std::size_t max_kept,
                       std::vector<int>& pref_out) {
    if (kept.size() >= max_kept) forget_kept();
    const auto [id, fresh] = kept.insert(s);
    kept_last = id;
    if (!fresh) {
      pref_out.assign(kept_pref.begin() + kept_begin[id], kept_pref.begin() + kept_begin[id + 1]);
      return kept_h[id];
    }
    const double v = evaluate(rh, s);
    keep_evaluation(v, rh->preferred(), rh->relaxed_plan());
    pref_out.assign(rh->preferred().begin(), rh->preferred().end());
    return v;
  }

  /// h_FF with every action counted as 1 (plan length), whatever the task's costs.
  RelaxedHeuristic* unit_ff() {
    lc = nullptr;
    if (!hff_unit) {
      hff_unit = std::make_unique<RelaxedHeuristic>(tr, RelaxedHeuristic::Kind::FF, false, true);
    }
    return hff_unit.get();
  }

  /// The relaxed heuristic of kind `k` (null for blind and for LM-cut, which then evaluates).
  RelaxedHeuristic* heuristic(HeuristicKind k, bool plus_one) {
    const bool unit = task.unit_cost;
    lc = nullptr;
    switch (k) {
      case HeuristicKind::LmCut:
        if (!lmcut) lmcut = std::make_unique<LmCut>(tr);
        if (!lmcut->supported()) return heuristic(HeuristicKind::Max, false);
        lc = lmcut.get();
        return nullptr;
      case HeuristicKind::FF:
        if (plus_one && !unit) {
          if (!hff1)
            hff1 = std::make_unique<RelaxedHeuristic>(tr, RelaxedHeuristic::Kind::FF, true);
          return hff1.get();
        }
        if (!hff) hff = std::make_unique<RelaxedHeuristic>(tr, RelaxedHeuristic::Kind::FF);
        return hff.get();
      case HeuristicKind::Add:
        if (!hadd)
          hadd = std::make_unique<RelaxedHeuristic>(tr, RelaxedHeuristic::Kind::Add,
                                                    plus_one && !unit);
        return hadd.get();
      case HeuristicKind::Max:
        if (!hmax) hmax = std::make_unique<RelaxedHeuristic>(tr, RelaxedHeuristic::Kind::Max);
        return hmax.get();
      case HeuristicKind::Blind:
        return nullptr;
    }
    return nullptr;
  }

  double evaluate(RelaxedHeuristic* rh, const std::uint64_t* s) {
    ++stats.evaluated;
    if (lc) return lc->evaluate(s);
    if (!rh) return tr.is_goal(s) ? 0 : (task.unit_cost ? 1 : 0);
    return rh->evaluate(s);
  }

  void reset() {
    reg.clear();
    g.clear();
    h.clear();
    parent.clear();
    pop.clear();
    status.clear();
  }

  StateId add_state(const std::uint64_t* s, bool& is_new) {
    auto [id, fresh] = reg.insert(s);
    is_new = fresh;
    if (fresh) {
      g.push_back(kInfinity);
      h.push_back(0);
      parent.push_back(kNoState);
      pop.push_back(-1);
      status.push_back(kNew);
      ++stats.states;
    }
    return id;
  }

  std::uint64_t bytes(std::size_t open_entries, std::size_t entry_size) {
    const std::uint64_t b = reg.bytes() + g.capacity() * 8 + h.capacity() * 8 +
                            parent.capacity() * 4 + pop.capacity() * 4 + status.capacity() +
                            open_entries * entry_size;
    peak = std::max(peak, b);
    return b;
  }

  std::vector<int> extract(StateId id) const {
    std::vector<int> plan;
    while (parent[id] != kNoState) {
      if (pop[id] <= kMacro) {  // a lookahead's operators, last first
        const std::vector<int>& seq = macros[static_cast<std::size_t>(kMacro - pop[id])];
        plan.insert(plan.end(), seq.rbegin(), seq.rend());
      } else {
        plan.push_back(pop[id]);
      }
      id = parent[id];
    }
    std::reverse(plan.begin(), plan.end());
    return plan;
  }

  // ----------------------------------------------------------------------------- lazy GBFS
  /// Whether lazy GBFS counts actions in h_FF for costs (SearchOptions::unit_cost_guidance).
  bool unit_cost_guided(const SearchOptions& opt) const {
    return opt.unit_cost_guidance && opt.landmarks && opt.heuristic == HeuristicKind::FF &&
           !task.unit_cost && task.num_vars.empty() && task.num_conditions.empty();
  }

  /// With `probe_per_step` > 0: YAHSP's lookahead from every expanded state (Vidal 2004: the
  /// relaxed plan's operators applied, in order of cost, wherever they are applicable, and the
  /// state they lead to evaluated and expanded as a successor), for at most probe_per_step
  /// expansions per operator of the start's relaxed plan (max_expansions is then ignored).
  SearchResult lazy_gbfs(const std::uint64_t* start, const SearchOptions& opt, Budget& budget,
                         std::uint64_t max_expansions = ~std::uint64_t{0},
                         double probe_per_step = 0) {
    SearchResult res;
    const std::uint64_t expanded0 = stats.expanded;
    reset();
    // With landmarks (the satisficing default) on a task with constant action costs, h_FF
    // counts actions, as lama-first's cost type "one" (SearchOptions::unit_cost_guidance).
    const bool unit_guided = unit_cost_guided(opt);
    RelaxedHeuristic* rh = unit_guided ? unit_ff() : heuristic(opt.heuristic, true);
    const bool use_pref = opt.preferred && rh && rh->kind() == RelaxedHeuristic::Kind::FF;
    // LAMA's second heuristic: landmark counts, in queues of their own.
    const Landmarks* lms = nullptr;
    if (opt.landmarks && rh) {
      // Found once per start (the portfolio's searches share them).
      if (!landmarks || landmarks_reasonable != opt.reasonable_orders ||
          !std::equal(start, start + W, landmarks_start.begin())) {
        landmarks = std::make_unique<Landmarks>(tr, start, 20000, opt.reasonable_orders);
        landmarks_start.assign(start, start + W);
        landmarks_reasonable = opt.reasonable_orders;
      }
      if (landmarks->size() > 0) lms = landmarks.get();
    }
    if (rh) {
      const bool last = opt.supporter_ties == SearchOptions::Ties::Last ||
                        (opt.supporter_ties == SearchOptions::Ties::Auto && lms);
      rh->set_supporter_ties_last(last);
    }
    const std::size_t LW = lms ? lms->words() : 0;
    std::vector<std::uint64_t> acc;
    std::vector<int> lpref, merged;
    std::vector<double> hl;
    // The kept evaluations (SearchOptions::keep_evaluations), and the helpful actions of the
    // state evaluated last (which is the next one expanded).
    const bool keep = opt.keep_evaluations && rh && !lms && !opt.helpful_achievers;
    if (keep && (kept_slot != slot(rh) ||
                 kept_ties_last != (opt.supporter_ties == SearchOptions::Ties::Last))) {
      forget_kept();
      kept_slot = slot(rh);
      kept_ties_last = opt.supporter_ties == SearchOptions::Ties::Last;
    }
    std::vector<int> last_pref;
    auto eval = [&](const std::uint64_t* s) {
      return keep ? evaluate_kept(rh, s, opt.kept_evaluations_max, last_pref) : evaluate(rh, s);
    };
    bool fresh;
    const StateId s0 = add_state(start, fresh);
    g[s0] = 0;
    h[s0] = eval(start);
    stats.initial_h = h[s0];
    if (h[s0] == kInfinity) {
      res.status = SearchStatus::Unsolvable;
      return res;
    }
    const bool lookahead = probe_per_step > 0 && use_pref && !keep && !opt.helpful_achievers;
    if (lookahead)
      max_expansions = static_cast<std::uint64_t>(
          std::ceil(probe_per_step *
                    static_cast<double>(std::max<std::size_t>(rh->relaxed_plan().size(), 1))));
    macros.clear();
    std::vector<std::uint64_t> ahead(lookahead ? W : 0);
    std::vector<int> ahead_ops;
    if (lms) {
      acc.resize(LW);
      lms->accept(nullptr, start, acc.data());
      hl.push_back(lms->count(start, acc.data()));
    }
    // Queues: 0 h_FF, 1 h_FF preferred, 2 landmarks, 3 landmarks preferred, 4 successors of
    // novel states (by h_FF), 5 type-based.
    std::vector<int> pool;  // the operators of every run (RunQueue), in push order
    RunQueue open[5] = {RunQueue(pool), RunQueue(pool), RunQueue(pool), RunQueue(pool),
                        RunQueue(pool)};
    static const std::mt19937_64 kTypeSeed(0x5eed);
    TypeQueue typed(kTypeSeed);
    int prio[6] = {0, 0, 0, 0, 0, 0};
    const bool use_novelty = opt.novelty && opt.type_exploration;
    NoveltyTable novelty(tr.layout().fact_words());
    std::vector<std::uint8_t> novel;  // per state
    if (use_novelty) novel.push_back(novelty.novel(start, h[s0]));
    double best_h = h[s0], best_l = lms ? hl[s0] : 0;
    auto expand = [&](StateId id) {
      status[id] = kClosed;
      ++stats.expanded;
      if (keep) {
        kept_applicable(kept_last, ops);  // id is the state evaluated last
      } else {
        ops.clear();
        tr.applicable_ops(reg.get(id), ops);
      }
      if (use_pref && opt.helpful_achievers) {
        // FF's helpful actions: applicable operators adding a relaxed-plan subgoal
        pref.clear();
        for (int o : ops) {
          const auto& op = task.ops[o];
          bool helpful = false;
          for (int f : op.add) helpful = helpful || rh->is_subgoal(f);
          for (const auto& ce : op.cond) {
            for (int f : ce.add) helpful = helpful || rh->is_subgoal(f);
          }
          if (helpful) pref.push_back(o);
        }
      } else if (use_pref && keep) {
        pref.swap(last_pref);  // the next evaluation writes last_pref afresh
      } else if (use_pref) {
        pref.assign(rh->preferred().begin(), rh->preferred().end());
      }
      if (use_pref && lms && opt.landmark_preferred) {
        // LAMA: preferred by either heuristic, in both preferred queues
        lms->preferred(task, reg.get(id), acc.data() + std::size_t{id} * LW, ops, lpref);
        merged.clear();
        std::set_union(pref.begin(), pref.end(), lpref.begin(), lpref.end(),
                       std::back_inserter(merged));
        pref.swap(merged);
      }
      const bool is_novel = use_novelty && novel[id];
      const auto b0 = static_cast<std::uint32_t>(pool.size());
      pool.insert(pool.end(), ops.begin(), ops.end());
      const auto b1 = static_cast<std::uint32_t>(pool.size());
      open[0].push_run(h[id], id, b0, b1);
      if (is_novel) open[4].push_run(h[id], id, b0, b1);
      if (lms) open[2].push_run(hl[id], id, b0, b1);
      if (opt.type_exploration) {
        for (int o : ops) typed.push(h[id], g[id], {id, o});
      }
      stats.generated += ops.size();
      if (use_pref && !pref.empty()) {
        pool.insert(pool.end(), pref.begin(), pref.end());
        const auto p1 = static_cast<std::uint32_t>(pool.size());
        open[1].push_run(h[id], id, b1, p1);
        if (lms) open[3].push_run(hl[id], id, b1, p1);
      }
    };
    // A state just registered (g, parent and pop set): evaluated, then closed as a goal (true:
    // `res` holds the plan), as a dead end, or expanded.
    auto admit = [&](StateId id, const std::uint64_t* s) {
      h[id] = eval(s);
      if (lms) {
        acc.resize((std::size_t{id} + 1) * LW);
        lms->accept(acc.data() + std::size_t{parent[id]} * LW, s,
                    acc.data() + std::size_t{id} * LW);
        hl.push_back(lms->count(s, acc.data() + std::size_t{id} * LW));
      }
      if (use_novelty) novel.push_back(h[id] != kInfinity && novelty.novel(s, h[id]));
      if (h[id] == kInfinity) {
        status[id] = kDead;
        return false;
      }
      if (tr.is_goal(s)) {
        res.status = SearchStatus::Solved;
        res.plan = extract(id);
        res.cost = g[id];
        return true;
      }
      bool progress = false;
      if (h[id] < best_h) {
        best_h = h[id];
        progress = true;
      }
      if (lms && hl[id] < best_l) {
        best_l = hl[id];
        progress = true;
      }
      if (progress && use_pref) {
        prio[1] -= 1000;  // boost the preferred queues on progress
        prio[3] -= 1000;
      }
      expand(id);
      return false;
    };
    // YAHSP's lookahead from `id`, just expanded (its relaxed plan is the heuristic's last):
    // the state it leads to is admitted as a successor. True: `res` holds the plan.
    auto look_ahead = [&](StateId id) {
      ahead_ops = rh->relaxed_plan_by_cost();
      std::copy_n(reg.get(id), W, ahead.begin());
      std::vector<int> seq;
      double cost = 0;
      for (bool applied = true; applied;) {
        applied = false;
        for (int& o : ahead_ops) {
          if (o < 0 || !tr.applicable(ahead.data(), o)) continue;
          cost += tr.cost(ahead.data(), o);
          tr.apply(ahead.data(), o, buf.data(), scratch);
          std::copy_n(buf.data(), W, ahead.begin());
          seq.push_back(o);
          o = -1;
          applied = true;
        }
      }
      if (seq.size() < 2) return false;  // a successor the queues hold already
      bool is_new;
      const StateId la = add_state(ahead.data(), is_new);
      if (!is_new) return false;
      ++stats.lookaheads;
      g[la] = g[id] + cost;
      parent[la] = id;
      pop[la] = kMacro - static_cast<int>(macros.size());
      macros.push_back(std::move(seq));
      return admit(la, ahead.data());
    };
    if (tr.is_goal(start)) {
      res.status = SearchStatus::Solved;
      return res;
    }
    expand(s0);
    if (lookahead && look_ahead(s0)) return res;
    while (true) {
      const std::size_t queue_bytes = open[0].bytes() + open[1].bytes() + open[2].bytes() +
                                      open[3].bytes() + open[4].bytes() +
                                      pool.capacity() * sizeof(int) + novelty.bytes() +
                                      novel.capacity() + typed.size() * 2 * sizeof(QueueItem);
      const Budget::Stop stop = budget.check(
          1, bytes(0, 0) + queue_bytes + acc.capacity() * 8 + (keep ? kept_bytes() : 0));
      if (stop != Budget::Stop::None) {
        res.status = from_stop(stop);
        return res;
      }
      if (stats.expanded - expanded0 >= max_expansions) {
        res.status = SearchStatus::StepLimit;
        return res;
      }
      if (race_start && stats.expanded >= race_start_at) std::exchange(race_start, nullptr)();
      if (race_bound && stats.expanded > race_bound->load(std::memory_order_relaxed)) {
        outpaced = true;
        res.status = SearchStatus::StepLimit;
        return res;
      }
      // Alternate between the non-empty queues: the one popped least often goes next (the
      // preferred queues' counts drop by 1000 whenever a heuristic improves).
      int q = -1;
      for (int k = 0; k < 6; ++k) {
        const bool nonempty = k == 5 ? !typed.empty() : !open[k].empty();
        if (nonempty && (q < 0 || prio[k] < prio[q])) q = k;
      }
      if (q < 0) {
        res.status = SearchStatus::Exhausted;
        return res;
      }
      ++prio[q];
      const QueueItem e = q == 5 ? typed.pop() : open[q].pop();
      tr.apply(reg.get(e.parent), e.op, buf.data(), scratch);
      const double ng = g[e.parent] + tr.cost(reg.get(e.parent), e.op);
      const StateId id = add_state(buf.data(), fresh);
      if (!fresh) continue;  // lazy search: registered states are closed or dead
      g[id] = ng;
      parent[id] = e.parent;
      pop[id] = e.op;
      if (admit(id, buf.data())) return res;
      if (lookahead && status[id] == kClosed && look_ahead(id)) return res;
    }
  }

  // ------------------------------------------------------------------- eager A* / wA*
  /// f = g + w * h. States with g + (admissible ? h : 0) >= bound are pruned.
  /// With `orbit` (and object symmetries in the task, symbolic/symmetry.hpp) the registry
  /// holds one representative per orbit and the plan is mapped back to real operators.
  SearchResult eager(const std::uint64_t* start, HeuristicKind hk, bool plus_one, double w,
                     double bound, std::uint64_t max_evaluations, Budget& budget,
                     bool orbit = false) {
    SearchResult res;
    reset();
    RelaxedHeuristic* rh = heuristic(hk, plus_one);
    if (rh) rh->set_supporter_ties_last(false);
    const bool admissible =
        hk == HeuristicKind::Max || hk == HeuristicKind::Blind || hk == HeuristicKind::LmCut;
    Symmetry* sym = nullptr;
    if (orbit) {
      if (!symmetry) symmetry = std::make_unique<Symmetry>(tr);
      if (symmetry->active()) sym = symmetry.get();
    }
    std::vector<std::uint64_t> rep(sym ? W : 0);
    auto canonical = [&](const std::uint64_t* s) -> const std::uint64_t* {
      if (!sym) return s;
      sym->canonicalize(s, rep.data());
      return rep.data();
    };
    bool fresh;
    const std::uint64_t* start_rep = canonical(start);
    const StateId s0 = add_state(start_rep, fresh);
    g[s0] = 0;
    h[s0] = evaluate(rh, start_rep);
    stats.initial_h = h[s0];
    if (h[s0] == kInfinity) {
      res.status = SearchStatus::Unsolvable;
      return res;
    }
    std::vector<EagerEntry> open;
    std::uint64_t seq = 0;
    heap_push(open, EagerEntry{w * h[s0], h[s0], seq++, 0.0, s0});
    status[s0] = kOpen;
    const std::uint64_t evals0 = stats.evaluated;
    while (!open.empty()) {
      const Budget::Stop stop = budget.check(1, bytes(open.size(), sizeof(EagerEntry)));
      if (stop != Budget::Stop::None) {
        res.status = from_stop(stop);
        return res;
      }
      if (stats.evaluated - evals0 >= max_evaluations) {
        res.status = SearchStatus::StepLimit;
        return res;
      }
      const EagerEntry e = heap_pop(open);
      const StateId id = e.id;
      if (e.g != g[id] || status[id] == kClosed) continue;  // stale
      const std::uint64_t* s = reg.get(id);
      if (tr.is_goal(s)) {
        res.status = SearchStatus::Solved;
        res.plan = extract(id);
        res.cost = g[id];
        if (sym) res.plan = sym->real_plan(start, res.plan);
        return res;
      }
      status[id] = kClosed;
      ++stats.expanded;
      ops.clear();
      tr.applicable_ops(s, ops);
      for (int o : ops) {
        s = reg.get(id);  // the registry may have grown
        tr.apply(s, o, buf.data(), scratch);
        const double ng = g[id] + tr.cost(s, o);
        ++stats.generated;
        if (ng >= bound) continue;
        const std::uint64_t* succ = canonical(buf.data());
        const StateId sid = add_state(succ, fresh);
        if (fresh) {
          h[sid] = evaluate(rh, succ);
          if (h[sid] == kInfinity) {
            status[sid] = kDead;
            continue;
          }
        } else {
          if (status[sid] == kDead || ng >= g[sid]) continue;
          if (status[sid] == kClosed) ++stats.reopened;
        }
        if (admissible && ng + h[sid] >= bound) continue;
        g[sid] = ng;
        parent[sid] = id;
        pop[sid] = o;
        status[sid] = kOpen;
        heap_push(open, EagerEntry{ng + w * h[sid], h[sid], seq++, ng, sid});
      }
    }
    res.status = SearchStatus::Exhausted;
    return res;
  }

  // ------------------------------------------------------------------------------ EHC
  SearchResult ehc(const std::uint64_t* start, const SearchOptions& opt, Budget& budget) {
    SearchResult res;
    reset();
    RelaxedHeuristic* rh = heuristic(HeuristicKind::FF, true);
    rh->set_supporter_ties_last(false);
    bool fresh;
    StateId cur = add_state(start, fresh);
    g[cur] = 0;
    double hcur = evaluate(rh, start);
    stats.initial_h = hcur;
    if (hcur == kInfinity) {
      res.status = SearchStatus::Unsolvable;
      return res;
    }
    std::vector<int> cur_pref(rh->preferred().begin(), rh->preferred().end());
    std::vector<int> plan;
    std::vector<std::uint32_t> visited;
    std::uint32_t epoch = 0;
    std::vector<StateId> queue;
    std::vector<std::uint32_t> pref_begin, pref_end;
    std::vector<int> pref_pool;
    while (!tr.is_goal(reg.get(cur))) {
      ++epoch;
      queue.clear();
      pref_pool.clear();
      auto remember_pref = [&](StateId id, const std::vector<int>& p) {
        if (pref_begin.size() <= id) {
          pref_begin.resize(id + 1, 0);
          pref_end.resize(id + 1, 0);
        }
        pref_begin[id] = static_cast<std::uint32_t>(pref_pool.size());
        pref_pool.insert(pref_pool.end(), p.begin(), p.end());
        pref_end[id] = static_cast<std::uint32_t>(pref_pool.size());
      };
      auto visit = [&](StateId id) {
        if (visited.size() <= id) visited.resize(id + 1, 0);
        visited[id] = epoch;
      };
      visit(cur);
      remember_pref(cur, cur_pref);
      queue.push_back(cur);
      StateId found = kNoState;
      for (std::size_t qi = 0; qi < queue.size() && found == kNoState; ++qi) {
        const StateId sid = queue[qi];
        const Budget::Stop stop = budget.check(1, bytes(queue.size() + pref_pool.size(), 4));
        if (stop != Budget::Stop::None) {
          res.status = from_stop(stop);
          return res;
        }
        ++stats.expanded;
        ops.clear();
        if (opt.preferred) {
          ops.assign(pref_pool.begin() + pref_begin[sid], pref_pool.begin() + pref_end[sid]);
        } else {
          tr.applicable_ops(reg.get(sid), ops);
        }
        for (int o : ops) {
          const std::uint64_t* s = reg.get(sid);
          tr.apply(s, o, buf.data(), scratch);
          ++stats.generated;
          const double ng = g[sid] + tr.cost(s, o);
          const StateId nid = add_state(buf.data(), fresh);
          if (nid < visited.size() && visited[nid] == epoch) continue;
          visit(nid);
          if (!fresh && status[nid] == kDead) continue;
          parent[nid] = sid;
          pop[nid] = o;
          g[nid] = ng;
          const double hv = evaluate(rh, buf.data());
          if (hv == kInfinity) {
            status[nid] = kDead;
            continue;
          }
          if (hv < hcur) {
            found = nid;
            hcur = hv;
            cur_pref.assign(rh->preferred().begin(), rh->preferred().end());
            break;
          }
          remember_pref(nid, rh->preferred());
          queue.push_back(nid);
        }
      }
      if (found == kNoState) {
        // FF's fallback: complete best-first search from the start.
        SearchOptions o2 = opt;
        o2.algorithm = Algorithm::Gbfs;
        return lazy_gbfs(start, o2, budget);
      }
      std::vector<int> seg;
      for (StateId x = found; x != cur; x = parent[x]) seg.push_back(pop[x]);
      plan.insert(plan.end(), seg.rbegin(), seg.rend());
      cur = found;
    }
    res.status = SearchStatus::Solved;
    res.plan = std::move(plan);
    return res;
  }

  double plan_cost(const std::uint64_t* start, const std::vector<int>& plan) {
    std::vector<std::uint64_t> a(start, start + W), b(W);
    double c = 0;
    for (int o : plan) {
      if (!tr.applicable(a.data(), o)) return kInfinity;
      c += tr.cost(a.data(), o);
      tr.apply(a.data(), o, b.data(), scratch);
      a.swap(b);
    }
    return c;
  }

  bool reaches(const std::uint64_t* start, const std::vector<int>& plan) {
    std::vector<std::uint64_t> a(start, start + W), b(W);
    for (int o : plan) {
      if (!tr.applicable(a.data(), o)) return false;
      tr.apply(a.data(), o, b.data(), scratch);
      a.swap(b);
    }
    return tr.is_goal(a.data());
  }

  std::vector<int> eliminate(const std::uint64_t* start, std::vector<int> plan) {
    double best = plan_cost(start, plan);
    std::vector<std::uint64_t> a(W), b(W);
    std::vector<int> cand;
    for (std::size_t i = 0; i < plan.size();) {
      // skip step i, then keep every later step that is still applicable
      cand.assign(plan.begin(), plan.begin() + static_cast<std::ptrdiff_t>(i));
      a.assign(start, start + W);
      for (std::size_t k = 0; k < i; ++k) {
        tr.apply(a.data(), plan[k], b.data(), scratch);
        a.swap(b);
      }
      double c = plan_cost(start, cand);
      for (std::size_t k = i + 1; k < plan.size(); ++k) {
        if (!tr.applicable(a.data(), plan[k])) continue;
        c += tr.cost(a.data(), plan[k]);
        tr.apply(a.data(), plan[k], b.data(), scratch);
        a.swap(b);
        cand.push_back(plan[k]);
      }
      if (tr.is_goal(a.data()) && (c < best || (c == best && cand.size() < plan.size()))) {
        plan = cand;
        best = c;
      } else {
        ++i;
      }
    }
    return plan;
  }

  /// The GBFS portfolio starts with the lookahead probe.
  bool probing(const SearchOptions& opt) const {
    return opt.lookahead_probe > 0 && opt.landmarks && opt.preferred &&
           opt.heuristic == HeuristicKind::FF && !unit_cost_guided(opt);
  }

  /// The GBFS portfolio's first plan, all with landmark and h_FF queues: a short probe with
  /// lookahead (SearchOptions::lookahead_probe) or, where there is none, the relaxed plan's
  /// applicable operators preferred (few, sharp) for a while; then, with no limit, every
  /// applicable achiever of a relaxed-plan subgoal (FF's wider helpful actions, which escape
  /// plateaus such as depot's). Each starts afresh but for the landmarks.
  SearchResult portfolio(const std::uint64_t* start, const SearchOptions& opt, Budget& budget) {
    SearchResult res;
    outpaced = false;
    if (probing(opt)) {
      // (A lookahead applies every relaxed-plan operator it can, some of them for nothing:
      // its plans lose their needless steps at once.) The probe follows the relaxed plans
      // already: when it runs out they mislead, and following them without the lookahead
      // does no better (depot p19 10 549 expansions after it, 1 258 with the helpful
      // achievers at once).
      res = lazy_gbfs(start, opt, budget, 0, opt.lookahead_probe);
      if (res.status == SearchStatus::Solved) res.plan = eliminate(start, std::move(res.plan));
    } else {
      res = lazy_gbfs(start, opt, budget, opt.first_expansions);
    }
    if (res.status == SearchStatus::StepLimit && !outpaced &&
        budget.stopped() == Budget::Stop::None) {
      SearchOptions o2 = opt;
      o2.helpful_achievers = true;
      res = lazy_gbfs(start, o2, budget);
    }
    return res;
  }

  /// SearchOptions::race: this Impl runs the portfolio as configured and, once it has expanded
  /// opt.race_after states without a plan, a second one runs the same portfolio with the first
  /// achiever's ties, as if started then: the second's plan is kept when race_after plus its
  /// expansions are fewer than the first's (the first is kept on a tie), and its
  /// configuration's counts become this one's. Neither stops before it has expanded more than
  /// it could to win, so the outcome does not depend on the threads' speed; with one thread
  /// the second runs after the first, up to where it could still win. The memory limit is
  /// shared out once the second starts: each gets half.
  SearchResult race(const std::uint64_t* start, const SearchOptions& opt, Budget& budget) {
    constexpr std::uint64_t kNone = std::numeric_limits<std::uint64_t>::max();
    auto lower = [](std::atomic<std::uint64_t>& a, std::uint64_t v) {
      std::uint64_t cur = a.load();
      while (v < cur && !a.compare_exchange_weak(cur, v)) {
      }
    };
    Impl other(tr);
    SearchOptions second = opt;
    second.supporter_ties = SearchOptions::Ties::First;
    const std::uint64_t lag = opt.race_after;
    // Each its own copy of the budget (the same deadline, cancel flag and work left; half the
    // memory limit once both run); the caller's is charged the kept one's work afterwards,
    // which is the same on every run, not the other's, which depends on how far it got before
    // it stopped.
    Budget budget1 = budget, budget2 = budget;
    const std::uint64_t limit = budget.memory_limit();
    if (limit != kNone) budget2.set_memory_limit_bytes(limit / 2);
    // Each stops once past what could still win: the first past lag + the second's count at
    // its plan, the second past the first's count at its plan - lag.
    std::atomic<std::uint64_t> bound_first{kNone}, bound_second{kNone};
    SearchResult mine, theirs;
    std::uint64_t mine_at = 0, theirs_at = 0;
    const bool two = opt.threads == 0 ? std::thread::hardware_concurrency() >= 2 : opt.threads >= 2;
    bool started = false;
    std::thread t;
    std::exception_ptr failed;
    auto run_second = [&] {
      other.race_bound = &bound_second;
      theirs = other.portfolio(start, second, budget2);
      other.race_bound = nullptr;
      if (theirs.status != SearchStatus::Solved) return;
      theirs_at = other.stats.expanded;
      lower(bound_first, lag + theirs_at);
    };
    race_start_at = lag;
    race_start = [&] {  // (on the first's thread)
      started = true;
      if (limit != kNone) budget1.set_memory_limit_bytes(limit / 2);
      if (!two) return;
      try {
        t = std::thread([&] {
          try {
            run_second();
          } catch (...) {
            failed = std::current_exception();
            bound_first.store(0);  // stops the first too
          }
        });
      } catch (const std::system_error&) {
        // no thread to be had: the second runs after the first
      }
    };
    race_bound = &bound_first;
    try {
      mine = portfolio(start, opt, budget1);
    } catch (...) {
      race_bound = nullptr;
      race_start = nullptr;
      bound_second.store(0);
      if (t.joinable()) t.join();
      throw;
    }
    race_bound = nullptr;
    race_start = nullptr;
    if (mine.status == SearchStatus::Solved) {
      mine_at = stats.expanded;  // at least lag where the second started
      if (started) lower(bound_second, mine_at - std::min(mine_at, lag));
    }
    if (t.joinable()) {
      t.join();
    } else if (started) {
      run_second();  // one thread
    }
    if (failed) std::rethrow_exception(failed);
    const bool first_ok = mine.status == SearchStatus::Solved;
    const bool second_won = started && theirs.status == SearchStatus::Solved &&
                            (!first_ok || lag + theirs_at < mine_at);
    budget.check((second_won ? budget2 : budget1).work() - budget.work());
    budget.check_now();  // a deadline or cancel that stopped them stops the caller's too
    peak = std::max(peak, other.peak);
    if (second_won) {
      stats = other.stats;
      mine = std::move(theirs);
    }
    stats.raced = started;
    stats.race_second_won = second_won;
    stats.race_expansions = second_won ? theirs_at : first_ok ? mine_at : 0;
    return mine;
  }

  SearchResult run(const std::uint64_t* start, const SearchOptions& opt, Budget& budget) {
    stats = SearchStats{};
    peak = 0;
    const auto t0 = std::chrono::steady_clock::now();
    if (opt.memory_limit) budget.set_memory_limit_bytes(opt.memory_limit);
    auto seconds = [&] {
      return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    };
    SearchResult res;
    switch (opt.algorithm) {
      case Algorithm::Gbfs:
        if (opt.first_expansions > 0 && !opt.helpful_achievers) {
          res = probing(opt) && opt.race && opt.supporter_ties == SearchOptions::Ties::Auto
                    ? race(start, opt, budget)
                    : portfolio(start, opt, budget);
        } else {
          res = lazy_gbfs(start, opt, budget);
        }
        break;
      case Algorithm::Ehc:
        res = opt.heuristic == HeuristicKind::FF ? ehc(start, opt, budget)
                                                 : lazy_gbfs(start, opt, budget);
        break;
      case Algorithm::Astar:
        res = eager(start, opt.heuristic, false, 1.0, kInfinity, ~std::uint64_t{0}, budget,
                    opt.symmetry);
        break;
      case Algorithm::Wastar:
        res = eager(start, opt.heuristic, false, opt.weight, kInfinity, ~std::uint64_t{0}, budget);
        break;
    }
    if (res.status == SearchStatus::Solved) {
      res.cost = plan_cost(start, res.plan);
      stats.first_plan_cost = res.cost;
      stats.first_plan_seconds = seconds();
    }
    const bool anytime =
        opt.improve && (opt.algorithm == Algorithm::Gbfs || opt.algorithm == Algorithm::Ehc);
    if (res.status == SearchStatus::Solved && anytime) {
      res.plan = eliminate(start, std::move(res.plan));
      res.cost = plan_cost(start, res.plan);
      // One pool of heuristic evaluations, proportional to the first search's, shared by the
      // phases in order: cheap tasks get a thorough improvement, hard ones a short one.
      const std::uint64_t first = stats.evaluated;
      std::uint64_t pool =
          static_cast<std::uint64_t>(opt.improve_factor * static_cast<double>(first));
      pool = std::clamp(pool, opt.improve_min, std::max(opt.improve_min, opt.improve_max));
      const double num_ops = static_cast<double>(std::max<std::size_t>(1, task.ops.size()));
      const double work_pool = std::max(0.0, opt.improve_work / num_ops);
      if (work_pool < static_cast<double>(pool)) pool = static_cast<std::uint64_t>(work_pool);
      const HeuristicKind hk = opt.heuristic;
      for (double w : {5.0, 3.0, 2.0, 1.5, 1.0}) {
        if (res.cost <= 0 || pool == 0) break;
        ++stats.improvement_phases;
        const std::uint64_t before = stats.evaluated;
        SearchResult r = eager(start, hk, false, w, res.cost, pool, budget);
        pool -= std::min(pool, stats.evaluated - before);
        if (r.status == SearchStatus::Solved) {
          std::vector<int> p = eliminate(start, std::move(r.plan));
          const double c = plan_cost(start, p);
          if (c < res.cost) {
            res.plan = std::move(p);
            res.cost = c;
          }
        } else if (r.status == SearchStatus::Exhausted) {
          break;  // nothing cheaper than the incumbent exists
        } else if (r.status != SearchStatus::StepLimit) {
          break;  // time, memory or cancel: keep the best plan so far
        }
      }
    }
    stats.search_seconds = seconds();
    stats.peak_bytes = peak;
    res.stats = stats;
    return res;
  }
};

Searcher::Searcher(const Transitions& tr) : impl_(std::make_unique<Impl>(tr)) {}
Searcher::~Searcher() = default;

void Searcher::adopt_kept(const Searcher& from,
                          const std::function<bool(const std::uint64_t*, const std::vector<int>&,
                                                   std::uint64_t*)>& carry) {
  Impl& to = *impl_;
  const Impl& fr = *from.impl_;
  to.forget_kept();
  to.kept_slot = fr.kept_slot;
  to.kept_ties_last = fr.kept_ties_last;
  std::vector<std::uint64_t> out(to.W);
  std::vector<int> plan, pref;
  for (StateId id = 0; id < fr.kept.size(); ++id) {
    plan.assign(fr.kept_plan.begin() + fr.kept_plan_begin[id],
                fr.kept_plan.begin() + fr.kept_plan_begin[id + 1]);
    std::fill(out.begin(), out.end(), 0);
    if (!carry(fr.kept.get(id), plan, out.data())) continue;
    if (!to.kept.insert(out.data()).second) continue;
    pref.assign(fr.kept_pref.begin() + fr.kept_begin[id],
                fr.kept_pref.begin() + fr.kept_begin[id + 1]);
    to.keep_evaluation(fr.kept_h[id], pref, plan);
  }
}

std::size_t Searcher::kept_evaluations() const {
  return impl_->kept.size();
}

SearchResult Searcher::solve(const SearchOptions& opt, Budget& budget) {
  std::vector<std::uint64_t> s0;
  impl_->tr.initial_state(s0);
  return impl_->run(s0.data(), opt, budget);
}

SearchResult Searcher::solve_from(const std::uint64_t* start, const SearchOptions& opt,
                                  Budget& budget) {
  return impl_->run(start, opt, budget);
}

double Searcher::plan_cost(const std::uint64_t* start, const std::vector<int>& plan) const {
  return impl_->plan_cost(start, plan);
}

bool Searcher::reaches_goal(const std::uint64_t* start, const std::vector<int>& plan) const {
  return impl_->reaches(start, plan);
}

std::vector<int> Searcher::eliminate_redundant(const std::uint64_t* start,
                                               std::vector<int> plan) const {
  return impl_->eliminate(start, std::move(plan));
}

}  // namespace asymov::symbolic
