// Uses an installed mien: the shipped scheme by name (found in the installation's share/mien),
// the shipped FAP table, and one expression applied to a synthetic face. Prints one line per
// fact for test_install.sh to check.
#include <iostream>

#include "mien/core/shipped_files.hpp"
#include "mien/core/version.hpp"
#include "mien/fap/fap_table_io.hpp"
#include "mien/shape/scheme.hpp"

int main(int argc, char** argv) {
  try {
    const mien::shape::Scheme scheme = mien::shape::find_scheme("ibug68");
    std::cout << "version " << mien::version() << "\n";
    std::cout << "shipped " << mien::shipped_root() << "\n";
    std::cout << "points " << scheme.n_points << "\n";
    const std::string table = argc > 1 ? argv[1] : mien::shipped_root() + "/models/fap_default.yml";
    const mien::fap::FapTable t = mien::fap::load_fap_table(table);
    std::cout << "expressions";
    for (const auto& e : t.expressions) std::cout << " " << e.name;
    std::cout << "\n";
  } catch (const std::exception& e) {
    std::cerr << "consumer: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
