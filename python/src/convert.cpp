// python/src/convert.cpp
#include "python/src/convert.h"

#include <cstddef>
#include <type_traits>

namespace skyisle::py {

static_assert(std::is_standard_layout_v<sim::UavAction> && std::is_trivially_copyable_v<sim::UavAction>,
              "the numpy action dtype maps sim::UavAction byte for byte");

sim::Scenario scenario_or_raise(const std::string& json_text, const std::string& source) {
  sim::ScenarioLoad l = sim::parse_scenario(json_text, source);
  if (l.problems.empty() && l.scenario) return *l.scenario;
  std::string msg;
  for (const sim::Problem& p : l.problems) {
    if (!msg.empty()) msg += "\n";
    msg += sim::format_problem(source, p);
  }
  if (msg.empty()) msg = source + ": invalid scenario";
  throw pyb::value_error(msg);
}

pyb::dict metrics_dict(const sim::EpisodeMetrics& m) {
  pyb::dict d;
  sim::for_each_metric(m, [&](const char* key, const auto& v) { d[key] = v; });
  return d;
}

pyb::dtype action_dtype() { return pyb::dtype::of<sim::UavAction>(); }

const sim::UavAction* action_pointer(const pyb::array& a, size_t count, const char* what) {
  if (!a.dtype().is(action_dtype()))
    throw pyb::value_error(std::string(what) + ": expected an array of skyisle.ACTION_DTYPE, got dtype " +
                           std::string(pyb::str(a.dtype())));
  if (!(a.flags() & pyb::array::c_style))
    throw pyb::value_error(std::string(what) + ": the action array must be C-contiguous");
  if (size_t(a.size()) != count)
    throw pyb::value_error(std::string(what) + ": expected " + std::to_string(count) + " actions, got " +
                           std::to_string(a.size()));
  return static_cast<const sim::UavAction*>(a.data());
}

}  // namespace skyisle::py
