// Errors thrown by every mien library. Libraries never print: they throw these or return a status.
#pragma once

#include <stdexcept>
#include <string>

namespace mien {

// A caller passed an argument outside its domain; the message names the function, the argument
// and its value.
class InvalidArgument : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A file exists but its content is not what was expected; the message names the file and the key
// or line.
class FormatError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A file could not be opened, read or written; the message names the file and the reason.
class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace mien
