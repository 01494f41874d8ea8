// python/src/bind_policy.cpp — trained actors from a checkpoint, policy file or
// run folder (rl/checkpoint.h). act() computes what `skyisle policy act` prints
// (app/cmd_policy.cpp): the raw actor outputs, tanh of the continuous pair, and
// per discrete head the argmax choice and the softmax probabilities, one
// observation row at a time through the same forward pass.
#include <pybind11/stl.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "python/src/bindings.h"
#include "python/src/convert.h"
#include "rl/checkpoint.h"
#include "rl/env_adapter.h"
#include "rl/gumbel_softmax.h"

namespace skyisle::py {
namespace {

class PyPolicy {
 public:
  PyPolicy(const std::string& path, const std::string& side) : side_(side) {
    if (side != "red" && side != "blue") throw pyb::value_error("side: expected 'red' or 'blue', got '" + side + "'");
    lp_ = rl::load_policy(path, side, 1);  // CheckpointError -> ValueError naming the file
  }

  int num_agents() const { return lp_.nets->num_agents(); }
  // The expert residual actors fly beside ("" for plain actors; docs/training.md).
  const std::string& expert() const { return lp_.spec.expert; }
  int obs_dim(int unit) const { return spec(unit).obs_dim; }
  std::string type(int unit) const {
    check(unit);
    return lp_.spec.types[size_t(unit)] == sim::UavType::Fighter ? "fighter" : "recon";
  }
  pyb::dict heads(int unit) const {
    check(unit);
    const rl::HeadLayout& h = lp_.spec.heads[size_t(unit)];
    pyb::dict d;
    d["radar"] = h.radar.size;
    d["jammer"] = h.jammer.size;
    d["attack"] = h.attack.size;
    return d;
  }

  // obs: (B, obs_dim) float32 (or (obs_dim,)). Returns the `policy act` fields
  // as arrays with a leading batch axis.
  pyb::dict act(int unit, const pyb::array_t<float, pyb::array::c_style | pyb::array::forcecast>& obs) {
    check(unit);
    const rl::AgentSpec& s = spec(unit);
    const rl::HeadLayout& h = lp_.spec.heads[size_t(unit)];
    if (obs.ndim() < 1 || obs.ndim() > 2 || obs.shape(obs.ndim() - 1) != s.obs_dim)
      throw pyb::value_error("observations: " + side_ + "/" + std::to_string(unit) + " (" + type(unit) +
                             ") observes " + std::to_string(s.obs_dim) + " values per row; got an array of shape " +
                             shape_text(obs));
    const pyb::ssize_t B = obs.ndim() == 1 ? 1 : obs.shape(0);
    const pyb::ssize_t A = s.action_dim();
    pyb::array_t<float> raw({B, A}), roll(B), thrust(B);
    const char* names[3] = {"radar", "jammer", "attack"};
    const rl::HeadBlock* blocks[3] = {&h.radar, &h.jammer, &h.attack};
    std::vector<pyb::array_t<int64_t>> choice;
    std::vector<pyb::array_t<float>> prob;
    for (int k = 0; k < 3; ++k) {
      choice.emplace_back(pyb::array_t<int64_t>(blocks[k]->size > 0 ? B : 0));
      prob.emplace_back(pyb::array_t<float>({blocks[k]->size > 0 ? B : 0, pyb::ssize_t(std::max(blocks[k]->size, 0))}));
    }
    {
      pyb::gil_scoped_release nogil;
      for (pyb::ssize_t b = 0; b < B; ++b) {
        const float* r = lp_.nets->actor_forward(unit, obs.data() + b * s.obs_dim, 1);
        std::copy(r, r + A, raw.mutable_data() + b * A);
        roll.mutable_data()[b] = std::tanh(r[0]);
        thrust.mutable_data()[b] = std::tanh(r[1]);
        for (int k = 0; k < 3; ++k) {
          const int K = blocks[k]->size;
          if (K <= 0) continue;
          rl::softmax_rows(r + blocks[k]->offset, 1, K, K, 1.0f, prob[size_t(k)].mutable_data() + b * K, K);
          choice[size_t(k)].mutable_data()[b] = rl::argmax(r + blocks[k]->offset, K);
        }
      }
    }
    pyb::dict out;
    out["raw"] = raw;
    out["roll_rate"] = roll;
    out["thrust"] = thrust;
    for (int k = 0; k < 3; ++k)
      if (blocks[k]->size > 0)
        out[names[k]] = pyb::dict(pyb::arg("choice") = choice[size_t(k)], pyb::arg("probabilities") = prob[size_t(k)]);
    return out;
  }

  std::string path() const { return lp_.path; }

 private:
  void check(int unit) const {
    if (unit < 0 || unit >= num_agents())
      throw pyb::value_error("agent " + side_ + "/" + std::to_string(unit) + " does not exist; the " + side_ +
                             " side of " + lp_.path + " has units 0.." + std::to_string(num_agents() - 1));
  }
  const rl::AgentSpec& spec(int unit) const {
    check(unit);
    return lp_.spec.agents[size_t(unit)];
  }
  static std::string shape_text(const pyb::array& a) {
    std::string s = "(";
    for (pyb::ssize_t i = 0; i < a.ndim(); ++i) s += (i ? ", " : "") + std::to_string(a.shape(i));
    return s + (a.ndim() == 1 ? ",)" : ")");
  }

  std::string side_;
  rl::LoadedPolicy lp_;
};

}  // namespace

void bind_policy(pybind11::module_& m) {
  pyb::class_<PyPolicy>(m, "PolicyCore")
      .def(pyb::init<const std::string&, const std::string&>(), pyb::arg("path"), pyb::arg("side") = "red")
      .def("act", &PyPolicy::act, pyb::arg("unit"), pyb::arg("obs"))
      .def("obs_dim", &PyPolicy::obs_dim, pyb::arg("unit"))
      .def("type", &PyPolicy::type, pyb::arg("unit"))
      .def("heads", &PyPolicy::heads, pyb::arg("unit"))
      .def_property_readonly("num_agents", &PyPolicy::num_agents)
      .def_property_readonly("expert", &PyPolicy::expert)
      .def_property_readonly("path", &PyPolicy::path);
}

}  // namespace skyisle::py
