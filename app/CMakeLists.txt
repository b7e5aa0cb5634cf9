add_executable(asymov main.cpp cmd_pddl.cpp cmd_check.cpp)
target_compile_definitions(asymov PRIVATE ASYMOV_VERSION="${PROJECT_VERSION}")
find_package(CLI11 REQUIRED)
target_link_libraries(asymov PRIVATE asymov::engine CLI11::CLI11)
