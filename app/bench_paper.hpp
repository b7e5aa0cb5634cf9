// `asymov bench paper` (cmd_bench_paper.cpp).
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
};
int run_bench_paper(const PaperArgs& a);

}  // namespace asymov::app
