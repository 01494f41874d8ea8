// python/src/bind_vec_env.cpp — sim::VecEnv over numpy arrays (PufferLib style):
// the observation, reward, flag and action arrays are allocated once here and
// bound to the C++ env, so step() writes into them in place (no copies, the GIL
// released, the C++ thread pool underneath) and auto-resets finished envs,
// keeping each ended episode's final observation, return and length for the
// Gymnasium-style infos built in python/skyisle/vec_env.py.
//
// Python calls step() once per step with its policy in between, so the pool is
// made for that (sim/world/worker_pool.h): workers spin a bounded time after a step
// to be awake for the next, and a step is a stealable job, so a worker that
// slept anyway (or lost its core to another process) never stalls a step.
#include <pybind11/stl.h>

#include <algorithm>
#include <memory>
#include <optional>
#include <string>
#include <thread>

#include "python/src/bindings.h"
#include "python/src/convert.h"
#include "sim/world/vec_env.h"
#include "sim/world/worker_pool.h"

namespace skyisle::py {
namespace {

// Microseconds an idle worker spins for the next step before it sleeps: longer
// than the Python between two steps of a small policy, bounded so an idle env
// does not hold a core.
constexpr int kStepSpinUs = 2000;

class PyVecEnv {
 public:
  PyVecEnv(const std::string& json, const std::string& source, int num_envs, uint64_t seed, int threads,
           int spin_us)
      : scenario_(scenario_or_raise(json, source)) {
    if (num_envs < 1) throw pyb::value_error("num_envs: must be >= 1, got " + std::to_string(num_envs));
    if (threads < 0) throw pyb::value_error("threads: must be >= 0, got " + std::to_string(threads));
    if (spin_us < 0) throw pyb::value_error("spin_us: must be >= 0, got " + std::to_string(spin_us));
    const int hw = int(std::max(1u, std::thread::hardware_concurrency()));
    threads_ = threads == 0 ? std::min(num_envs, hw) : std::min(threads, num_envs);
    num_envs_ = num_envs;
    pool_ = std::make_unique<sim::WorkerPool>(threads_, sim::WorkerPoolOptions{spin_us, num_envs});
    make_env(seed);
    const pyb::ssize_t E = num_envs, U = env_->num_uavs(), S = env_->obs_stride();
    obs_ = pyb::array_t<float>({E, S});
    final_obs_ = pyb::array_t<float>({E, S});
    rewards_ = pyb::array_t<float>({E, U});
    returns_ = pyb::array_t<float>({E, U});
    episode_returns_ = pyb::array_t<float>({E, U});
    lengths_ = pyb::array_t<int32_t>(E);
    episode_lengths_ = pyb::array_t<int32_t>(E);
    terminated_ = pyb::array_t<bool>(E);
    truncated_ = pyb::array_t<bool>(E);
    actions_ = pyb::array(action_dtype(), {E, U});
    ready_ids_ = pyb::array_t<int32_t>(E);
    std::fill_n(ready_ids_.mutable_data(), E, 0);
    send_ids_.assign(size_t(E), 0);
    send_actions_.assign(size_t(E * U), sim::UavAction{});
    for (pyb::array_t<float>* a : {&obs_, &final_obs_, &rewards_, &returns_, &episode_returns_})
      std::fill_n(a->mutable_data(), a->size(), 0.0f);
    std::fill_n(lengths_.mutable_data(), E, 0);
    std::fill_n(episode_lengths_.mutable_data(), E, 0);
    std::fill_n(terminated_.mutable_data(), E, false);
    std::fill_n(truncated_.mutable_data(), E, false);
    std::fill_n(static_cast<sim::UavAction*>(actions_.mutable_data()), E * U, sim::UavAction{});
    bind_buffers();
  }

  // seed: None keeps the env's seed and restarts every env at episode 0; an
  // int S seeds env k's episodes from mix_seed(S, k) from now on; a list
  // (one per env, Gymnasium's reset(seed=[...])) seeds env k's from its own
  // entry, a None entry keeping that env's current base seed.
  void reset(const pyb::object& seed) {
    const bool per_env = !seed.is_none() && !pyb::isinstance<pyb::int_>(seed);
    if (pyb::isinstance<pyb::int_>(seed)) {
      make_env(seed.cast<uint64_t>());
      bind_buffers();
    } else if (!seed.is_none()) {
      const auto list = seed.cast<std::vector<std::optional<uint64_t>>>();
      if (list.size() != size_t(num_envs_))
        throw pyb::value_error("reset: seed list has " + std::to_string(list.size()) + " entries for " +
                               std::to_string(num_envs_) + " envs (one seed or None per env)");
      seeds_.resize(list.size());
      for (size_t k = 0; k < list.size(); ++k) seeds_[k] = list[k] ? *list[k] : env_->env_seed(int(k));
    }
    std::fill_n(returns_.mutable_data(), returns_.size(), 0.0f);
    std::fill_n(lengths_.mutable_data(), lengths_.size(), 0);
    std::fill_n(terminated_.mutable_data(), terminated_.size(), false);
    std::fill_n(truncated_.mutable_data(), truncated_.size(), false);
    pyb::gil_scoped_release nogil;
    if (per_env)
      env_->reset(seeds_);
    else
      env_->reset();
  }

