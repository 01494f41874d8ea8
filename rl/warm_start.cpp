// rl/warm_start.cpp — see warm_start.h.
#include "rl/warm_start.h"

#include <cmath>
#include <cstdio>

#include "rl/actor_policy.h"
#include "rl/checkpoint.h"
#include "rl/trainer.h"
#include "sim/policy/policy.h"

namespace skyisle::rl {
namespace {

void report_bc(const MessageCallback& msg, const std::string& what, const Demonstrations& d, const BcReport& rep) {
  if (!msg) return;
  char buf[512];
  int n = std::snprintf(buf, sizeof buf,
                        "%s: %d/%d episodes, %lld steps; discrete accuracy %.3f -> %.3f, command MSE %.3f -> %.3f;",
                        what.c_str(), d.episodes_kept, d.episodes_run, (long long)d.steps, rep.accuracy_before,
                        rep.accuracy_after, rep.mse_before, rep.mse_after);
  for (int k = 0; k < kHeadKinds && n > 0 && n < int(sizeof buf); ++k)
    if (rep.head_accuracy[k] >= 0)
      n += std::snprintf(buf + n, sizeof buf - size_t(n), " %s %.3f", head_kind_name(k), rep.head_accuracy[k]);
  msg(buf);
}

}  // namespace

Demonstrations clone_teacher(const TrainConfig& cfg, const sim::Scenario& scenario, const std::string& demo_blue,
                             const NetworkSide& side, Maddpg& nets, PrioritizedReplay* replay,
                             const MessageCallback& msg) {
  sim::Scenario demo_s = scenario;
  if (cfg.bc_max_steps > 0) demo_s.max_steps = cfg.bc_max_steps;
  std::unique_ptr<sim::Policy> teacher;
  std::unique_ptr<LoadedPolicy> teacher_nets;
  DemoOptions opt;
  opt.episodes = cfg.bc_episodes;
  opt.seed = sim::mix_seed(cfg.seed, 0xbc0);
  opt.opponent_obs = side.opponent_obs() > 0;
  if (cfg.bc_source == "rule") {
    teacher = sim::make_policy("rule");
  } else {
    teacher_nets = std::make_unique<LoadedPolicy>(load_policy(cfg.bc_source, "red", 1));
    check_team_compatible(teacher_nets->spec, side.spec(), cfg.bc_source, "this scenario (red)");
    teacher = std::make_unique<ActorPolicy>(*teacher_nets->nets, teacher_nets->spec, "checkpoint");
    opt.min_success = cfg.bc_min_success;  // paper 2.2: task success >= 75 %
  }
  // Demonstrations face a scripted blue (a learning/frozen blue has no policy object here).
  auto blue_demo = sim::make_policy(demo_blue);
  Demonstrations d = collect_demonstrations(demo_s, *teacher, *blue_demo, opt, replay);
  if (d.episodes_kept == 0)
    throw TrainError("behaviour cloning: no demonstration episode reached the success threshold " +
                     std::to_string(opt.min_success));
  BcOptions bo;
  bo.epochs = cfg.bc_epochs;
  bo.batch = cfg.bc_batch;
  bo.lr = float(cfg.bc_lr);
  bo.seed = cfg.seed;
  BcReport rep = behaviour_clone(nets, d, bo);
  report_bc(msg, "behaviour cloning", d, rep);
  // DAgger (behaviour_cloning.h): the clone flies, the teacher labels, aggregate, re-train.
  // (The config key bc_dagger_expert_share keeps its name: the teacher's share of the flown actions.)
  for (int it = 1; cfg.bc_source == "rule" && it <= cfg.bc_dagger_iters && cfg.bc_dagger_episodes > 0; ++it) {
    ActorPolicy clone(nets, side.spec(), "clone");
    DemoOptions dopt;
    dopt.episodes = cfg.bc_dagger_episodes;
    dopt.seed = sim::mix_seed(cfg.seed, 0xda0 + uint64_t(it));
    dopt.driver = &clone;
    dopt.teacher_share = std::pow(cfg.bc_dagger_expert_share, double(it));
    Demonstrations more = collect_demonstrations(demo_s, *teacher, *blue_demo, dopt, nullptr);
    append_demonstrations(d, more);
    bo.seed = sim::mix_seed(cfg.seed, uint64_t(it));
    rep = behaviour_clone(nets, d, bo);
    report_bc(msg, "DAgger " + std::to_string(it) + " (expert share " + std::to_string(dopt.teacher_share).substr(0, 5) + ")",
              d, rep);
  }
  return d;
}

std::unique_ptr<BcRegulariser> make_bc_term(const TrainConfig& cfg, Demonstrations d, const Maddpg& nets) {
  if (cfg.bc_reg_lr <= 0) return nullptr;
  return std::make_unique<BcRegulariser>(std::move(d), nets, cfg.bc_batch, float(cfg.bc_reg_lr),
                                         sim::mix_seed(cfg.seed, 0xb7),
                                         cfg.sil_share > 0 ? size_t(cfg.sil_capacity) : 0, cfg.sil_share);
}

SelfImitation::SelfImitation(const TrainConfig& cfg, const NetworkSide& side, BcRegulariser& term)
    : max_steps_(cfg.max_steps), filter_(cfg.sil_filter), term_(&term) {
  const size_t E = size_t(cfg.envs), T = size_t(cfg.max_steps);
  obs_.assign(E, std::vector<float>(T * size_t(side.total_obs())));
  act_.assign(E, std::vector<float>(T * size_t(side.total_act())));
  alive_.assign(E, std::vector<uint8_t>(T * side.spec().agents.size()));
  len_.assign(E, 0);
}

void SelfImitation::record_step(int env, const NetworkSide& side, const sim::Arena& arena) {
  const size_t K = size_t(env), t = size_t(len_[K]);
  if (t >= size_t(max_steps_)) return;
  std::copy_n(side.obs_row(env), side.total_obs(), obs_[K].data() + t * side.total_obs());
  std::copy_n(side.act_row(env), side.total_act(), act_[K].data() + t * side.total_act());
  const size_t N = side.spec().agents.size();
  for (size_t u = 0; u < N; ++u) alive_[K][t * N + u] = arena.state().uav(side.team(), int(u)).alive ? 1 : 0;
  ++len_[K];
}

void SelfImitation::keep_episode(int env, const NetworkSide& side, const sim::EpisodeMetrics& em) {
  if (em.outcome != sim::Outcome::Win || (filter_ == SilFilter::Capture && !em.captured)) return;
  const size_t K = size_t(env), N = side.spec().agents.size();
  const std::vector<int>& obs_off = side.obs_offsets();
  const std::vector<int>& act_off = side.act_offsets();
  for (int t = 0; t < len_[K]; ++t) {
    const float* o = obs_[K].data() + size_t(t) * side.total_obs();
    const float* a = act_[K].data() + size_t(t) * side.total_act();
    for (size_t u = 0; u < N; ++u)
      if (alive_[K][size_t(t) * N + u]) term_->add_own(int(u), o + obs_off[u], a + act_off[u]);
  }
  ++episodes_;
}

}  // namespace skyisle::rl
