# The planner library: one target per part, dependencies declared, no GL/ImGui/threads.
add_library(asymov_common INTERFACE)
target_include_directories(asymov_common INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(asymov_common INTERFACE asymov::warnings)

add_library(asymov_pddl STATIC pddl/parser.cpp)
target_link_libraries(asymov_pddl PUBLIC asymov_common)

add_library(asymov_task STATIC task/ground_task.cpp task/grounder.cpp)
target_link_libraries(asymov_task PUBLIC asymov_pddl)

add_library(asymov_symbolic STATIC symbolic/state.cpp symbolic/relaxed.cpp symbolic/search.cpp
                                   symbolic/validate.cpp symbolic/landmarks.cpp
                                   symbolic/symmetry.cpp)
target_link_libraries(asymov_symbolic PUBLIC asymov_task asymov_pddl)

# World model and its loaders (Eigen, yaml-cpp, assimp, urdfdom). No FCL here.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(assimp REQUIRED)
find_package(urdfdom REQUIRED)
add_library(asymov_world STATIC world/world.cpp world/kinematics.cpp world/composition.cpp
                                world/mesh_loader.cpp world/urdf_loader.cpp
                                world/scenario_loader.cpp world/omplapp.cpp)
target_link_libraries(asymov_world PUBLIC asymov_common Eigen3::Eigen
                                   PRIVATE yaml-cpp assimp::assimp ${urdfdom_LIBRARIES})
target_include_directories(asymov_world SYSTEM PRIVATE ${urdfdom_INCLUDE_DIRS})

# Collision on FCL 0.7: geometry, broad phase, validity / motion / distance queries.
find_package(fcl REQUIRED)
add_library(asymov_collision STATIC collision/collision.cpp)
target_link_libraries(asymov_collision PUBLIC asymov_world PRIVATE fcl)

# Roadmaps on OMPL's sampling and nearest-neighbour pieces (no OMPL planner inside).
find_package(ompl REQUIRED)
add_library(asymov_roadmap STATIC roadmap/roadmap.cpp roadmap/grasp_placement.cpp)
target_link_libraries(asymov_roadmap PUBLIC asymov_collision PRIVATE ${OMPL_LIBRARIES})
target_include_directories(asymov_roadmap SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})

# Timed trajectories of a plan, sampled at any time; the plan file (JSON, read with yaml-cpp's
# located marks); coordination with timing and the geometric replay (collision checks).
add_library(asymov_trajectory STATIC trajectory/trajectory.cpp trajectory/coordinate.cpp
                                     trajectory/replay.cpp)
target_link_libraries(asymov_trajectory PUBLIC asymov_world asymov_collision PRIVATE yaml-cpp)

# The plain-data Scene of a world at a state, with overlays (roadmaps, paths, labels): what
# ui/render draws. No GL here.
add_library(asymov_scene STATIC scene/scene.cpp)
target_link_libraries(asymov_scene PUBLIC asymov_world asymov_trajectory asymov_roadmap)

# The link between symbolic and geometric (links file, binding) and the aSyMov search.
add_library(asymov_hybrid STATIC hybrid/model.cpp hybrid/generate.cpp hybrid/planner.cpp
                                  hybrid/problem.cpp)
target_link_libraries(asymov_hybrid PUBLIC asymov_symbolic asymov_roadmap asymov_trajectory
                                    PRIVATE yaml-cpp)

# Everything the faces link.
add_library(asymov_engine INTERFACE)
add_library(asymov::engine ALIAS asymov_engine)
target_link_libraries(asymov_engine INTERFACE asymov_symbolic asymov_world asymov_collision
                                            asymov_roadmap asymov_trajectory asymov_scene
                                            asymov_hybrid)