  // None: the env's own `actions` array; otherwise a C-contiguous (E, U) array of
  // ACTION_DTYPE, read in place. Returns how many envs ended their episode.
  int step(const pyb::object& actions) {
    const sim::UavAction* a = action_source(actions);
    {
      pyb::gil_scoped_release nogil;
      env_->step(std::span<const sim::UavAction>(a, action_count()));
    }
    return tally();
  }

  // n steps in one call: before each, policy(observations) returns the actions
  // (as step() takes them; None: the env's `actions` array, which the policy may
  // fill in place). Returns how many episodes ended in the n steps; the infos
  // arrays (final obs, returns, lengths) then hold each env's latest ended one.
  // send(env_ids, actions): EnvPool's asynchronous step (sim::VecEnv::send).
  // env_ids: None (every env), an int, or a sequence / integer array of ids; actions: None (the
  // env's `actions` rows of those envs) or a C-contiguous (len(env_ids), U)
  // ACTION_DTYPE array (an (U,) row for one int id). Copied before return.
  void send(const pyb::object& env_ids, const pyb::object& actions) {
    const size_t n = env_ids.is_none() ? all_ids() : parse_ids(env_ids);
    const size_t U = size_t(env_->num_uavs());
    const sim::UavAction* a = nullptr;
    if (actions.is_none()) {
      const auto* all = static_cast<const sim::UavAction*>(actions_.data());
      for (size_t i = 0; i < n; ++i) {
        const int k = send_ids_[i];
        std::copy_n(all + size_t(k) * U, U, send_actions_.begin() + std::ptrdiff_t(i * U));
      }
      a = send_actions_.data();
    } else {
      a = action_rows(actions, n * U, "send: actions");
    }
    env_->send(std::span<const int>(send_ids_.data(), n), std::span<const sim::UavAction>(a, n * U));
  }
  // recv(min_envs, max_envs): waits for at least min_envs sent envs (fewer if
  // fewer are in flight), writes up to max_envs (0: any number) finished ids
  // to `ready_ids` and returns how many; their rows of the arrays are current.
  int recv(int min_envs, int max_envs) {
    if (max_envs < 0) throw pyb::value_error("recv: max_envs must be >= 0, got " + std::to_string(max_envs));
    const int cap = max_envs == 0 ? num_envs_ : std::min(max_envs, num_envs_);
    int n = 0;
    {
      pyb::gil_scoped_release nogil;
      n = env_->recv(min_envs, std::span<int>(ready_ids_.mutable_data(), size_t(cap)));
    }
    last_ended_ = 0;
    const int32_t* ids = ready_ids_.data();
    for (int i = 0; i < n; ++i) last_ended_ += tally_env(ids[i]);
    return n;
  }
  int in_flight() const { return env_->in_flight(); }

