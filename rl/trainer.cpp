// rl/trainer.cpp — see trainer.h for the loop, rounds and the resume guarantee.
#include "rl/trainer.h"

#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <fstream>
#include <sstream>

#include "rl/actor_policy.h"
#include "rl/behaviour_cloning.h"
#include "rl/checkpoint.h"
#include "rl/env_adapter.h"
#include "rl/gumbel_softmax.h"
#include "rl/maddpg.h"
#include "rl/prioritized_replay.h"
#include "rl/replay_state_io.h"
#include "rl/worker_pool.h"
#include "sim/arena.h"
#include "sim/atomic_file.h"
#include "sim/policy.h"
#include "sim/side_frame.h"
#include "sim/vec_env.h"

namespace skyisle::rl {
namespace fs = std::filesystem;

namespace {

// Run-folder files (sim/atomic_file.h), a failure reported as a TrainError.
void write_run_file(const fs::path& path, const std::string& content) {
  try {
    sim::write_file_atomic(path, content);
  } catch (const sim::FileError& e) {
    throw TrainError(e.what());
  }
}

constexpr const char* kCsvHeader =
    "episode,env_steps,avg_reward,preservation,win,captured,kills,losses,actor_loss,critic_loss,"
    "mean_q,beta,wall_s\n";

// Losses are left empty (not 0) for rounds without an update (warm-up).
std::string csv_row(const EpisodeRow& r) {
  char loss[128] = "";
  if (r.updated) std::snprintf(loss, sizeof loss, "%.6g,%.6g,%.6g", r.actor_loss, r.critic_loss, r.mean_q);
  else std::snprintf(loss, sizeof loss, ",,");
  char buf[512];
  std::snprintf(buf, sizeof buf, "%d,%lld,%.6f,%.6f,%d,%d,%d,%d,%s,%.4f,%.3f\n", r.episode, (long long)r.env_steps,
                r.avg_reward, r.preservation, r.win, r.captured, r.kills, r.losses, loss, r.beta, r.wall_s);
  return buf;
}

// Rough resident size of a run: replay slots (rl/prioritized_replay.h layout),
// networks with targets, gradients and Adam moments, and the batch buffers.
struct MemoryEstimate {
  double buffer = 0, nets = 0, batch = 0;
  double total() const { return buffer + nets + batch; }
};

// Bytes of one replay slot (rl/prioritized_replay.h storage: float16 observations,
// continuous actions and argmax indices, rewards, links, flags, stream, sequence,
// and the sum tree's leaf and node when prioritized).
double replay_slot_bytes(const std::vector<AgentSpec>& agents, bool per, double critic_obs) {
  double tot_obs = critic_obs, cont = 0, heads = 0;
  for (const auto& a : agents) {
    tot_obs += a.obs_dim;
    cont += a.continuous;
    heads += double(a.discrete_heads.size());
  }
  return 2 * tot_obs + 2 * cont + heads + 4 * double(agents.size()) + 4 + 1 + 2 + 8 + (per ? 16 : 0);
}

}  // namespace

int64_t auto_buffer_slots(const std::vector<AgentSpec>& agents, bool per, double critic_obs) {
  constexpr double kAutoBufferBytes = 2.0 * 1024 * 1024 * 1024;
  return std::min<int64_t>(500000, int64_t(kAutoBufferBytes / replay_slot_bytes(agents, per, critic_obs)));
}

namespace {

// Entity networks (rl/entity_net.h): the sizes of one agent's networks, measured on
// networks built at batch 1 (their workspace grows linearly with the batch).
struct EntityNetSizes {
  double params = 0, workspace_per_row = 0;
};
EntityNetSizes entity_net_sizes(const TeamSpec& spec, const TrainConfig& c, int i) {
  const EntityTeam team = make_entity_team(spec);
  int D = 0, obs_off = 0, act_off = 0;
  for (const auto& a : spec.agents) D += a.obs_dim + a.action_dim();
  const int total_obs = D - [&] { int t = 0; for (const auto& a : spec.agents) t += a.action_dim(); return t; }();
  EntityCriticShape cs;
  cs.row = D;
  for (int j = 0; j < int(spec.agents.size()); ++j) {
    const EntityUnit& u = team.units[size_t(j)];
    if (j == i) {
      cs.obs_offset = obs_off;
      cs.obs = u.slots;
      cs.act_offset = total_obs + act_off;
      cs.heads = u.heads;
    } else {
      cs.allies.push_back({obs_off, u.slots.own_size, u.recon, total_obs + act_off, u.heads});
    }
    obs_off += spec.agents[size_t(j)].obs_dim;
    act_off += spec.agents[size_t(j)].action_dim();
  }
  cs.radar_choices = team.radar_choices;
  cs.jammer_choices = team.jammer_choices;
  cs.hidden = c.hidden;
  cs.width = c.entity_width;
  const EntityUnit& u = team.units[size_t(i)];
  EntityActor actor({u.slots, u.heads, c.hidden, c.entity_width}, 1), target_actor({u.slots, u.heads, c.hidden, c.entity_width}, 1, true);
  EntityCritic critic(cs, 1), target_critic(cs, 1, true);
  return {double(actor.num_params() + critic.num_params()),
          double(actor.workspace_floats() + target_actor.workspace_floats() + critic.workspace_floats() +
                 target_critic.workspace_floats())};
}

// critic_obs: the critic-only block of every row (critic_opponent_obs), 0 when off.
MemoryEstimate estimate_side(const TeamSpec& spec, const TrainConfig& c, bool per, double critic_obs = 0) {
  const std::vector<AgentSpec>& agents = spec.agents;
  double tot_obs = critic_obs, tot_act = 0, heads = 0, cont = 0, widest_act = 0;
  for (const auto& a : agents) {
    tot_obs += a.obs_dim;
    tot_act += a.action_dim();
    cont += a.continuous;
    heads += double(a.discrete_heads.size());
    widest_act = std::max(widest_act, double(a.action_dim()));
  }
  const double N = double(agents.size()), H = c.hidden, D = tot_obs + tot_act;
  MemoryEstimate m;
  m.buffer = double(c.buffer_size) * replay_slot_bytes(agents, per, critic_obs);
  double params = 0;
  for (const auto& a : agents) {
    params += a.obs_dim * H + H + H * H + H + H * a.action_dim() + a.action_dim();  // actor
    params += D * H + H + H * H + H + H + 1;                                         // critic
  }
  m.nets = params * 4.0 * 6.0;  // params, targets, grads, Adam m and v, scratch
  // Workspaces of rl/maddpg.cpp at its max_batch, as allocated: per agent the
  // actor and its target (full Mlp: input copy, activations, two backward
  // buffers), the lean critic and target critic, the actor-loss critic input
  // [B][D] and the gathered rows; shared, the critic inputs of s and s'; plus
  // the sampled batch.
  const double B = std::max(c.batch_size, c.envs), Bs = c.batch_size;
  double work = 2.0 * B * D;
  for (const auto& a : agents) {
    const double O = a.obs_dim, A = a.action_dim();
    work += 2.0 * (B * (O + 2 * H + A) + 2.0 * B * std::max({O, H, A}));  // actor, target actor
    work += 2.0 * B * (2 * H + 1) + 2.0 * B * std::max(H, widest_act) + 2.0 * B * H;  // critics
    work += B * D + 2.0 * B * O + 3.0 * B * A + 2.0 * B;                  // AgentWork
  }
  work += Bs * (2 * tot_obs + tot_act + N + 4);
  m.batch = 4.0 * work;
  if (c.arch == Architecture::Entity) {
    // Per agent: its networks (copies of its type's tensors, with targets, gradients
    // and Adam moments) and their workspaces, the gathered rows and its action
    // buffers; shared, the critic rows of s and s' and the sampled batch.
    m.nets = 0;
    work = 2.0 * B * D + Bs * (2 * tot_obs + tot_act + N + 4);
    for (int i = 0; i < int(agents.size()); ++i) {
      const EntityNetSizes z = entity_net_sizes(spec, c, i);
      m.nets += 4.0 * 6.0 * z.params;
      const double O = agents[size_t(i)].obs_dim, A = agents[size_t(i)].action_dim();
      work += B * z.workspace_per_row + 2.0 * B * O + 5.0 * B * A + 2.0 * B;
    }
    m.batch = 4.0 * work;
  }
  return m;
}

double available_memory_bytes() {
  std::ifstream in("/proc/meminfo");
  std::string key;
  double kb = 0;
  while (in >> key >> kb) {
    if (key == "MemAvailable:") return kb * 1024.0;
    std::string unit;
    in >> unit;
  }
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGE_SIZE);
  return pages > 0 && page > 0 ? double(pages) * double(page) : 0.0;
}

sim::RewardAllocation allocation_for(const TrainConfig& c, sim::RewardAllocation scenario_alloc) {
  switch (c.reward_allocation) {
    case AllocationChoice::Individual: return sim::RewardAllocation::Individual;
    case AllocationChoice::Team: return sim::RewardAllocation::Team;
    case AllocationChoice::Dynamic: return sim::RewardAllocation::Dynamic;
    case AllocationChoice::Auto:
      if (c.uses_bc()) return sim::RewardAllocation::Dynamic;  // rainbow: paper 2.1.3
      return scenario_alloc;
    case AllocationChoice::Scenario: return scenario_alloc;
  }
  return scenario_alloc;
}

// Keys that must agree between a checkpoint and the config of the resumed run.
const char* kResumeKeys[] = {"variant", "blue", "blue_curriculum", "seed", "envs", "hidden", "arch", "entity_width", "buffer_size", "batch_size",
                             "nstep", "max_steps", "reward_allocation", "train_every", "critic_opponent_obs",
                             "residual", "residual_logit", "updates_per_round", "warmup_steps"};

// One side driven by networks: the learner (red, or blue `maddpg`) or a frozen checkpoint.
struct NetSide {
  int team = 0;
  bool learning = false;
  TeamSpec spec;
  std::unique_ptr<Maddpg> m;
  std::unique_ptr<LoadedPolicy> frozen;  // owns m's twin when frozen
  Maddpg* nets = nullptr;
  std::unique_ptr<PrioritizedReplay> replay;
  ReplayBatchStorage batch;
  std::vector<float> prio;
  std::vector<sim::Rng> explore;  // per agent
  sim::Rng sample_rng;
  bool per = false;
  // Rollout buffers, [E][...].
  std::vector<float> obs, act, rew, final_obs;
  std::vector<std::vector<float>> gather;  // per network group: its agents' rows, agent-major
  // Loss means over the current round's updates.
  double aloss = 0, closs = 0, q = 0;
  int64_t n_upd = 0;
  int total_obs = 0, total_act = 0;
  std::vector<int> obs_off, act_off;
  // Critic-only block after the agents' observations: the opponents' own
  // observations (critic_opponent_obs), opponent_obs floats, 0 when off.
  int opponent_obs = 0;
  // Residual actors (spec.expert set): the expert beside them, one per env.
  std::vector<std::unique_ptr<ResidualExpert>> experts;

