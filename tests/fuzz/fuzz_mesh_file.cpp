// libFuzzer target: the bytes go to asymov::fuzz::mesh_file (harness.hpp).
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "harness.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  asymov::fuzz::mesh_file(std::string_view(reinterpret_cast<const char*>(data), size));
  return 0;
}
