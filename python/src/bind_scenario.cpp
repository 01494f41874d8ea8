// python/src/bind_scenario.cpp — scenario files and JSON text: load, validate,
// canonical form (sim/scenario/scenario.h; field reference: docs/scenario-reference.md).
#include <pybind11/stl.h>

#include <utility>
#include <vector>

#include "python/src/bindings.h"
#include "python/src/convert.h"

namespace skyisle::py {
namespace {

using Problems = std::vector<std::pair<std::string, std::string>>;

std::pair<pyb::object, Problems> result_of(const sim::ScenarioLoad& l) {
  Problems probs;
  for (const sim::Problem& p : l.problems) probs.emplace_back(p.path, p.message);
  if (l.problems.empty() && l.scenario) return {pyb::str(sim::scenario_to_json(*l.scenario)), probs};
  return {pyb::none(), probs};
}

}  // namespace

void bind_scenario(pybind11::module_& m) {
  m.def("parse_scenario",
        [](const std::string& text, const std::string& source) { return result_of(sim::parse_scenario(text, source)); },
        pyb::arg("text"), pyb::arg("source") = "<string>",
        "-> (canonical JSON or None, [(path, message), ...])");
  m.def("load_scenario_file", [](const std::string& path) { return result_of(sim::load_scenario_file(path)); },
        pyb::arg("path"), "-> (canonical JSON or None, [(path, message), ...])");
  m.def("save_scenario_file",
        [](const std::string& text, const std::string& path) {
          sim::Scenario s = scenario_or_raise(text, "<scenario>");
          std::string err;
          if (!sim::save_scenario_file(s, path, &err)) throw pyb::value_error(path + ": " + err);
        },
        pyb::arg("text"), pyb::arg("path"));
}

}  // namespace skyisle::py