  void init_buffers(int E) {
    experts.clear();
    if (!spec.expert.empty())
      for (int k = 0; k < E; ++k) experts.push_back(std::make_unique<ResidualExpert>(spec));
    total_obs = total_act = 0;
    obs_off.clear();
    act_off.clear();
    for (const auto& a : spec.agents) {
      obs_off.push_back(total_obs);
      act_off.push_back(total_act);
      total_obs += a.obs_dim;
      total_act += a.action_dim();
    }
    total_obs += opponent_obs;
    obs.assign(size_t(E) * total_obs, 0.0f);
    act.assign(size_t(E) * total_act, 0.0f);
    rew.assign(size_t(E) * spec.agents.size(), 0.0f);
    final_obs.assign(size_t(E) * total_obs, 0.0f);
    // One gather buffer per network group: the rows of all its agents, at most a batch.
    const auto& groups = nets->network_groups();
    gather.resize(groups.size());
    for (size_t k = 0; k < groups.size(); ++k) {
      const size_t rows = std::min(groups[k].size() * size_t(E), size_t(nets->config().max_batch));
      gather[k].assign(rows * size_t(spec.agents[size_t(groups[k].front())].obs_dim), 0.0f);
    }
  }
};

}  // namespace

struct Trainer::Impl {
  sim::Scenario scenario;
  TrainConfig cfg;
  fs::path run_dir;
  std::unique_ptr<WorkerPool> pool;
  // The rollout envs: a round starts episode episodes_done + k in env k with
  // its own seed and runs until all of them ended.
  std::unique_ptr<sim::VecEnv> envs;
  std::vector<std::unique_ptr<sim::Policy>> blue_scripted;  // per env, when blue is scripted
  NetSide red, blue;
  bool blue_net = false;
  std::vector<sim::UavAction> actions;  // [E][num_uavs]
  std::vector<uint8_t> active;
  std::vector<int> active_list;
  std::vector<sim::EpisodeMetrics> ep_metrics;
  int episodes_done = 0;
  int64_t env_steps = 0, steps_since_train = 0;
  bool bit_exact = true, resumed = false;
  std::string last_ckpt;
  std::deque<EpisodeRow> recent;
  std::unique_ptr<BcRegulariser> bc_reg;  // bc_reg_lr > 0: the BC term of fine-tuning
  // Self-imitation (sil_share > 0): red's unit-steps of the episode in flight in
  // each env (observations, flown action vectors, alive flags), sized once.
  std::vector<std::vector<float>> sil_obs, sil_act;  // [E][max_steps * total]
  std::vector<std::vector<uint8_t>> sil_alive;       // [E][max_steps * N]
  std::vector<int> sil_len;
  int sil_episodes = 0;
  std::vector<CurriculumStage> curriculum;  // blue_curriculum, parsed
  // Self-play (blue = self): snapshots of red's actor parameters, oldest first.
  bool self_play = false;
  std::deque<std::vector<float>> self_pool;
  int next_snapshot = 0;
  sim::Rng self_rng;
  int stop_after = -1;
  const std::atomic<bool>* stop_flag = nullptr;

