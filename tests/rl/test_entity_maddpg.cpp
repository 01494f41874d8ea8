// tests/rl/test_entity_maddpg.cpp — MADDPG with entity networks (rl/maddpg.h
// "Entity networks"): one set of tensors per unit type through every update,
// sizes that do not grow with the team, determinism across thread counts, a
// critic that learns, and a trained policy flown at other team sizes
// (rl/checkpoint.h fit_policy_to).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "rl/actor_policy.h"
#include "rl/checkpoint.h"
#include "rl/maddpg.h"
#include "rl/trainer.h"
#include "sim/world/arena.h"
#include "sim/world/episode.h"
#include "sim/policy/policy.h"
#include "sim/scenario/scenario.h"
#include "tests/rl/rl_test_files.h"

namespace skyisle::rl {
namespace {
namespace fs = std::filesystem;
sim::Scenario load(const std::string& name) { return test::shipped_scenario(name); }
using test::metrics_without_wall;

MaddpgConfig entity_config(int max_batch) {
  MaddpgConfig c;
  c.arch = Architecture::Entity;
  c.max_batch = max_batch;
  c.seed = 5;
  return c;
}

// A batch of real observations and actions: random flights of the scenario.
struct Batch {
  int B = 0;
  std::vector<float> obs, act, ret, next_obs, disc, w;
  MaddpgBatch view() { return {B, obs.data(), act.data(), ret.data(), next_obs.data(), disc.data(), w.data()}; }
};

Batch real_batch(const sim::Scenario& s, const TeamSpec& spec, const Maddpg& m, int B, uint64_t seed) {
  Batch b;
  b.B = B;
  b.obs.assign(size_t(B) * m.total_obs(), 0.0f);
  b.next_obs = b.obs;
  b.act.assign(size_t(B) * m.total_act(), 0.0f);
  b.ret.assign(size_t(B) * m.num_agents(), 0.0f);
  b.disc.assign(size_t(B), 0.9f);
  b.w.assign(size_t(B), 1.0f);
  sim::Arena arena(s);
  arena.reset(seed);
  sim::Rng rng(seed);
  std::vector<sim::UavAction> actions(size_t(arena.num_uavs()));
  for (int r = 0; r < B; ++r) {
    for (int u = 0; u < m.num_agents(); ++u) arena.observe(0, u, b.obs.data() + size_t(r) * m.total_obs() + m.obs_offset(u));
    for (int u = 0; u < arena.num_uavs(); ++u) {
      const int team = u < arena.team_size(0) ? 0 : 1;
      const int unit = team == 0 ? u : u - arena.team_size(0);
      actions[size_t(u)] = sim::random_uav_action(rng, arena.action_layout(team),
                                                   arena.state().uav(team, unit).type == sim::UavType::Fighter);
    }
    for (int u = 0; u < m.num_agents(); ++u)
      from_uav_action(spec.heads[size_t(u)], actions[size_t(u)], b.act.data() + size_t(r) * m.total_act() + m.act_offset(u));
    arena.step(actions);
    for (int u = 0; u < m.num_agents(); ++u) {
      arena.observe(0, u, b.next_obs.data() + size_t(r) * m.total_obs() + m.obs_offset(u));
      b.ret[size_t(r) * m.num_agents() + size_t(u)] = float(arena.state().reward[size_t(u)]);
    }
    if (arena.state().done()) arena.reset(seed + uint64_t(r) + 1);
  }
  return b;
}

bool same_params(const Network& a, const Network& b) {
  return a.num_params() == b.num_params() &&
         std::memcmp(a.params(), b.params(), sizeof(float) * a.num_params()) == 0;
}

// Every agent of a type holds its type's tensors bit for bit after updates, and
// the tensors moved; fighters and recon have sets of their own.
TEST(EntityMaddpg, EachTypeSharesOneSetOfTensorsThroughUpdates) {
  const sim::Scenario s = load("5v5_rectangle.json");
  sim::Arena arena(s);
  const TeamSpec spec = make_team_spec(arena, 0);
  Maddpg m(spec.agents, entity_config(32), nullptr, make_entity_team(spec));
  ASSERT_TRUE(m.entity());
  int recon = 0;
  for (auto t : spec.types) recon += t == sim::UavType::Recon;
  ASSERT_GT(recon, 0);
  ASSERT_LT(recon, m.num_agents());
  const std::vector<float> before(m.nets(0).actor->params(), m.nets(0).actor->params() + m.nets(0).actor->num_params());
  Batch b = real_batch(s, spec, m, 32, 3);
  for (int k = 0; k < 5; ++k) m.update(b.view(), nullptr);
  for (int i = 0; i < m.num_agents(); ++i) {
    const int rep = m.type_group(i).front();
    EXPECT_EQ((spec.types[size_t(i)] == sim::UavType::Recon), (spec.types[size_t(rep)] == sim::UavType::Recon));
    EXPECT_TRUE(same_params(*m.nets(i).actor, *m.nets(rep).actor)) << "agent " << i;
    EXPECT_TRUE(same_params(*m.nets(i).critic, *m.nets(rep).critic)) << "agent " << i;
    EXPECT_TRUE(same_params(*m.nets(i).target_actor, *m.nets(rep).target_actor)) << "agent " << i;
    EXPECT_TRUE(same_params(*m.nets(i).target_critic, *m.nets(rep).target_critic)) << "agent " << i;
  }
  int moved = 0;
  for (size_t k = 0; k < before.size(); ++k) moved += before[k] != m.nets(0).actor->params()[k];
  EXPECT_GT(moved, int(before.size() / 2));
  // Fighters and recon: different observation blocks and heads, different sets.
  int first_recon = 0;
  while (spec.types[size_t(first_recon)] != sim::UavType::Recon) ++first_recon;
  EXPECT_NE(m.nets(0).actor->num_params(), m.nets(first_recon).actor->num_params());
}

// Network sizes per type are the same at 5 v 5, 10 v 10 and 50 v 50.
TEST(EntityMaddpg, NetworkSizesDoNotGrowWithTheTeam) {
  std::vector<size_t> fighter, recon;
  size_t paper_critic = 0;  // one critic of the paper's networks at 50 v 50: (D, 64, 64, 1)
  for (const char* f : {"5v5_rectangle.json", "10v10_rectangle.json", "50v50_rectangle.json"}) {
    sim::Arena arena(load(f));
    const TeamSpec spec = make_team_spec(arena, 0);
    Maddpg m(spec.agents, entity_config(4), nullptr, make_entity_team(spec));
    paper_critic = size_t(m.critic_input()) * 64 + 64 + 64 * 64 + 64 + 64 + 1;
    for (int i = 0; i < m.num_agents(); ++i) {
      if (m.type_group(i).front() != i) continue;
      const size_t n = m.nets(i).actor->num_params() + m.nets(i).critic->num_params();
      (spec.types[size_t(i)] == sim::UavType::Recon ? recon : fighter).push_back(n);
    }
  }
  ASSERT_EQ(fighter.size(), 3u);
  ASSERT_EQ(recon.size(), 3u);
  EXPECT_EQ(fighter[0], fighter[1]);
  EXPECT_EQ(fighter[0], fighter[2]);
  EXPECT_EQ(recon[0], recon[2]);
  // The paper's 50 critics at 50 v 50 hold over a thousand times more parameters.
  EXPECT_GT(paper_critic * 50, 1000 * (fighter[2] + recon[2]));
}

// Same updates (bits) on one and two worker threads; a subset of agents per
// update (update_agents) is a different update that still shares the tensors.
TEST(EntityMaddpg, DeterministicAcrossThreadsAndSubsetsStayShared) {
  const sim::Scenario s = load("7v7_rectangle.json");
  sim::Arena arena(s);
  const TeamSpec spec = make_team_spec(arena, 0);
  WorkerPool one(1), two(2);
  auto run = [&](WorkerPool* pool, int update_agents) {
    MaddpgConfig c = entity_config(32);
    c.update_agents = update_agents;
    auto m = std::make_unique<Maddpg>(spec.agents, c, pool, make_entity_team(spec));
    Batch b = real_batch(s, spec, *m, 32, 11);
    std::vector<float> prio(32);
    for (int k = 0; k < 4; ++k) m->update(b.view(), prio.data());
    return m;
  };
  auto a = run(&one, 0), b = run(&two, 0), c = run(&two, 2), d = run(&one, 2);
  for (int i = 0; i < a->num_agents(); ++i) {
    EXPECT_TRUE(same_params(*a->nets(i).actor, *b->nets(i).actor)) << i;
    EXPECT_TRUE(same_params(*a->nets(i).critic, *b->nets(i).critic)) << i;
    EXPECT_TRUE(same_params(*c->nets(i).critic, *d->nets(i).critic)) << i;
    EXPECT_TRUE(same_params(*c->nets(i).actor, *c->nets(c->type_group(i).front()).actor)) << i;
  }
  EXPECT_FALSE(same_params(*a->nets(0).critic, *c->nets(0).critic));
}

// The shared critic regresses a fixed target: its loss falls by an order of magnitude.
TEST(EntityMaddpg, SharedCriticLearnsAFixedTarget) {
  const sim::Scenario s = load("5v5_rectangle.json");
  sim::Arena arena(s);
  const TeamSpec spec = make_team_spec(arena, 0);
  MaddpgConfig c = entity_config(64);
  c.actor_lr = 0;
  Maddpg m(spec.agents, c, nullptr, make_entity_team(spec));
  Batch b = real_batch(s, spec, m, 64, 21);
  for (size_t r = 0; r < size_t(b.B); ++r)
    for (int u = 0; u < m.num_agents(); ++u) b.ret[r * size_t(m.num_agents()) + size_t(u)] = 0.5f;
  std::fill(b.disc.begin(), b.disc.end(), 0.0f);
  const double first = m.update(b.view(), nullptr).critic_loss;
  double last = first;
  for (int k = 0; k < 300; ++k) last = m.update(b.view(), nullptr).critic_loss;
  EXPECT_LT(last, 0.1 * first) << "first " << first << " last " << last;
}

TEST(EntityMaddpg, RefusesAMissingOrMismatchedTeam) {
  sim::Arena arena(load("5v5_rectangle.json"));
  const TeamSpec spec = make_team_spec(arena, 0);
  EXPECT_THROW(Maddpg(spec.agents, entity_config(4), nullptr, EntityTeam{}), std::invalid_argument);
  EntityTeam t = make_entity_team(spec);
  t.units[0].slots.enemy_count += 1;
  EXPECT_THROW(Maddpg(spec.agents, entity_config(4), nullptr, t), std::invalid_argument);
  MaddpgConfig residual = entity_config(4);
  residual.residual_logit = 4;
  EXPECT_THROW(Maddpg(spec.agents, residual, nullptr, make_entity_team(spec)), std::invalid_argument);
}

// A run trained at 7 v 7 with entity networks flies 5 v 5 and 10 v 10 teams: every
// unit of a type gets the trained tensors of its type, and it acts.
TEST(EntityMaddpg, TrainedPolicyFliesOtherTeamSizes) {
  sim::Scenario s = load("7v7_rectangle.json");
  TrainConfig c;
  c.arch = Architecture::Entity;
  c.variant = Variant::Rainbow;
  c.bc_episodes = 0;
  c.episodes = 4;
  c.max_steps = 100;
  c.envs = 2;
  c.threads = 2;
  c.buffer_size = 2000;
  c.batch_size = 32;
  c.warmup_steps = 64;
  c.train_every = 16;
  c.checkpoint_every = 2;
  const fs::path dir = fs::temp_directory_path() / "skyisle_entity_transfer";
  fs::remove_all(dir);
  TrainSummary sum = Trainer(s, c, dir).run(false);
  EXPECT_GT(sum.updates, 0);
  LoadedPolicy trained = load_policy(dir.string());
  EXPECT_EQ(trained.config.arch, Architecture::Entity);
  for (const char* f : {"5v5_rectangle.json", "10v10_rectangle.json"}) {
    LoadedPolicy lp = load_policy(dir.string());
    const sim::Scenario other = load(f);
    sim::Arena arena(other);
    fit_policy_to(lp, make_team_spec(arena, 0), f);
    ASSERT_EQ(lp.nets->num_agents(), other.red.size) << f;
    for (int i = 0; i < lp.nets->num_agents(); ++i) {
      const bool recon = lp.spec.types[size_t(i)] == sim::UavType::Recon;
      int src = 0;
      while ((trained.spec.types[size_t(src)] == sim::UavType::Recon) != recon) ++src;
      EXPECT_TRUE(same_params(*lp.nets->nets(i).actor, *trained.nets->nets(src).actor)) << f << " unit " << i;
    }
    ActorPolicy red(*lp.nets, lp.spec);
    auto blue = sim::make_policy("rule");
    const sim::EpisodeResult r = sim::run_episode(arena, red, *blue, sim::episode_seeds(3, 0));
    EXPECT_GT(r.metrics[0].length, 0) << f;
  }
  // The paper's networks fit one team size only.
  fs::path pdir = fs::temp_directory_path() / "skyisle_entity_transfer_paper";
  fs::remove_all(pdir);
  TrainConfig p = c;
  p.arch = Architecture::Paper;
  p.episodes = 2;
  Trainer(s, p, pdir).run(false);
  LoadedPolicy lp = load_policy(pdir.string());
  sim::Arena five(load("5v5_rectangle.json"));
  EXPECT_THROW(fit_policy_to(lp, make_team_spec(five, 0), "5v5"), CheckpointError);
  fs::remove_all(dir);
  fs::remove_all(pdir);
}

// Entity training in the trainer (rollouts act one pass per unit type over all its
// agents and envs; updates draw update_agents per type): the same metrics at 1
// and 2 threads, and a run stopped after its episode-2 checkpoint and resumed
// ends with the uninterrupted run's metrics and actors.
TEST(EntityMaddpg, TrainingIsDeterministicAcrossThreadsAndResumesBitExact) {
  const sim::Scenario s = load("5v5_rectangle.json");
  TrainConfig c;
  c.arch = Architecture::Entity;
  c.variant = Variant::Rainbow;
  c.bc_episodes = 0;
  c.episodes = 4;
  c.max_steps = 80;
  c.envs = 2;
  c.buffer_size = 2000;
  c.batch_size = 32;
  c.warmup_steps = 64;
  c.train_every = 16;
  c.update_agents = 2;
  c.checkpoint_every = 2;
  const fs::path base = fs::temp_directory_path() / "skyisle_entity_det";
  fs::remove_all(base);
  TrainConfig one = c, two = c;
  one.threads = 1;
  two.threads = 2;
  const TrainSummary a = Trainer(s, one, base / "t1").run(false);
  Trainer(s, two, base / "t2").run(false);
  EXPECT_GT(a.updates, 0);
  const std::string m1 = metrics_without_wall(base / "t1");
  EXPECT_EQ(std::count(m1.begin(), m1.end(), '\n'), 5);
  EXPECT_EQ(m1, metrics_without_wall(base / "t2"));
  {
    Trainer t(s, two, base / "cut");
    t.stop_after(2);
    t.run(false);
  }
  const TrainSummary r = Trainer(s, two, base / "cut").run(true);
  EXPECT_TRUE(r.resumed);
  EXPECT_TRUE(r.bit_exact_resume);
  EXPECT_EQ(m1, metrics_without_wall(base / "cut"));
  LoadedPolicy pa = load_policy((base / "t2").string()), pb = load_policy((base / "cut").string());
  for (int i = 0; i < pa.nets->num_agents(); ++i)
    EXPECT_TRUE(same_params(*pa.nets->nets(i).actor, *pb.nets->nets(i).actor)) << "agent " << i;
  fs::remove_all(base);
}

// The start-up estimate refuses a run above max_memory_gb before allocating it,
// naming the figure and the settings to change; the default buffer at 50 v 50 is
// sized to the 2 GiB rule (about 27,000 slots), not the paper's 5e5.
TEST(EntityMaddpg, MemoryLimitRefusesBeforeAllocating) {
  const sim::Scenario s = load("50v50_rectangle.json");
  TrainConfig c;
  c.arch = Architecture::Entity;
  c.bc_episodes = 0;
  c.episodes = 1;
  c.max_memory_gb = 1.0;
  const fs::path dir = fs::temp_directory_path() / "skyisle_entity_memory";
  fs::remove_all(dir);
  try {
    Trainer t(s, c, dir);
    FAIL() << "a 50 v 50 run with the default buffer fitted in 1 GB";
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("max_memory_gb"), std::string::npos) << m;
    EXPECT_NE(m.find("buffer_size="), std::string::npos) << m;
    const size_t at = m.find("buffer_size=") + 12;
    const long long slots = std::stoll(m.substr(at));
    EXPECT_GT(slots, 20000) << m;
    EXPECT_LT(slots, 40000) << m;
  }
  EXPECT_FALSE(fs::exists(dir / "checkpoints"));
  fs::remove_all(dir);
}

TEST(EntityMaddpg, ConfigRefusesWhatEntityNetworksCannotDo) {
  TrainConfig c;
  c.arch = Architecture::Entity;
  c.variant = Variant::Rainbow;
  EXPECT_NO_THROW(validate_config(c));  // the warm-start clone is per type
  for (auto set : std::vector<std::function<void(TrainConfig&)>>{
           [](TrainConfig& x) { x.bc_reg_lr = 1e-4; },
           [](TrainConfig& x) { x.sil_share = 0.2; }, [](TrainConfig& x) { x.residual = Residual::Rule; },
           [](TrainConfig& x) { x.critic_opponent_obs = 1; }, [](TrainConfig& x) { x.blue = "self"; }}) {
    TrainConfig d = c;
    set(d);
    EXPECT_THROW(validate_config(d), ConfigError);
  }
  TrainConfig e = config_from_json(config_to_json(c), "test");
  EXPECT_EQ(e.arch, Architecture::Entity);
}

}  // namespace
}  // namespace skyisle::rl
