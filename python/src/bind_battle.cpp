// python/src/bind_battle.cpp — one battle driven from Python, the engine of
// skyisle.parallel_env (python/skyisle/parallel_env.py): the Arena, the scripted
// or checkpoint blue side, an optional .skyrep recording and an optional OSMesa
// renderer that draws exactly what `skyisle render` draws for the same replay
// frame (render/replay_renderer.cpp: trails from the preceding frames, the score
// summed from the per-step rewards).
#include <pybind11/stl.h>

#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "python/src/bindings.h"
#include "python/src/convert.h"
#include "render/frame_renderer.h"
#include "rl/actor_policy.h"
#include "rl/checkpoint.h"
#include "rl/opponents.h"
#include "sim/world/arena.h"
#include "sim/world/episode.h"
#include "sim/policy/policy.h"
#include "sim/recording/recording.h"

namespace skyisle::py {
namespace {

class Battle {
 public:
  // blue: a scripted policy name, a checkpoint / policy file / run folder whose
  // red actors fly blue, or "" for Python-controlled blue agents.
  Battle(const std::string& json, const std::string& source, const std::string& blue)
      : scenario_(scenario_or_raise(json, source)), arena_(scenario_) {
    actions_.resize(size_t(arena_.num_uavs()));
    if (!blue.empty()) {
      rl::SidePolicy sp = rl::scripted_side_policy(blue);
      if (!sp.policy) {
        try {
          sp = rl::checkpoint_side_policy(blue, "red", 1, arena_, "the blue side", "checkpoint");
        } catch (const rl::CheckpointError& e) {
          throw pyb::value_error("blue: " + std::string(e.what()) + " (scripted policies: " +
                                 sim::scripted_policy_names() + ")");
        }
      }
      blue_ = std::move(sp.policy);
      blue_nets_ = std::move(sp.nets);
      blue_name_ = sp.label;
    }
  }
  ~Battle() { close_recording(); }

  int controlled() const { return blue_ ? arena_.team_size(0) : arena_.num_uavs(); }

  void reset(uint64_t base_seed, uint64_t episode, const std::string& replay_path) {
    close_recording();
    const sim::EpisodeSeeds seeds = sim::episode_seeds(base_seed, episode);
    arena_.reset(seeds.arena);
    if (blue_) blue_->reset(arena_, 1, seeds.blue);
    score_[0] = score_[1] = 0;
    if (!replay_path.empty()) {
      try {
        writer_.open(replay_path, arena_, "python", blue_ ? blue_name_ : "python");
      } catch (const std::exception& e) {
        throw pyb::value_error("replay_path: " + std::string(e.what()));
      }
    }
    if (renderer_) {
      renderer_->scene().clear_trails();
      renderer_->scene().observe(view());
    }
  }

  // `actions`: controlled() entries of ACTION_DTYPE (red slots, then blue when
  // blue is Python's).
  void step(const pyb::array& actions) {
    const sim::UavAction* a = action_pointer(actions, size_t(controlled()), "actions");
    if (arena_.state().done()) throw pyb::value_error("step() after the episode ended: call reset()");
    {
      pyb::gil_scoped_release nogil;
      std::copy(a, a + controlled(), actions_.begin());
      if (blue_) {
        const int n = arena_.team_size(0);
        blue_->act(arena_, 1, std::span<sim::UavAction>(actions_.data() + n, size_t(arena_.team_size(1))));
      }
      arena_.step(actions_);
      const sim::WorldState& w = arena_.state();
      for (size_t u = 0; u < w.uavs.size() && u < w.reward.size(); ++u) score_[w.uavs[u].team & 1] += w.reward[u];
      if (writer_.is_open()) {
        writer_.add_step(arena_, actions_);
        if (w.done()) writer_.finish(arena_);
      }
      if (renderer_) renderer_->scene().observe(view());
    }
  }

  // Finishes an open recording (episode cut short: trailer says neither
  // terminated nor truncated).
  void close_recording() {
    if (writer_.is_open()) {
      try {
        writer_.finish(arena_);
      } catch (const std::exception&) {
      }
    }
  }

  pyb::array_t<float> observe(int team, int unit) const {
    check_unit(team, unit);
    pyb::array_t<float> out(arena_.obs_size(team, unit));
    arena_.observe(team, unit, out.mutable_data());
    return out;
  }

  // Global state for centralised critics (PettingZoo state()): per uav slot
  // (red then blue) alive, x/W, y/H, cos heading, sin heading, speed/max_speed,
  // roll/max_roll, hp/max_hp, team; then capture holder (-1/0/1), progress,
  // contested. World frame (not mirrored).
  pyb::array_t<float> state_vector() const {
    const sim::WorldState& w = arena_.state();
    const size_t per = 9;
    pyb::array_t<float> out(pyb::ssize_t(w.uavs.size() * per + 3));
    float* o = out.mutable_data();
    for (const sim::UavState& u : w.uavs) {
      const sim::UavTypeParams& p = scenario_.uav(u.type);
      *o++ = u.alive ? 1.0f : 0.0f;
      *o++ = float(u.x / scenario_.map_size.x);
      *o++ = float(u.y / scenario_.map_size.y);
      *o++ = std::cos(u.heading);
      *o++ = std::sin(u.heading);
      *o++ = float(u.speed / p.max_speed);
      *o++ = float(u.roll / scenario_.flight.max_roll);
      *o++ = float(u.hp / p.hit_points);
      *o++ = float(u.team);
    }
    *o++ = float(w.capture_holder);
    *o++ = w.capture_progress;
    *o++ = w.contested ? 1.0f : 0.0f;
    return out;
  }

