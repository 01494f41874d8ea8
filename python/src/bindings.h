// python/src/bindings.h — one registration function per bound concept.
#pragma once
#include <pybind11/pybind11.h>

namespace skyisle::py {
void bind_scenario(pybind11::module_& m);
void bind_battle(pybind11::module_& m);
void bind_vec_env(pybind11::module_& m);
void bind_recording(pybind11::module_& m);
void bind_policy(pybind11::module_& m);
void bind_render(pybind11::module_& m);
}  // namespace skyisle::py
