// python/src/convert.h — shared helpers of the pybind11 bindings: the numpy
// dtype of sim::UavAction, metrics and events as Python objects, scenario text
// -> sim::Scenario with ValueError on problems.
#pragma once
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <string>

#include "sim/world/action.h"
#include "sim/world/metrics.h"
#include "sim/scenario/scenario.h"
#include "sim/world/world.h"

namespace skyisle::py {

namespace pyb = pybind11;

// Parses canonical (or any) scenario JSON; throws pybind11::value_error listing
// every problem as "SOURCE: PATH: MESSAGE".
sim::Scenario scenario_or_raise(const std::string& json_text, const std::string& source);

// The same keys and values as the replay trailer / `replay export` metrics.
pyb::dict metrics_dict(const sim::EpisodeMetrics& m);

// The numpy dtype of sim::UavAction (fields roll_rate, thrust, radar, jammer,
// attack at the struct's own offsets, so an array of it is the C++ action buffer).
pyb::dtype action_dtype();

// Checks `a` is a C-contiguous array of action_dtype() with `count` elements;
// throws ValueError naming `what` otherwise.
const sim::UavAction* action_pointer(const pyb::array& a, size_t count, const char* what);

}  // namespace skyisle::py
