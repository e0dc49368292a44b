/// Writes the differential test's scenarios as files, for the distributed comparison
/// (mpi_differential.sh): `differential_scenarios DIR SEED COUNT` writes DIR/diff-SEED-I.toml
/// for I in [0, COUNT) and prints their paths, one a line.

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "tests/differential/small_scenarios.hpp"

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: differential_scenarios DIR SEED COUNT\n");
    return 2;
  }
  const std::filesystem::path dir = argv[1];
  const std::uint64_t seed = std::strtoull(argv[2], nullptr, 10);
  const std::uint64_t count = std::strtoull(argv[3], nullptr, 10);
  std::filesystem::create_directories(dir);
  for (std::uint64_t i = 0; i < count; ++i) {
    const auto s = sortcheck::differential::small_scenario(seed, i);
    const auto path = dir / (s.name + ".toml");
    std::ofstream out(path);
    out << sortcheck::differential::scenario_file(s, seed, i);
    if (!out) {
      std::fprintf(stderr, "differential_scenarios: cannot write %s\n", path.c_str());
      return 2;
    }
    std::printf("%s\n", path.c_str());
  }
  return 0;
}
