# Benchmarks: print figures, assert nothing (README "Benchmarks").
add_executable(asymov_bench_pddl pddl_bench.cpp)
target_link_libraries(asymov_bench_pddl PRIVATE asymov::engine)
target_compile_definitions(asymov_bench_pddl PRIVATE ASYMOV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Collision checks per second against the straightforward FCL use (links FCL itself for it).
find_package(fcl REQUIRED)
add_executable(asymov_bench_collision collision_bench.cpp)
target_link_libraries(asymov_bench_collision PRIVATE asymov::engine fcl)
target_compile_definitions(asymov_bench_collision PRIVATE ASYMOV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The editor worker: snapshot publication at 1,000 and 100,000 roadmap nodes, step and pause
# latency, memory (issue 7 "Targets"). Needs ui/session.
if(TARGET asymov_session)
  add_executable(asymov_bench_session session_bench.cpp)
  target_link_libraries(asymov_bench_session PRIVATE asymov_session)
  target_compile_definitions(asymov_bench_session PRIVATE ASYMOV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# The PDDL reader on a generated 20 MB problem: MB/s and peak RSS, optionally grounding it.
add_executable(asymov_bench_parse parse_bench.cpp)
target_link_libraries(asymov_bench_parse PRIVATE asymov::engine)

# The CLI's peak resident memory, `asymov pddl-plan` on issue 2's six instances beside Fast
# Downward's (README "CLI memory"). Links nothing of ours: its own resident size is the floor of
# what it measures in its children.
add_executable(asymov_bench_cli cli_bench.cpp)
target_link_libraries(asymov_bench_cli PRIVATE asymov::warnings)
target_compile_definitions(asymov_bench_cli PRIVATE ASYMOV_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                    ASYMOV_CLI="$<TARGET_FILE:asymov>")
add_dependencies(asymov_bench_cli asymov)
