// One table of names per enum: parsing, printing, --help and the docs all read it, so a value's
// name is written once. Thread-safety: pure functions over constant tables.
#pragma once

#include <array>
#include <cstddef>
#include <string>

#include "mien/core/error.hpp"

namespace mien {

template <typename E>
struct EnumName {
  E value;
  const char* name;
};

template <typename E, std::size_t N>
using EnumNames = std::array<EnumName<E>, N>;

template <typename E, std::size_t N>
const char* enum_name(const EnumNames<E, N>& table, E value) {
  for (const auto& row : table)
    if (row.value == value) return row.name;
  return "?";
}

// "a, b, c": the values a user may give.
template <typename E, std::size_t N>
std::string enum_choices(const EnumNames<E, N>& table, const char* separator = ", ") {
  std::string out;
  for (const auto& row : table) out += (out.empty() ? "" : separator) + std::string(row.name);
  return out;
}

// Throws InvalidArgument "<what>: unknown value '<s>' (a, b, c)".
template <typename E, std::size_t N>
E enum_parse(const EnumNames<E, N>& table, const std::string& s, const char* what) {
  for (const auto& row : table)
    if (s == row.name) return row.value;
  throw InvalidArgument(std::string(what) + ": unknown value '" + s + "' (" + enum_choices(table) +
                        ")");
}

}  // namespace mien

// Declares `const char* to_string(E)` and `E FROM(const std::string&)` over the table NAMES, in
// the namespace where it is used (next to the enum, so that argument-dependent lookup finds it).
#define MIEN_ENUM_FUNCTIONS(E, NAMES, FROM, WHAT)                           \
  inline const char* to_string(E v) { return ::mien::enum_name(NAMES, v); } \
  inline E FROM(const std::string& s) { return ::mien::enum_parse(NAMES, s, WHAT); }
