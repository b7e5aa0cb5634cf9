# ui/: the GL renderer (render/), video encoding (video/), and — with issue 7 — the editor
# panels and the planner worker thread. With ASYMOV_BUILD_UI=OFF this folder is not entered at
# all, and the headless faces in app/ build and run without it.
find_package(PkgConfig REQUIRED)
pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy)
pkg_check_modules(GLFW3 REQUIRED IMPORTED_TARGET glfw3)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
pkg_check_modules(LIBAV REQUIRED IMPORTED_TARGET libavcodec libavformat libavutil libswscale)

add_subdirectory(${PROJECT_SOURCE_DIR}/shaders ${CMAKE_CURRENT_BINARY_DIR}/shaders)

# The renderer of scene::Scene, its contexts (GLFW window / EGL headless), images, ImGui.
add_library(asymov_render STATIC render/context.cpp render/camera.cpp render/image.cpp
                                 render/renderer.cpp render/imgui_layer.cpp)
target_include_directories(asymov_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(asymov_render PUBLIC asymov_scene asymov::warnings
                      PRIVATE asymov_shaders PkgConfig::EPOXY PkgConfig::GLFW3 PkgConfig::STB
                              PkgConfig::IMGUI)

# MP4 files from frames (libavcodec / libavformat / libswscale), encoded on a thread of its own.
find_package(Threads REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(yaml-cpp REQUIRED)
add_library(asymov_video STATIC video/video.cpp)
target_include_directories(asymov_video PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(asymov_video PUBLIC asymov_render asymov::warnings
                      PRIVATE PkgConfig::LIBAV Threads::Threads)

# The planner worker thread and its snapshots (no GL): also built alone for the TSan stage.
add_subdirectory(session)

# The editor (issue 7): layout, panels, viewport, scripting. Depends on the renderer, the
# video encoder and the session.
add_library(asymov_editor STATIC editor/search_panels.cpp editor/editor.cpp editor/script.cpp
                                  editor/settings.cpp editor/world_edit.cpp)
target_include_directories(asymov_editor PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(asymov_editor PUBLIC asymov_session asymov_render asymov_video
                                           asymov::warnings
                      PRIVATE PkgConfig::IMGUI PkgConfig::GLFW3 PkgConfig::EPOXY yaml-cpp
                              nlohmann_json::nlohmann_json)
