// rl/memory_plan.cpp — see memory_plan.h.
#include "rl/memory_plan.h"

#include <algorithm>
#include <cstdio>
#include <memory>

#include "rl/aligned_allocator.h"
#include "rl/entity_net.h"
#include "rl/mappo_learner.h"
#include "rl/maddpg.h"
#include "rl/mlp.h"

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

// Floats of an actors-only copy of a side's networks (MaddpgConfig::actors_only:
// the opponents that fly snapshots of red): `params` of all its actors, as a
// snapshot stores them, and `resident` = those plus the actors' workspaces at
// max_batch rows.
struct ActorCopySizes {
  double params = 0, resident = 0;
};
ActorCopySizes actor_copy_sizes(const TeamSpec& spec, const TrainConfig& c, int max_batch) {
  ActorCopySizes z;
  const bool entity = c.arch == Architecture::Entity;
  const EntityTeam team = entity ? make_entity_team(spec) : EntityTeam{};
  for (int i = 0; i < int(spec.agents.size()); ++i) {
    const AgentSpec& a = spec.agents[size_t(i)];
    std::unique_ptr<Network> actor;
    if (entity) {
      const EntityUnit& u = team.units[size_t(i)];
      actor = std::make_unique<EntityActor>(EntityActorShape{u.slots, u.heads, c.hidden, c.entity_width}, 1);
    } else {
      actor = std::make_unique<Mlp>(MlpShape{a.obs_dim, {c.hidden, c.hidden}, a.action_dim()}, 1);
    }
    const double p = double(actor->num_params());
    z.params += p;
    z.resident += 2.0 * p + double(actor->workspace_floats()) * double(max_batch);  // params and grads
  }
  return z;
}

// What an AlignedFloats of `floats` floats holds resident (rl/aligned_allocator.h:
// from 8 MiB on, whole 2 MiB huge pages; at 50 v 50 that rounding of every
// agent's critic parameters and critic-input rows adds about 0.25 GB).
double aligned_bytes(double floats) { return double(aligned_allocation_bytes(size_t(4.0 * floats))); }

}  // namespace

// critic_obs: the critic-only block of every row (critic_opponent_obs), 0 when off.
MemoryEstimate estimate_side(const TeamSpec& spec, const TrainConfig& c, bool per, double critic_obs) {
  const std::vector<AgentSpec>& agents = spec.agents;
  double tot_obs = critic_obs, tot_act = 0, widest_act = 0;
  for (const auto& a : agents) {
    tot_obs += a.obs_dim;
    tot_act += a.action_dim();
    widest_act = std::max(widest_act, double(a.action_dim()));
  }
  const double N = double(agents.size()), H = c.hidden, D = tot_obs + tot_act;
  const bool residual = !spec.expert.empty();
  MemoryEstimate m;
  m.buffer = double(c.buffer_size) * PrioritizedReplay::slot_bytes(agents, per, critic_obs);
  // Workspaces of rl/maddpg.cpp at its max_batch, as allocated: small buffers in
  // floats, the big aligned ones in bytes (rounded as allocated). Shared: the
  // critic inputs of s and s' ([B][D] each) and the sampled batch (observations,
  // next observations, actions, returns, discounts, weights, indices).
  const double B = std::max(c.batch_size, c.envs), Bs = c.batch_size;
  double work = Bs * (2 * tot_obs + tot_act + N + 4);
  double big = 2.0 * aligned_bytes(B * D);
  if (c.arch == Architecture::Entity) {
    // Per agent: its networks (copies of its type's tensors, with targets, gradients
    // and Adam moments) and their workspaces, the gathered rows and its action buffers.
    for (int i = 0; i < int(agents.size()); ++i) {
      const EntityNetSizes z = entity_net_sizes(spec, c, i);
      m.nets += 4.0 * 6.0 * z.params;
      m.state += 4.0 * 4.0 * z.params;
      const double O = agents[size_t(i)].obs_dim, A = agents[size_t(i)].action_dim();
      work += B * z.workspace_per_row + 2.0 * B * O + 5.0 * B * A + 2.0 * B;
    }
  } else {
    for (const auto& a : agents) {
      const double O = a.obs_dim, A = a.action_dim();
      const double actor = O * H + H + H * H + H + H * A + A, critic = D * H + H + H * H + H + H + 1;
      // Parameters and gradients of each network and of its target (one aligned
      // buffer each), and Adam's m and v (plain vectors).
      m.nets += 4.0 * (aligned_bytes(actor) + aligned_bytes(critic)) + 2.0 * 4.0 * (actor + critic);
      // A checkpoint holds the parameters of each network and its target and Adam's m and v.
      m.state += 4.0 * 4.0 * (actor + critic);
      // Actor and target actor (full Mlp: input copy, activations, two backward
      // buffers); the lean critic (activations, two backward buffers of at most
      // the widest action's input-gradient columns) and its target.
      work += 2.0 * (B * (O + 2 * H + A) + 2.0 * B * std::max({O, H, A}));
      work += 2.0 * B * (2 * H + 1) + 2.0 * B * std::max(H, widest_act) + 2.0 * B * H;
      // AgentWork: gathered o and o', the raw, soft and d_raw actions (residual
      // actors: also raw + prior, and actor_forward's output rows), dq and td;
      // the actor-loss critic input [B][D] is a big aligned one.
      work += 2.0 * B * O + (residual ? 5.0 : 3.0) * B * A + 2.0 * B;
      big += aligned_bytes(B * D);
    }
  }
  m.batch = 4.0 * work + big;
  // MAPPO keeps no replay: its round storage (one episode per env) instead.
  if (c.algo == Algorithm::Mappo) m.buffer = mappo_storage_bytes(spec, c);
  return m;
}