  Impl(const sim::Scenario& s, const TrainConfig& c, fs::path dir) : scenario(s), cfg(c), run_dir(std::move(dir)) {
    validate_config(cfg);
    curriculum = parse_curriculum(cfg.blue_curriculum);
    scenario.max_steps = cfg.max_steps;
    scenario.rewards.allocation = allocation_for(cfg, s.rewards.allocation);
    // Potential-based shaping is policy-invariant only with the learner's own
    // discount (Ng, Harada & Russell 1999): the run's gamma replaces the file's.
    scenario.rewards.shaping_gamma = cfg.gamma;
    pool = std::make_unique<WorkerPool>(cfg.threads);
    // Below 8 envs a pool hand-off per step costs more than it saves: the envs
    // step on the caller's thread and the pool serves the updates.
    envs = std::make_unique<sim::VecEnv>(scenario, cfg.envs, cfg.seed, *pool,
                                         sim::VecEnvOptions{sim::Episodes::ByCaller, cfg.envs >= 8 ? 0 : 1});
    const int E = cfg.envs;
    actions.assign(size_t(E) * envs->arena(0).num_uavs(), sim::UavAction{});
    active.assign(size_t(E), 0);
    active_list.reserve(size_t(E));
    ep_metrics.resize(size_t(E));
    resolve_buffer_size();
    check_memory();
    setup_learner(red, 0, cfg.variant, 101);
    const std::string& b = cfg.blue;
    if (b == "maddpg") {
      blue_net = true;
      setup_learner(blue, 1, Variant::Maddpg, 202);  // the paper's opponent: standard MADDPG
    } else if (b == "self") {
      // Red's own actors fly blue through the side-symmetric frame: the teams must match.
      blue_net = true;
      self_play = true;
      blue.team = 1;
      blue.spec = make_team_spec(envs->arena(0), 1);
      check_team_compatible(red.spec, blue.spec, "blue = self", "the blue side of this scenario");
      MaddpgConfig mc;
      mc.hidden = cfg.hidden;
      mc.max_batch = std::max(cfg.batch_size, cfg.envs);
      mc.seed = sim::mix_seed(cfg.seed, 303);
      blue.m = std::make_unique<Maddpg>(blue.spec.agents, mc, pool.get());
      blue.nets = blue.m.get();
      blue.init_buffers(E);
      self_rng = sim::Rng(sim::mix_seed(cfg.seed, 0x5e1f));
    } else if (sim::make_policy(b)) {
      for (int k = 0; k < E; ++k) blue_scripted.push_back(sim::make_policy(b));
    } else if (fs::exists(b) || b.find(".safetensors") != std::string::npos) {
      blue_net = true;
      blue.team = 1;
      blue.frozen = std::make_unique<LoadedPolicy>(load_policy(b, "red", std::max(E, 1)));
      blue.spec = make_team_spec(envs->arena(0), 1, blue.frozen->spec.expert);
      fit_policy_to(*blue.frozen, blue.spec, "the blue side of this scenario");
      blue.nets = blue.frozen->nets.get();
      blue.init_buffers(E);
    } else {
      throw ConfigError("config key 'blue': '" + b + "' is neither a policy (" +
                        std::string(sim::scripted_policy_names()) + ", maddpg, self) nor a checkpoint file");
    }
  }

  // buffer_size = 0 (the default): the paper's 5e5 slots (Table 2), or as many as
  // fit in kAutoBufferBytes when the team's slots are larger (2 GiB: 500,000 slots
  // up to 10 v 10; about 27,000 at 50 v 50). With a learning blue side each side's
  // buffer is sized so.
  void resolve_buffer_size() {
    if (cfg.buffer_size != 0) return;
    cfg.buffer_size = auto_buffer_slots(make_team_spec(envs->arena(0), 0, red_expert()).agents, cfg.uses_per(),
                                        cfg.critic_opponent_obs ? double(team_obs_size(envs->arena(0), 1)) : 0.0);
    cfg.buffer_size = std::max<int64_t>(cfg.buffer_size, std::max<int64_t>(16, cfg.batch_size));
  }

  // Refuses a run whose buffer and networks would not fit in the machine's
  // available memory, before anything big is allocated.
  std::string memory_line;  // the estimate of check_memory(), printed when the run starts
  void check_memory() {
    // The other side's observations, when the critics see them (critic_opponent_obs).
    auto opponent_obs = [&](int team) {
      return cfg.critic_opponent_obs ? double(team_obs_size(envs->arena(0), 1 - team)) : 0.0;
    };
    MemoryEstimate m = estimate_side(make_team_spec(envs->arena(0), 0, red_expert()), cfg, cfg.uses_per(),
                                     opponent_obs(0));
    if (cfg.blue == "maddpg") {
      TrainConfig bc = cfg;
      bc.variant = Variant::Maddpg;
      MemoryEstimate b = estimate_side(make_team_spec(envs->arena(0), 1), bc, false, opponent_obs(1));
      m.buffer += b.buffer;
      m.nets += b.nets;
      m.batch += b.batch;
    }
    // Floats of one stored red unit-step (observation, action, label/target) of the
    // self-imitation ring and the demonstrations.
    double unit_step = 0;
    for (const auto& a : make_team_spec(envs->arena(0), 0, red_expert()).agents)
      unit_step += double(a.obs_dim + 2 * a.action_dim());
    if (cfg.sil_share > 0) {
      // Self-imitation: the ring of own unit-steps and one episode in flight per env.
      m.buffer += 4.0 * unit_step * (double(cfg.sil_capacity) + double(cfg.envs) * double(cfg.max_steps));
    }
    if (cfg.uses_bc()) {
      // Behaviour cloning keeps every demonstration unit-step (observation, action
      // target, labels) of the BC and DAgger missions, plus one mission in flight.
      const double steps = double(cfg.bc_max_steps > 0 ? cfg.bc_max_steps : cfg.max_steps);
      const double missions = double(cfg.bc_episodes) + double(cfg.bc_dagger_iters) * double(cfg.bc_dagger_episodes);
      m.buffer += 4.0 * unit_step * steps * (missions + 1.0);
    }
    const double avail = available_memory_bytes();
    char line[320];
    std::snprintf(line, sizeof line,
                  "memory: about %.2f GB (replay buffer and demonstrations %.2f, networks and optimiser %.2f, "
                  "update workspaces %.2f) of %.2f GB available",
                  m.total() / 1e9, m.buffer / 1e9, m.nets / 1e9, m.batch / 1e9, avail / 1e9);
    memory_line = line;
    const bool limited = cfg.max_memory_gb > 0;
    const double limit = limited ? cfg.max_memory_gb * 1e9 : 0.8 * avail;
    if ((!limited && avail <= 0) || m.total() <= limit) return;
    char buf[640];
    std::snprintf(buf, sizeof buf,
                  "this run needs about %.2f GB (replay buffer and demonstrations %.2f GB at buffer_size=%lld, networks and "
                  "optimiser %.2f GB at hidden=%d, update workspaces %.2f GB at batch_size=%d) but %s %.2f GB; lower "
                  "buffer_size (or hidden / batch_size%s)",
                  m.total() / 1e9, m.buffer / 1e9, (long long)cfg.buffer_size, m.nets / 1e9, cfg.hidden,
                  m.batch / 1e9, cfg.batch_size,
                  limited ? "max_memory_gb (--max-memory) allows" : "80 % of the memory available is", limit / 1e9,
                  cfg.arch == Architecture::Entity ? "" : ", or arch=entity for large teams");
    throw ConfigError(buf);
  }

  // The expert red's residual actors correct ("" for plain actors).
  // The residual key's names are the experts' policy names (rl/train_config.cpp).
  std::string red_expert() const { return cfg.residual == Residual::None ? "" : enum_name(cfg.residual); }

