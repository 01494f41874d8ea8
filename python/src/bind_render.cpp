// python/src/bind_render.cpp — frames as `skyisle render` draws them
// (render/replay_renderer.h), as H x W x 3 uint8 arrays; PNG reading for tests.
#include <pybind11/stl.h>

#include <memory>
#include <optional>
#include <string>

#include "python/src/bindings.h"
#include "python/src/convert.h"
#include "render/png_writer.h"
#include "render/replay_renderer.h"

namespace skyisle::py {

std::shared_ptr<sim::Recording> recording_of(const pyb::object& handle);

namespace {

pyb::array_t<uint8_t> rgb(const render::Image& img) {
  pyb::array_t<uint8_t> out({img.height, img.width, 3});
  uint8_t* o = out.mutable_data();
  const size_t n = size_t(img.width) * size_t(img.height);
  for (size_t i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) o[3 * i + size_t(c)] = img.rgba[4 * i + size_t(c)];
  return out;
}

void check_size(int w, int h) {
  if (w < 16 || h < 16 || w > 8192 || h > 8192)
    throw pyb::value_error("size: expected 16..8192 x 16..8192, got " + std::to_string(w) + "x" + std::to_string(h));
}

std::optional<render::Region> region_of(const std::optional<std::vector<double>>& zoom) {
  if (!zoom) return std::nullopt;
  if (zoom->size() != 4 || (*zoom)[2] <= 0 || (*zoom)[3] <= 0)
    throw pyb::value_error("zoom: expected (x, y, w, h) in map units with w, h > 0");
  return render::Region{(*zoom)[0], (*zoom)[1], (*zoom)[2], (*zoom)[3]};
}

}  // namespace

void bind_render(pybind11::module_& m) {
  m.def("render_replay_frame",
        [](const pyb::object& handle, int index, int width, int height, std::optional<std::vector<double>> zoom) {
          check_size(width, height);
          auto r = recording_of(handle);
          const auto region = region_of(zoom);
          if (index < 0 || index >= int(r->frames.size()))
            throw pyb::value_error("frame " + std::to_string(index) + " outside the replay's 0.." +
                                   std::to_string(int(r->frames.size()) - 1));
          render::Image img;
          {
            pyb::gil_scoped_release nogil;
            img = render::render_replay_frame(*r, index, width, height, region);
          }
          return rgb(img);
        },
        pyb::arg("replay"), pyb::arg("index"), pyb::arg("width"), pyb::arg("height"), pyb::arg("zoom") = pyb::none());
  m.def("render_initial_state",
        [](const std::string& json, const std::string& source, uint64_t seed, int width, int height,
           std::optional<std::vector<double>> zoom) {
          check_size(width, height);
          const sim::Scenario s = scenario_or_raise(json, source);
          const auto region = region_of(zoom);
          render::Image img;
          {
            pyb::gil_scoped_release nogil;
            img = render::render_initial_state(s, seed, width, height, region);
          }
          return rgb(img);
        },
        pyb::arg("scenario_json"), pyb::arg("source"), pyb::arg("seed"), pyb::arg("width"), pyb::arg("height"),
        pyb::arg("zoom") = pyb::none());
  m.def("read_png",
        [](const std::string& path) {
          try {
            return rgb(render::read_png(path));
          } catch (const std::runtime_error& e) {
            throw pyb::value_error(e.what());
          }
        },
        pyb::arg("path"));
  m.def("write_png",
        [](const pyb::array_t<uint8_t, pyb::array::c_style | pyb::array::forcecast>& a, const std::string& path) {
          if (a.ndim() != 3 || a.shape(2) != 3) throw pyb::value_error("write_png: expected an H x W x 3 uint8 array");
          render::Image img(int(a.shape(1)), int(a.shape(0)));
          const size_t n = size_t(img.width) * size_t(img.height);
          for (size_t i = 0; i < n; ++i) {
            for (int c = 0; c < 3; ++c) img.rgba[4 * i + size_t(c)] = a.data()[3 * i + size_t(c)];
            img.rgba[4 * i + 3] = 255;
          }
          try {
            render::write_png(path, img);
          } catch (const std::runtime_error& e) {
            throw pyb::value_error(e.what());
          }
        },
        pyb::arg("image"), pyb::arg("path"));
}

}  // namespace skyisle::py
