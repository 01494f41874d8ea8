#include "app/experiment_plan.h"

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

namespace skyisle::app {
namespace {

using nlohmann::json;

[[noreturn]] void fail(const std::string& src, const std::string& path, const std::string& msg) {
  throw std::runtime_error(src + ": " + path + ": " + msg);
}

std::string value_string(const json& v) {
  if (v.is_string()) return v.get<std::string>();
  return v.dump();
}

std::map<std::string, std::string> read_set(const json& j, const std::string& src,
                                            const std::string& path) {
  std::map<std::string, std::string> out;
  if (j.is_null()) return out;
  if (!j.is_object()) fail(src, path, "expected an object of key: value overrides");
  for (auto it = j.begin(); it != j.end(); ++it) out[it.key()] = value_string(it.value());
  return out;
}

int read_int(const json& j, const char* key, const std::string& src, const std::string& path,
             int dflt, bool required) {
  if (!j.contains(key)) {
    if (required) fail(src, path + "." + key, "required");
    return dflt;
  }
  const json& v = j.at(key);
  if (!v.is_number_integer() || v.get<long long>() < 1)
    fail(src, path + "." + key, "expected a positive integer, got " + v.dump());
  return v.get<int>();
}

std::string sanitize(const std::string& s) {
  std::string out;
  for (char c : s) out += (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '+') ? c : '_';
  return out;
}

}  // namespace

std::string job_key(const ExperimentRunSpec& r) { return r.group + "/" + r.variant; }

ExperimentPlan load_experiment_plan(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open experiment plan");
  std::stringstream ss;
  ss << in.rdbuf();
  json j;
  try {
    j = json::parse(ss.str());
  } catch (const json::parse_error& e) {
    throw std::runtime_error(path + ": malformed JSON: " + e.what());
  }
  if (!j.is_object()) fail(path, "$", "expected an object");
  if (j.value("format", "") != "skyisle.experiment") fail(path, "format", "expected \"skyisle.experiment\"");
  if (j.value("version", 0) != 1) fail(path, "version", "expected 1");
  ExperimentPlan p;
  p.source = path;
  p.name = j.value("name", "experiment");
  p.description = j.value("description", "");
  if (!j.contains("seeds") || !j["seeds"].is_array() || j["seeds"].empty())
    fail(path, "seeds", "expected a non-empty array of integers");
  for (size_t i = 0; i < j["seeds"].size(); ++i) {
    const json& s = j["seeds"][i];
    if (!s.is_number_integer()) fail(path, "seeds[" + std::to_string(i) + "]", "expected an integer");
    p.seeds.push_back(s.get<int>());
  }
  if (!j.contains("budgets") || !j["budgets"].is_object()) fail(path, "budgets", "expected an object");
  for (auto it = j["budgets"].begin(); it != j["budgets"].end(); ++it) {
    const std::string bp = "budgets." + it.key();
    const json& b = it.value();
    if (!b.is_object()) fail(path, bp, "expected an object");
    ExperimentBudget eb;
    eb.episodes = read_int(b, "episodes", path, bp, 0, true);
    eb.max_steps = read_int(b, "max_steps", path, bp, 0, true);
    eb.eval_episodes = read_int(b, "eval_episodes", path, bp, 100, false);
    eb.eval_max_steps = read_int(b, "eval_max_steps", path, bp, eb.max_steps, false);
    eb.set = read_set(b.value("set", json()), path, bp + ".set");
    p.budgets[it.key()] = eb;
  }
  if (!j.contains("runs") || !j["runs"].is_array() || j["runs"].empty())
    fail(path, "runs", "expected a non-empty array");
  for (size_t i = 0; i < j["runs"].size(); ++i) {
    const std::string rp = "runs[" + std::to_string(i) + "]";
    const json& r = j["runs"][i];
    if (!r.is_object()) fail(path, rp, "expected an object");
    ExperimentRunSpec spec;
    for (const char* key : {"group", "scenario", "variant"})
      if (!r.contains(key) || !r[key].is_string()) fail(path, rp + "." + key, "expected a string");
    spec.group = r["group"];
    spec.scenario = r["scenario"];
    spec.variant = r["variant"];
    spec.set = read_set(r.value("set", json()), path, rp + ".set");
    p.runs.push_back(spec);
  }
  if (j.contains("paper")) {
    const json& pp = j["paper"];
    p.paper_metric = pp.value("metric", "");
    if (pp.contains("values") && pp["values"].is_object())
      for (auto it = pp["values"].begin(); it != pp["values"].end(); ++it)
        if (it.value().is_number()) p.paper_values[it.key()] = it.value().get<double>();
  }
  return p;
}

std::vector<ExperimentJob> expand_jobs(const ExperimentPlan& plan) {
  std::vector<ExperimentJob> jobs;
  for (const auto& r : plan.runs)
    for (int seed : plan.seeds)
      jobs.push_back({r, seed, sanitize(r.group) + "__" + sanitize(r.variant) + "__s" + std::to_string(seed)});
  return jobs;
}

}  // namespace skyisle::app
