// `asymov bench paper` and `asymov bench merge` (cmd_bench_paper.cpp).
#pragma once

#include <string>
#include <vector>

namespace asymov::app {

struct PaperArgs {
  std::vector<std::string> scenarios;  ///< names under assets/scenarios, or files; empty: all four
  std::string setting;                 ///< only this setting ("static, symbolic", ...); empty: all
  int runs = 10;
  int max_steps = 5000;
  double timeout = 120;
  /// Run only shard `shard` of `shards` (1-based): the runs (scenario x setting x seed, in that
  /// order) whose index modulo `shards` is shard - 1. A sweep across hosts: one process per shard.
  int shard = 1, shards = 1;
  std::string jsonl;  ///< one JSON line per run (schema asymov-bench-paper/1), for bench merge
};
int run_bench_paper(const PaperArgs& a);

/// Reads the JSON lines of `bench paper --jsonl` runs (any number of shards, in any order) and
/// prints the same tables as one unsharded run would.
int run_bench_merge(const std::vector<std::string>& files);

}  // namespace asymov::app
