# The planner library: one target per part, dependencies declared, no GL/ImGui/threads.
add_library(asymov_common INTERFACE)
target_include_directories(asymov_common INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(asymov_common INTERFACE asymov::warnings)

add_library(asymov_pddl STATIC pddl/parser.cpp)
target_link_libraries(asymov_pddl PUBLIC asymov_common)

add_library(asymov_task STATIC task/ground_task.cpp task/grounder.cpp)
target_link_libraries(asymov_task PUBLIC asymov_pddl)

add_library(asymov_symbolic STATIC symbolic/state.cpp symbolic/relaxed.cpp symbolic/search.cpp
                                   symbolic/validate.cpp symbolic/landmarks.cpp)
target_link_libraries(asymov_symbolic PUBLIC asymov_task asymov_pddl)

# Everything the faces link.
add_library(asymov_engine INTERFACE)
add_library(asymov::engine ALIAS asymov_engine)
target_link_libraries(asymov_engine INTERFACE asymov_symbolic)