  int step_many(int n, const pyb::function& policy) {
    if (n < 0) throw pyb::value_error("step_many: n must be >= 0, got " + std::to_string(n));
    int ended = 0;
    for (int i = 0; i < n; ++i) {
      const pyb::object acts = policy(obs_);
      ended += step(acts);
    }
    return ended;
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

  pyb::array_t<float> obs_, final_obs_, rewards_, returns_, episode_returns_;
  pyb::array_t<int32_t> lengths_, episode_lengths_;
  pyb::array_t<bool> terminated_, truncated_;
  pyb::array actions_;

 private:
  void make_env(uint64_t seed) {
    env_.reset();  // the old env frees its arenas on the pool first
    sim::VecEnvOptions opt;
    opt.steal = true;
    env_ = std::make_unique<sim::VecEnv>(scenario_, num_envs_, seed, *pool_, opt);
  }
  void bind_buffers() {
    env_->bind({obs_.mutable_data(), rewards_.mutable_data(), reinterpret_cast<uint8_t*>(terminated_.mutable_data()),
                reinterpret_cast<uint8_t*>(truncated_.mutable_data()), final_obs_.mutable_data()});
  }
  size_t action_count() const { return size_t(env_->num_envs()) * size_t(env_->num_uavs()); }
  // step()'s actions: the env's own array, or action_rows() of one per uav of every env.
  const sim::UavAction* action_source(const pyb::object& actions) {
    if (actions.is_none()) return static_cast<const sim::UavAction*>(actions_.data());
    return action_rows(actions, action_count(), "actions");
  }
  // Episode returns and lengths after a step; an ended env's go to the
  // episode_* arrays and restart at 0. Returns the number of ended envs.
  int tally() {
    int ended = 0;
    for (int k = 0; k < env_->num_envs(); ++k) ended += tally_env(k);
    return ended;
  }
  // tally() of env k alone (send/recv: only the envs a recv returned); 1 if it ended.
  int tally_env(int k) {
    const size_t U = size_t(env_->num_uavs());
    const float* r = rewards_.data() + size_t(k) * U;
    float* ret = returns_.mutable_data() + size_t(k) * U;
    int32_t* len = lengths_.mutable_data();
    for (size_t u = 0; u < U; ++u) ret[u] += r[u];
    ++len[k];
    if (!terminated_.data()[k] && !truncated_.data()[k]) return 0;
    std::copy(ret, ret + U, episode_returns_.mutable_data() + size_t(k) * U);
    std::fill(ret, ret + U, 0.0f);
    episode_lengths_.mutable_data()[k] = len[k];
    len[k] = 0;
    return 1;
  }
  size_t all_ids() {
    for (int k = 0; k < num_envs_; ++k) send_ids_[size_t(k)] = k;
    return size_t(num_envs_);
  }
  // env_ids of send(): into send_ids_, returning how many; an id outside the envs is an IndexError.
  size_t parse_ids(const pyb::object& env_ids) {
    PyObject* o = env_ids.ptr();
    auto id = [&](int64_t k) {
      if (k < 0 || k >= num_envs_)
        throw pyb::index_error("send: env id " + std::to_string(k) + " outside 0.." + std::to_string(num_envs_ - 1));
      return int(k);
    };
    if (PyLong_Check(o)) {
      const long long k = PyLong_AsLongLong(o);
      if (k == -1 && PyErr_Occurred()) throw pyb::error_already_set();
      send_ids_[0] = id(k);
      return 1;
    }
    const auto ids = pyb::array_t<int64_t, pyb::array::c_style | pyb::array::forcecast>::ensure(env_ids);
    if (!ids || ids.ndim() > 1)
      throw pyb::value_error("send: env_ids must be an int or a 1-d sequence of env ids");
    if (size_t(ids.size()) > send_ids_.size())
      throw pyb::value_error("send: " + std::to_string(ids.size()) + " env ids for " + std::to_string(num_envs_) +
                             " envs");
    const int64_t* d = ids.data();
    for (pyb::ssize_t i = 0; i < ids.size(); ++i) send_ids_[size_t(i)] = id(d[i]);
    return size_t(ids.size());
  }
  // The hot path's check of `count` actions (step(), send()), in a few loads: an
  // ndarray whose descriptor is the action dtype's own object (what the env's
  // arrays, np.zeros(..., ACTION_DTYPE) and their views carry), C-contiguous, of
  // that size. Anything else takes action_pointer(), which converts or names the
  // problem (as `what`).
  const sim::UavAction* action_rows(const pyb::object& actions, size_t count, const char* what) {
    const auto& api = pyb::detail::npy_api::get();
    PyObject* o = actions.ptr();
    if (api.PyArray_Check_(o)) {
      const auto* a = pyb::detail::array_proxy(o);
      if (a->descr == action_descr_.ptr() && (a->flags & pyb::detail::npy_api::NPY_ARRAY_C_CONTIGUOUS_)) {
        size_t n = 1;
        for (int d = 0; d < a->nd; ++d) n *= size_t(a->dimensions[d]);
        if (n == count) return reinterpret_cast<const sim::UavAction*>(a->data);
      }
    }
    return action_pointer(actions.cast<pyb::array>(), count, what);
  }

  sim::Scenario scenario_;
  pyb::dtype action_descr_ = action_dtype();
  std::vector<uint64_t> seeds_;  // reset(seed=[...]) scratch
  std::vector<int> send_ids_;                // send() scratch, one per env
  std::vector<sim::UavAction> send_actions_;  // send(actions=None) scratch
 public:
  pyb::array_t<int32_t> ready_ids_;           // recv(): the ids it returned, first n
  int last_ended_ = 0;                        // recv(): how many of them ended an episode
 private:
  int threads_ = 1;
  int num_envs_ = 0;
  std::unique_ptr<sim::WorkerPool> pool_;  // outlives env_ (declared first)
  std::unique_ptr<sim::VecEnv> env_;
};

// The random actions `skyisle bench sim` steps its envs with (app/cmd_bench.cpp:
// per env k an Rng seeded mix_seed(mix_seed(seed, k), 0xbe4c), `frames` frames of
// every uav), as (frames, E, U) ACTION_DTYPE, so bench/python/bench_vec_env.py
// replays the very trajectories the C++ bench times and compares like with like.
pyb::array bench_sim_actions(const std::string& json, const std::string& source, int num_envs, uint64_t seed,
                             int frames) {
  if (num_envs < 1 || frames < 1) throw pyb::value_error("bench_sim_actions: num_envs and frames must be >= 1");
  const sim::Scenario s = scenario_or_raise(json, source);
  const int U = s.red.size + s.blue.size;
  sim::ActionLayout layout;
  layout.attack_choices = std::max(s.red.size, s.blue.size) + 1;
  const int K = std::max(1, s.ew.frequencies);
  layout.radar_choices = K + 1;
  layout.jammer_choices = K + 2;
  pyb::array out(action_dtype(), {pyb::ssize_t(frames), pyb::ssize_t(num_envs), pyb::ssize_t(U)});
  auto* a = static_cast<sim::UavAction*>(out.mutable_data());
  for (int k = 0; k < num_envs; ++k) {
    sim::Rng rng(sim::mix_seed(sim::mix_seed(seed, uint64_t(k)), 0xbe4c));
    for (int f = 0; f < frames; ++f)
      for (int u = 0; u < U; ++u)
        a[(size_t(f) * size_t(num_envs) + size_t(k)) * size_t(U) + size_t(u)] = sim::random_uav_action(rng, layout);
  }
  return out;
}

// VecEnvCore.fast_step() / fast_send() / fast_recv(): step(), send() and recv()
// as METH_FASTCALL builtins whose self is a capsule holding the env, so a call
// skips pybind11's dispatcher (argument loading and overload resolution: about
// 1,400 instructions a call, 1.5 % of a 10 v 10 env step, measured with
// callgrind). The capsule owns a reference to the VecEnvCore object, which
// keeps the env alive as long as the builtin is.
constexpr const char* kFastCapsule = "skyisle.VecEnvCore.fast";

pyb::object arg(PyObject* const* args, Py_ssize_t nargs, Py_ssize_t i) {
  return pyb::reinterpret_borrow<pyb::object>(i < nargs ? args[i] : Py_None);
}
int int_arg(PyObject* const* args, Py_ssize_t nargs, Py_ssize_t i, int dflt) {
  if (i >= nargs || args[i] == Py_None) return dflt;
  const long v = PyLong_AsLong(args[i]);
  if (v == -1 && PyErr_Occurred()) throw pyb::error_already_set();
  return int(std::clamp<long>(v, -(1L << 30), 1L << 30));
}

PyObject* call_step(PyVecEnv& env, PyObject* const* args, Py_ssize_t nargs) {
  if (nargs > 1) throw pyb::type_error("step: takes at most one argument (actions)");
  return PyLong_FromLong(env.step(arg(args, nargs, 0)));
}
// VecEnv.send(actions=None, env_ids=None) itself (python/skyisle/vec_env.py
// binds it per instance): the public argument order, None ids meaning all envs.
PyObject* call_send(PyVecEnv& env, PyObject* const* args, Py_ssize_t nargs) {
  if (nargs > 2) throw pyb::type_error("send: takes at most actions and env_ids");
  env.send(arg(args, nargs, 1), arg(args, nargs, 0));
  Py_RETURN_NONE;
}
PyObject* call_recv(PyVecEnv& env, PyObject* const* args, Py_ssize_t nargs) {
  if (nargs > 2) throw pyb::type_error("recv: takes at most min_envs and max_envs");
  return PyLong_FromLong(env.recv(int_arg(args, nargs, 0, 1), int_arg(args, nargs, 1, 0)));
}

template <PyObject* (*Call)(PyVecEnv&, PyObject* const*, Py_ssize_t)>
PyObject* fast_call(PyObject* self, PyObject* const* args, Py_ssize_t nargs) {
  auto* env = static_cast<PyVecEnv*>(PyCapsule_GetPointer(self, kFastCapsule));
  if (!env) return nullptr;
  try {
    return Call(*env, args, nargs);
  } catch (pyb::error_already_set& e) {
    e.restore();
  } catch (const pyb::builtin_exception& e) {
    e.set_error();
  } catch (const std::out_of_range& e) {
    PyErr_SetString(PyExc_IndexError, e.what());
  } catch (const std::invalid_argument& e) {
    PyErr_SetString(PyExc_ValueError, e.what());
  } catch (const std::exception& e) {
    PyErr_SetString(PyExc_RuntimeError, e.what());
  }
  return nullptr;
}

template <PyObject* (*Call)(PyVecEnv&, PyObject* const*, Py_ssize_t)>
PyCFunction fast_fn() {
  return reinterpret_cast<PyCFunction>(reinterpret_cast<void (*)()>(&fast_call<Call>));
}

PyMethodDef kFastStepDef = {"step", fast_fn<call_step>(), METH_FASTCALL,
                            "step(actions=None) -> episodes ended (VecEnvCore.step without pybind11's dispatcher)"};
PyMethodDef kFastSendDef = {"send", fast_fn<call_send>(), METH_FASTCALL,
                            "send(actions=None, env_ids=None) (VecEnvCore.send without pybind11's dispatcher, "
                            "in VecEnv.send's argument order)"};
PyMethodDef kFastRecvDef = {"recv", fast_fn<call_recv>(), METH_FASTCALL,
                            "recv(min_envs=1, max_envs=0) -> envs returned, ids in ready_ids "
                            "(VecEnvCore.recv without pybind11's dispatcher)"};

pyb::object make_fast(pyb::object core, PyMethodDef* def) {
  PyVecEnv* env = core.cast<PyVecEnv*>();
  PyObject* capsule = PyCapsule_New(env, kFastCapsule, [](PyObject* c) {
    Py_XDECREF(static_cast<PyObject*>(PyCapsule_GetContext(c)));
  });
  if (!capsule) throw pyb::error_already_set();
  PyCapsule_SetContext(capsule, core.release().ptr());
  PyObject* f = PyCFunction_New(def, capsule);
  Py_DECREF(capsule);
  if (!f) throw pyb::error_already_set();
  return pyb::reinterpret_steal<pyb::object>(f);
}

}  // namespace

void bind_vec_env(pybind11::module_& m) {
  m.def("bench_sim_actions", &bench_sim_actions, pyb::arg("scenario_json"), pyb::arg("source"), pyb::arg("num_envs"),
        pyb::arg("seed"), pyb::arg("frames") = 256);
  pyb::class_<PyVecEnv>(m, "VecEnvCore")
      .def(pyb::init<const std::string&, const std::string&, int, uint64_t, int, int>(), pyb::arg("scenario_json"),
           pyb::arg("source"), pyb::arg("num_envs"), pyb::arg("seed"), pyb::arg("threads"),
           pyb::arg("spin_us") = kStepSpinUs)
      .def("reset", &PyVecEnv::reset, pyb::arg("seed") = pyb::none())
      .def("step", &PyVecEnv::step, pyb::arg("actions") = pyb::none())
      .def("step_many", &PyVecEnv::step_many, pyb::arg("n"), pyb::arg("policy"))
      .def("send", &PyVecEnv::send, pyb::arg("env_ids") = pyb::none(), pyb::arg("actions") = pyb::none())
      .def("recv", &PyVecEnv::recv, pyb::arg("min_envs") = 1, pyb::arg("max_envs") = 0)
      .def_property_readonly("in_flight", &PyVecEnv::in_flight)
      .def_readonly("ready_ids", &PyVecEnv::ready_ids_)
      .def_readonly("recv_ended", &PyVecEnv::last_ended_)
      .def(
          "fast_step", [](pyb::object core) { return make_fast(std::move(core), &kFastStepDef); },
          "step as a builtin without the dispatcher (bind once, call per step)")
      .def(
          "fast_send", [](pyb::object core) { return make_fast(std::move(core), &kFastSendDef); },
          "send as a builtin without the dispatcher")
      .def(
          "fast_recv", [](pyb::object core) { return make_fast(std::move(core), &kFastRecvDef); },
          "recv as a builtin without the dispatcher")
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
      .def_readonly("final_observations", &PyVecEnv::final_obs_)
      .def_readonly("episode_returns", &PyVecEnv::episode_returns_)
      .def_readonly("episode_lengths", &PyVecEnv::episode_lengths_)
      .def_readonly("actions", &PyVecEnv::actions_);
}

}  // namespace skyisle::py
