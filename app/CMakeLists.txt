# `asymov`, built as three executables so that a command loads only the libraries it uses
# (face.hpp, README "CLI memory"): asymov (the PDDL commands; hands the others on),
# asymov-geometry (+ worlds, collision, roadmaps, hybrid planning: no GL, no FFmpeg) and, with
# ASYMOV_BUILD_UI, asymov-ui (+ render, export-video, edit). One main.cpp, built per face.
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
# Every face knows whether the build has the renderer: the command list and `bench render`.
if(ASYMOV_BUILD_UI)
  add_compile_definitions(ASYMOV_HAVE_UI=1)
endif()

# The PDDL commands: the PDDL half of the engine only (no Eigen, assimp, FCL, OMPL, GL).
add_library(asymov_app_pddl OBJECT cmd_pddl.cpp ground_limit_flags.cpp face.cpp)
target_link_libraries(asymov_app_pddl PUBLIC asymov_symbolic CLI11::CLI11)

# The commands on worlds, roadmaps and the hybrid planner.
add_library(asymov_app_geometry OBJECT cmd_check.cpp cmd_plan.cpp cmd_bench.cpp cmd_hybrid.cpp
                                       cmd_bench_paper.cpp cmd_validate.cpp limit_flags.cpp)
target_link_libraries(asymov_app_geometry PUBLIC asymov_app_pddl asymov::engine
                                          nlohmann_json::nlohmann_json)
# OMPL's planners, for `asymov bench roadmap` only (cmd_bench.cpp).
find_package(ompl REQUIRED)
target_include_directories(asymov_app_geometry SYSTEM PUBLIC ${OMPL_INCLUDE_DIRS})
target_link_libraries(asymov_app_geometry PUBLIC ${OMPL_LIBRARIES})

if(ASYMOV_BUILD_UI)
  # render / export-video / edit / bench render: the renderer, the video encoder, the editor.
  add_library(asymov_app_ui OBJECT cmd_render.cpp cmd_edit.cpp)
  target_link_libraries(asymov_app_ui PUBLIC asymov_app_geometry asymov_render asymov_video
                                             asymov_editor)
endif()

# `asymov --version`'s second line: the commit, refreshed at every build (cmake/git_version.cmake
# rewrites git_version.hpp only when it changes).
add_custom_target(
  asymov_git_version
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/git_version.hpp -P ${PROJECT_SOURCE_DIR}/cmake/git_version.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/git_version.hpp
  VERBATIM)

# asymov_face(TARGET OUTPUT_NAME FACE OBJECTS...): main.cpp with ASYMOV_FACE=FACE, linking the
# object libraries OBJECTS (each one named: an object library's objects go only into the targets
# that link it directly).
function(asymov_face target output face)
  add_executable(${target} main.cpp)
  set_target_properties(${target} PROPERTIES OUTPUT_NAME ${output})
  target_compile_definitions(${target} PRIVATE ASYMOV_VERSION="${PROJECT_VERSION}"
                                               ASYMOV_FACE=${face})
  add_dependencies(${target} asymov_git_version)
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
  target_link_libraries(${target} PRIVATE ${ARGN})
endfunction()

asymov_face(asymov asymov 0 asymov_app_pddl)
asymov_face(asymov_geometry asymov-geometry 1 asymov_app_pddl asymov_app_geometry)
# Building `asymov` builds the binaries it hands commands to.
add_dependencies(asymov asymov_geometry)
if(ASYMOV_BUILD_UI)
  asymov_face(asymov_ui asymov-ui 2 asymov_app_pddl asymov_app_geometry asymov_app_ui)
  add_dependencies(asymov asymov_ui)
endif()
