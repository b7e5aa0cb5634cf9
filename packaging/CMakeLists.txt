# Install rules and the Debian package (CPack DEB). README "Packaging"; tested by
# packaging/test-deb.sh (not part of CI: it installs the package on the machine) and, on a
# freshly bootstrapped Debian 12 where apt resolves every Depends, packaging/test-deb-fresh.sh.
#
# Installed layout (prefix /usr in the package):
#   bin/asymov                                   the program: its PDDL commands, and the
#                                                launcher of the two below (app/face.hpp)
#   libexec/asymov-studio/asymov-geometry        its commands on worlds, roadmaps, hybrid plans
#   libexec/asymov-studio/asymov-ui              render, export-video, edit (shaders embedded)
#   share/asymov-studio/assets/                  scenarios, worlds, meshes, PDDL, links files;
#                                                found from bin/ and libexec/asymov-studio/
#                                                at run time (app/paths.hpp)
#   share/applications/asymov-studio.desktop     desktop entry (runs `asymov`: the editor)
#   share/icons/hicolor/scalable/apps/asymov-studio.svg
#   share/man/man1/asymov.1.gz                   generated from the CLI's --help (gen-man.sh)
#   share/bash-completion/completions/asymov
#   share/doc/asymov-studio/{copyright,README.md}

# app/paths.hpp looks for <exe>/../share/asymov-studio: the literal "share", not
# CMAKE_INSTALL_DATADIR, so that the two cannot disagree.
set(ASYMOV_DATA_DESTINATION share/asymov-studio)

install(TARGETS asymov RUNTIME DESTINATION bin)
# app/face.cpp looks for <exe>/../libexec/asymov-studio: the literal "libexec" too.
install(TARGETS asymov_geometry RUNTIME DESTINATION libexec/asymov-studio)
if(TARGET asymov_ui)
  install(TARGETS asymov_ui RUNTIME DESTINATION libexec/asymov-studio)
endif()
install(DIRECTORY ${PROJECT_SOURCE_DIR}/assets/ DESTINATION ${ASYMOV_DATA_DESTINATION}/assets)
install(FILES asymov-studio.desktop DESTINATION share/applications)
install(FILES asymov-studio.svg DESTINATION share/icons/hicolor/scalable/apps)
install(FILES asymov.bash-completion DESTINATION share/bash-completion/completions
        RENAME asymov)
install(FILES copyright ${PROJECT_SOURCE_DIR}/README.md DESTINATION share/doc/asymov-studio)

# The man page, from the freshly built binaries' help (re-generated whenever one relinks:
# asymov hands each command's --help to the binary that runs it).
set(ASYMOV_MAN_PAGE ${CMAKE_CURRENT_BINARY_DIR}/asymov.1.gz)
add_custom_command(
  OUTPUT ${ASYMOV_MAN_PAGE}
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/gen-man.sh $<TARGET_FILE:asymov> ${ASYMOV_MAN_PAGE}
  DEPENDS asymov asymov_geometry $<TARGET_NAME_IF_EXISTS:asymov_ui>
          ${CMAKE_CURRENT_SOURCE_DIR}/gen-man.sh
  COMMENT "Generating the man page asymov(1) from asymov --help"
  VERBATIM)
add_custom_target(asymov_man ALL DEPENDS ${ASYMOV_MAN_PAGE})
install(FILES ${ASYMOV_MAN_PAGE} DESTINATION share/man/man1)

# The Debian package: cpack -G DEB in the build folder (test-deb.sh does it).
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME asymov-studio)
set(CPACK_PACKAGE_VENDOR "aSyMov Studio")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "hybrid task, motion and manipulation planner with an editor")
set(CPACK_PACKAGE_INSTALL_DIRECTORY asymov-studio)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_RESOURCE_FILE_LICENSE ${PROJECT_SOURCE_DIR}/COPYING)
set(CPACK_STRIP_FILES ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_MAINTAINER
    "aSyMov Studio maintainers <maintainers@users.noreply.asymovstudio.example>")
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
# The Description's first line is the summary above; this is its long text.
set(CPACK_DEBIAN_PACKAGE_DESCRIPTION
    "aSyMov Studio plans for robots that must decide both what to do (a PDDL 2.1
task) and how to move (probabilistic roadmaps in their configuration spaces),
in the aSyMov way: the symbolic and the geometric searches interleaved.
.
It comes as one program, asymov: the editor (a GLFW window showing the search,
its roadmaps and the plans), and headless subcommands to plan, validate, check
scenarios, render screenshots and export MP4 videos (EGL, llvmpipe without a
GPU), and to run reproducible benchmarks. Example scenarios are included.")
# The libraries asymov links (dpkg-shlibdeps), and those it loads at run time, which
# shlibdeps cannot see: libepoxy and Dear ImGui's OpenGL3 backend dlopen libEGL.so.1 and
# libGL.so.1 (glvnd); Mesa's EGL and its DRI drivers give llvmpipe when there is no GPU;
# GLFW dlopens libXrandr, libXinerama, libXcursor and libXi for its X11 windows (monitors,
# cursors, input), which Debian's libglfw3 does not declare (test-deb-fresh.sh found them:
# on a fresh install the window loaded them from packages no dependency brought in).
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS
    "libgl1, libegl1, libegl-mesa0, libgl1-mesa-dri, libxrandr2, libxinerama1, libxcursor1, libxi6")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "bash-completion")
include(CPack)
