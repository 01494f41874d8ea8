// rl/memory_plan.cpp — see memory_plan.h.
#include "rl/memory_plan.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <fstream>

#include "rl/entity_net.h"
#include "rl/mappo_learner.h"
#include "rl/maddpg.h"

namespace skyisle::rl {
int64_t auto_buffer_slots(const std::vector<AgentSpec>& agents, bool per, double critic_obs) {
  constexpr double kAutoBufferBytes = 2.0 * 1024 * 1024 * 1024;
  return std::min<int64_t>(500000, int64_t(kAutoBufferBytes / PrioritizedReplay::slot_bytes(agents, per, critic_obs)));
}

namespace {

// Entity networks (rl/entity_net.h): the sizes of one agent's networks, measured on
// networks built at batch 1 (their workspace grows linearly with the batch).
struct EntityNetSizes {
  double params = 0, workspace_per_row = 0;
};
EntityNetSizes entity_net_sizes(const TeamSpec& spec, const TrainConfig& c, int i) {
  const EntityTeam team = make_entity_team(spec);
  const EntityCriticShape cs = entity_critic_shape(spec.agents, team, i, 0, c.hidden, c.entity_width);
  const EntityUnit& u = team.units[size_t(i)];
  EntityActor actor({u.slots, u.heads, c.hidden, c.entity_width}, 1), target_actor({u.slots, u.heads, c.hidden, c.entity_width}, 1, true);
  EntityCritic critic(cs, 1), target_critic(cs, 1, true);
  return {double(actor.num_params() + critic.num_params()),
          double(actor.workspace_floats() + target_actor.workspace_floats() + critic.workspace_floats() +
                 target_critic.workspace_floats())};
}

}  // namespace

// critic_obs: the critic-only block of every row (critic_opponent_obs), 0 when off.
MemoryEstimate estimate_side(const TeamSpec& spec, const TrainConfig& c, bool per, double critic_obs) {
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
  m.buffer = double(c.buffer_size) * PrioritizedReplay::slot_bytes(agents, per, critic_obs);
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
  // MAPPO keeps no replay: its round storage (one episode per env) instead.
  if (c.algo == Algorithm::Mappo) m.buffer = mappo_storage_bytes(spec, c);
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

void resolve_buffer_size(TrainConfig& cfg, const sim::Arena& arena, const std::string& red_expert) {
  if (cfg.buffer_size != 0) return;
  cfg.buffer_size = auto_buffer_slots(make_team_spec(arena, 0, red_expert).agents, cfg.uses_per(),
                                      cfg.critic_opponent_obs ? double(team_obs_size(arena, 1)) : 0.0);
  cfg.buffer_size = std::max<int64_t>(cfg.buffer_size, std::max<int64_t>(16, cfg.batch_size));
}

std::string check_memory(const TrainConfig& cfg, const sim::Arena& arena, const std::string& red_expert) {
  // The other side's observations, when the critics see them (critic_opponent_obs).
  auto opponent_obs = [&](int team) {
    return cfg.critic_opponent_obs ? double(team_obs_size(arena, 1 - team)) : 0.0;
  };
  MemoryEstimate est = estimate_side(make_team_spec(arena, 0, red_expert), cfg, cfg.uses_per(),
                                   opponent_obs(0));
  if (cfg.blue == "maddpg") {
    TrainConfig bc = cfg;
    bc.variant = Variant::Maddpg;
    MemoryEstimate b = estimate_side(make_team_spec(arena, 1), bc, false, opponent_obs(1));
    est.buffer += b.buffer;
    est.nets += b.nets;
    est.batch += b.batch;
  }
  // Floats of one stored red unit-step (observation, action, label/target) of the
  // self-imitation ring and the demonstrations.
  double unit_step = 0;
  for (const auto& a : make_team_spec(arena, 0, red_expert).agents)
    unit_step += double(a.obs_dim + 2 * a.action_dim());
  if (cfg.sil_share > 0) {
    // Self-imitation: the ring of own unit-steps and one episode in flight per env.
    est.buffer += 4.0 * unit_step * (double(cfg.sil_capacity) + double(cfg.envs) * double(cfg.max_steps));
  }
  if (cfg.uses_bc()) {
    // Behaviour cloning keeps every demonstration unit-step (observation, action
    // target, labels) of the BC and DAgger missions, plus one mission in flight.
    const double steps = double(cfg.bc_max_steps > 0 ? cfg.bc_max_steps : cfg.max_steps);
    const double missions = double(cfg.bc_episodes) + double(cfg.bc_dagger_iters) * double(cfg.bc_dagger_episodes);
    est.buffer += 4.0 * unit_step * steps * (missions + 1.0);
  }
  const double avail = available_memory_bytes();
  char line[320];
  std::snprintf(line, sizeof line,
                "memory: about %.2f GB (replay buffer and demonstrations %.2f, networks and optimiser %.2f, "
                "update workspaces %.2f) of %.2f GB available",
                est.total() / 1e9, est.buffer / 1e9, est.nets / 1e9, est.batch / 1e9, avail / 1e9);
  const std::string memory_line = line;
  const bool limited = cfg.max_memory_gb > 0;
  const double limit = limited ? cfg.max_memory_gb * 1e9 : 0.8 * avail;
  if ((!limited && avail <= 0) || est.total() <= limit) return memory_line;
  char buf[640];
  std::snprintf(buf, sizeof buf,
                "this run needs about %.2f GB (replay buffer and demonstrations %.2f GB at buffer_size=%lld, networks and "
                "optimiser %.2f GB at hidden=%d, update workspaces %.2f GB at batch_size=%d) but %s %.2f GB; lower "
                "buffer_size (or hidden / batch_size%s)",
                est.total() / 1e9, est.buffer / 1e9, (long long)cfg.buffer_size, est.nets / 1e9, cfg.hidden,
                est.batch / 1e9, cfg.batch_size,
                limited ? "max_memory_gb (--max-memory) allows" : "80 % of the memory available is", limit / 1e9,
                cfg.algo == Algorithm::Mappo   ? "; for algo=mappo the storage is max_steps x envs steps"
                : cfg.arch == Architecture::Entity ? ""
                                                   : ", or arch=entity for large teams");
  throw ConfigError(buf);
}

}  // namespace skyisle::rl
