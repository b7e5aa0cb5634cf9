# Benchmarks: print figures, assert nothing (README "Benchmarks").
add_executable(asymov_bench_pddl pddl_bench.cpp)
target_link_libraries(asymov_bench_pddl PRIVATE asymov::engine)
target_compile_definitions(asymov_bench_pddl PRIVATE ASYMOV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Collision checks per second against the straightforward FCL use (links FCL itself for it).
find_package(fcl REQUIRED)
add_executable(asymov_bench_collision collision_bench.cpp)
target_link_libraries(asymov_bench_collision PRIVATE asymov::engine fcl)
target_compile_definitions(asymov_bench_collision PRIVATE ASYMOV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
