add_executable(asymov main.cpp cmd_pddl.cpp cmd_check.cpp cmd_plan.cpp cmd_bench.cpp cmd_hybrid.cpp
                      cmd_bench_paper.cpp limit_flags.cpp)
target_compile_definitions(asymov PRIVATE ASYMOV_VERSION="${PROJECT_VERSION}")
# `asymov --version`'s second line: the commit, refreshed at every build (cmake/git_version.cmake
# rewrites git_version.hpp only when it changes).
add_custom_target(
  asymov_git_version
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/git_version.hpp -P ${PROJECT_SOURCE_DIR}/cmake/git_version.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/git_version.hpp
  VERBATIM)
add_dependencies(asymov asymov_git_version)
target_include_directories(asymov PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
target_link_libraries(asymov PRIVATE asymov::engine CLI11::CLI11 nlohmann_json::nlohmann_json)
# OMPL's planners, for `asymov bench roadmap` only (cmd_bench.cpp).
find_package(ompl REQUIRED)
target_include_directories(asymov SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
target_link_libraries(asymov PRIVATE ${OMPL_LIBRARIES})
# render / export-video / bench render: only with the renderer (ASYMOV_BUILD_UI).
if(ASYMOV_BUILD_UI)
  target_sources(asymov PRIVATE cmd_render.cpp cmd_edit.cpp)
  target_compile_definitions(asymov PRIVATE ASYMOV_HAVE_UI=1)
  target_link_libraries(asymov PRIVATE asymov_render asymov_video asymov_editor)
endif()
