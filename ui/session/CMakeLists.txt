# PlannerSession (the planner's worker thread, snapshots) and TraceReplay: no GL, no ImGui.
find_package(Threads REQUIRED)
find_package(nlohmann_json REQUIRED)
add_library(asymov_session STATIC session.cpp trace_replay.cpp events.cpp)
target_include_directories(asymov_session PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(asymov_session PUBLIC asymov::engine Threads::Threads asymov::warnings
                      PRIVATE nlohmann_json::nlohmann_json)
