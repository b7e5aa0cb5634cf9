add_executable(asymov main.cpp cmd_pddl.cpp cmd_check.cpp cmd_plan.cpp cmd_bench.cpp cmd_hybrid.cpp
                      cmd_bench_paper.cpp)
target_compile_definitions(asymov PRIVATE ASYMOV_VERSION="${PROJECT_VERSION}")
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