  void setup_learner(NetSide& s, int team, Variant variant, uint64_t salt) {
    TrainConfig vc = cfg;
    vc.variant = variant;
    s.team = team;
    s.learning = true;
    s.spec = make_team_spec(envs->arena(0), team, team == 0 ? red_expert() : "");
    s.opponent_obs = cfg.critic_opponent_obs ? team_obs_size(envs->arena(0), 1 - team) : 0;
    MaddpgConfig mc;
    mc.critic_obs = s.opponent_obs;
    mc.hidden = cfg.hidden;
    mc.actor_lr = float(cfg.actor_lr);
    mc.critic_lr = float(cfg.critic_lr);
    mc.tau = float(cfg.tau);
    mc.grad_clip = float(cfg.grad_clip);
    mc.logit_reg = float(cfg.logit_reg);
    mc.temperature = float(cfg.gumbel_temperature);
    mc.max_batch = std::max(cfg.batch_size, cfg.envs);
    mc.priority = cfg.priority_mode;
    mc.seed = sim::mix_seed(cfg.seed, salt);
    if (!s.spec.expert.empty()) mc.residual_logit = float(cfg.residual_logit);
    mc.arch = cfg.arch;
    mc.entity_width = cfg.entity_width;
    mc.update_agents = cfg.update_agents;
    s.m = std::make_unique<Maddpg>(s.spec.agents, mc, pool.get(),
                                   cfg.arch == Architecture::Entity ? make_entity_team(s.spec) : EntityTeam{});
    s.nets = s.m.get();
    ReplayConfig rc;
    rc.capacity = size_t(cfg.buffer_size);
    rc.agents = s.spec.agents;
    rc.critic_obs = s.opponent_obs;
    rc.num_streams = cfg.envs;
    rc.n_step = vc.effective_nstep();
    rc.gamma = float(cfg.gamma);
    rc.prioritized = vc.uses_per();
    rc.alpha = cfg.per_alpha;
    rc.priority_eps = cfg.per_eps;
    s.per = vc.uses_per();
    s.replay = std::make_unique<PrioritizedReplay>(rc);
    s.batch = ReplayBatchStorage(cfg.batch_size, s.replay->total_obs(), s.replay->total_act(),
                                 int(s.spec.agents.size()));
    s.prio.assign(size_t(cfg.batch_size), 0.0f);
    s.explore.clear();
    for (size_t i = 0; i < s.spec.agents.size(); ++i)
      s.explore.emplace_back(sim::mix_seed(cfg.seed, salt * 1000 + i));
    s.sample_rng = sim::Rng(sim::mix_seed(cfg.seed, salt + 7));
    s.init_buffers(cfg.envs);
  }

  double progress() const { return double(episodes_done) / double(cfg.episodes); }
  double beta() const { return cfg.per_beta0 + (1.0 - cfg.per_beta0) * progress(); }
  float noise() const {
    return float(cfg.explore_noise + (cfg.explore_noise_final - cfg.explore_noise) * progress());
  }

  // Rollout loops: a pool hand-off costs a thread wake-up per call (tens of µs,
  // milliseconds on a loaded machine) while one env step or a batch-of-E actor
  // pass costs a few µs, so rollouts run on the caller's thread unless there are
  // many envs; the pool is kept for the updates (batch 256), where it pays.
  template <typename F>
  void for_tasks(int n, F&& f) {
    if (cfg.envs >= 8) {
      pool->parallel_for(n, f);
    } else {
      for (int t = 0; t < n; ++t) f(t);
    }
  }

  // Observations of one net side for env k (team picture of each unit).
  void observe(NetSide& s, int k, float* dst) {
    const sim::Arena& a = envs->arena(k);
    if (!s.experts.empty()) {
      // Residual actors: the expert acts on this state once; its actions end the observations.
      ResidualExpert& e = *s.experts[size_t(k)];
      e.step(a, s.team);
      for (size_t u = 0; u < s.spec.agents.size(); ++u) e.observe(a, s.team, int(u), dst + s.obs_off[u]);
    } else {
      for (size_t u = 0; u < s.spec.agents.size(); ++u) a.observe(s.team, int(u), dst + s.obs_off[u]);
    }
    // The critic-only block: every opponent unit's own observation (its frame).
    if (s.opponent_obs > 0) observe_team(a, 1 - s.team, dst + (s.total_obs - s.opponent_obs));
  }

  // Batched actor inference over the active envs, one task per network group: an
  // agent alone (paper networks), or a unit type (entity networks: its agents share
  // one actor, so 50 passes of batch E become one of batch 50 E).
  void act(NetSide& s, bool explore) {
    const int n = int(active_list.size());
    const int team_base = s.team == 0 ? 0 : envs->arena(0).team_size(0);
    const int U = envs->arena(0).num_uavs();
    const float sigma = noise();
    // Agent i's raw outputs `x` for active env row j -> its command in `actions`.
    auto emit = [&](int i, int j, const float* x) {
      const HeadLayout& h = s.spec.heads[size_t(i)];
      const int k = active_list[size_t(j)];
      float* av = s.act.data() + size_t(k) * s.total_act + s.act_off[size_t(i)];
      if (explore) {
        exploratory_action(h, x, sigma, float(cfg.gumbel_temperature), float(cfg.explore_random),
                           s.explore[size_t(i)], av);
        // explore_discrete < 1: this unit-step keeps the noisy commands but flies
        // the actor's argmax heads (the evaluated policy) instead of the samples.
        if (cfg.explore_discrete < 1.0 && s.explore[size_t(i)].uniform() >= cfg.explore_discrete) {
          for (int d = 0; d < h.num_discrete; ++d) {
            const HeadBlock& b = h.discrete[size_t(d)];
            std::fill(av + b.offset, av + b.offset + b.size, 0.0f);
            av[b.offset + argmax(x + b.offset, b.size)] = 1.0f;
          }
        }
      } else
        deterministic_action(h, x, av);
      // Nets see their side in the team-relative frame; blue's command is mirrored back.
      actions[size_t(k) * U + size_t(team_base + i)] = sim::to_world_action(to_uav_action(h, av), s.team);
    };
    auto obs_row = [&](int i, int j) {
      return s.obs.data() + size_t(active_list[size_t(j)]) * s.total_obs + s.obs_off[size_t(i)];
    };
    const auto& groups = s.nets->network_groups();
    const int max_b = s.nets->config().max_batch;
    for_tasks(int(groups.size()), [&](int k) {
      const std::vector<int>& g = groups[size_t(k)];
      const int rep = g.front();
      const int O = s.spec.agents[size_t(rep)].obs_dim, A = s.spec.agents[size_t(rep)].action_dim();
      float* buf = s.gather[size_t(k)].data();
      const int rows = int(g.size()) * n;  // row r: agent g[r / n] in active env r % n
      for (int r0 = 0; r0 < rows; r0 += max_b) {
        const int b = std::min(max_b, rows - r0);
        for (int r = 0; r < b; ++r) std::copy_n(obs_row(g[size_t((r0 + r) / n)], (r0 + r) % n), O, buf + size_t(r) * O);
        const float* raw = s.nets->actor_forward(rep, buf, b);
        for (int r = 0; r < b; ++r) emit(g[size_t((r0 + r) / n)], (r0 + r) % n, raw + size_t(r) * A);
      }
    });
  }

