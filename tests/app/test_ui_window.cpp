// tests/app/test_ui_window.cpp — `skyisle gui` in a real X window under Xvfb for
// a few frames; the screenshot is read back from the X server.
#include <gtest/gtest.h>

#include <cstdlib>
#include <set>

#include "render/png_writer.h"
#include "ui_test_util.h"

namespace skyisle::app::ui {
namespace {
namespace fs = std::filesystem;

#ifdef SKYISLE_BINARY
int run(const std::string& cmd) {
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

TEST(UiWindow, GuiUnderXvfbShowsTheEditor) {
  testing::TempCwd tmp("gui");
  ASSERT_EQ(run("command -v xvfb-run >/dev/null"), 0) << "xvfb-run is required (Debian package xvfb)";
  const std::string cmd = std::string("xvfb-run -a -s '-screen 0 1600x900x24' ") + SKYISLE_BINARY + " gui " +
                          testing::src("scenarios/7v7_triangle.json") +
                          " --frames 5 --screenshot gui.png > gui.log 2>&1";
  ASSERT_EQ(run(cmd), 0) << testing::read_bytes("gui.log");
  ASSERT_TRUE(fs::exists("gui.png"));
  const render::Image img = render::read_png("gui.png");
  EXPECT_EQ(img.width, 1600);
  EXPECT_EQ(img.height, 900);
  // Not blank: a UI frame has many colours (panels, text, water, islands).
  std::set<uint32_t> colours;
  for (size_t i = 0; i < img.rgba.size(); i += 4 * 7)
    colours.insert(uint32_t(img.rgba[i]) | uint32_t(img.rgba[i + 1]) << 8 | uint32_t(img.rgba[i + 2]) << 16);
  EXPECT_GT(colours.size(), 50u);
}

TEST(UiWindow, GuiWithoutDisplaySaysSo) {
  testing::TempCwd tmp("gui_nodisplay");
  const int rc = run(std::string("env -u DISPLAY ") + SKYISLE_BINARY + " gui > out.log 2>&1");
  EXPECT_NE(rc, 0);
  EXPECT_NE(testing::read_bytes("out.log").find("no display: set DISPLAY or use skyisle edit --script"), std::string::npos)
      << testing::read_bytes("out.log");
}
#endif

}  // namespace
}  // namespace skyisle::app::ui
