// Writing outputs so that an interrupted run never leaves a truncated file behind.
// Thread-safety: calls on different paths may run concurrently; two writers of one path race
// (the last rename wins, neither file is ever partial).
#pragma once

#include <functional>
#include <string>

namespace mien {

// Calls write(tmp) with a temporary path in the folder of `path`
// (`.<name>.<program>.<pid>_<n>.tmp`), fsyncs it, renames it onto `path` and fsyncs the folder. On
// any exception the temporary file is removed and the exception propagates. Throws IoError if the
// folder is not writable or the rename fails.
void write_atomically(const std::string& path,
                      const std::function<void(const std::string&)>& write);

// Writes `content` to `path` atomically.
void write_text_atomically(const std::string& path, const std::string& content);

// The same file, compared after resolving links and '..' (false if either does not exist).
bool same_file(const std::string& a, const std::string& b);

}  // namespace mien