void resolve_buffer_size(TrainConfig& cfg, const sim::Arena& arena, const std::string& red_expert) {
  if (cfg.buffer_size != 0) return;
  cfg.buffer_size = auto_buffer_slots(make_team_spec(arena, 0, red_expert).agents, cfg.uses_per(),
                                      cfg.critic_opponent_obs ? double(team_obs_size(arena, 1)) : 0.0);
  cfg.buffer_size = std::max<int64_t>(cfg.buffer_size, std::max<int64_t>(16, cfg.batch_size));
}

MemoryEstimate estimate_run(const TrainConfig& cfg, const sim::Arena& arena, const std::string& red_expert) {
  // The other side's observations, when the critics see them (critic_opponent_obs).
  auto opponent_obs = [&](int team) {
    return cfg.critic_opponent_obs ? double(team_obs_size(arena, 1 - team)) : 0.0;
  };
  MemoryEstimate est = estimate_side(make_team_spec(arena, 0, red_expert), cfg, cfg.uses_per(), opponent_obs(0));
  if (cfg.blue == "maddpg") {
    // A learning blue side (plain MADDPG, uniform replay) holds its own replay
    // buffer, networks and workspaces.
    TrainConfig bc = cfg;
    bc.variant = Variant::Maddpg;
    const MemoryEstimate b = estimate_side(make_team_spec(arena, 1), bc, false, opponent_obs(1));
    est.buffer += b.buffer;
    est.nets += b.nets;
    est.batch += b.batch;
    est.state += b.state;
  }
  // Opponents flying snapshots of red (rl/league_opponent.h, rl/opponents.h):
  // actors-only copies of red's networks (one per env in a league, one for
  // blue = self) and the snapshots kept, which a checkpoint stores as well.
  if (cfg.league || cfg.blue == "self") {
    const TeamSpec blue = make_team_spec(arena, 1, red_expert);
    const int copies = cfg.league ? cfg.envs : 1;
    const int batch = cfg.league ? std::max(1, arena.team_size(1)) : std::max(cfg.batch_size, cfg.envs);
    const int pool = cfg.league ? cfg.league_pool_size : cfg.self_play_pool;
    const ActorCopySizes z = actor_copy_sizes(blue, cfg, batch);
    est.nets += 4.0 * (double(copies) * z.resident + double(pool) * z.params);
    est.state += 4.0 * double(pool) * z.params;
  }
  // The replay rows a checkpoint may hold (docs/training.md "Run-folder
  // behaviour"): under auto at most checkpoint_buffer_max_mb of them (the buffers
  // are included only while they fit), under always all of them. MAPPO's round
  // storage is not checkpointed.
  const double replay = cfg.algo == Algorithm::Mappo ? 0.0 : est.buffer;
  const double max_rows = double(cfg.checkpoint_buffer_max_mb) * 1024.0 * 1024.0;
  const double replay_in_checkpoint = cfg.checkpoint_buffer == CheckpointBuffer::Never    ? 0.0
                                      : cfg.checkpoint_buffer == CheckpointBuffer::Always ? replay
                                                                                          : std::min(replay, max_rows);
  // Checkpoints: the writer copies every network tensor and Adam moment (one
  // training state), and malloc keeps those pages after the write; the next
  // checkpoint reads the one before whole to drop its replay rows (auto), as
  // --resume reads the one it continues from: a second state and the rows it holds.
  est.checkpoint = 2.0 * est.state + replay_in_checkpoint;
  // Floats of one stored red unit-step (observation, action, label/target) of the
  // self-imitation ring and the demonstrations.
  double unit_step = 0;
  for (const auto& a : make_team_spec(arena, 0, red_expert).agents)
    unit_step += double(a.obs_dim + 2 * a.action_dim());
  // The warm start runs only with demonstrations (MaddpgLearner::warm_start: bc_episodes > 0),
  // and self-imitation only within its BC term (bc_reg_lr > 0).
  const bool warm_start = cfg.uses_bc() && cfg.bc_episodes > 0;
  if (warm_start && cfg.bc_reg_lr > 0 && cfg.sil_share > 0) {
    // Self-imitation: the ring of own unit-steps and one episode in flight per env.
    est.buffer += 4.0 * unit_step * (double(cfg.sil_capacity) + double(cfg.envs) * double(cfg.max_steps));
  }
  if (warm_start) {
    // Behaviour cloning keeps every demonstration unit-step (observation, action
    // target, labels) of the BC and DAgger missions, plus one mission in flight.
    const double steps = double(cfg.bc_max_steps > 0 ? cfg.bc_max_steps : cfg.max_steps);
    const double missions = double(cfg.bc_episodes) + double(cfg.bc_dagger_iters) * double(cfg.bc_dagger_episodes);
    est.buffer += 4.0 * unit_step * steps * (missions + 1.0);
  }
  return est;
}

