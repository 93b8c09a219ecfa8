// po::value with a default printed as written: the one helper every option group uses.
#pragma once

#include <boost/program_options.hpp>
#include <type_traits>

#include "mien/core/error.hpp"

namespace mien::cli {

namespace po = boost::program_options;

// po::value(target) with the target's current value as its default, printed as written.
template <typename T>
po::typed_value<T>* defaulted(T* target) {
  if constexpr (std::is_floating_point_v<T>) {
    return po::value(target)->default_value(*target, format_number(double(*target)));
  } else {
    return po::value(target)->default_value(*target);
  }
}

}  // namespace mien::cli