  // Critic-only updates: the actors' learning rate at 0 while they last; the
  // actors then start learning at actor_lr with fresh Adam moments.
  static void set_actor_lr(NetSide& s, float lr) {
    for (int i = 0; i < s.m->num_agents(); ++i) s.m->nets(i).actor_opt.config().lr = lr;
  }
  void thaw_actors(NetSide& s) const {
    set_actor_lr(s, float(cfg.actor_lr));
    for (int i = 0; i < s.m->num_agents(); ++i) s.m->nets(i).actor_opt.reset();
  }

  void train_side(NetSide& s) {
    if (!s.learning) return;
    PrioritizedReplay& r = *s.replay;
    if (r.sampleable() < size_t(cfg.batch_size) || r.steps_added() < uint64_t(cfg.warmup_steps)) return;
    ReplayBatch view = s.batch.view();
    for (int u = 0; u < cfg.updates_per_round; ++u) {
      // Red's first critic_warmup_updates updates leave its actors unchanged when
      // no warm start ran them offline (critic_warmup counts into updates()).
      const bool frozen = &s == &red && s.m->updates() < cfg.critic_warmup_updates;
      if (frozen) set_actor_lr(s, 0.0f);
      r.sample(cfg.batch_size, beta(), s.sample_rng, view);
      MaddpgBatch mb{cfg.batch_size, view.obs, view.actions, view.returns, view.next_obs, view.discount,
                     s.per ? view.weights : nullptr};
      UpdateStats st = s.m->update(mb, s.prio.data());
      if (frozen) {
        if (s.m->updates() == cfg.critic_warmup_updates)
          thaw_actors(s);
        else
          set_actor_lr(s, float(cfg.actor_lr));
      }
      if (s.per) r.update_priorities(view.indices, s.prio.data(), cfg.batch_size);
      if (bc_reg && &s == &red)
        for (int b = 0; b < cfg.bc_reg_steps; ++b) bc_reg->step(*s.m);
      s.aloss += st.actor_loss;
      s.closs += st.critic_loss;
      s.q += st.mean_q;
      s.n_upd++;
    }
  }

  // ---------- self-play ----------
  void snapshot_red() {
    std::vector<float> p;
    for (int i = 0; i < red.m->num_agents(); ++i) {
      const Network& a = *red.m->nets(i).actor;
      p.insert(p.end(), a.params(), a.params() + a.num_params());
    }
    self_pool.push_back(std::move(p));
    if (int(self_pool.size()) > cfg.self_play_pool) self_pool.pop_front();
  }

  // Before a round: take a snapshot when one is due, then fly a uniformly drawn one.
  void pick_self_opponent() {
    if (self_pool.empty() || episodes_done >= next_snapshot) {
      snapshot_red();
      next_snapshot = episodes_done + cfg.self_play_every;
    }
    const std::vector<float>& p = self_pool[self_rng.below(uint32_t(self_pool.size()))];
    size_t at = 0;
    for (int i = 0; i < blue.m->num_agents(); ++i) {
      Network& a = *blue.m->nets(i).actor;
      std::copy_n(p.data() + at, a.num_params(), a.params());
      at += a.num_params();
    }
  }

  // One round: episodes [episodes_done, episodes_done + R).
  void run_round(int R) {
    if (self_play) pick_self_opponent();
    const int U = envs->arena(0).num_uavs();
    const int NR = envs->arena(0).team_size(0);
    for (NetSide* s : {&red, &blue}) s->aloss = s->closs = s->q = 0, s->n_upd = 0;
    for (int k = 0; k < R; ++k) {
      const uint64_t seed = sim::mix_seed(cfg.seed ^ 0x5eedULL, uint64_t(episodes_done + k));
      envs->start(k, seed);
      if (!curriculum.empty()) {
        // Opponent curriculum: a new scripted blue when this episode's stage changes it.
        const std::string& b = curriculum_blue(curriculum, cfg.blue, episodes_done + k);
        if (b != blue_scripted[size_t(k)]->name()) blue_scripted[size_t(k)] = sim::make_policy(b);
      }
      if (!blue_scripted.empty()) blue_scripted[size_t(k)]->reset(envs->arena(k), 1, sim::mix_seed(seed, 7));
      for (NetSide* s : {&red, &blue})
        if (!s->experts.empty())
          s->experts[size_t(k)]->reset(envs->arena(k), s->team, sim::mix_seed(seed, 11 + uint64_t(s->team)));
      active[size_t(k)] = 1;
      if (!sil_len.empty()) sil_len[size_t(k)] = 0;
    }
    for (;;) {
      active_list.clear();
      for (int k = 0; k < R; ++k)
        if (active[size_t(k)]) active_list.push_back(k);
      if (active_list.empty()) break;
      const int n = int(active_list.size());
      for_tasks(n, [&](int j) {
        const int k = active_list[size_t(j)];
        observe(red, k, red.obs.data() + size_t(k) * red.total_obs);
        if (blue_net) observe(blue, k, blue.obs.data() + size_t(k) * blue.total_obs);
      });
      act(red, true);
      if (blue_net) act(blue, blue.learning);
      for_tasks(n, [&](int j) {
        const int k = active_list[size_t(j)];
        std::span<sim::UavAction> all(actions.data() + size_t(k) * U, size_t(U));
        if (!blue_scripted.empty()) blue_scripted[size_t(k)]->act(envs->arena(k), 1, all.subspan(size_t(NR)));
        if (!sil_len.empty()) record_own_step(k);
      });
      envs->step(actions);
      for_tasks(n, [&](int j) {
        const int k = active_list[size_t(j)];
        if (envs->arena(k).state().done()) {
          observe(red, k, red.final_obs.data() + size_t(k) * red.total_obs);
          if (blue_net) observe(blue, k, blue.final_obs.data() + size_t(k) * blue.total_obs);
        }
      });
      for (int k : active_list) {
        const sim::Arena& a = envs->arena(k);
        const sim::WorldState& ws = a.state();
        const bool term = ws.terminated, trunc = ws.truncated && !ws.terminated;
        for (NetSide* s : {&red, &blue}) {
          if (!s->learning) continue;
          const size_t N = s->spec.agents.size();
          float* rw = s->rew.data() + size_t(k) * N;
          for (size_t u = 0; u < N; ++u) rw[u] = ws.reward[size_t(ws.slot(s->team, int(u)))];
          s->replay->add(k, s->obs.data() + size_t(k) * s->total_obs, s->act.data() + size_t(k) * s->total_act,
                         rw, term, trunc, ws.done() ? s->final_obs.data() + size_t(k) * s->total_obs : nullptr);
        }
        ++env_steps;
        ++steps_since_train;
        if (ws.done()) {
          active[size_t(k)] = 0;
          ep_metrics[size_t(k)] = a.metrics(0);
          if (!sil_len.empty()) keep_own_episode(k);
        }
      }
      while (steps_since_train >= cfg.train_every) {
        steps_since_train -= cfg.train_every;
        train_side(red);
        if (blue_net) train_side(blue);
      }
    }
  }

  // ---------- self-imitation ----------
  void setup_self_imitation() {
    if (!bc_reg || cfg.sil_share <= 0) return;
    const size_t E = size_t(cfg.envs), T = size_t(cfg.max_steps);
    sil_obs.assign(E, std::vector<float>(T * size_t(red.total_obs)));
    sil_act.assign(E, std::vector<float>(T * size_t(red.total_act)));
    sil_alive.assign(E, std::vector<uint8_t>(T * red.spec.agents.size()));
    sil_len.assign(E, 0);
  }

