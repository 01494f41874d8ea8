// python/src/bind_vec_env.cpp — sim::VecEnv over numpy arrays (PufferLib style):
// the observation, reward, flag and action arrays are allocated once here and
// bound to the C++ env, so step() writes into them in place (no copies, the GIL
// released, the C++ thread pool underneath) and auto-resets finished envs.
#include <pybind11/stl.h>

#include <algorithm>
#include <memory>
#include <string>
#include <thread>

#include "python/src/bindings.h"
#include "python/src/convert.h"
#include "sim/vec_env.h"

namespace skyisle::py {
namespace {

class PyVecEnv {
 public:
  PyVecEnv(const std::string& json, const std::string& source, int num_envs, uint64_t seed, int threads)
      : scenario_(scenario_or_raise(json, source)) {
    if (num_envs < 1) throw pyb::value_error("num_envs: must be >= 1, got " + std::to_string(num_envs));
    if (threads < 0) throw pyb::value_error("threads: must be >= 0, got " + std::to_string(threads));
    const int hw = int(std::max(1u, std::thread::hardware_concurrency()));
    threads_ = threads == 0 ? std::min(num_envs, hw) : std::min(threads, num_envs);
    env_ = std::make_unique<sim::VecEnv>(scenario_, num_envs, seed, threads_);
    const pyb::ssize_t E = num_envs, U = env_->num_uavs();
    obs_ = pyb::array_t<float>({E, pyb::ssize_t(env_->obs_stride())});
    rewards_ = pyb::array_t<float>({E, U});
    terminated_ = pyb::array_t<bool>(E);
    truncated_ = pyb::array_t<bool>(E);
    actions_ = pyb::array(action_dtype(), {E, U});
    std::fill_n(obs_.mutable_data(), obs_.size(), 0.0f);
    std::fill_n(rewards_.mutable_data(), rewards_.size(), 0.0f);
    std::fill_n(terminated_.mutable_data(), E, false);
    std::fill_n(truncated_.mutable_data(), E, false);
    std::fill_n(static_cast<sim::UavAction*>(actions_.mutable_data()), E * U, sim::UavAction{});
    env_->bind({obs_.mutable_data(), rewards_.mutable_data(), reinterpret_cast<uint8_t*>(terminated_.mutable_data()),
                reinterpret_cast<uint8_t*>(truncated_.mutable_data())});
  }

  void reset() {
    pyb::gil_scoped_release nogil;
    env_->reset();
  }

  // None: the env's own `actions` array; otherwise a C-contiguous (E, U) array of
  // ACTION_DTYPE, read in place.
  void step(const pyb::object& actions) {
    const size_t n = size_t(env_->num_envs()) * size_t(env_->num_uavs());
    const sim::UavAction* a = actions.is_none() ? static_cast<const sim::UavAction*>(actions_.data())
                                                : action_pointer(actions.cast<pyb::array>(), n, "actions");
    pyb::gil_scoped_release nogil;
    env_->step(std::span<const sim::UavAction>(a, n));
  }

  pyb::dict slot_info(int slot) const {
    if (slot < 0 || slot >= env_->num_uavs())
      throw pyb::value_error("slot " + std::to_string(slot) + " outside 0.." + std::to_string(env_->num_uavs() - 1));
    const sim::Arena& a = env_->arena(0);
    const int n_red = a.team_size(0);
    const int team = slot < n_red ? 0 : 1, unit = slot < n_red ? slot : slot - n_red;
    const sim::UavType type = a.state().uav(team, unit).type;
    const sim::ObservationLayout& L = a.obs_layout(team, type);
    const sim::ActionLayout A = a.action_layout(team);
    pyb::dict d;
    d["team"] = team;
    d["unit"] = unit;
    d["type"] = type == sim::UavType::Fighter ? "fighter" : "recon";
    d["obs_offset"] = env_->obs_offset(slot);
    d["obs_size"] = env_->obs_size(slot);
    d["obs_names"] = L.names;
    d["radar_choices"] = A.radar_choices;
    d["jammer_choices"] = type == sim::UavType::Fighter ? A.jammer_choices : 0;
    d["attack_choices"] = type == sim::UavType::Fighter ? A.attack_choices : 0;
    return d;
  }

  pyb::dict last_metrics(int k, int team) const {
    if (k < 0 || k >= env_->num_envs()) throw pyb::value_error("env " + std::to_string(k) + " out of range");
    return metrics_dict(env_->last_metrics(k, team & 1));
  }

  int num_envs() const { return env_->num_envs(); }
  int num_uavs() const { return env_->num_uavs(); }
  int obs_stride() const { return env_->obs_stride(); }
  int threads() const { return threads_; }
  int team_size(int t) const { return env_->arena(0).team_size(t & 1); }

  pyb::array_t<float> obs_, rewards_;
  pyb::array_t<bool> terminated_, truncated_;
  pyb::array actions_;

 private:
  sim::Scenario scenario_;
  int threads_ = 1;
  std::unique_ptr<sim::VecEnv> env_;
};

}  // namespace

void bind_vec_env(pybind11::module_& m) {
  pyb::class_<PyVecEnv>(m, "VecEnvCore")
      .def(pyb::init<const std::string&, const std::string&, int, uint64_t, int>(), pyb::arg("scenario_json"),
           pyb::arg("source"), pyb::arg("num_envs"), pyb::arg("seed"), pyb::arg("threads"))
      .def("reset", &PyVecEnv::reset)
      .def("step", &PyVecEnv::step, pyb::arg("actions") = pyb::none())
      .def("slot_info", &PyVecEnv::slot_info, pyb::arg("slot"))
      .def("last_metrics", &PyVecEnv::last_metrics, pyb::arg("env"), pyb::arg("team"))
      .def("team_size", &PyVecEnv::team_size, pyb::arg("team"))
      .def_property_readonly("num_envs", &PyVecEnv::num_envs)
      .def_property_readonly("num_uavs", &PyVecEnv::num_uavs)
      .def_property_readonly("obs_stride", &PyVecEnv::obs_stride)
      .def_property_readonly("threads", &PyVecEnv::threads)
      .def_readonly("observations", &PyVecEnv::obs_)
      .def_readonly("rewards", &PyVecEnv::rewards_)
      .def_readonly("terminated", &PyVecEnv::terminated_)
      .def_readonly("truncated", &PyVecEnv::truncated_)
      .def_readonly("actions", &PyVecEnv::actions_);
}

}  // namespace skyisle::py
