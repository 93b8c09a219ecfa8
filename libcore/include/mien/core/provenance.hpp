// How a model or table was made: the record every file the toolkit writes carries, so that a file
// explains itself. Thread-safety: pure functions (reading the environment only).
#pragma once

#include <string>

namespace mien {

// Now in UTC as ISO 8601 ("2026-12-14T17:03:24Z"), or the time SOURCE_DATE_EPOCH gives when it is
// set (reproducible-builds.org): reruns then give byte-identical files.
std::string utc_timestamp();

struct Provenance {
  std::string producer;  // tool and version ("mien-asm-train 0.1.0")
  std::string created;   // utc_timestamp() when it was made
  std::string digest;    // fnv1a_hex of the inputs (their names and landmarks)
};

// A record made now by `producer` from inputs whose digest is `digest`.
Provenance provenance_now(const std::string& producer, const std::string& digest);

}  // namespace mien