  // Before env k steps: what red observed and flew, and who was alive to fly it.
  void record_own_step(int k) {
    const size_t K = size_t(k), t = size_t(sil_len[K]);
    if (t >= size_t(cfg.max_steps)) return;
    std::copy_n(red.obs.data() + K * red.total_obs, red.total_obs, sil_obs[K].data() + t * red.total_obs);
    std::copy_n(red.act.data() + K * red.total_act, red.total_act, sil_act[K].data() + t * red.total_act);
    const size_t N = red.spec.agents.size();
    for (size_t u = 0; u < N; ++u) sil_alive[K][t * N + u] = envs->arena(k).state().uav(0, int(u)).alive ? 1 : 0;
    ++sil_len[K];
  }

  // A finished episode of env k that passes sil_filter goes into the BC term's own ring.
  void keep_own_episode(int k) {
    const sim::EpisodeMetrics& em = ep_metrics[size_t(k)];
    if (em.outcome != sim::Outcome::Win || (cfg.sil_filter == SilFilter::Capture && !em.captured)) return;
    const size_t K = size_t(k), N = red.spec.agents.size();
    for (int t = 0; t < sil_len[K]; ++t) {
      const float* o = sil_obs[K].data() + size_t(t) * red.total_obs;
      const float* a = sil_act[K].data() + size_t(t) * red.total_act;
      for (size_t u = 0; u < N; ++u)
        if (sil_alive[K][size_t(t) * N + u]) bc_reg->add_own(int(u), o + red.obs_off[u], a + red.act_off[u]);
    }
    ++sil_episodes;
  }

  // ---------- run folder ----------
  fs::path ckpt_dir() const { return run_dir / "checkpoints"; }

  void save_checkpoint() {
    SafetensorsWriter w;
    w.set_metadata("format", "skyisle.checkpoint");
    w.set_metadata("version", "1");
    w.set_metadata("config", config_to_json(cfg));
    w.set_metadata("scenario", sim::scenario_to_json(scenario));
    w.set_metadata("episode", std::to_string(episodes_done));
    w.set_metadata("env_steps", std::to_string(env_steps));
    w.set_metadata("variant", variant_name(cfg.variant));
    w.set_metadata("red.spec", team_spec_to_json(red.spec, cfg.arch == Architecture::Entity));
    if (blue.learning) w.set_metadata("blue.spec", team_spec_to_json(blue.spec, cfg.arch == Architecture::Entity));
    bool with_buffer = cfg.checkpoint_buffer == CheckpointBuffer::Always;
    if (cfg.checkpoint_buffer == CheckpointBuffer::Auto) {
      size_t bytes = ReplayStateIO::state_bytes(*red.replay) +
                     (blue.learning ? ReplayStateIO::state_bytes(*blue.replay) : 0);
      with_buffer = bytes <= size_t(cfg.checkpoint_buffer_max_mb) * 1024u * 1024u;
    }
    w.set_metadata("replay_included", with_buffer ? "1" : "0");
    int64_t counters[3] = {episodes_done, env_steps, steps_since_train};
    w.add_i64("trainer.counters", {3}, counters);
    for (NetSide* s : {&red, &blue}) {
      if (!s->learning) continue;
      const std::string side = sim::team_name(s->team);
      add_team_tensors(w, side, *s->m, true);
      std::vector<uint64_t> rng;
      for (const auto& r : s->explore) {
        rng.push_back(r.state());
        rng.push_back(r.increment());
      }
      rng.push_back(s->sample_rng.state());
      rng.push_back(s->sample_rng.increment());
      w.add_u64(side + ".rollout_rng", {int64_t(rng.size() / 2), 2}, rng.data());
      if (with_buffer) ReplayStateIO::save(*s->replay, side + ".replay", w);
    }
    fs::create_directories(ckpt_dir());
    char name[64];
    std::snprintf(name, sizeof name, "ckpt_%06d.safetensors", episodes_done);
    try {
      w.write(ckpt_dir() / name);
    } catch (const SafetensorsError& e) {
      throw TrainError(e.what());
    }
    write_run_file(ckpt_dir() / "latest", std::string(name) + "\n");
    last_ckpt = (ckpt_dir() / name).string();
    // Keep the newest keep_checkpoints files (names sort by episode).
    std::vector<std::string> all;
    for (const auto& e : fs::directory_iterator(ckpt_dir())) {
      std::string f = e.path().filename().string();
      if (f.rfind("ckpt_", 0) == 0 && f.size() > 12 && f.substr(f.size() - 12) == ".safetensors") all.push_back(f);
    }
    std::sort(all.begin(), all.end());
    for (size_t i = 0; i + size_t(cfg.keep_checkpoints) < all.size(); ++i) fs::remove(ckpt_dir() / all[i]);
  }

  void load_checkpoint(const std::string& path) {
    SafetensorsFile f;
    try {
      f = SafetensorsFile::read(path);
    } catch (const SafetensorsError& e) {
      throw CheckpointError(e.what());
    }
    try {
      if (f.metadata_value("format") != "skyisle.checkpoint")
        throw CheckpointError(path + ": not a skyisle checkpoint (metadata format)");
      TrainConfig saved = config_from_json(f.metadata_value("config"), path + " (metadata config)");
      nlohmann::json a = nlohmann::json::parse(config_to_json(saved));
      nlohmann::json b = nlohmann::json::parse(config_to_json(cfg));
      for (const char* k : kResumeKeys)
        if (a[k] != b[k])
          throw CheckpointError(path + ": config key '" + k + "' is " + a[k].dump() + " in the checkpoint but " +
                                b[k].dump() + " now; a resumed run must keep it");
      check_team_compatible(team_spec_from_json(f.metadata_value("red.spec"), path), red.spec, path,
                            "this scenario (red)");
      if (blue.learning)
        check_team_compatible(team_spec_from_json(f.metadata_value("blue.spec"), path), blue.spec, path,
                              "this scenario (blue)");
      const bool with_buffer = f.metadata_value("replay_included") == "1";
      int64_t counters[3];
      f.read_i64("trainer.counters", {3}, counters);
      episodes_done = int(counters[0]);
      env_steps = counters[1];
      steps_since_train = counters[2];
      for (NetSide* s : {&red, &blue}) {
        if (!s->learning) continue;
        const std::string side = sim::team_name(s->team);
        read_team_tensors(f, side, *s->m, true);
        std::vector<uint64_t> rng((s->explore.size() + 1) * 2);
        f.read_u64(side + ".rollout_rng", {int64_t(rng.size() / 2), 2}, rng.data());
        for (size_t i = 0; i < s->explore.size(); ++i) s->explore[i].set_raw(rng[2 * i], rng[2 * i + 1]);
        s->sample_rng.set_raw(rng[rng.size() - 2], rng[rng.size() - 1]);
        if (with_buffer) ReplayStateIO::load(*s->replay, side + ".replay", f);
      }
      bit_exact = with_buffer;
    } catch (const SafetensorsError& e) {
      throw CheckpointError(e.what());
    } catch (const ConfigError& e) {
      throw CheckpointError(e.what());
    }
  }

