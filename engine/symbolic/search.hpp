// Symbolic searches over a ground task: GBFS (lazy, with preferred operators), FF's enforced
// hill-climbing with GBFS fallback, A* and weighted A*, plus an anytime improvement phase and
// plan post-processing (action elimination).
//
// Everything is deterministic: ties break by insertion order, successors come in operator-id
// order, and the budgets that end phases count expansions, never seconds. The wall-clock limit
// in `Budget` only stops a run (reported as TimeLimit, or as the best plan so far when the
// anytime phase is cut short).
//
// A `Searcher` keeps its registries and heuristics between runs, so planning from many states
// of one task (the hybrid planner's symbolic heuristic, seed §5.2) reuses its memory.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "common/budget.hpp"
#include "symbolic/relaxed.hpp"
#include "symbolic/state.hpp"

namespace asymov::symbolic {

enum class Algorithm { Gbfs, Ehc, Astar, Wastar };
/// LmCut (symbolic/landmarks.hpp) is admissible like Max and much stronger; on tasks it does
/// not support (conditional effects, numeric conditions, state-dependent costs) it is h_max.
enum class HeuristicKind { FF, Add, Max, Blind, LmCut };

struct SearchOptions {
  Algorithm algorithm = Algorithm::Gbfs;
  HeuristicKind heuristic = HeuristicKind::FF;
  double weight = 3;      ///< wA*: f = g + weight * h
  bool preferred = true;  ///< GBFS / EHC: use helpful actions (h_FF only)
  /// GBFS: helpful actions are all applicable achievers of relaxed-plan subgoals (FF) rather
  /// than only the relaxed plan's applicable operators (Fast Downward).
  bool helpful_achievers = false;
  /// GBFS: a third queue of type-based exploration (random over (h, g) buckets, seeded).
  bool type_exploration = true;
  /// GBFS: a queue of the successors of novel states only, ordered by h_FF: a state is novel
  /// when it makes some fact true that no evaluated state of the same h_FF value had (novelty 1
  /// of Lipovetzky & Geffner's best-first width search, partitioned by h). It leaves large
  /// plateaus and dead-end subtrees that the relaxation does not see (tidybot p06: an object's
  /// target cell walled in, 73 885 -> 17 366 expansions). Only together with
  /// type_exploration: both are the exploration queues, and a caller that turns exploration off
  /// (the hybrid planner's short plans) gets neither.
  bool novelty = true;
  /// GBFS: landmark-count queues beside the h_FF ones, as LAMA (symbolic/landmarks.hpp).
  bool landmarks = true;
  /// GBFS: h_FF's best supporter of a fact among achievers of equal h_add cost
  /// (RelaxedHeuristic::set_supporter_ties_last). The choice changes relaxed plans and helpful
  /// actions, and the search follows chaotically; over the shared suite the last achiever
  /// takes 23.1 s of CPU against 31.4 s for the first (FD's; both runs under the same load),
  /// tidybot p06 1.1 against 5.5 s, p05 0.7 against 1.8 s, depots-numeric instance-6 0.4
  /// against 3.1 s, but depot p19 0.7 against 0.2 s and depot p06 1.3 against 1.2 s (cost 112
  /// against 66); cost sum 11 380 against 11 261. Auto: the last with the landmark queues
  /// (the satisficing default), the first without them (the hybrid planner's short plans
  /// turn landmarks off: its plans stay as they were). The improvement phases, A* and EHC
  /// always take the first.
  enum class Ties { Auto, First, Last };
  Ties supporter_ties = Ties::Auto;
  /// GBFS with landmarks, on tasks with action costs (constant: no numeric variables or
  /// conditions): the first plan's search counts every action as 1 in h_FF (lama-first's cost
  /// type "one"; the landmark counts already do) instead of cost + 1; plans, g and the
  /// improvement phases keep the real costs. Over the shared suite only transport and
  /// elevators have such costs: cost sum 11 380 -> 10 761; instructions of transport p06 4.41
  /// -> 3.55 G, p07 5.44 -> 5.70 G, p08 6.94 -> 6.64 G (README); every other instance the
  /// same search. Without landmarks (the hybrid planner's searches) h_FF keeps cost + 1.
  bool unit_cost_guidance = true;
  /// GBFS with landmarks: reasonable orderings too (symbolic/landmarks.hpp), over mutexes.
  /// Off: over the shared suite they cost more than they save (25.7 s of CPU against 20.6,
  /// both runs under the same load; probBLOCKS-17-0 34 061 expansions against 18 246, depot
  /// p06 57 208 against 22 955, probBLOCKS-8-0 2 660 against 3 861; cost sum 11 302 against
  /// 11 380; tidybot has one: 29 landmarks on p01).
  bool reasonable_orders = false;
  /// GBFS with landmarks and preferred operators: operators achieving an interesting landmark
  /// are preferred too (the union with h_FF's goes to both preferred queues, as in LAMA).
  bool landmark_preferred = true;
  /// GBFS portfolio: expansions the first configuration (relaxed-plan helpful actions) gets
  /// before the search restarts preferring all achievers (0: no portfolio, one search
  /// without restart or lookahead probe). Where the lookahead probe runs, it takes that
  /// configuration's place.
  std::uint64_t first_expansions = 30'000;
  /// GBFS portfolio with landmarks, before the configurations above: a probe with YAHSP's
  /// lookahead (Vidal 2004) from every expanded state — the relaxed plan's operators applied
  /// in order of cost wherever they are applicable, and the state they lead to evaluated and
  /// expanded beside the successors — for lookahead_probe expansions per operator of the
  /// start's relaxed plan (0: no probe). Where the relaxed plans lead the way it finds a plan
  /// in a few expansions per step (tidybot p01: 11 594 -> 520 expansions, rovers p35 10 332 ->
  /// 44, satellite p20 6 242 -> 69); where they mislead (depot's stacks) it takes longer than
  /// the search without it, and the probe's budget bounds the loss; the search preferring
  /// all achievers follows it (depot p19: 1 258 expansions after it, where the relaxed
  /// plan's applicable operators alone take 10 549). Not on tasks whose h_FF
  /// counts actions for costs (unit_cost_guidance): the lookahead is blind to costs
  /// (transport's plans cost a third more with it).
  double lookahead_probe = 20;
  /// GBFS portfolio with the lookahead probe and the supporter ties left to Auto (the
  /// satisficing default): once it has expanded race_after states without a plan, a second
  /// configuration, the same portfolio with the first achiever's ties (FD's), races it for
  /// the first plan as if started then, and the plan of the one that gets there in fewer
  /// expansions so counted is kept (the first's on a tie), then improved. Either configuration
  /// follows its ties chaotically on large plateaus, and the two rarely get stuck on the same
  /// one (depot p06: 22 013 and 9 348 expansions to a first plan; README "Race"). Deterministic:
  /// neither stops before it has expanded more than it could to win, so the outcome never depends
  /// on which thread ran faster; `threads` only changes how long it takes.
  bool race = true;
  /// The first's expansions before the second starts: tasks solved within them run one
  /// search (two searches at once slow each other down: on this project's machines each
  /// runs about a third slower).
  std::uint64_t race_after = 1000;
  /// Threads for the race: 0 = two where the hardware runs two at once, else one; 1 = one
  /// after the other (the second up to where it could still win: the same plan, later).
  int threads = 0;
  /// After the first plan of GBFS / EHC: improve it by weighted A* phases (weights 5, 3, 2,
  /// 1.5, 1) pruned by the best cost, sharing one budget of evaluations, and by action
  /// elimination. A* results are already optimal (with an admissible heuristic).
  bool improve = true;
  /// Heuristic evaluations the improvement phases may use together:
  /// clamp(improve_factor * evaluations of the first search, improve_min, improve_max).
  /// The eager phases evaluate every successor they generate, so where they help they do so
  /// early: over the shared suite no phase found a cheaper plan after its first 2 900
  /// evaluations, while 30 000 cost seconds on large tasks for nothing (rovers p35 3.4 s,
  /// tidybot p06 7 s of CPU). Hence the small cap.
  std::uint64_t improve_min = 3'000;
  double improve_factor = 1;
  std::uint64_t improve_max = 4'000;
  /// ... and at most improve_work / (ground operators) of them: an evaluation explores every
  /// operator, so on large tasks the cap above alone costs seconds (tidybot, 30 000 operators:
  /// 333 evaluations instead of 3 000; transport p08: 2.6 -> 1.3 s of CPU; the suite's cost
  /// sum 11 235 -> 11 297, reference 11 832). Counted work, so runs stay deterministic.
  double improve_work = 1e7;
  /// A*: orbit search over the task's object symmetries (symbolic/symmetry.hpp): one state
  /// per orbit, plans mapped back; the optimal cost is unchanged.
  bool symmetry = true;
  /// Memory limit for the search's own structures (bytes; 0 = none).
  std::uint64_t memory_limit = 0;
  /// GBFS without landmarks or FF's achiever-helpful actions: each state's h_FF value,
  /// helpful actions and (once expanded) applicable operators are kept between the searches
  /// of this Searcher, so a state evaluated by an earlier search is not evaluated again — the
  /// same values, so the same searches and plans. For callers that search again and again from
  /// nearby states: the hybrid planner's symbolic estimates (Hanoi P0bis, static roadmaps, its
  /// first 40 steps: 92 254 evaluations of 2 979 states). At most kept_evaluations_max states (then
  /// forgotten, all at once).
  bool keep_evaluations = false;
  std::size_t kept_evaluations_max = 200'000;
};

enum class SearchStatus {
  Solved,
  Unsolvable,
  Exhausted,
  TimeLimit,
  MemoryLimit,
  StepLimit,
  Cancelled
};

const char* to_string(SearchStatus s);
const char* to_string(Algorithm a);
const char* to_string(HeuristicKind h);

struct SearchStats {
  std::uint64_t expanded = 0;
  std::uint64_t lookaheads = 0;  ///< lazy GBFS: lookahead states evaluated
  std::uint64_t generated = 0;
  std::uint64_t evaluated = 0;
  std::uint64_t reopened = 0;
  std::uint64_t states = 0;  ///< registered, summed over phases
  double initial_h = 0;
  double search_seconds = 0;
  double first_plan_cost = 0;
  double first_plan_seconds = 0;
  int improvement_phases = 0;
  std::uint64_t peak_bytes = 0;
  /// SearchOptions::race: whether the second configuration ran, and whether its plan was
  /// kept. The counts above are then the kept configuration's (with the improvement phases),
  /// race_expansions its expansions to its plan; the other ran on until it could no longer
  /// win, how far depending on the threads' speed, and is not counted.
  bool raced = false;
  bool race_second_won = false;
  std::uint64_t race_expansions = 0;  ///< the kept configuration's expansions to its plan
};

struct SearchResult {
  SearchStatus status = SearchStatus::Exhausted;
  std::vector<int> plan;  ///< operator ids (goal operators of disjunctive goals included)
  double cost = 0;
  SearchStats stats;
};

class Searcher {
 public:
  explicit Searcher(const Transitions& tr);
  ~Searcher();
  Searcher(const Searcher&) = delete;
  Searcher& operator=(const Searcher&) = delete;

