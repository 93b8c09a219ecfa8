// libFuzzer harness: the FAP table file reader, textures included.
#include "fuzz_file.hpp"
#include "mien/fap/fap_table_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return mien::fuzz::read_file(data, size, ".yml",
                               [](const std::string& p) { mien::fap::load_fap_table(p); });
}