  void warm_start(const MessageCallback& msg) {
    if (!cfg.uses_bc() || cfg.bc_episodes <= 0) return;
    sim::Scenario demo_s = scenario;
    if (cfg.bc_max_steps > 0) demo_s.max_steps = cfg.bc_max_steps;
    std::unique_ptr<sim::Policy> expert;
    std::unique_ptr<LoadedPolicy> expert_nets;
    DemoOptions opt;
    opt.episodes = cfg.bc_episodes;
    opt.seed = sim::mix_seed(cfg.seed, 0xbc0);
    opt.opponent_obs = red.opponent_obs > 0;
    if (cfg.bc_source == "rule") {
      expert = sim::make_policy("rule");
    } else {
      expert_nets = std::make_unique<LoadedPolicy>(load_policy(cfg.bc_source, "red", 1));
      check_team_compatible(expert_nets->spec, red.spec, cfg.bc_source, "this scenario (red)");
      expert = std::make_unique<ActorPolicy>(*expert_nets->nets, expert_nets->spec, "checkpoint");
      opt.min_success = cfg.bc_min_success;  // paper 2.2: task success >= 75 %
    }
    // Demonstrations face a scripted blue (the learning/frozen blue has no policy object here).
    auto blue_demo = sim::make_policy(blue_scripted.empty() ? "rule" : cfg.blue);
    Demonstrations d = collect_demonstrations(demo_s, *expert, *blue_demo, opt, red.replay.get());
    if (d.episodes_kept == 0)
      throw TrainError("behaviour cloning: no demonstration episode reached the success threshold " +
                       std::to_string(opt.min_success));
    BcOptions bo;
    bo.epochs = cfg.bc_epochs;
    bo.batch = cfg.bc_batch;
    bo.lr = float(cfg.bc_lr);
    bo.seed = cfg.seed;
    BcReport rep = behaviour_clone(*red.m, d, bo);
    report_bc(msg, "behaviour cloning", d, rep);
    // DAgger (behaviour_cloning.h): the clone flies, the expert labels, aggregate, re-train.
    for (int it = 1; cfg.bc_source == "rule" && it <= cfg.bc_dagger_iters && cfg.bc_dagger_episodes > 0; ++it) {
      ActorPolicy clone(*red.m, red.spec, "clone");
      DemoOptions dopt;
      dopt.episodes = cfg.bc_dagger_episodes;
      dopt.seed = sim::mix_seed(cfg.seed, 0xda0 + uint64_t(it));
      dopt.driver = &clone;
      dopt.expert_share = std::pow(cfg.bc_dagger_expert_share, double(it));
      Demonstrations more = collect_demonstrations(demo_s, *expert, *blue_demo, dopt, nullptr);
      append_demonstrations(d, more);
      bo.seed = sim::mix_seed(cfg.seed, uint64_t(it));
      rep = behaviour_clone(*red.m, d, bo);
      report_bc(msg, "DAgger " + std::to_string(it) + " (expert share " + std::to_string(dopt.expert_share).substr(0, 5) + ")", d, rep);
    }
    critic_warmup(msg);
    if (cfg.bc_reg_lr > 0)
      bc_reg = std::make_unique<BcRegulariser>(std::move(d), *red.m, cfg.bc_batch, float(cfg.bc_reg_lr),
                                               sim::mix_seed(cfg.seed, 0xb7),
                                               cfg.sil_share > 0 ? size_t(cfg.sil_capacity) : 0, cfg.sil_share);
    setup_self_imitation();
  }

  // critic_warmup_updates MADDPG updates with the actors' learning rate at 0 (their
  // parameters and targets stay the clone's), on the replay, which holds the
  // demonstrations' transitions; the actors' Adam state is then cleared.
  void critic_warmup(const MessageCallback& msg) {
    if (cfg.critic_warmup_updates <= 0) return;
    PrioritizedReplay& r = *red.replay;
    if (r.sampleable() < size_t(cfg.batch_size)) {
      if (msg) msg("critic warm-up skipped: the replay holds fewer than batch_size transitions");
      return;
    }
    set_actor_lr(red, 0.0f);
    ReplayBatch view = red.batch.view();
    double closs = 0, q = 0;
    for (int u = 0; u < cfg.critic_warmup_updates; ++u) {
      r.sample(cfg.batch_size, cfg.per_beta0, red.sample_rng, view);
      MaddpgBatch mb{cfg.batch_size, view.obs, view.actions, view.returns, view.next_obs, view.discount,
                     red.per ? view.weights : nullptr};
      UpdateStats st = red.m->update(mb, red.prio.data());
      if (red.per) r.update_priorities(view.indices, red.prio.data(), cfg.batch_size);
      closs = st.critic_loss;
      q = st.mean_q;
    }
    thaw_actors(red);
    if (msg) {
      char buf[200];
      std::snprintf(buf, sizeof buf, "critic warm-up: %d updates on %zu transitions, last critic loss %.4g, mean Q %.4g",
                    cfg.critic_warmup_updates, r.sampleable(), closs, q);
      msg(buf);
    }
  }

