// Structural object symmetries of a ground STRIPS task, for orbit search in optimal search.
//
// Two objects a, b are interchangeable when the transposition (a b), applied to every fact and
// operator name, maps the task onto itself: every fact to a fact, the goal onto the goal, and
// every operator onto an operator of the same cost whose preconditions, adds and deletes are
// the mapped ones. This is checked on the ground task itself (not guessed from the PDDL), so
// such a transposition is an automorphism of the transition system: it maps applicable
// operators to applicable ones, successors to successors, goal states to goal states, and
// preserves every path's cost. Objects are grouped into classes (candidates with the same
// occurrence profile are tested against each class's first member); the transpositions of a
// class generate all its permutations, so any permutation of objects within classes is an
// automorphism too. Gripper's balls form a class, and so do its two grippers.
//
// Orbit search: A* stores, instead of a state s, a representative σ(s) for some such
// permutation σ. Since h*(σ(s)) = h*(s) and every edge of the search over representatives
// corresponds to an edge of the same cost between states of the same orbits (and back), the
// cheapest goal path over representatives has the optimal cost, and A* over them stays optimal
// with an admissible heuristic. The representative comes from colour refinement over the
// objects of each class (colours from the true facts an object appears in, with the colours
// of their other arguments), with individualisation to break ties: symmetric states mostly
// get the same representative (more pruning); when they do not, only pruning is lost, never
// soundness, because whatever permutation is used lies in the group. Plans over
// representatives are mapped back to real operators by composing the permutations.
//
// Only for tasks without conditional effects, numeric variables or conditions, and with
// constant costs; otherwise (or when no two objects are interchangeable) active() is false.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "symbolic/state.hpp"

namespace asymov::symbolic {

class Symmetry {
 public:
  explicit Symmetry(const Transitions& tr);

  /// Whether some class has at least two objects.
  bool active() const { return !classes_.empty(); }
  std::size_t num_classes() const { return classes_.size(); }
  /// Objects in classes of two or more.
  std::size_t num_symmetric_objects() const;

  /// Writes the representative of `s`'s orbit into `out` (fact words only; the task has no
  /// numeric variables). `out` must not alias `s`.
  void canonicalize(const std::uint64_t* s, std::uint64_t* out);
  /// The real plan from `start` for `plan`, a plan over representatives as orbit search
  /// returns it (the start's representative, then each operator applied to the current
  /// representative and the result canonicalised). Empty when an operator has no image
  /// (cannot happen for a plan of this task).
  std::vector<int> real_plan(const std::uint64_t* start, const std::vector<int>& plan);

 private:
  struct Entry {  // a fact or operator: name id, object arguments
    int name = -1;
    std::vector<int> args;
  };
  static std::uint64_t key(int name, const std::vector<int>& args);
  int find(const std::vector<std::pair<std::uint64_t, int>>& index,
           const std::vector<Entry>& entries, int name, const std::vector<int>& args) const;
  int distinct_colors(const std::vector<std::uint64_t>& col);
  void refine();
  void permutation(const std::uint64_t* s);                     // perm_ (object -> object) for s
  bool apply_perm(const std::uint64_t* s, std::uint64_t* out);  // out = perm_(s)
  int image_op(int op, const std::vector<int>& perm);

  const Transitions& tr_;
  std::size_t words_ = 0;
  int num_objects_ = 0;
  std::vector<std::string> names_, objects_;
  std::vector<Entry> facts_, ops_;
  std::vector<std::pair<std::uint64_t, int>> fact_index_, op_index_;  // sorted by key
  std::vector<std::vector<int>> classes_;  // members in increasing id order, 2 or more
  std::vector<int> class_of_;              // per object, or -1
  std::vector<std::vector<std::pair<int, int>>> incidence_;  // per object: (fact, position)
  std::vector<int> touched_facts_;                           // facts with an argument in a class
  std::vector<std::uint64_t> untouched_mask_;
  // per call
  std::vector<std::uint64_t> color_, next_color_, sorted_;
  std::vector<std::pair<std::uint64_t, int>> order_;
  std::vector<char> frozen_;
  std::vector<int> perm_, tau_, tmp_perm_, args_, v1_, v2_;
  std::vector<std::uint64_t> succ_, rep_;
  Transitions::Scratch scratch_;
  const std::uint64_t* state_ = nullptr;
};

}  // namespace asymov::symbolic