std::string check_memory(const TrainConfig& cfg, const sim::Arena& arena, const std::string& red_expert) {
  return check_memory(cfg, arena, red_expert, read_process_memory());
}

std::string check_memory(const TrainConfig& cfg, const sim::Arena& arena, const std::string& red_expert,
                         const ProcessMemory& process) {
  MemoryEstimate est = estimate_run(cfg, arena, red_expert);
  // What is resident already: the program and its libraries, the scenario, the
  // envs and the worker pool (about 60 MB).
  est.process = process.vm_rss;
  // The worker threads beyond the caller's may each get a malloc arena.
  const std::optional<MemoryLimit> limit = binding_memory_limit(process, cfg.max_memory_gb, cfg.threads - 1);
  char parts[320];
  std::snprintf(parts, sizeof parts,
                "replay buffer and demonstrations %.2f, networks and optimiser %.2f, update workspaces %.2f, "
                "checkpoint copies %.2f, the process %.2f",
                est.buffer / 1e9, est.nets / 1e9, est.batch / 1e9, est.checkpoint / 1e9, est.process / 1e9);
  char line[768];
  if (limit)
    std::snprintf(line, sizeof line, "memory: about %.2f GB (%s); the limit is %s at %.2f GB, which leaves %.2f GB",
                  est.total() / 1e9, parts, limit->name.c_str(), limit->limit / 1e9, limit->bytes / 1e9);
  else
    std::snprintf(line, sizeof line, "memory: about %.2f GB (%s); no limit known", est.total() / 1e9, parts);
  if (!limit || est.total() <= limit->bytes) return line;
  char buf[1024];
  std::snprintf(buf, sizeof buf,
                "this run needs about %.2f GB (replay buffer and demonstrations %.2f GB at buffer_size=%lld, networks and "
                "optimiser %.2f GB at hidden=%d, update workspaces %.2f GB at batch_size=%d, checkpoint copies %.2f GB, "
                "the process %.2f GB) but the limit is %s at %.2f GB, which leaves %.2f GB for it; lower "
                "buffer_size (or hidden / batch_size%s)",
                est.total() / 1e9, est.buffer / 1e9, (long long)cfg.buffer_size, est.nets / 1e9, cfg.hidden,
                est.batch / 1e9, cfg.batch_size, est.checkpoint / 1e9, est.process / 1e9, limit->name.c_str(),
                limit->limit / 1e9, limit->bytes / 1e9,
                cfg.algo == Algorithm::Mappo       ? "; for algo=mappo the storage is max_steps x envs steps"
                : cfg.arch == Architecture::Entity ? ""
                                                   : ", or arch=entity for large teams");
  throw ConfigError(buf);
}

}  // namespace skyisle::rl
