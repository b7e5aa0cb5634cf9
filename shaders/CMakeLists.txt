# GLSL sources of ui/render, embedded into the binary at build time (embed.cmake).
set(ASYMOV_SHADER_SOURCES
  ${CMAKE_CURRENT_SOURCE_DIR}/common.glsl
  ${CMAKE_CURRENT_SOURCE_DIR}/body.vert ${CMAKE_CURRENT_SOURCE_DIR}/body.frag
  ${CMAKE_CURRENT_SOURCE_DIR}/shadow.vert ${CMAKE_CURRENT_SOURCE_DIR}/shadow.frag
  ${CMAKE_CURRENT_SOURCE_DIR}/ground.vert ${CMAKE_CURRENT_SOURCE_DIR}/ground.frag
  ${CMAKE_CURRENT_SOURCE_DIR}/lines.vert ${CMAKE_CURRENT_SOURCE_DIR}/lines.frag
  ${CMAKE_CURRENT_SOURCE_DIR}/text.vert ${CMAKE_CURRENT_SOURCE_DIR}/text.frag)
# Passed to the script joined with "|" (a ;-list would be split into arguments).
string(REPLACE ";" "|" ASYMOV_SHADER_LIST "${ASYMOV_SHADER_SOURCES}")
set(ASYMOV_SHADERS_CPP ${CMAKE_CURRENT_BINARY_DIR}/shaders_embedded.cpp)
add_custom_command(
  OUTPUT ${ASYMOV_SHADERS_CPP}
  COMMAND ${CMAKE_COMMAND} "-DSOURCES=${ASYMOV_SHADER_LIST}" -DOUTPUT=${ASYMOV_SHADERS_CPP}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed.cmake
  DEPENDS ${ASYMOV_SHADER_SOURCES} ${CMAKE_CURRENT_SOURCE_DIR}/embed.cmake
  COMMENT "Embedding shaders"
  VERBATIM)
add_library(asymov_shaders STATIC ${ASYMOV_SHADERS_CPP})
target_include_directories(asymov_shaders PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(asymov_shaders PRIVATE asymov::warnings)
