#include "face.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <system_error>
#include <vector>

#include "common/diagnostic.hpp"

namespace asymov::app {

const char* face_binary(Face face) {
  switch (face) {
    case Face::Pddl:
      return "asymov";
    case Face::Geometry:
      return "asymov-geometry";
    case Face::Ui:
      return "asymov-ui";
  }
  return "asymov";
}

namespace {

/// This process's arguments, argv[0] included: NUL-terminated strings, empty ones kept.
std::vector<std::string> own_arguments() {
  std::ifstream in("/proc/self/cmdline", std::ios::binary);
  const std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<std::string> args;
  std::string::size_type start = 0;
  for (std::string::size_type nul; (nul = all.find('\0', start)) != std::string::npos;
       start = nul + 1)
    args.push_back(all.substr(start, nul - start));
  return args;
}

}  // namespace

int run_in_face(Face face, const char* command) {
  namespace fs = std::filesystem;
  const char* name = face_binary(face);
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  std::vector<std::string> args = own_arguments();
  std::string tried;
  if (!ec && !args.empty()) {
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    std::fflush(stdout);
    std::fflush(stderr);
    const fs::path dir = exe.parent_path();
    for (const fs::path& p : {dir / name, dir.parent_path() / "libexec" / "asymov-studio" / name}) {
      ::execv(p.c_str(), argv.data());
      tried += (tried.empty() ? "" : "; ") + p.string() + ": " + std::strerror(errno);
    }
  } else {
    tried = "cannot read /proc/self/exe or /proc/self/cmdline";
  }
  std::fprintf(stderr,
               "asymov: %s is run by %s, which cannot be started (%s): the installation is "
               "incomplete\n",
               command, name, tried.c_str());
  return static_cast<int>(ExitCode::Internal);
}

}  // namespace asymov::app
