# Benchmarks: print figures, assert nothing (README "Benchmarks").
add_executable(asymov_bench_pddl pddl_bench.cpp)
target_link_libraries(asymov_bench_pddl PRIVATE asymov::engine)
target_compile_definitions(asymov_bench_pddl PRIVATE ASYMOV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