  /// Plans from the task's initial state.
  SearchResult solve(const SearchOptions& opt, Budget& budget);
  /// Plans from `start` (a packed state of this task).
  SearchResult solve_from(const std::uint64_t* start, const SearchOptions& opt, Budget& budget);

  /// Cost of `plan` from `start`, or kInfinity when some step is inapplicable.
  double plan_cost(const std::uint64_t* start, const std::vector<int>& plan) const;
  /// Whether `plan` reaches the goal from `start`.
  bool reaches_goal(const std::uint64_t* start, const std::vector<int>& plan) const;
  /// Greedy action elimination: removes operators whose removal (with the steps that then become
  /// inapplicable) still reaches the goal at a lower cost.
  std::vector<int> eliminate_redundant(const std::uint64_t* start, std::vector<int> plan) const;

  /// SearchOptions::keep_evaluations across tasks: the evaluations `from` keeps (of another
  /// task, with the same operators and cost model) taken over by this Searcher where the
  /// caller knows them to hold here. `carry(state, relaxed_plan, out)` gets each kept state of
  /// `from` and the operators of its relaxed plan; it writes the state in this task's layout
  /// into `out` and returns true when the state's h_FF value and helpful actions are the same
  /// in this task — for a task that only adds preconditions to some operators, where none of
  /// them is in that relaxed plan (a relaxed plan avoiding them is still the one of best
  /// supporters, and an unreachable goal stays unreachable). Replaces what this one kept.
  void adopt_kept(const Searcher& from,
                  const std::function<bool(const std::uint64_t*, const std::vector<int>&,
                                           std::uint64_t*)>& carry);
  /// How many evaluations this Searcher keeps (SearchOptions::keep_evaluations).
  std::size_t kept_evaluations() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace asymov::symbolic
