// The renderer's GLSL sources, embedded at build time (embed.cmake): no shader file is read at
// run time, so the binary draws wherever it is installed.
#pragma once

namespace asymov::shaders {

/// The text of shader file `name` (e.g. "body.frag"), or nullptr when there is none.
const char* source(const char* name);

}  // namespace asymov::shaders
