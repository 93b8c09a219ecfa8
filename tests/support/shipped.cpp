#include "shipped.hpp"

#include <opencv2/imgcodecs.hpp>

#include "mien/fap/fap_table_io.hpp"

namespace mien::test {

std::string source_dir() { return MIEN_SOURCE_DIR; }

const shape::AsmModel& shipped_model() {
  static const shape::AsmModel m = shape::load_model(source_dir() + "/models/asm_helen68.yml");
  return m;
}

const fap::FapTable& shipped_table() {
  static const fap::FapTable t = fap::load_fap_table(source_dir() + "/models/fap_default.yml");
  return t;
}

const shape::Scheme& ibug68_scheme() {
  static const shape::Scheme s = shape::find_scheme("ibug68");
  return s;
}

cv::Mat sample_photo(const std::string& name, int flags) {
  return cv::imread(source_dir() + "/data/samples/" + name, flags);
}

}  // namespace mien::test
