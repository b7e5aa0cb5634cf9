# libFuzzer targets (ASYMOV_FUZZ=ON, clang only; the `fuzz` preset): one executable per reader,
# fuzz_<target>, each a thin LLVMFuzzerTestOneInput over harness.cpp. The top-level
# CMakeLists.txt compiles every target of the project with -fsanitize=fuzzer-no-link,address,
# undefined; these executables link -fsanitize=fuzzer,address,undefined. `asymov_fuzzers`
# builds them all and only the engine libraries they link. tests/fuzz/run.sh runs them
# (README "Fuzzing").
set(ASYMOV_FUZZ_TARGETS pddl_domain pddl_problem world_yaml scenario_yaml links_yaml omplapp_cfg
    plan_json mesh_file)

add_library(asymov_fuzz_harness STATIC harness.cpp)
target_link_libraries(asymov_fuzz_harness PUBLIC asymov_pddl asymov_task asymov_world
                                          asymov_trajectory asymov_hybrid asymov::warnings)
target_compile_definitions(asymov_fuzz_harness PRIVATE ASYMOV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_custom_target(asymov_fuzzers)
foreach(t IN LISTS ASYMOV_FUZZ_TARGETS)
  add_executable(fuzz_${t} fuzz_${t}.cpp)
  target_link_libraries(fuzz_${t} PRIVATE asymov_fuzz_harness)
  target_compile_options(fuzz_${t} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer,address,undefined)
  add_dependencies(asymov_fuzzers fuzz_${t})
endforeach()
