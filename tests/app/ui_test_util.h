// tests/app/ui_test_util.h — helpers shared by the UI tests: temp folders, file
// bytes, one headless session per script.
#pragma once
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "app/ui/ui_script.h"

namespace skyisle::app::ui::testing {

inline std::string src(const std::string& rel) { return std::string(SKYISLE_SOURCE_DIR) + "/" + rel; }

inline std::string read_bytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A fresh folder under the system temp dir, made the working directory while
// the object lives (scripts save through relative paths typed into the UI).
class TempCwd {
 public:
  explicit TempCwd(const std::string& name) {
    dir_ = std::filesystem::temp_directory_path() / ("skyisle_ui_" + name);
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
    old_ = std::filesystem::current_path();
    std::filesystem::current_path(dir_);
  }
  ~TempCwd() { std::filesystem::current_path(old_); }
  const std::filesystem::path& dir() const { return dir_; }

 private:
  std::filesystem::path dir_, old_;
};

inline void run_steps(HeadlessUi& ui, const nlohmann::json& steps, const std::string& frames_dir = "") {
  ScriptRunner r(ui, {frames_dir, false, {}});
  r.run(steps, "<test>");
}

}  // namespace skyisle::app::ui::testing
