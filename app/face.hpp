// The three binaries behind `asymov`, and how one hands a command line to another.
//
// `asymov` is one program to its users, built as three executables so that a command starts
// without the shared libraries it does not use (README "CLI memory": the renderer's FFmpeg
// alone brings 130 libraries and 25 MB resident):
//
//   asymov            Face::Pddl      pddl-plan, validate DOMAIN PROBLEM PLAN (links the PDDL
//                                     half of the engine only); every other command is handed on
//   asymov-geometry   Face::Geometry  + plan, check, gen-pddl, validate SCENARIO PLAN.json, bench
//                                     (worlds, FCL, OMPL, assimp; no GL, no FFmpeg)
//   asymov-ui         Face::Ui        + render, export-video, edit, bench render, the editor
//                                     without a subcommand (ASYMOV_BUILD_UI only)
//
// Each binary knows every command (names, descriptions: `asymov --help` is the same from any
// of them) and runs those of its face and below; a command of a higher face replaces the
// process (execv) with that face's binary and the same arguments, so its output, exit code
// and process id are that binary's, as if it had been the one started. The binaries sit side
// by side in the build tree (build/<preset>/app/) and in <prefix>/libexec/asymov-studio/
// beside <prefix>/bin/asymov when installed (packaging/CMakeLists.txt).
#pragma once

namespace asymov::app {

enum class Face { Pddl = 0, Geometry = 1, Ui = 2 };

/// The executable's file name of a face ("asymov", "asymov-geometry", "asymov-ui").
const char* face_binary(Face face);

/// Replaces this process by FACE's binary, run with this process's own arguments
/// (/proc/self/cmdline). Looks beside this executable (/proc/self/exe), then in
/// ../libexec/asymov-studio/ from it. Returns only when neither can be run: it has then
/// printed why and returns ExitCode::Internal.
int run_in_face(Face face, const char* command);

}  // namespace asymov::app
