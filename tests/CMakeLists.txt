# tests: unit (GoogleTest, label "unit"), CLI end-to-end (label "cli"), the shared-suite
# regression (label "suite"). Benchmarks in bench/ are added by the top-level CMakeLists.txt
# (built, not run by ctest).
#
#   ctest --test-dir build/<preset> -L 'unit|cli'   # fast: well under a minute on 2 cores
#   ctest --test-dir build/<preset> -L suite        # ../shared/benchmarks/pddl, a few minutes
find_package(GTest REQUIRED)
include(GoogleTest)

set(ASYMOV_TEST_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/data")

# ------------------------------------------------------------------------------------ unit
add_executable(asymov_unit_tests
  unit/test_parser.cpp
  unit/test_grounder.cpp
  unit/test_heuristics.cpp
  unit/test_search.cpp
  unit/test_validate.cpp)
target_link_libraries(asymov_unit_tests PRIVATE asymov::engine GTest::gtest_main asymov::warnings)
target_compile_definitions(asymov_unit_tests PRIVATE
  ASYMOV_TEST_DATA="${ASYMOV_TEST_DATA_DIR}"
  ASYMOV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(asymov_unit_tests
  TEST_PREFIX "unit."
  WORKING_DIRECTORY "${ASYMOV_TEST_DATA_DIR}"
  DISCOVERY_TIMEOUT 60
  NO_PRETTY_VALUES
  PROPERTIES LABELS unit TIMEOUT 60)

# World model, loaders and collision (FCL): a binary of their own, label "unit".
add_executable(asymov_geometry_tests
  unit/test_world.cpp
  unit/test_scenario.cpp
  unit/test_collision.cpp
  unit/test_omplapp.cpp
  unit/test_urdf.cpp
  unit/test_assets.cpp
  unit/test_limits.cpp)
target_link_libraries(asymov_geometry_tests PRIVATE asymov::engine GTest::gtest_main
                      asymov::warnings)
target_compile_definitions(asymov_geometry_tests PRIVATE
  ASYMOV_TEST_DATA="${ASYMOV_TEST_DATA_DIR}"
  ASYMOV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(asymov_geometry_tests
  TEST_PREFIX "unit."
  WORKING_DIRECTORY "${ASYMOV_TEST_DATA_DIR}"
  DISCOVERY_TIMEOUT 60
  NO_PRETTY_VALUES
  PROPERTIES LABELS unit TIMEOUT 120)

# Roadmaps (OMPL-based): a binary of their own, label "unit".
add_executable(asymov_roadmap_tests unit/test_roadmap.cpp unit/test_grasp_placement.cpp
               unit/test_kd_nearest.cpp)
target_link_libraries(asymov_roadmap_tests PRIVATE asymov::engine GTest::gtest_main
                      asymov::warnings)
target_compile_definitions(asymov_roadmap_tests PRIVATE
  ASYMOV_TEST_DATA="${ASYMOV_TEST_DATA_DIR}"
  ASYMOV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(asymov_roadmap_tests
  TEST_PREFIX "unit."
  WORKING_DIRECTORY "${ASYMOV_TEST_DATA_DIR}"
  DISCOVERY_TIMEOUT 60
  NO_PRETTY_VALUES
  PROPERTIES LABELS unit TIMEOUT 300)

# Trajectories, the plan file, coordination and the geometric replay: a binary of their own
# (it links only asymov_trajectory and what that needs), label "unit".
add_executable(asymov_trajectory_tests unit/test_trajectory.cpp)
target_link_libraries(asymov_trajectory_tests PRIVATE asymov_trajectory GTest::gtest_main
                      asymov::warnings)
target_compile_definitions(asymov_trajectory_tests PRIVATE
  ASYMOV_TEST_DATA="${ASYMOV_TEST_DATA_DIR}"
  ASYMOV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(asymov_trajectory_tests
  TEST_PREFIX "unit."
  WORKING_DIRECTORY "${ASYMOV_TEST_DATA_DIR}"
  DISCOVERY_TIMEOUT 60
  NO_PRETTY_VALUES
  PROPERTIES LABELS unit TIMEOUT 120)

# Tests that use two threads at once (label "threads": the tsan preset runs these).
add_executable(asymov_thread_tests unit/test_threads.cpp)
target_link_libraries(asymov_thread_tests PRIVATE asymov::engine GTest::gtest_main
                      asymov::warnings)
target_compile_definitions(asymov_thread_tests PRIVATE
  ASYMOV_TEST_DATA="${ASYMOV_TEST_DATA_DIR}"
  ASYMOV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(asymov_thread_tests
  TEST_PREFIX "threads."
  WORKING_DIRECTORY "${ASYMOV_TEST_DATA_DIR}"
  DISCOVERY_TIMEOUT 60
  NO_PRETTY_VALUES
  PROPERTIES LABELS "threads" TIMEOUT 300)

# The fuzzers' regression inputs (tests/data/fuzz/TARGET/), replayed through the fuzz harnesses
# themselves (tests/fuzz/harness.cpp, here without libFuzzer), label "unit".
add_executable(asymov_fuzz_regression_tests unit/test_fuzz_regressions.cpp fuzz/harness.cpp)
target_link_libraries(asymov_fuzz_regression_tests PRIVATE asymov::engine GTest::gtest_main
                      asymov::warnings)
target_compile_definitions(asymov_fuzz_regression_tests PRIVATE
  ASYMOV_TEST_DATA="${ASYMOV_TEST_DATA_DIR}"
  ASYMOV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(asymov_fuzz_regression_tests
  TEST_PREFIX "unit."
  WORKING_DIRECTORY "${ASYMOV_TEST_DATA_DIR}"
  DISCOVERY_TIMEOUT 60
  NO_PRETTY_VALUES
  PROPERTIES LABELS unit TIMEOUT 120)

# The editor's planner worker (ui/session). Its thread tests have label "threads", so the tsan
# preset runs them (packaging/test.sh builds ui/session alone there, ASYMOV_BUILD_SESSION=ON).
if(TARGET asymov_session)
  add_executable(asymov_session_tests unit/test_session.cpp)
  target_link_libraries(asymov_session_tests PRIVATE asymov_session GTest::gtest_main
                        asymov::warnings)
  target_compile_definitions(asymov_session_tests PRIVATE
    ASYMOV_TEST_DATA="${ASYMOV_TEST_DATA_DIR}"
    ASYMOV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # SessionRun: tens of planner steps each (the ci stage only: minutes under TSan).
  gtest_discover_tests(asymov_session_tests
    TEST_PREFIX "unit."
    TEST_FILTER "SessionRun.*"
    WORKING_DIRECTORY "${ASYMOV_TEST_DATA_DIR}"
    DISCOVERY_TIMEOUT 60
    NO_PRETTY_VALUES
    PROPERTIES LABELS "unit" TIMEOUT 300)
  # SessionThreads: the concurrency, few steps each (the ci stage and TSan).
  gtest_discover_tests(asymov_session_tests
    TEST_PREFIX "threads."
    TEST_FILTER "SessionThreads.*"
    WORKING_DIRECTORY "${ASYMOV_TEST_DATA_DIR}"
    DISCOVERY_TIMEOUT 60
    NO_PRETTY_VALUES
    PROPERTIES LABELS "threads" TIMEOUT 600)
endif()

# ----------------------------------------------------------------------------------- suite
# One test per instance of ../shared/benchmarks/pddl/MANIFEST.tsv (found relative to the
# project root; skipped with a loud message when absent). Each instance test writes its plan
# cost to suite-results/; suite.tally, run after them (a fixture cleanup test, so it runs even
# when some instances fail), sums those against the reference costs.
set(ASYMOV_SUITE_RESULTS_DIR "${CMAKE_CURRENT_BINARY_DIR}/suite-results")
add_executable(asymov_suite_tests unit/test_suite.cpp)
target_link_libraries(asymov_suite_tests PRIVATE asymov::engine GTest::gtest_main asymov::warnings)
target_compile_definitions(asymov_suite_tests PRIVATE
  ASYMOV_TEST_DATA="${ASYMOV_TEST_DATA_DIR}"
  ASYMOV_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  ASYMOV_SUITE_RESULTS_DIR="${ASYMOV_SUITE_RESULTS_DIR}")
# PRE_TEST: the instance list is read from the manifest when ctest runs, not when we build.
gtest_discover_tests(asymov_suite_tests
  TEST_PREFIX "suite."
  TEST_FILTER "-SuiteTally.*"
  DISCOVERY_MODE PRE_TEST
  DISCOVERY_TIMEOUT 60
  NO_PRETTY_VALUES
  PROPERTIES LABELS suite TIMEOUT 600 FIXTURES_REQUIRED asymov_suite_results)
# A cleanup test of the fixture: ctest runs it after every instance test, passed or failed.
add_test(NAME suite.tally COMMAND asymov_suite_tests --gtest_filter=SuiteTally.*)
set_tests_properties(suite.tally PROPERTIES LABELS suite TIMEOUT 60
                     FIXTURES_CLEANUP asymov_suite_results)

# ------------------------------------------------------------------------------------- cli
# asymov_cli_test(NAME [SCRIPT-OPTIONS...] EXPECTED_RC REGEX -- ARGS...)
# runs tests/cli/run_cli_test.sh [SCRIPT-OPTIONS...] EXPECTED_RC REGEX -- asymov ARGS...
# in tests/data (so paths are short and relative). REGEX "-" checks nothing; @TMP@ in any
# argument is a per-test temporary directory. See the script's header for the options.
# CMake splits arguments at ';', so a regex here writes '.' where the output has a ';'.
set(ASYMOV_CLI_SCRIPT "${CMAKE_CURRENT_SOURCE_DIR}/cli/run_cli_test.sh")
function(asymov_cli_test name)
  set(before "")
  set(after "")
  set(seen_sep FALSE)
  foreach(arg IN LISTS ARGN)
    if(NOT seen_sep AND arg STREQUAL "--")
      set(seen_sep TRUE)
    elseif(seen_sep)
      list(APPEND after "${arg}")
    else()
      list(APPEND before "${arg}")
    endif()
  endforeach()
  if(NOT seen_sep)
    message(FATAL_ERROR "asymov_cli_test(${name}): missing -- before the asymov arguments")
  endif()
  add_test(NAME cli.${name}
           COMMAND bash "${ASYMOV_CLI_SCRIPT}" ${before} -- "$<TARGET_FILE:asymov>" ${after}
           WORKING_DIRECTORY "${ASYMOV_TEST_DATA_DIR}")
  set_tests_properties(cli.${name} PROPERTIES LABELS cli TIMEOUT 60)
endfunction()

set(G_DOM gripper/domain.pddl)
set(G_P01 gripper/p01.pddl)
# Extended regexes for the plan-cost line printed after a plan.
set(COST5 [=[^. cost = 5 \(plan length\)$]=])

# --- plans found and checked
asymov_cli_test(pddl_plan.gripper_ok --stdout [=[^\(pick b1 ra (left|right)\)$]=] 0 "${COST5}"
                -- pddl-plan ${G_DOM} ${G_P01})
asymov_cli_test(pddl_plan.gripper_p02_ok 0 [=[^. cost = 10 \(plan length\)]=]
                -- pddl-plan ${G_DOM} gripper/p02.pddl)
# The default search's lookahead probe reports its states; --no-lookahead makes none.
asymov_cli_test(pddl_plan.lookahead_states_reported 0 [=[^. lookahead states: [1-9]]=]
                -- pddl-plan ${G_DOM} gripper/p02.pddl --stats)
asymov_cli_test(pddl_plan.no_lookahead --no-match [=[lookahead states]=]
                --validate ${G_DOM} gripper/p02.pddl @TMP@/plan 0 [=[^. cost = 10 \(plan length\)]=]
                -- pddl-plan ${G_DOM} gripper/p02.pddl --stats --no-lookahead --plan @TMP@/plan)
asymov_cli_test(pddl_plan.goal_already_true --no-match [=[^\(]=] 0 [=[^. cost = 0 \(plan length\)]=]
                -- pddl-plan ${G_DOM} gripper/at-goal.pddl)
asymov_cli_test(pddl_plan.briefcase_conditional_forall --stdout [=[\(move-briefcase home office\)]=]
                0 [=[^. cost = 3 \(plan length\)]=]
                -- pddl-plan briefcase/domain.pddl briefcase/p01.pddl)
asymov_cli_test(pddl_plan.lights_negative_preconditions 0 [=[^. cost = 2 \(plan length\)]=]
                -- pddl-plan lights/domain.pddl lights/p01.pddl)
asymov_cli_test(pddl_plan.doors_adl --stdout [=[^\(escape\)$]=] 0 [=[^. cost = 6 \(plan length\)]=]
                -- pddl-plan doors/domain.pddl doors/p01.pddl)
asymov_cli_test(pddl_plan.doors_disjunctive_goal --no-match __goal__ 0 [=[^. cost = 2 \(plan length\)]=]
                -- pddl-plan doors/domain.pddl doors/p02.pddl)
asymov_cli_test(pddl_plan.fuel_numeric_metric 0 [=[^. cost = 8 \(metric\)]=]
                -- pddl-plan fuel/domain.pddl fuel/p01.pddl)
asymov_cli_test(pddl_plan.bank_assign_scale 0 [=[^. cost = 4 \(plan length\)]=]
                -- pddl-plan bank/domain.pddl bank/p01.pddl)
asymov_cli_test(pddl_plan.roads_action_costs --no-match [=[\(drive s g\)]=] 0 [=[^. cost = 3 \(metric\)]=]
                -- pddl-plan roads/domain.pddl roads/p01.pddl)
asymov_cli_test(pddl_plan.blocks_untyped 0 [=[^. cost = 6 \(plan length\)]=]
                -- pddl-plan blocks/domain.pddl blocks/p01.pddl)
asymov_cli_test(pddl_plan.amphibian_either --stdout [=[\(sail duck port island\)]=]
                0 [=[^. cost = 4 \(plan length\)]=]
                -- pddl-plan amphibian/domain.pddl amphibian/p01.pddl)
asymov_cli_test(pddl_plan.crlf_line_ends --gen crlf @TMP@/crlf.pddl 0 "${COST5}"
                -- pddl-plan @TMP@/crlf.pddl ${G_P01})
asymov_cli_test(pddl_plan.deep_domain_200_levels
                --gen deep-domain-200 @TMP@/deep.pddl --gen deep-domain-problem @TMP@/p.pddl
                0 [=[^\(a\)$]=] -- pddl-plan @TMP@/deep.pddl @TMP@/p.pddl)
asymov_cli_test(pddl_plan.deep_goal_253_levels --gen deep-problem-253 @TMP@/p.pddl
                0 [=[^. cost = 3 \(plan length\)]=] -- pddl-plan ${G_DOM} @TMP@/p.pddl)
asymov_cli_test(pddl_plan.plan_file_written --file-match @TMP@/out.plan [=[^\(move ra rb\)$]=]
                --validate ${G_DOM} ${G_P01} @TMP@/out.plan
                0 "${COST5}" -- pddl-plan ${G_DOM} ${G_P01} --plan @TMP@/out.plan)
asymov_cli_test(pddl_plan.plan_file_unwritable 32 - -- pddl-plan ${G_DOM} ${G_P01}
                --plan @TMP@/no/such/dir/out.plan)
asymov_cli_test(pddl_plan.no_plan_file_without_plan --no-file @TMP@/out.plan 10 - --
                pddl-plan ${G_DOM} gripper/unreachable.pddl --plan @TMP@/out.plan)
asymov_cli_test(pddl_plan.stats --stdout [=[^. expanded: [0-9]+$]=] --stdout [=[^. ground operators: 18 ]=]
                --stdout [=[^. search: gbfs, heuristic ff, initial h = 5$]=] 0 "${COST5}"
                -- pddl-plan ${G_DOM} ${G_P01} --stats)
asymov_cli_test(pddl_plan.deterministic --repeat-same 0 [=[^. cost = 10 ]=]
                -- pddl-plan ${G_DOM} gripper/p02.pddl)
asymov_cli_test(pddl_plan.generous_timeout 0 "${COST5}" -- pddl-plan ${G_DOM} ${G_P01} --timeout 30)

# --- every search and heuristic
foreach(search gbfs ehc wastar)
  foreach(h auto ff add blind)
    asymov_cli_test(search.${search}_${h} --validate ${G_DOM} gripper/p02.pddl @TMP@/p.plan
                    0 [=[^. cost = [0-9]+ \(plan length\)]=]
                    -- pddl-plan ${G_DOM} gripper/p02.pddl --search ${search} --heuristic ${h}
                    --plan @TMP@/p.plan)
  endforeach()
endforeach()
# A* is optimal with the admissible heuristics (auto = max).
foreach(h auto max blind)
  asymov_cli_test(search.astar_${h}_optimal 0 [=[^. cost = 10 \(plan length\)]=]
                  -- pddl-plan ${G_DOM} gripper/p02.pddl --search astar --heuristic ${h})
endforeach()
asymov_cli_test(search.astar_metric_optimal 0 [=[^. cost = 8 \(metric\)]=]
                -- pddl-plan fuel/domain.pddl fuel/p01.pddl --search astar)
asymov_cli_test(search.astar_time_weighted_metric --stdout [=[^\(drive s g\)$]=]
                0 [=[^. cost = 20 \(metric\)$]=]
                -- pddl-plan roads/domain.pddl roads/p03.pddl --search astar)
# Regression (fixed bug): written (* 10 (total-time)) instead of (* (total-time) 10), the time term of the metric
# is dropped from the action costs, and A* prints the 3-step plan with "cost = 33 (metric)".
asymov_cli_test(search.astar_time_weighted_metric_factor_first --stdout [=[^\(drive s g\)$]=]
                0 [=[^. cost = 20 \(metric\)$]=]
                -- pddl-plan roads/domain.pddl roads/p02.pddl --search astar)
asymov_cli_test(search.no_improve 0 [=[^. cost = [0-9]+ \(plan length\)]=]
                -- pddl-plan ${G_DOM} gripper/p02.pddl --no-improve)
asymov_cli_test(search.no_preferred 0 [=[^. cost = [0-9]+ \(plan length\)]=]
                -- pddl-plan ${G_DOM} gripper/p02.pddl --no-preferred --search ehc)
asymov_cli_test(search.wastar_weight 0 [=[^. cost = [0-9]+ \(plan length\)]=]
                -- pddl-plan ${G_DOM} gripper/p02.pddl --search wastar --weight 1.5)

# --- no plan (10-19) and limits (20-29)
asymov_cli_test(no_plan.unsolvable_static 10 [=[proven unsolvable]=]
                -- pddl-plan ${G_DOM} gripper/unreachable.pddl)
asymov_cli_test(no_plan.unsolvable_numeric 10 [=[proven unsolvable]=]
                -- pddl-plan fuel/domain.pddl fuel/p02.pddl)
# Numeric tasks the relaxation gets wrong (see test_heuristics.cpp): blind A* solves them...
asymov_cli_test(no_plan.halving_blind_astar 0 [=[^. cost = 2 \(plan length\)$]=]
                -- pddl-plan halving/domain.pddl halving/p01.pddl --search astar --heuristic blind)
asymov_cli_test(no_plan.copy_blind_astar 0 [=[^. cost = 4 \(plan length\)$]=]
                -- pddl-plan copy/domain.pddl copy/p01.pddl --search astar --heuristic blind)
# ...Regression (fixed bug): but the default search calls them "proven unsolvable" (exit 10): scale-down by 2
# never shrinks a relaxed value, and (assign (y) (x)) is not re-evaluated once (x) grows.
asymov_cli_test(no_plan.halving_default 0 [=[^. cost = 2 \(plan length\)$]=]
                -- pddl-plan halving/domain.pddl halving/p01.pddl)
asymov_cli_test(no_plan.copy_default 0 [=[^. cost = 4 \(plan length\)$]=]
                -- pddl-plan copy/domain.pddl copy/p01.pddl)
asymov_cli_test(no_plan.exhausted 11 [=[search space exhausted]=]
                -- pddl-plan trap/domain.pddl trap/p03.pddl)
foreach(search ehc astar wastar)
  asymov_cli_test(no_plan.exhausted_${search} 11 [=[search space exhausted]=]
                  -- pddl-plan trap/domain.pddl trap/p03.pddl --search ${search})
endforeach()
asymov_cli_test(limits.timeout 20 [=[time limit of 0.3 s reached]=]
                -- pddl-plan trap/domain.pddl trap/p22.pddl --timeout 0.3)
# without orbit search: trap's 21 interchangeable switches make a few dozen orbits
asymov_cli_test(limits.timeout_astar 20 [=[time limit]=]
                -- pddl-plan trap/domain.pddl trap/p22.pddl --timeout 0.3 --search astar --no-symmetry)
asymov_cli_test(no_plan.exhausted_astar_orbits 11 [=[search space exhausted]=]
                -- pddl-plan trap/domain.pddl trap/p22.pddl --timeout 60 --search astar)
asymov_cli_test(limits.memory 21 [=[memory limit of 1 MB reached]=]
                -- pddl-plan trap/domain.pddl trap/p22.pddl --memory-limit 1)
# Regression (fixed bug): Budget::set_timeout overflows for timeouts past ~9.2e9 s (int64 nanoseconds): the
# deadline lands in the past and the run stops at once, "time limit of 1e+10 s reached" (20).
asymov_cli_test(limits.huge_timeout 11 [=[search space exhausted]=]
                -- pddl-plan trap/domain.pddl trap/p10.pddl --timeout 1e10)
asymov_cli_test(limits.large_timeout 11 [=[search space exhausted]=]
                -- pddl-plan trap/domain.pddl trap/p10.pddl --timeout 1e9)
# Regression (fixed bug): cmd_pddl.cpp computes `memory_mb << 20` unchecked: 2^44 MB wraps to a limit of 0 bytes,
# so gripper stops at once with "memory limit of 17592186044416 MB reached" (21).
asymov_cli_test(limits.huge_memory_limit 0 "${COST5}"
                -- pddl-plan ${G_DOM} ${G_P01} --memory-limit 17592186044416)
asymov_cli_test(limits.no_memory_limit 0 "${COST5}" -- pddl-plan ${G_DOM} ${G_P01} --memory-limit 0)

# --- bad input (30-39), each located as FILE:LINE:COL
asymov_cli_test(errors.truncated 30 [=[^errors/truncated\.pddl:8:13: unclosed '\('.*]=]
                -- pddl-plan errors/truncated.pddl ${G_P01})
asymov_cli_test(errors.unbalanced_paren 30 [=[^errors/unbalanced-close\.pddl:5:1: unbalanced '\)']=]
                -- pddl-plan errors/unbalanced-close.pddl ${G_P01})
asymov_cli_test(errors.unclosed_paren 30 [=[^errors/unclosed-open\.pddl:1:1: unclosed '\('.*]=]
                -- pddl-plan errors/unclosed-open.pddl ${G_P01})
asymov_cli_test(errors.nul_byte --gen nul @TMP@/nul.pddl 30 [=[/nul\.pddl:3:6: binary data]=]
                -- pddl-plan @TMP@/nul.pddl ${G_P01})
asymov_cli_test(errors.control_byte --gen ctrl @TMP@/ctrl.pddl 30 [=[/ctrl\.pddl:2:3: binary data]=]
                -- pddl-plan @TMP@/ctrl.pddl ${G_P01})
asymov_cli_test(errors.non_ascii_name --gen utf8-name @TMP@/u.pddl 30 [=[/u\.pddl:3:20: non-ASCII]=]
                -- pddl-plan @TMP@/u.pddl ${G_P01})
asymov_cli_test(errors.empty_domain --gen empty @TMP@/empty.pddl 30 [=[/empty\.pddl:1:1: empty file]=]
                -- pddl-plan @TMP@/empty.pddl ${G_P01})
asymov_cli_test(errors.empty_problem --gen empty @TMP@/empty.pddl 30 [=[/empty\.pddl:1:1: empty file]=]
                -- pddl-plan ${G_DOM} @TMP@/empty.pddl)
asymov_cli_test(errors.wrong_arity 30
                [=[^errors/wrong-arity\.pddl:7:35: predicate 'connected' takes 2 arguments but is given 1]=]
                -- pddl-plan errors/wrong-arity.pddl ${G_P01})
asymov_cli_test(errors.wrong_arity_init 30
                [=[^errors/problem-wrong-arity\.pddl:4:24: predicate 'at' takes 2 arguments]=]
                -- pddl-plan ${G_DOM} errors/problem-wrong-arity.pddl)
asymov_cli_test(errors.unknown_predicate 30 [=[^errors/unknown-predicate\.pddl:8:19: unknown predicate 'r']=]
                -- pddl-plan errors/unknown-predicate.pddl ${G_P01})
asymov_cli_test(errors.unknown_predicate_goal 30
                [=[^errors/problem-unknown-predicate\.pddl:5:27: unknown predicate 'painted']=]
                -- pddl-plan ${G_DOM} errors/problem-unknown-predicate.pddl)
asymov_cli_test(errors.unknown_object 30 [=[^errors/unknown-object\.pddl:7:19: unknown object or constant 'b2']=]
                -- pddl-plan ${G_DOM} errors/unknown-object.pddl)
asymov_cli_test(errors.unknown_type 30 [=[^errors/unknown-type\.pddl:6:47: unknown type 'hallway']=]
                -- pddl-plan errors/unknown-type.pddl ${G_P01})
asymov_cli_test(errors.unknown_type_objects 30
                [=[^errors/problem-unknown-type\.pddl:5:20: unknown type 'hand']=]
                -- pddl-plan ${G_DOM} errors/problem-unknown-type.pddl)
asymov_cli_test(errors.duplicate_parameter 30
                [=[^errors/duplicate-parameter\.pddl:5:24: duplicate parameter '\?a']=]
                -- pddl-plan errors/duplicate-parameter.pddl ${G_P01})
asymov_cli_test(errors.unbound_variable 30 [=[^errors/unbound-variable\.pddl:7:16: unbound variable '\?y']=]
                -- pddl-plan errors/unbound-variable.pddl ${G_P01})
asymov_cli_test(errors.type_cycle 30 [=[^errors/type-cycle\.pddl:3:11: type 'a' is its own ancestor]=]
                -- pddl-plan errors/type-cycle.pddl ${G_P01})
asymov_cli_test(errors.unknown_requirement 30
                [=[^errors/unknown-requirement\.pddl:2:26: unknown requirement ':teleportation']=]
                -- pddl-plan errors/unknown-requirement.pddl ${G_P01})
asymov_cli_test(errors.domain_name_mismatch 30
                [=[^errors/domain-mismatch\.pddl:2:12: problem is for domain 'tiny-grabber']=]
                -- pddl-plan ${G_DOM} errors/domain-mismatch.pddl)
asymov_cli_test(errors.problem_as_domain 30 [=[^gripper/p01\.pddl:2:9: this file defines a problem]=]
                -- pddl-plan ${G_P01} ${G_P01})
asymov_cli_test(errors.domain_as_problem 30 [=[^gripper/domain\.pddl:3:9: this file defines a domain]=]
                -- pddl-plan ${G_DOM} ${G_DOM})
asymov_cli_test(errors.missing_goal 30 [=[^errors/problem-missing-goal\.pddl:1:1: missing \(:goal]=]
                -- pddl-plan ${G_DOM} errors/problem-missing-goal.pddl)
asymov_cli_test(errors.trailing_text 30 [=[^errors/trailing-text\.pddl:4:1: text after the end]=]
                -- pddl-plan errors/trailing-text.pddl ${G_P01})
asymov_cli_test(errors.durative_action 31
                [=[^errors/durative\.pddl:6:3: durative actions \(:durative-action\) are not supported]=]
                -- pddl-plan errors/durative.pddl ${G_P01})
asymov_cli_test(errors.derived 31 [=[^errors/derived\.pddl:4:3: derived predicates \(:derived\) are not supported]=]
                -- pddl-plan errors/derived.pddl ${G_P01})
asymov_cli_test(errors.durative_requirement 31
                [=[^errors/durative-requirement\.pddl:3:18: requirement :durative-actions is not supported]=]
                -- pddl-plan errors/durative-requirement.pddl ${G_P01})
asymov_cli_test(errors.missing_domain_file 32 [=[^no/such/domain\.pddl: cannot open]=]
                -- pddl-plan no/such/domain.pddl ${G_P01})
asymov_cli_test(errors.missing_problem_file 32 [=[^no/such/problem\.pddl: cannot open]=]
                -- pddl-plan ${G_DOM} no/such/problem.pddl)
# Regression (fixed bug): a directory given as a file is reported as "file is 9223372036854775807 bytes, over the
# limit of 536870912" with exit 34; read_text_file means to say "cannot read file (is it a
# directory?)" (exit 32) but on Linux an ifstream opens a directory and tellg() returns
# LLONG_MAX, not -1.
asymov_cli_test(errors.directory_as_problem 32 [=[^gripper: cannot read]=] -- pddl-plan ${G_DOM} gripper)
asymov_cli_test(errors.nesting_domain --gen deep-domain-300 @TMP@/deep.pddl
                34 [=[/deep\.pddl:261:1: parentheses nested deeper than 256 levels]=]
                -- pddl-plan @TMP@/deep.pddl ${G_P01})
asymov_cli_test(errors.nesting_problem --gen deep-problem-300 @TMP@/deep.pddl
                34 [=[/deep\.pddl:260:1: parentheses nested deeper than 256 levels]=]
                -- pddl-plan ${G_DOM} @TMP@/deep.pddl)
asymov_cli_test(errors.nesting_option --gen deep-problem-20 @TMP@/deep.pddl
                34 [=[/deep\.pddl:20:1: parentheses nested deeper than 16 levels]=]
                -- pddl-plan ${G_DOM} @TMP@/deep.pddl --max-nesting 16)
# --max-nesting is capped at 1000 (the recursive reader's stack safety): 30000 levels are
# refused with a located limit error, and a larger flag value is a usage error.
asymov_cli_test(errors.nesting_option_max --gen deep-problem-30000 @TMP@/deep.pddl
                34 [=[deep.pddl:[0-9]+:[0-9]+: parentheses nested deeper than 1000]=]
                -- pddl-plan ${G_DOM} @TMP@/deep.pddl --max-nesting 1000)
asymov_cli_test(errors.nesting_option_huge 35 -
                -- pddl-plan ${G_DOM} gripper/p01.pddl --max-nesting 100000)

# --- validate
asymov_cli_test(validate.ok --stdout [=[^plan valid: 5 steps, plan length = 5$]=] 0 -
                -- validate ${G_DOM} ${G_P01} plans/gripper-p01-valid.plan)
asymov_cli_test(validate.ipc_timed_format 0 [=[^plan valid: 5 steps]=]
                -- validate ${G_DOM} ${G_P01} plans/gripper-p01-timed.plan)
asymov_cli_test(validate.metric 0 [=[^plan valid: 3 steps, metric = 8$]=]
                -- validate fuel/domain.pddl fuel/p01.pddl plans/fuel-p01-valid.plan)
asymov_cli_test(validate.bad_precondition 33
                [=[^plans/gripper-p01-bad-pre\.plan:3:1: plan invalid at step 2 \(pick b2 ra left\): precondition \(free left\) is false]=]
                -- validate ${G_DOM} ${G_P01} plans/gripper-p01-bad-pre.plan)
asymov_cli_test(validate.goal_not_reached 33 [=[plan invalid: the goal does not hold.*\(at b2 rb\)]=]
                -- validate ${G_DOM} ${G_P01} plans/gripper-p01-short.plan)
asymov_cli_test(validate.empty_plan 33 [=[the goal does not hold]=]
                -- validate ${G_DOM} ${G_P01} plans/gripper-p01-empty.plan)
asymov_cli_test(validate.unknown_action 33 [=[^plans/gripper-p01-unknown-action\.plan:2:1: unknown action 'teleport']=]
                -- validate ${G_DOM} ${G_P01} plans/gripper-p01-unknown-action.plan)
asymov_cli_test(validate.wrong_arity 33 [=[^plans/gripper-p01-wrong-arity\.plan:1:1: action 'pick' takes 3 arguments]=]
                -- validate ${G_DOM} ${G_P01} plans/gripper-p01-wrong-arity.plan)
asymov_cli_test(validate.unknown_object 33 [=[^plans/gripper-p01-unknown-object\.plan:2:1: unknown object 'b9']=]
                -- validate ${G_DOM} ${G_P01} plans/gripper-p01-unknown-object.plan)
asymov_cli_test(validate.wrong_type 33 [=[^plans/gripper-p01-wrong-type\.plan:2:1: object 'b2' is not of type room]=]
                -- validate ${G_DOM} ${G_P01} plans/gripper-p01-wrong-type.plan)
asymov_cli_test(validate.plan_syntax 30 [=[^plans/gripper-p01-syntax\.plan:2:1: expected '\('.*]=]
                -- validate ${G_DOM} ${G_P01} plans/gripper-p01-syntax.plan)
asymov_cli_test(validate.missing_plan 32 [=[^no-such\.plan: cannot open]=]
                -- validate ${G_DOM} ${G_P01} no-such.plan)
asymov_cli_test(validate.bad_domain 30 [=[^errors/truncated\.pddl:8:13:]=]
                -- validate errors/truncated.pddl ${G_P01} plans/gripper-p01-valid.plan)

# --- validate SCENARIO PLAN.json (hybrid plans: the actions against the scenario's PDDL, the
# trajectories replayed for collisions; hand-written plans of tests/data/plans/)
set(LANES hybrid/lanes/scenario.yaml)
set(FB_SCENARIO ${PROJECT_SOURCE_DIR}/assets/scenarios/forklifts-blocked/scenario.yaml)
asymov_cli_test(validate_hybrid.ok
                --stdout [=[^plan valid: 2 actions. actions valid against lanes / lanes-1 \(plan length = 2\). trajectories collision-free over 3 s]=]
                0 - -- validate ${LANES} plans/lanes-valid.json)
asymov_cli_test(validate_hybrid.robots_meet 33
                [=[^plans/lanes-crossing\.json: plan invalid: collision at t = 11\.2[0-9]* s \(during \(goto a a-start a-goal\), \(goto b b-start b-goal\)\): link 'a/body' collides with link 'b/body'$]=]
                -- validate ${LANES} plans/lanes-crossing.json)
asymov_cli_test(validate_hybrid.carried_object_hits_stand 33
                [=[^plans/lanes-carry-into-stand\.json: plan invalid: collision at t = 2\.[0-9]* s \(during \(goto a a-start a-goal\)\): object 'crate' collides with static body 'stand'$]=]
                -- validate ${LANES} plans/lanes-carry-into-stand.json)
# A coarser --resolution samples fewer instants (and still finds the collision).
asymov_cli_test(validate_hybrid.resolution 33 [=[collision at t = 2\.[0-9]+ s .*object 'crate' collides with static body 'stand']=]
                -- validate ${LANES} plans/lanes-carry-into-stand.json --resolution 0.05)
asymov_cli_test(validate_hybrid.symbolic_precondition 33
                [=[^plans/lanes-wrong-action\.json:6:5: plan invalid at step 2 \(goto b b-goal b-start\): precondition \(at b b-goal\) is false$]=]
                -- validate ${LANES} plans/lanes-wrong-action.json)
asymov_cli_test(validate_hybrid.carried_unknown_robot 30
                [=[^plans/lanes-carried-unknown-robot\.json:7:30: unknown robot 'forklift-9'. expected a robot of the world$]=]
                -- validate ${LANES} plans/lanes-carried-unknown-robot.json)
asymov_cli_test(validate_hybrid.not_json 30 [=[^plans/lanes-not-json\.json:5:3: not valid JSON]=]
                -- validate ${LANES} plans/lanes-not-json.json)
asymov_cli_test(validate_hybrid.not_solved 33 [=[status is 'no-plan'. expected a solved plan]=]
                -- validate ${LANES} plans/lanes-no-plan.json)
asymov_cli_test(validate_hybrid.scenario_without_pddl 30
                [=[^worlds/scene\.yaml: the scenario names no PDDL domain]=]
                -- validate worlds/scene.yaml plans/empty-hybrid.json)
asymov_cli_test(validate_hybrid.missing_plan 32 [=[^no-such\.json: cannot open the plan file]=]
                -- validate ${LANES} no-such.json)
asymov_cli_test(validate_hybrid.missing_scenario 32 [=[^no/such/scenario\.yaml: cannot open]=]
                -- validate no/such/scenario.yaml plans/lanes-valid.json)
asymov_cli_test(validate_hybrid.bad_resolution 35 [=[--resolution]=]
                -- validate ${LANES} plans/lanes-valid.json --resolution 0)
asymov_cli_test(validate_hybrid.forklifts_geometry_ok
                0 [=[^plan valid: 2 actions. actions not checked \(--geometry-only\). trajectories collision-free over 4 s]=]
                -- validate ${FB_SCENARIO} plans/forklifts-blocked-valid.json --geometry-only)
asymov_cli_test(validate_hybrid.forklifts_into_wall 33
                [=[^plans/forklifts-blocked-into-wall\.json: plan invalid: collision at t = 3\.0[0-9]* s \(during \(goto forklift-2 start-2 window-2\)\): link 'forklift-2/forks' collides with static body 'wall'$]=]
                -- validate ${FB_SCENARIO} plans/forklifts-blocked-into-wall.json --geometry-only)
asymov_cli_test(validate_hybrid.deterministic --repeat-same 0 - -- validate ${LANES} plans/lanes-valid.json)

# --- the command line itself (35)
asymov_cli_test(usage.version 0 [=[^asymov [0-9]+\.[0-9]+\.[0-9]+]=] -- --version)
asymov_cli_test(usage.help 0 [=[pddl-plan]=] -- --help)
# No subcommand is the main job: headless (no display) it says what to run instead of opening
# the editor; without the UI it prints the help.
asymov_cli_test(usage.no_subcommand 0 [=[no display, so the editor window does not open|Exit codes]=] --)
set_tests_properties(cli.usage.no_subcommand PROPERTIES ENVIRONMENT "DISPLAY=;WAYLAND_DISPLAY=")
asymov_cli_test(usage.unknown_subcommand 35 - -- frobnicate)
asymov_cli_test(usage.missing_problem 35 - -- pddl-plan ${G_DOM})
asymov_cli_test(usage.bad_search 35 [=[--search]=] -- pddl-plan ${G_DOM} ${G_P01} --search dfs)
asymov_cli_test(usage.bad_heuristic 35 [=[--heuristic]=] -- pddl-plan ${G_DOM} ${G_P01} --heuristic fast)
asymov_cli_test(search.astar_lmcut 0 [=[; cost = ]=] -- pddl-plan ${G_DOM} ${G_P01} --search astar --heuristic lmcut)
asymov_cli_test(usage.negative_timeout 35 [=[--timeout]=] -- pddl-plan ${G_DOM} ${G_P01} --timeout -1)
asymov_cli_test(usage.bad_weight 35 [=[--weight]=] -- pddl-plan ${G_DOM} ${G_P01} --weight 0.5)
asymov_cli_test(usage.unknown_option 35 - -- pddl-plan ${G_DOM} ${G_P01} --frobnicate)
asymov_cli_test(usage.validate_missing_plan_arg 35 - -- validate ${G_DOM} ${G_P01})

# --------------------------------------------------------------------------------- check
# `asymov check` on the world files of tests/data/worlds (test_scenario.cpp loads the same
# files), and on OMPL.app's problems and paths when ../shared is there at configure time.
asymov_cli_test(check.world_ok
                --stdout [=[^scenario workshop \(worlds/valid\.yaml\)$]=]
                --stdout [=[^  static bodies: 3 \(5 shapes\), triangles: 36$]=]
                --stdout [=[^  robots: 2 \(5 dofs in all\)$]=]
                --stdout [=[^    cart: planar base, 2 links, 1 joints, 4 dofs$]=]
                --stdout [=[^    arm: fixed base, 3 links, 2 joints, 1 dofs$]=]
                --stdout [=[^  objects: 3 \(crate, tray, cup\)$]=]
                --stdout [=[^  grasps: 3, placements: 5, supports: 4, zones: 1, allowed-collision pairs: 2$]=]
                --no-match [=[invalid|error|cannot]=]
                0 [=[^  initial state( and grasps)?: collision-free$]=] -- check worlds/valid.yaml)
asymov_cli_test(check.scenario_bundle_ok
                --stdout [=[^scenario workshop-scene \(worlds/scene\.yaml\)$]=]
                --stdout [=[^  static bodies: 3 \(5 shapes\), triangles: 36$]=]
                0 [=[^  initial state( and grasps)?: collision-free$]=] -- check worlds/scene.yaml)
# Malformed worlds: exit 30 (bad input) or 32 (a file missing), each error as FILE:LINE:COL.
asymov_cli_test(check.negative_box_size 30
                [=[^worlds/bad-negative-size\.yaml:6:18: box size -2 is not positive]=]
                -- check worlds/bad-negative-size.yaml)
asymov_cli_test(check.missing_mesh 32
                [=[^worlds/bad-missing-mesh\.yaml:6:15: cannot load mesh '\.\./meshes/no-such-mesh\.stl'.*mesh file not found]=]
                -- check worlds/bad-missing-mesh.yaml)
asymov_cli_test(check.garbage_mesh 30
                [=[^worlds/bad-garbage-mesh\.yaml:6:15: cannot load mesh '\.\./meshes/garbage\.stl'.*cannot read mesh]=]
                -- check worlds/bad-garbage-mesh.yaml)
asymov_cli_test(check.yaml_syntax 30 [=[^worlds/bad-syntax\.yaml:7:4: malformed YAML]=]
                -- check worlds/bad-syntax.yaml)
asymov_cli_test(check.every_error_reported
                --stderr [=[^worlds/bad-several\.yaml:7:9: unknown key 'colour' in a shape]=]
                --stderr [=[^worlds/bad-several\.yaml:13:27: sphere radius is -0\.5. expected a positive number]=]
                --stderr [=[^worlds/bad-several\.yaml:17:28: unknown support 'shelf']=]
                --stdout-empty
                30 - -- check worlds/bad-several.yaml)
asymov_cli_test(check.initial_collision 30
                [=[initial configuration of robot 'cart' is invalid: link 'cart/chassis' collides with static body 'wall']=]
                -- check worlds/bad-initial-collision.yaml)
asymov_cli_test(check.grasp_too_deep 30
                [=[grasp 'sunk' of object 'crate' by robot 'cart' .* is invalid]=]
                -- check worlds/bad-grasp.yaml)
asymov_cli_test(check.missing_file 32 [=[^worlds/no-such-world\.yaml: cannot open file$]=]
                -- check worlds/no-such-world.yaml)
asymov_cli_test(check.directory 32 [=[^worlds: is a directory]=] -- check worlds)
asymov_cli_test(check.path_needs_omplapp 31 [=[path is supported for OMPL\.app problems]=]
                -- check worlds/valid.yaml --path worlds/omplapp/Easy-six-numbers.path)
asymov_cli_test(check.no_scenario 35 - -- check)

set(ASYMOV_OMPLAPP_DIR "${PROJECT_SOURCE_DIR}/../shared/benchmarks/omplapp")
if(EXISTS "${ASYMOV_OMPLAPP_DIR}/Easy.cfg")
  foreach(p Easy Twistycool cubicles)
    asymov_cli_test(check.omplapp_${p}_path_ok
                    --stdout "^scenario ${p} "
                    --stdout [=[^  robots: 1 \(7 dofs in all\)$]=]
                    --stdout [=[^    robot: free base, 1 links, 0 joints, 7 dofs$]=]
                    0 [=[^path .*: [0-9]+ waypoints, [0-9]+ motions, [0-9]+ configurations checked in [0-9.]+ s: collision-free$]=]
                    -- check "${ASYMOV_OMPLAPP_DIR}/${p}.cfg" --path "${ASYMOV_OMPLAPP_DIR}/${p}.path")
  endforeach()
  asymov_cli_test(check.omplapp_Easy_counts 0 [=[^path .*/Easy\.path: 40 waypoints, 39 motions, ]=]
                  -- check "${ASYMOV_OMPLAPP_DIR}/Easy.cfg" --path "${ASYMOV_OMPLAPP_DIR}/Easy.path")
  asymov_cli_test(check.omplapp_cfg_only --no-match [=[^path ]=]
                  0 [=[^  initial state( and grasps)?: collision-free$]=]
                  -- check "${ASYMOV_OMPLAPP_DIR}/Easy.cfg")
  asymov_cli_test(check.omplapp_shifted_path_collides 33
                  [=[^path worlds/omplapp/Easy-shifted-y30\.path: (waypoint|motion) .* is invalid.*collides with static body 'environment']=]
                  -- check "${ASYMOV_OMPLAPP_DIR}/Easy.cfg" --path worlds/omplapp/Easy-shifted-y30.path)
  asymov_cli_test(check.omplapp_path_six_numbers 30
                  [=[^worlds/omplapp/Easy-six-numbers\.path:3:1: expected 7 numbers 'x y z qx qy qz qw', got 6]=]
                  -- check "${ASYMOV_OMPLAPP_DIR}/Easy.cfg" --path worlds/omplapp/Easy-six-numbers.path)
  asymov_cli_test(check.omplapp_missing_path 32 [=[^worlds/omplapp/no-such\.path: cannot open file]=]
                  -- check "${ASYMOV_OMPLAPP_DIR}/Easy.cfg" --path worlds/omplapp/no-such.path)
else()
  # Loud, and counted as skipped (not passed) by ctest.
  add_test(NAME cli.check.omplapp_SKIPPED
           COMMAND bash -c "echo 'SKIPPED: ../shared is missing (looked for ${ASYMOV_OMPLAPP_DIR}/Easy.cfg): the OMPL.app check tests did NOT run' >&2; exit 77")
  set_tests_properties(cli.check.omplapp_SKIPPED PROPERTIES LABELS cli SKIP_RETURN_CODE 77)
endif()

# --- asymov plan (single-robot motion planning with our roadmap)
set(FB ${PROJECT_SOURCE_DIR}/assets/scenarios/forklifts-blocked/scenario.yaml)
asymov_cli_test(plan.scenario_robot_solved --file-match @TMP@/p.json [=["status": "solved"]=]
                0 [=[^forklifts-blocked: solved. path of [0-9]+ waypoints]=]
                -- plan ${FB} --robot forklift-1 --goal "-3 2.0 1.57 0" --json @TMP@/p.json)
# The big-box blocks the passage: the roadmap grows (static world) but never reaches the goal.
asymov_cli_test(plan.scenario_blocked_times_out 20 [=[: timeout. ]=]
                -- plan ${FB} --robot forklift-1 --goal "3 -2.35 0 0" --timeout 1)
asymov_cli_test(plan.scenario_blocked_node_limit 22 [=[: node-limit. ]=]
                -- plan ${FB} --robot forklift-1 --goal "3 -2.35 0 0" --max-nodes 300)
# A work budget (samples drawn) stops at the same place every run, unlike --timeout.
asymov_cli_test(plan.scenario_blocked_work_limit --repeat-same 22 [=[: work-limit. .* 2000 samples]=]
                -- plan ${FB} --robot forklift-1 --goal "3 -2.35 0 0" --max-work 2000)
asymov_cli_test(plan.goal_in_collision 30 [=[goal configuration is invalid: link 'forklift-1/.*' collides with static body 'wall']=]
                -- plan ${FB} --robot forklift-1 --goal "0 0 0 0")
asymov_cli_test(plan.goal_wrong_size 35 [=[^--goal: got 2 numbers. expected 4 numbers for robot 'forklift-1'$]=]
                -- plan ${FB} --robot forklift-1 --goal "1 2")
asymov_cli_test(plan.unknown_robot 35 [=[unknown robot 'forklift-9']=]
                -- plan ${FB} --robot forklift-9 --goal "1 2 0 0")
asymov_cli_test(plan.hybrid_solves 0 [=[forklifts-blocked: solved after [0-9]+ steps]=]
                -- plan ${FB})
asymov_cli_test(plan.hybrid_step_limit 22 [=[step-limit after 3 steps]=]
                -- plan ${FB} --max-steps 3)
asymov_cli_test(plan.hybrid_bad_heuristic 35 [=[heuristic: 'fast'. expected hybrid]=]
                -- plan ${FB} --heuristic fast)
# Roadmaps learned on one run are reused by the next in the same world (§5.3): --roadmap-out
# DIR writes one file per roadmap, --roadmap-in DIR starts from them; the reused run is solved
# in fewer steps, twice the same way; a roadmap of another world is refused (exit 30).
add_test(NAME cli.plan.hybrid_roadmap_reuse
         COMMAND bash -c [=[
set -u
asymov=$1 fb=$2 door=$3
t=$(mktemp -d "${TMPDIR:-/tmp}/asymov-reuse.XXXXXX") || exit 2
trap 'rm -rf "$t"' EXIT
steps() { sed -n 's/.*solved after \([0-9]*\) steps.*/\1/p' <<<"$1"; }
a=$("$asymov" plan "$fb" --seed 1 --roadmap-out "$t/rm" 2>&1) || { echo "$a"; echo "FAIL: first run"; exit 1; }
ls "$t/rm"/*.roadmap >/dev/null || { echo "FAIL: no roadmap files"; exit 1; }
b=$("$asymov" plan "$fb" --seed 1 --roadmap-in "$t/rm" 2>&1) || { echo "$b"; echo "FAIL: reuse run"; exit 1; }
c=$("$asymov" plan "$fb" --seed 1 --roadmap-in "$t/rm" 2>/dev/null)
echo "first: $(steps "$a") steps; reused: $(steps "$b") steps"
grep -q "loaded 6 roadmaps" <<<"$b" || { echo "$b"; echo "FAIL: roadmaps not loaded"; exit 1; }
[ "$(steps "$b")" -lt "$(steps "$a")" ] || { echo "FAIL: reuse did not save steps"; exit 1; }
[ "$(grep -v '^loaded' <<<"$b" | grep -v '^time ')" = "$c" ] || { echo "FAIL: reuse not deterministic"; exit 1; }
d=$("$asymov" plan "$door" --roadmap-in "$t/rm" 2>&1); rc=$?
echo "$d"
[ "$rc" = 30 ] || { echo "FAIL: another world's roadmap: expected exit 30, got $rc"; exit 1; }
grep -q "built in another world" <<<"$d" || { echo "FAIL: no fingerprint message"; exit 1; }
echo PASS
]=] bash "$<TARGET_FILE:asymov>" "${FB}"
            "${PROJECT_SOURCE_DIR}/assets/scenarios/forklifts-door/scenario.yaml")
set_tests_properties(cli.plan.hybrid_roadmap_reuse PROPERTIES LABELS cli TIMEOUT 300)
# bench paper across hosts: two shards with --jsonl, merged, give the unsharded table; merge
# locates bad lines and refuses a run given twice.
add_test(NAME cli.bench.paper_shards_merge
         COMMAND bash -c [=[
set -u
asymov=$1
t=$(mktemp -d "${TMPDIR:-/tmp}/asymov-shards.XXXXXX") || exit 2
trap 'rm -rf "$t"' EXIT
args=(bench paper --scenario forklifts-blocked --setting "learn, symbolic" --runs 3 --max-steps 25 --time-limit 60)
whole=$("$asymov" "${args[@]}" 2>/dev/null | grep 'learn, symbolic') || { echo "FAIL: unsharded run"; exit 1; }
"$asymov" "${args[@]}" --shard 1/2 --jsonl "$t/a.jsonl" >/dev/null 2>&1 || { echo "FAIL: shard 1"; exit 1; }
"$asymov" "${args[@]}" --shard 2/2 --jsonl "$t/b.jsonl" >/dev/null 2>&1 || { echo "FAIL: shard 2"; exit 1; }
[ "$(wc -l < "$t/a.jsonl")" = 2 ] && [ "$(wc -l < "$t/b.jsonl")" = 1 ] || { echo "FAIL: shard sizes"; exit 1; }
merged=$("$asymov" bench merge "$t/b.jsonl" "$t/a.jsonl") || { echo "FAIL: merge"; exit 1; }
echo "$merged"
m=$(grep 'learn, symbolic' <<<"$merged")
# time columns differ run to run: compare steps (and their standard error), solved and solutions
cut_cols() { awk '{ $5=""; $6=""; print }' <<<"$1"; }
[ "$(cut_cols "$whole")" = "$(cut_cols "$m")" ] || { echo "FAIL: merged '$m' != unsharded '$whole'"; exit 1; }
out=$("$asymov" bench merge "$t/a.jsonl" "$t/a.jsonl" 2>&1); rc=$?
[ "$rc" = 30 ] && grep -q "expected each run once" <<<"$out" || { echo "$out"; echo "FAIL: duplicate run"; exit 1; }
printf '{"schema": "asymov-bench-paper/1"}\nnot json\n' > "$t/bad.jsonl"
out=$("$asymov" bench merge "$t/bad.jsonl" 2>&1); rc=$?
[ "$rc" = 30 ] && grep -q 'bad.jsonl:1: a field is missing' <<<"$out" || { echo "$out"; echo "FAIL: bad line"; exit 1; }
out=$("$asymov" bench paper --shard 0/2 2>&1); rc=$?
[ "$rc" = 35 ] || { echo "$out"; echo "FAIL: bad shard"; exit 1; }
echo PASS
]=] bash "$<TARGET_FILE:asymov>")
set_tests_properties(cli.bench.paper_shards_merge PROPERTIES LABELS cli TIMEOUT 300)
asymov_cli_test(plan.missing_roadmap 32 [=[no-such\.rm: cannot open roadmap file]=]
                -- plan ${FB} --robot forklift-1 --goal "-3 2.0 1.57 0" --roadmap-in no-such.rm)
asymov_cli_test(plan.roadmap_not_a_roadmap 30 [=[: not an aSyMov roadmap file]=]
                -- plan ${FB} --robot forklift-1 --goal "-3 2.0 1.57 0" --roadmap-in gripper/domain.pddl)
asymov_cli_test(plan.deterministic --repeat-same 0 [=[solved]=]
                -- plan ${FB} --robot forklift-1 --goal "-4.0 -0.5 1.57 0" --seed 7)
if(EXISTS "${ASYMOV_OMPLAPP_DIR}/Easy.cfg")
  asymov_cli_test(plan.omplapp_easy_solved --file-match @TMP@/e.json [=["status": "solved"]=]
                  0 [=[^Easy: solved. ]=]
                  -- plan "${ASYMOV_OMPLAPP_DIR}/Easy.cfg" --json @TMP@/e.json --roadmap-out @TMP@/e.rm)
endif()

# ---------------------------------------------------------------------- scene and golden images
# engine/scene unit tests (no GL: every build, label "unit"), and — with the renderer — the
# golden-image tests (tests/golden/README.md, label "golden") and the render / export-video CLI
# tests. Everything that draws pins Mesa's llvmpipe over EGL surfaceless; without an EGL
# context the golden tests skip loudly (ctest counts them as skipped, not passed).
add_executable(asymov_scene_tests golden/test_scene.cpp)
target_link_libraries(asymov_scene_tests PRIVATE asymov::engine GTest::gtest_main asymov::warnings)
target_compile_definitions(asymov_scene_tests PRIVATE ASYMOV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(asymov_scene_tests
  TEST_PREFIX "unit."
  DISCOVERY_TIMEOUT 60
  PROPERTIES LABELS unit TIMEOUT 60)

if(ASYMOV_BUILD_UI)
  set(ASYMOV_MESA_ENV
      "EGL_PLATFORM=surfaceless" "LIBGL_ALWAYS_SOFTWARE=1" "GALLIUM_DRIVER=llvmpipe")
  if(EXISTS /usr/share/glvnd/egl_vendor.d/50_mesa.json)
    list(APPEND ASYMOV_MESA_ENV
         "__EGL_VENDOR_LIBRARY_FILENAMES=/usr/share/glvnd/egl_vendor.d/50_mesa.json")
  endif()
  add_executable(asymov_golden_tests golden/test_golden.cpp)
  target_link_libraries(asymov_golden_tests PRIVATE asymov::engine asymov_render GTest::gtest
                        asymov::warnings)
  target_compile_definitions(asymov_golden_tests PRIVATE
    ASYMOV_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    ASYMOV_GOLDEN_OUT="${CMAKE_CURRENT_BINARY_DIR}/golden-out")
  gtest_discover_tests(asymov_golden_tests
    TEST_PREFIX "golden."
    DISCOVERY_TIMEOUT 60
    PROPERTIES LABELS golden TIMEOUT 120 ENVIRONMENT "${ASYMOV_MESA_ENV}"
               SKIP_REGULAR_EXPRESSION "golden test NOT run")

  # render / export-video end to end (label cli).
  set(GOLDEN_PLAN ${CMAKE_CURRENT_SOURCE_DIR}/golden/two-forklifts.plan.json)
  asymov_cli_test(render.initial_png --file-match @TMP@/fb.png PNG
                  0 [=[fb\.png: 320x180, forklifts-blocked at t = 0\.000 s, [0-9]+ bodies]=]
                  -- render ${FB} -o @TMP@/fb.png --size 320x180 --backend egl)
  asymov_cli_test(render.plan_time_overlays_ui --file-match @TMP@/m.png PNG
                  0 [=[m\.png: 320x180, forklifts-blocked at t = 3\.000 s]=]
                  -- render ${FB} -o @TMP@/m.png --size 320x180 --backend egl --plan ${GOLDEN_PLAN}
                     --time 3 --overlay trajectories,labels,roadmaps --roadmap-nodes 30
                     --camera iso --ui)
  # Without --plan, a time plans the scenario first (seed 1) with the hybrid planner.
  asymov_cli_test(render.time_plans_first 0
                  [=[planned in [0-9]+ steps]=]
                  -- render ${FB} -o @TMP@/x.png --time 2 --size 320x180 --backend egl)
  asymov_cli_test(render.bad_size 35 [=[--size: '12x' is not WIDTHxHEIGHT]=]
                  -- render ${FB} -o @TMP@/x.png --size 12x)
  asymov_cli_test(render.bad_camera 35 [=[--camera: unknown camera 'side'. expected scenario, top, iso, front]=]
                  -- render ${FB} -o @TMP@/x.png --camera side --backend egl)
  asymov_cli_test(render.bad_overlay 35 [=[--overlay: unknown overlay 'paths']=]
                  -- render ${FB} -o @TMP@/x.png --overlay paths)
  asymov_cli_test(render.bad_backend 35 [=[--backend: unknown backend 'vulkan']=]
                  -- render ${FB} -o @TMP@/x.png --backend vulkan)
  asymov_cli_test(render.missing_scenario 32 [=[no-such\.yaml: cannot open]=]
                  -- render no-such.yaml -o @TMP@/x.png)
  asymov_cli_test(render.bad_plan 30 [=[gripper/domain\.pddl:]=]
                  -- render ${FB} -o @TMP@/x.png --plan gripper/domain.pddl --backend egl)
  asymov_cli_test(export_video.mp4 --file-match @TMP@/v.mp4 ftyp
                  0 [=[v\.mp4: 61 frames, 320x180 at 10 fps \(6\.00 s of plan at speed 1\), libx264]=]
                  -- export-video ${FB} -o @TMP@/v.mp4 --size 320x180 --fps 10 --backend egl
                     --plan ${GOLDEN_PLAN})
  asymov_cli_test(export_video.mpeg4_speed --file-match @TMP@/v.mp4 ftyp
                  0 [=[v\.mp4: 16 frames, 160x90 at 5 fps \(6\.00 s of plan at speed 2\), mpeg4]=]
                  -- export-video ${FB} -o @TMP@/v.mp4 --size 160x90 --fps 5 --speed 2
                     --encoder mpeg4 --backend egl --plan ${GOLDEN_PLAN})
  asymov_cli_test(export_video.plans_first 0
                  [=[planned in [0-9]+ steps]=]
                  -- export-video ${FB} -o @TMP@/v.mp4 --size 320x180 --fps 10 --speed 20
                     --backend egl)
  asymov_cli_test(export_video.odd_size 35 [=[must have an even width and height]=]
                  -- export-video ${FB} -o @TMP@/v.mp4 --size 321x180 --plan ${GOLDEN_PLAN})
  asymov_cli_test(export_video.unknown_encoder --no-file @TMP@/v.mp4 35
                  [=[video encoder 'h266' is not available]=]
                  -- export-video ${FB} -o @TMP@/v.mp4 --size 320x180 --encoder h266
                     --backend egl --plan ${GOLDEN_PLAN})
  foreach(t render.initial_png render.plan_time_overlays_ui render.time_plans_first
            render.bad_camera render.bad_plan export_video.mp4 export_video.mpeg4_speed
            export_video.plans_first export_video.unknown_encoder)
    set_tests_properties(cli.${t} PROPERTIES ENVIRONMENT "${ASYMOV_MESA_ENV}")
  endforeach()
  # The GLFW backend needs a display: the configure-time one, else a virtual X server
  # (xvfb-run, installed by packaging/install-deps.sh); skipped loudly without either.
  find_program(XVFB_RUN xvfb-run)
  if(DEFINED ENV{DISPLAY} AND NOT "$ENV{DISPLAY}" STREQUAL "")
    asymov_cli_test(render.glfw_backend --file-match @TMP@/g.png PNG 0 [=[GLFW]=]
                    -- render ${FB} -o @TMP@/g.png --size 320x180 --backend glfw)
  elseif(XVFB_RUN)
    add_test(NAME cli.render.glfw_backend_xvfb
             COMMAND bash "${ASYMOV_CLI_SCRIPT}" 0 [=[GLFW]=]
                     -- ${XVFB_RUN} -a -s "-screen 0 640x480x24" "$<TARGET_FILE:asymov>" render ${FB}
                        -o ${CMAKE_CURRENT_BINARY_DIR}/glfw-xvfb.png --size 320x180 --backend glfw)
    set_tests_properties(cli.render.glfw_backend_xvfb PROPERTIES LABELS cli TIMEOUT 120
                         ENVIRONMENT "${ASYMOV_MESA_ENV}")
  else()
    add_test(NAME cli.render.glfw_backend_SKIPPED
             COMMAND bash -c "echo 'SKIPPED: no DISPLAY at configure time: the GLFW-window render test did NOT run' >&2; exit 77")
    set_tests_properties(cli.render.glfw_backend_SKIPPED PROPERTIES LABELS cli SKIP_RETURN_CODE 77)
  endif()
endif()

# ---------------------------------------------------------------------- the editor (issue 7)
# Golden images of the editor headless (tests/golden/test_editor.cpp, label "golden") and the
# `asymov edit` command lines (label "cli"): scripts, their errors, a broken PDDL file shown in
# the UI, no display.
if(ASYMOV_BUILD_UI)
  # The editor's crash recovery and the limits of its own files (no GL), label "unit".
  add_executable(asymov_editor_unit_tests unit/test_recovery.cpp)
  target_link_libraries(asymov_editor_unit_tests PRIVATE asymov_editor GTest::gtest_main
                        asymov::warnings)
  gtest_discover_tests(asymov_editor_unit_tests
    TEST_PREFIX "unit."
    DISCOVERY_TIMEOUT 60
    NO_PRETTY_VALUES
    PROPERTIES LABELS unit TIMEOUT 60)

  add_executable(asymov_editor_golden_tests golden/test_editor.cpp)
  target_link_libraries(asymov_editor_golden_tests PRIVATE asymov_editor asymov_render
                        GTest::gtest asymov::warnings)
  target_compile_definitions(asymov_editor_golden_tests PRIVATE
    ASYMOV_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    ASYMOV_GOLDEN_OUT="${CMAKE_CURRENT_BINARY_DIR}/golden-out")
  gtest_discover_tests(asymov_editor_golden_tests
    TEST_PREFIX "golden."
    DISCOVERY_TIMEOUT 60
    PROPERTIES LABELS golden TIMEOUT 180 ENVIRONMENT "${ASYMOV_MESA_ENV}"
               SKIP_REGULAR_EXPRESSION "golden test NOT run")

  # Scripts hold semicolons, which asymov_cli_test's argument list would split: these call
  # the runner directly, each script one bracket argument.
  add_test(NAME cli.edit.headless_screenshot
           COMMAND bash "${ASYMOV_CLI_SCRIPT}" --file-match @TMP@/e.png PNG
                   0 [=[e\.png: 480x270, forklifts-blocked, search state 1]=]
                   -- "$<TARGET_FILE:asymov>" edit ${FB} --headless --size 480x270 --seed 1
                      --screenshot @TMP@/e.png
                      --do [=[run-steps 5; select-state 1; toggle-roadmaps; camera top]=])
  add_test(NAME cli.edit.unknown_command
           COMMAND bash "${ASYMOV_CLI_SCRIPT}" --no-file @TMP@/e.png
                   35 [=[--do: command 2 'frobnicate 3': unknown command 'frobnicate'. expected one of run-steps]=]
                   -- "$<TARGET_FILE:asymov>" edit ${FB} --headless --screenshot @TMP@/e.png
                      --do [=[run-steps 2; frobnicate 3]=])
  add_test(NAME cli.edit.bad_argument
           COMMAND bash "${ASYMOV_CLI_SCRIPT}"
                   35 [=[--do: command 1 'run-steps x': argument 1 'x' is not an integer]=]
                   -- "$<TARGET_FILE:asymov>" edit ${FB} --headless --do [=[run-steps x]=])
  add_test(NAME cli.edit.no_such_state
           COMMAND bash "${ASYMOV_CLI_SCRIPT}" 30 [=[command 2 'select-state 99': no state 99]=]
                   -- "$<TARGET_FILE:asymov>" edit ${FB} --headless --seed 1
                      --do [=[run-steps 2; select-state 99]=])
  add_test(NAME cli.edit.scrub_without_plan
           COMMAND bash "${ASYMOV_CLI_SCRIPT}" 30 [=[command 1 'scrub 3': no plan yet]=]
                   -- "$<TARGET_FILE:asymov>" edit ${FB} --headless --do [=[scrub 3]=])
  foreach(t headless_screenshot unknown_command bad_argument no_such_state scrub_without_plan)
    set_tests_properties(cli.edit.${t} PROPERTIES LABELS cli TIMEOUT 60
                         WORKING_DIRECTORY "${ASYMOV_TEST_DATA_DIR}"
                         ENVIRONMENT "${ASYMOV_MESA_ENV}")
  endforeach()
  # Without a display and without --headless: a clear message and exit 24, not a crash in
  # glfwInit.
  add_test(NAME cli.edit.no_display
           COMMAND bash "${ASYMOV_CLI_SCRIPT}" 24 [=[no display .* the editor window cannot open]=]
                   -- env -u DISPLAY -u WAYLAND_DISPLAY "$<TARGET_FILE:asymov>" edit ${FB})
  set_tests_properties(cli.edit.no_display PROPERTIES LABELS cli TIMEOUT 60)
  # The window mode itself (GLFW, GLX on Mesa) on a virtual X server, where xvfb-run exists
  # (packaging/install-deps.sh installs it): load, run the search flat out while drawing 60
  # frames to buffer swap, print the frame times, quit. Skipped loudly without Xvfb.
  if(XVFB_RUN)
    add_test(NAME cli.edit.window_xvfb
             COMMAND bash "${ASYMOV_CLI_SCRIPT}" 0
                     [=[measure-frames: 60 frames at [0-9]+x[0-9]+ in the window, to buffer swap]=]
                     -- ${XVFB_RUN} -a -s "-screen 0 1280x800x24" "$<TARGET_FILE:asymov>" edit ${FB}
                        --size 960x540 --seed 1 --measure-frames 60)
    set_tests_properties(cli.edit.window_xvfb PROPERTIES LABELS cli TIMEOUT 180
                         ENVIRONMENT "${ASYMOV_MESA_ENV}")
  else()
    add_test(NAME cli.edit.window_xvfb
             COMMAND bash -c "echo 'window test NOT run: xvfb-run not found (apt-get install xvfb)'")
    set_tests_properties(cli.edit.window_xvfb PROPERTIES LABELS cli
                         SKIP_REGULAR_EXPRESSION "window test NOT run")
  endif()
  # Crash recovery in the window (tests/cli/recovery_window_test.sh): an edit made by a --do
  # script, the editor killed with SIGKILL, the next window session recovers, saves and quits.
  get_filename_component(FB_DIR ${FB} DIRECTORY)
  if(XVFB_RUN)
    add_test(NAME cli.edit.recovery_window_xvfb
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/recovery_window_test.sh
                     "$<TARGET_FILE:asymov>" "${FB_DIR}" "${XVFB_RUN}")
    set_tests_properties(cli.edit.recovery_window_xvfb PROPERTIES LABELS cli TIMEOUT 120
                         ENVIRONMENT "${ASYMOV_MESA_ENV}")
  else()
    add_test(NAME cli.edit.recovery_window_xvfb
             COMMAND bash -c "echo 'window recovery test NOT run: xvfb-run not found (apt-get install xvfb)'")
    set_tests_properties(cli.edit.recovery_window_xvfb PROPERTIES LABELS cli
                         SKIP_REGULAR_EXPRESSION "window recovery test NOT run")
  endif()
  # A broken PDDL domain (a copy of forklifts-blocked with a stray token) loads into the UI's
  # error view: the screenshot is written, the located error is printed, exit 30.
  add_test(NAME cli.edit.broken_pddl_shown
           COMMAND bash -c [=[
set -u
asymov=$1 src=$2
t=$(mktemp -d "${TMPDIR:-/tmp}/asymov-edit.XXXXXX") || exit 2
trap 'rm -rf "$t"' EXIT
cp "$src"/*.yaml "$src"/*.pddl "$t"/
sed -i '3s/^/  (:frobnicate)\n/' "$t/domain.pddl"
out=$("$asymov" edit "$t/scenario.yaml" --headless --size 640x360 --screenshot "$t/e.png" 2>&1)
rc=$?
echo "$out"
[ "$rc" = 30 ] || { echo "FAIL: expected exit 30, got $rc"; exit 1; }
grep -Eq 'domain\.pddl:3:[0-9]+: ' <<<"$out" || { echo "FAIL: no error located at domain.pddl:3"; exit 1; }
[ -s "$t/e.png" ] || { echo "FAIL: no screenshot"; exit 1; }
echo PASS
]=] bash "$<TARGET_FILE:asymov>" "${FB_DIR}")
  set_tests_properties(cli.edit.broken_pddl_shown PROPERTIES LABELS cli TIMEOUT 60
                       ENVIRONMENT "${ASYMOV_MESA_ENV}")
  # A recorded search replayed in the editor: `plan --trace`, then load-trace / trace-step /
  # select-state; the replayed tree has the run's states, a bad trace line is located.
  add_test(NAME cli.edit.trace_replay
           COMMAND bash -c [=[
set -u
asymov=$1 sc=$2
t=$(mktemp -d "${TMPDIR:-/tmp}/asymov-trace.XXXXXX") || exit 2
trap 'rm -rf "$t"' EXIT
"$asymov" plan "$sc" --seed 1 --max-steps 60 --trace "$t/run.jsonl" >/dev/null 2>&1
[ -s "$t/run.jsonl" ] || { echo "FAIL: no trace written"; exit 1; }
out=$("$asymov" edit "$sc" --headless --size 640x360 --screenshot "$t/e.png" \
      --do "load-trace $t/run.jsonl; trace-step 40; select-state 3; tab log" 2>&1)
rc=$?
echo "$out"
[ "$rc" = 0 ] || { echo "FAIL: expected exit 0, got $rc"; exit 1; }
[ -s "$t/e.png" ] || { echo "FAIL: no screenshot"; exit 1; }
head -c 300 "$t/run.jsonl" > "$t/bad.jsonl"; printf '\n{oops\n' >> "$t/bad.jsonl"
out=$("$asymov" edit "$sc" --headless --size 640x360 --do "load-trace $t/bad.jsonl" 2>&1)
rc=$?
echo "$out"
[ "$rc" = 30 ] || { echo "FAIL: expected exit 30 for a bad trace, got $rc"; exit 1; }
grep -Eq 'bad\.jsonl:[0-9]+: ' <<<"$out" || { echo "FAIL: the bad line is not located"; exit 1; }
echo PASS
]=] bash "$<TARGET_FILE:asymov>" "${FB}")
  set_tests_properties(cli.edit.trace_replay PROPERTIES LABELS cli TIMEOUT 120
                       ENVIRONMENT "${ASYMOV_MESA_ENV}")
endif()

# The hybrid planner (links, binding, search, the paper's scenarios): label "unit".
add_executable(asymov_hybrid_tests unit/test_hybrid.cpp)
target_link_libraries(asymov_hybrid_tests PRIVATE asymov::engine GTest::gtest_main
                      asymov::warnings)
target_compile_definitions(asymov_hybrid_tests PRIVATE
  ASYMOV_TEST_DATA="${ASYMOV_TEST_DATA_DIR}"
  ASYMOV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(asymov_hybrid_tests
  TEST_PREFIX "unit."
  WORKING_DIRECTORY "${ASYMOV_TEST_DATA_DIR}"
  DISCOVERY_TIMEOUT 60
  NO_PRETTY_VALUES
  PROPERTIES LABELS unit TIMEOUT 300)

# --- the fuzzers' finds (tests/data/fuzz/, README "Fuzzing") through the CLI: each a clean,
# located error (exit 30), never a crash
asymov_cli_test(fuzz.plan_entry_without_action 30
                [=[^fuzz/plan_json/action-without-action\.json:2:11: missing 'action'. expected the ground action as text$]=]
                -- validate ${FB_SCENARIO} fuzz/plan_json/action-without-action.json)
asymov_cli_test(fuzz.plan_empty 30
                [=[^fuzz/plan_json/empty\.json:1:1: expected a JSON object at the top level$]=]
                -- validate ${FB_SCENARIO} fuzz/plan_json/empty.json)
asymov_cli_test(fuzz.world_empty 30
                [=[^fuzz/world_yaml/empty\.yaml:1:1: expected a YAML map at the top level, got nothing$]=]
                -- check fuzz/world_yaml/empty.yaml)
asymov_cli_test(fuzz.scenario_nul_byte 30
                [=[^fuzz/scenario_yaml/nul-byte\.yaml:2:9: binary data. expected a YAML text file$]=]
                -- check fuzz/scenario_yaml/nul-byte.yaml)
asymov_cli_test(fuzz.links_composition_without_robot 30
                [=[composition-without-robot\.yaml:2:5: missing 'robot'. expected the composition's world robot$]=]
                -- plan fuzz/cli/links-composition-without-robot.yaml)

# --- asymov's three binaries (app/face.hpp, README "CLI memory"): the PDDL commands load none
# of the other commands' libraries (the dynamic loader's log), the others are handed on, and a
# missing binary is a clear error (tests/cli/faces_test.sh).
set(ASYMOV_FACES_CASES pddl_libraries geometry_libraries missing_face)
if(ASYMOV_BUILD_UI)
  list(APPEND ASYMOV_FACES_CASES ui_libraries)
endif()
foreach(case IN LISTS ASYMOV_FACES_CASES)
  add_test(NAME cli.faces.${case}
           COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/cli/faces_test.sh" "$<TARGET_FILE:asymov>"
                   ${case}
           WORKING_DIRECTORY "${ASYMOV_TEST_DATA_DIR}")
  set_tests_properties(cli.faces.${case} PROPERTIES LABELS cli TIMEOUT 60)
endforeach()

# --- limits (README "Limits"): adversarial inputs generated at test time (tests/cli/
# limits_test.sh), each run under `ulimit -v`, each ending with its located limit error.
set(ASYMOV_LIMITS_CASES
  pddl_million_objects pddl_duplicate_object_among_million pddl_forall_precondition
  pddl_forall_effect pddl_two_free_parameters pddl_ground_flags pddl_ground_memory
  plan_ground_flag world_triangles urdf_huge_number yaml_million_commas
  yaml_deep_nesting yaml_dev_zero yaml_many_errors world_huge_number world_huge_pose
  world_nan_scale scenario_huge_seed mesh_ten_million_triangles mesh_triangle_flag
  mesh_file_size mesh_importer_crash mesh_wrong_content cfg_huge_number plan_json_commas
  plan_json_huge_time cli_nan)
if(ASYMOV_BUILD_UI)
  list(APPEND ASYMOV_LIMITS_CASES script_frames)
endif()
foreach(case IN LISTS ASYMOV_LIMITS_CASES)
  add_test(NAME cli.limits.${case}
           COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/cli/limits_test.sh" "$<TARGET_FILE:asymov>"
                   ${case})
  set_tests_properties(cli.limits.${case} PROPERTIES LABELS cli TIMEOUT 60)
endforeach()
