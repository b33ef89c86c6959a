// libFuzzer target of the world and configuration loaders (scripts/fuzz.sh builds and runs it).
// The first byte chooses the loader (even: world, odd: configuration), the rest is the file's
// text. An exception other than InputError ends the run as a crash, as do sanitizer reports.

#include <cstddef>
#include <cstdint>
#include <string>

#include "tests/fuzz/loader_fuzz.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  if (data[0] % 2 == 0)
    quadsim::fuzz::fuzzWorld(text);
  else
    quadsim::fuzz::fuzzConfig(text);
  return 0;
}