  static void report_bc(const MessageCallback& msg, const std::string& what, const Demonstrations& d,
                        const BcReport& rep) {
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

  void rewrite_metrics_for_resume() {
    const fs::path p = run_dir / "metrics.csv";
    std::string out = kCsvHeader;
    std::ifstream in(p);
    std::string line;
    int kept = 0;
    recent.clear();
    if (in && std::getline(in, line)) {
      while (kept < episodes_done && std::getline(in, line)) {
        out += line + "\n";
        ++kept;
        // Columns: episode, env_steps, avg_reward, preservation, win (kCsvHeader).
        EpisodeRow r;
        std::istringstream ls(line);
        std::string f[5];
        for (auto& x : f) std::getline(ls, x, ',');
        try {
          r.episode = std::stoi(f[0]);
          r.avg_reward = std::stod(f[2]);
          r.preservation = std::stod(f[3]);
          r.win = std::stoi(f[4]);
        } catch (const std::exception&) {
          throw TrainError(p.string() + ": row " + std::to_string(kept) + " is not a metrics row");
        }
        recent.push_back(r);
        if (recent.size() > 10) recent.pop_front();
      }
    }
    if (kept < episodes_done)
      throw TrainError(p.string() + ": holds " + std::to_string(kept) + " episode rows but the checkpoint is at episode " +
                       std::to_string(episodes_done));
    write_run_file(p, out);
  }
};

Trainer::Trainer(const sim::Scenario& scenario, const TrainConfig& cfg, fs::path run_dir)
    : impl_(std::make_unique<Impl>(scenario, cfg, std::move(run_dir))) {}
Trainer::~Trainer() = default;
void Trainer::stop_after(int episodes) { impl_->stop_after = episodes; }
void Trainer::stop_when(const std::atomic<bool>* flag) { impl_->stop_flag = flag; }

TrainSummary Trainer::run(bool resume, const EpisodeCallback& on_episode, const MessageCallback& on_message) {
  Impl& m = *impl_;
  if (on_message && !m.memory_line.empty()) on_message(m.memory_line);
  std::error_code ec;
  fs::create_directories(m.run_dir, ec);
  if (ec) throw TrainError(m.run_dir.string() + ": cannot create the run folder");
  const fs::path latest = m.ckpt_dir() / "latest";
  if (resume) {
    if (!fs::exists(latest))
      throw TrainError(m.run_dir.string() + ": nothing to resume (no checkpoints/latest)");
    if (m.self_play)
      throw TrainError(m.run_dir.string() + ": blue = self cannot resume (the pool of snapshots is not in the "
                       "checkpoint)");
    if (m.cfg.bc_reg_lr > 0)
      throw TrainError(m.run_dir.string() + ": bc_reg_lr > 0 cannot resume (the demonstrations of the BC term are "
                       "not in the checkpoint))");
    // A kill during an atomic write leaves only its PATH.tmp; drop those first.
    for (const fs::path& dir : {m.run_dir, m.ckpt_dir()})
      if (fs::is_directory(dir))
        for (const auto& e : fs::directory_iterator(dir))
          if (e.path().extension() == ".tmp") fs::remove(e.path(), ec);
    m.load_checkpoint(resolve_checkpoint_path(m.run_dir.string()));
    m.resumed = true;
    m.rewrite_metrics_for_resume();
    // The resumed run's own settings (e.g. more episodes) replace the old ones.
    write_run_file(m.run_dir / "config.json", config_to_json(m.cfg));
    if (on_message) {
      on_message("resumed at episode " + std::to_string(m.episodes_done) + (m.bit_exact ? "" :
                 " (replay buffer not in the checkpoint: the continuation is not bit-identical)"));
    }
  } else {
    if (fs::exists(latest))
      throw TrainError(m.run_dir.string() + ": already holds a run (checkpoints/latest); use --resume or another --out");
    write_run_file(m.run_dir / "config.json", config_to_json(m.cfg));
    write_run_file(m.run_dir / "metrics.csv", kCsvHeader);
    m.warm_start(on_message);
    if (m.cfg.bc_checkpoint == 1 && m.cfg.uses_bc()) m.save_checkpoint();  // episode 0: BC only
  }
  std::FILE* csv = std::fopen((m.run_dir / "metrics.csv").c_str(), "a");
  if (!csv) throw TrainError((m.run_dir / "metrics.csv").string() + ": cannot open for appending");
  const auto t0 = std::chrono::steady_clock::now();
  const int start_episode = m.episodes_done;
  const int64_t start_steps = m.env_steps;
  int next_ckpt = (m.episodes_done / m.cfg.checkpoint_every + 1) * m.cfg.checkpoint_every;
  TrainSummary sum;
  bool interrupted = false;
  try {
    while (m.episodes_done < m.cfg.episodes) {
      const int R = std::min(m.cfg.envs, m.cfg.episodes - m.episodes_done);
      const double beta = m.red.per ? m.beta() : 1.0;
      m.run_round(R);
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      for (int k = 0; k < R; ++k) {
        const sim::EpisodeMetrics& em = m.ep_metrics[size_t(k)];
        EpisodeRow row;
        row.episode = m.episodes_done + k + 1;
        row.env_steps = m.env_steps;
        row.avg_reward = em.average_reward;
        row.preservation = em.preservation;
        row.win = em.outcome == sim::Outcome::Win;
        row.captured = em.captured;
        row.kills = em.kills;
        row.losses = em.losses;
        const double nu = double(std::max<int64_t>(1, m.red.n_upd));
        row.actor_loss = m.red.aloss / nu;
        row.critic_loss = m.red.closs / nu;
        row.mean_q = m.red.q / nu;
        row.beta = beta;
        row.updated = m.red.n_upd > 0;
        row.wall_s = wall;
        std::string line = csv_row(row);
        std::fputs(line.c_str(), csv);
        m.recent.push_back(row);
        if (m.recent.size() > 10) m.recent.pop_front();
        if (on_episode) {
          TrainProgress p;
          p.episode = row.episode;
          p.episodes = m.cfg.episodes;
          p.env_steps = m.env_steps;
          p.steps_per_s = wall > 0 ? double(m.env_steps - start_steps) / wall : 0;
          const int done_here = row.episode - start_episode;
          p.eta_s = done_here > 0 ? wall / done_here * (m.cfg.episodes - row.episode) : 0;
          for (const auto& r : m.recent) {
            p.recent_reward += r.avg_reward / double(m.recent.size());
            p.recent_preservation += r.preservation / double(m.recent.size());
          }
          p.updates = m.red.m->updates();
          on_episode(row, p);
        }
      }
      std::fflush(csv);
      m.episodes_done += R;
      bool saved_now = false;
      if (m.episodes_done >= next_ckpt || m.episodes_done >= m.cfg.episodes) {
        ::fsync(fileno(csv));
        m.save_checkpoint();
        saved_now = true;
        next_ckpt = (m.episodes_done / m.cfg.checkpoint_every + 1) * m.cfg.checkpoint_every;
      }
      if (m.stop_after >= 0 && m.episodes_done >= m.stop_after) break;
      if (m.stop_flag && m.stop_flag->load()) {
        // Interrupted (SIGINT/SIGTERM): the round is complete, so checkpoint it.
        if (!saved_now) {
          ::fsync(fileno(csv));
          m.save_checkpoint();
        }
        interrupted = true;
        if (on_message)
          on_message("interrupted: stopped after episode " + std::to_string(m.episodes_done) + ", checkpoint " +
                     m.last_ckpt);
        break;
      }
    }
  } catch (...) {
    std::fclose(csv);
    throw;
  }
  std::fclose(csv);
  sum.episodes = m.episodes_done;
  sum.env_steps = m.env_steps;
  sum.updates = m.red.m->updates();
  sum.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  int wins = 0;
  for (const auto& r : m.recent) {
    sum.recent_reward += r.avg_reward / double(m.recent.size());
    sum.recent_preservation += r.preservation / double(m.recent.size());
    wins += r.win;
  }
  sum.win_rate = m.recent.empty() ? 0 : double(wins) / double(m.recent.size());
  sum.resumed = m.resumed;
  sum.bit_exact_resume = m.bit_exact;
  sum.last_checkpoint = m.last_ckpt;
  sum.interrupted = interrupted;
  if (m.bc_reg && m.cfg.sil_share > 0 && on_message)
    on_message("self-imitation: " + std::to_string(m.sil_episodes) + " won episodes kept, " +
               std::to_string(m.bc_reg->own_added()) + " unit-steps added (" +
               std::to_string(m.bc_reg->own_samples(0)) + " held for agent 0)");
  std::string warning;
  if (sum.updates == 0 && m.cfg.episodes > 0) {
    warning = "0 updates: warm-up never reached (" + std::to_string(m.red.replay->steps_added()) +
              " transitions stored, warmup_steps=" + std::to_string(m.cfg.warmup_steps) +
              ", batch_size=" + std::to_string(m.cfg.batch_size) +
              "); the networks did not learn. Lower warmup_steps or run more/longer episodes";
    if (on_message) on_message("warning: " + warning);
  }
  nlohmann::ordered_json j;
  j["format"] = "skyisle.train_summary";
  j["variant"] = variant_name(m.cfg.variant);
  j["blue"] = m.cfg.blue;
  j["scenario"] = m.scenario.name;
  j["episodes"] = sum.episodes;
  j["env_steps"] = sum.env_steps;
  j["updates"] = sum.updates;
  j["wall_s_this_session"] = sum.wall_s;
  j["recent10_avg_reward"] = sum.recent_reward;
  j["recent10_preservation"] = sum.recent_preservation;
  j["recent10_win_rate"] = sum.win_rate;
  j["resumed"] = sum.resumed;
  j["resume_bit_exact"] = sum.bit_exact_resume;
  j["last_checkpoint"] = sum.last_checkpoint;
  j["interrupted"] = sum.interrupted;
  if (!warning.empty()) j["warning"] = warning;
  write_run_file(m.run_dir / "summary.json", j.dump(2) + "\n");
  return sum;
}

}  // namespace skyisle::rl
