cmake_minimum_required(VERSION 3.25)
project(asymov_studio VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "aSyMov Studio: hybrid task + motion + manipulation planning")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(ASYMOV_BUILD_UI "Build ui/ (renderer, editor). OFF builds the headless faces only." ON)
# The editor's planner worker (ui/session: no GL, no ImGui) — with the UI, and on its own for
# the TSan stage, which builds the thread tests without the renderer.
option(ASYMOV_BUILD_SESSION "Build ui/session (the planner worker thread) without the rest of ui/"
       OFF)
option(ASYMOV_BUILD_TESTS "Build the tests" ON)
option(ASYMOV_BUILD_BENCH "Build the benchmarks in tests/bench" ON)
option(ASYMOV_WERROR "Treat warnings as errors (CI turns this on)" OFF)
set(ASYMOV_SANITIZE "" CACHE STRING "Sanitizers: empty, 'address,undefined' or 'thread'")
# libFuzzer targets in tests/fuzz (clang; the `fuzz` preset, README "Fuzzing").
option(ASYMOV_FUZZ "Build the libFuzzer targets of tests/fuzz (clang only)" OFF)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(AsymovWarnings)

find_package(fmt REQUIRED)

if(ASYMOV_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "ASYMOV_FUZZ needs clang (libFuzzer): use the fuzz preset")
  endif()
  if(ASYMOV_SANITIZE)
    message(FATAL_ERROR "ASYMOV_FUZZ brings its own sanitizers: leave ASYMOV_SANITIZE empty")
  endif()
  # Every library the fuzzers link is instrumented for coverage, ASan and UBSan (UB aborts).
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

add_subdirectory(engine)
if(ASYMOV_BUILD_UI)
  add_subdirectory(ui)
elseif(ASYMOV_BUILD_SESSION)
  add_subdirectory(ui/session)
endif()
add_subdirectory(app)
# Install rules, the man page and the Debian package (CPack DEB): README "Packaging".
add_subdirectory(packaging)

if(ASYMOV_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ASYMOV_BUILD_BENCH)
  add_subdirectory(tests/bench)
endif()
if(ASYMOV_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
