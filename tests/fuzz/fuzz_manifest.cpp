// libFuzzer harness: the expression-set manifest reader (image,subject,expression[,landmarks]).
#include "fuzz_file.hpp"
#include "mien/fap/expression_set.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return mien::fuzz::read_file(data, size, ".csv", [](const std::string& p) {
    mien::fap::read_expression_set(p, mien::fap::SetLayout::kManifest);
  });
}
