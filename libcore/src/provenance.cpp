#include "mien/core/provenance.hpp"

#include <cstdlib>
#include <ctime>

namespace mien {

std::string utc_timestamp() {
  std::time_t t = std::time(nullptr);
  if (const char* epoch = std::getenv("SOURCE_DATE_EPOCH")) t = std::time_t(std::atoll(epoch));
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

Provenance provenance_now(const std::string& producer, const std::string& digest) {
  return {producer, utc_timestamp(), digest};
}

}  // namespace mien
