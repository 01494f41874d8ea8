// tests/rl/rl_test_files.h — what the rl tests read and write on disk: a shipped
// scenario, a fresh temporary run folder, a file's bytes, and metrics.csv without
// its timing column. One copy for every rl test file.
#pragma once
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "sim/scenario/scenario.h"

namespace skyisle::rl::test {

// scenarios/NAME of this repository (fails the test when it does not load).
inline sim::Scenario shipped_scenario(const std::string& name) {
  auto l = sim::load_scenario_file(std::string(SKYISLE_SOURCE_DIR) + "/scenarios/" + name);
  EXPECT_TRUE(l.scenario.has_value()) << name;
  return *l.scenario;
}

// An empty path under the temporary folder, PREFIX_NAME, removed first.
inline std::filesystem::path fresh_dir(const std::string& prefix, const std::string& name) {
  std::filesystem::path p = std::filesystem::temp_directory_path() / (prefix + "_" + name);
  std::filesystem::remove_all(p);
  return p;
}

inline std::string read_bytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// metrics.csv without its last column (wall_s, the only timing-dependent one).
inline std::string metrics_without_wall(const std::filesystem::path& dir) {
  std::istringstream in(read_bytes(dir / "metrics.csv"));
  std::string line, out;
  while (std::getline(in, line)) out += line.substr(0, line.rfind(',')) + "\n";
  return out;
}

}  // namespace skyisle::rl::test
