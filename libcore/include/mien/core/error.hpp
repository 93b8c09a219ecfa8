// Errors thrown by every mien library. Libraries never print: they throw these or return a status.
// Thread-safety: the types and helpers hold no state.
#pragma once

#include <sstream>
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

// A number as a reader would write it: the shortest form that reads back the same ("0.05", not
// "0.050000000000000003").
std::string format_number(double v);

// Throws InvalidArgument "<where>: <what> out of range: <value> (<allowed>)" unless `ok`: the one
// shape of every range message (e.g. check(levels >= 1, "FitOptions", "levels", levels, "1..6")).
template <typename T>
void check(bool ok, const char* where, const char* what, const T& value, const char* allowed) {
  if (ok) return;
  std::ostringstream v;
  if constexpr (std::is_floating_point_v<T>) {
    v << format_number(double(value));
  } else {
    v << value;
  }
  throw InvalidArgument(std::string(where) + ": " + what + " out of range: " + v.str() + " (" +
                        allowed + ")");
}

}  // namespace mien