  pyb::array_t<float> rewards() const {
    const std::vector<float>& r = arena_.state().reward;
    pyb::array_t<float> out(pyb::ssize_t(r.size()));
    std::copy(r.begin(), r.end(), out.mutable_data());
    return out;
  }
  pyb::array_t<bool> alive() const {
    const auto& u = arena_.state().uavs;
    pyb::array_t<bool> out(pyb::ssize_t(u.size()));
    for (size_t i = 0; i < u.size(); ++i) out.mutable_data()[i] = u[i].alive;
    return out;
  }

  pyb::dict info() const {
    const sim::WorldState& w = arena_.state();
    pyb::dict d;
    d["step"] = w.step;
    d["terminated"] = w.terminated;
    d["truncated"] = w.truncated;
    d["winner"] = w.winner;
    d["end_reason"] = end_reason_name(w.end_reason);
    d["capture_holder"] = w.capture_holder;
    d["capture_progress"] = w.capture_progress;
    d["episode_seed"] = arena_.episode_seed();
    return d;
  }

  pyb::dict layout(int team, int unit) const {
    check_unit(team, unit);
    const sim::UavType type = arena_.state().uav(team, unit).type;
    const sim::ObservationLayout& L = arena_.obs_layout(team, type);
    const sim::ActionLayout A = arena_.action_layout(team);
    pyb::dict d;
    d["type"] = type == sim::UavType::Fighter ? "fighter" : "recon";
    d["obs_size"] = L.size;
    d["obs_names"] = L.names;
    d["radar_choices"] = A.radar_choices;
    // Recon carry no jammer and no weapon (README "Observations and actions").
    d["jammer_choices"] = type == sim::UavType::Fighter ? A.jammer_choices : 0;
    d["attack_choices"] = type == sim::UavType::Fighter ? A.attack_choices : 0;
    return d;
  }

  pyb::array render(int width, int height) {
    if (width < 16 || height < 16 || width > 8192 || height > 8192)
      throw pyb::value_error("render size: expected 16..8192 x 16..8192, got " + std::to_string(width) + "x" +
                             std::to_string(height));
    ensure_renderer();
    render::Image img;
    {
      pyb::gil_scoped_release nogil;
      render::Camera cam = renderer_->scene().default_camera(width, height);
      renderer_->render(view(), cam, img);
    }
    pyb::array_t<uint8_t> out({img.height, img.width, 3});
    uint8_t* o = out.mutable_data();
    const size_t n = size_t(img.width) * size_t(img.height);
    for (size_t i = 0; i < n; ++i) {
      o[3 * i] = img.rgba[4 * i];
      o[3 * i + 1] = img.rgba[4 * i + 1];
      o[3 * i + 2] = img.rgba[4 * i + 2];
    }
    return out;
  }

  // Creates the renderer now, so its trails follow every later frame.
  void ensure_renderer() {
    if (renderer_) return;
    renderer_ = std::make_unique<render::FrameRenderer>(scenario_);
    renderer_->scene().observe(view());
  }

  const sim::Arena& arena() const { return arena_; }

 private:
  void check_unit(int team, int unit) const {
    if (team < 0 || team > 1 || unit < 0 || unit >= arena_.team_size(team))
      throw pyb::value_error("no unit " + std::to_string(unit) + " on team " + std::to_string(team));
  }
  render::FrameView view() const {
    render::FrameView v = render::view_of(arena_.state());
    v.score[0] = score_[0];
    v.score[1] = score_[1];
    if (v.done) {
      // As the replay renderer reads it from the trailer's metrics.
      const sim::EpisodeMetrics red = arena_.metrics(0), blue = arena_.metrics(1);
      v.winner = red.outcome == sim::Outcome::Win ? 0 : blue.outcome == sim::Outcome::Win ? 1 : -1;
      v.end_reason = red.end_reason;
    }
    return v;
  }

  sim::Scenario scenario_;
  sim::Arena arena_;
  std::unique_ptr<sim::Policy> blue_;
  std::unique_ptr<rl::LoadedPolicy> blue_nets_;
  std::string blue_name_;
  std::vector<sim::UavAction> actions_;
  double score_[2] = {0, 0};
  sim::RecordingWriter writer_;
  std::unique_ptr<render::FrameRenderer> renderer_;
};

}  // namespace

void bind_battle(pybind11::module_& m) {
  pyb::class_<Battle>(m, "Battle")
      .def(pyb::init<const std::string&, const std::string&, const std::string&>(), pyb::arg("scenario_json"),
           pyb::arg("source"), pyb::arg("blue"))
      .def("reset", &Battle::reset, pyb::arg("base_seed"), pyb::arg("episode"), pyb::arg("replay_path") = "")
      .def("step", &Battle::step, pyb::arg("actions"))
      .def("close_recording", &Battle::close_recording)
      .def("observe", &Battle::observe, pyb::arg("team"), pyb::arg("unit"))
      .def("state_vector", &Battle::state_vector)
      .def("rewards", &Battle::rewards)
      .def("alive", &Battle::alive)
      .def("info", &Battle::info)
      .def("layout", &Battle::layout, pyb::arg("team"), pyb::arg("unit"))
      .def("render", &Battle::render, pyb::arg("width"), pyb::arg("height"))
      .def("ensure_renderer", &Battle::ensure_renderer)
      .def("metrics", [](const Battle& b, int team) { return metrics_dict(b.arena().metrics(team & 1)); })
      .def("team_size", [](const Battle& b, int team) { return b.arena().team_size(team & 1); })
      .def_property_readonly("controlled", &Battle::controlled);
}

}  // namespace skyisle::py
