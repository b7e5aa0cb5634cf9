#include "ground_limit_flags.hpp"

#include <string>

namespace asymov::app {

void add_count_flag(CLI::App& app, const char* name, std::uint64_t& out, const std::string& what,
                    std::uint64_t default_value, std::uint64_t most) {
  app.add_option(name, out,
                 what + " (default " + std::to_string(default_value) + "; README \"Limits\")")
      ->check(CLI::Range(std::uint64_t{1}, most));
}

void add_ground_limit_flags(CLI::App& app, LimitFlags& f) {
  const task::GroundOptions d;
  add_count_flag(app, "--max-ground-facts", f.ground_facts,
                 "Most reachable ground facts (exit 34 beyond; $ASYMOV_GROUND_MAX_FACTS)",
                 d.max_facts);
  add_count_flag(app, "--max-ground-operators", f.ground_operators,
                 "Most reachable ground operators (exit 34 beyond; $ASYMOV_GROUND_MAX_OPERATORS)",
                 d.max_operators);
  add_count_flag(app, "--max-formula-nodes", f.formula_nodes,
                 "Most formula nodes made by expanding quantifiers over the objects (exit 34 "
                 "beyond; $ASYMOV_GROUND_MAX_FORMULA_NODES)",
                 d.max_formula_nodes);
  add_count_flag(app, "--max-ground-size", f.ground_size,
                 "Most effects and conditions of all ground operators together (exit 34 beyond; "
                 "$ASYMOV_GROUND_MAX_SIZE)",
                 d.max_ground_size);
}

task::GroundOptions ground_options(const LimitFlags& f) {
  task::GroundOptions o = task::default_ground_options();
  if (f.ground_facts) o.max_facts = f.ground_facts;
  if (f.ground_operators) o.max_operators = f.ground_operators;
  if (f.formula_nodes) o.max_formula_nodes = f.formula_nodes;
  if (f.ground_size) o.max_ground_size = f.ground_size;
  return o;
}

}  // namespace asymov::app
