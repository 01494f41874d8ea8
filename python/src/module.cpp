// python/src/module.cpp — the `skyisle._core` extension (README "Python"). The
// pure-Python package `skyisle` wraps it; import that, not this.
#include <pybind11/pybind11.h>

#include "python/src/bindings.h"
#include "python/src/convert.h"
#include "rl/checkpoint.h"
#include "sim/recording/recording.h"

PYBIND11_MODULE(_core, m) {
  namespace py = skyisle::py;
  m.doc() = "skyisle C++ core: scenarios, battles, the vectorised env, replays, policies, rendering";
  m.attr("__version__") = SKYISLE_VERSION;
  PYBIND11_NUMPY_DTYPE(skyisle::sim::UavAction, roll_rate, thrust, radar, jammer, attack);
  m.attr("ACTION_DTYPE") = py::action_dtype();
  // Bad files and bad arguments are ValueErrors (with the file and field in the message).
  pybind11::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const skyisle::sim::RecordingError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const skyisle::rl::CheckpointError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });
  py::bind_scenario(m);
  py::bind_battle(m);
  py::bind_vec_env(m);
  py::bind_recording(m);
  py::bind_policy(m);
  py::bind_render(m);
}
