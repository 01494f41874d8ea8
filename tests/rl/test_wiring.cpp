// tests/rl/test_wiring.cpp — the trainer's wiring of the MADDPG update, tested
// through its public API (Trainer::run and the checkpoint it writes), so a bug in
// how the pieces are connected fails even when every piece is right on its own:
//  - the PER importance weights reach the critic loss (rl/maddpg.h: L_Q = mean w (Q - y)^2);
//  - the TD errors of an update are written back as PER priorities (paper 2.1.2);
//  - the actor and critic learning rates land on the actor's and the critic's Adam.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "rl/checkpoint.h"
#include "rl/safetensors.h"
#include "rl/trainer.h"
#include "sim/scenario/scenario.h"

namespace skyisle::rl {
namespace {
namespace fs = std::filesystem;

sim::Scenario scenario() {
  auto l = sim::load_scenario_file(std::string(SKYISLE_SOURCE_DIR) + "/scenarios/5v5_rectangle.json");
  EXPECT_TRUE(l.scenario.has_value());
  return *l.scenario;
}

// A short PER run without behaviour cloning, checkpoint with the replay buffer.
TrainConfig small() {
  TrainConfig c;
  c.variant = Variant::MaddpgPer;
  c.episodes = 2;
  c.max_steps = 60;
  c.envs = 1;
  c.threads = 1;
  c.buffer_size = 2000;
  c.batch_size = 16;
  c.warmup_steps = 32;
  c.train_every = 16;
  c.bc_episodes = 0;
  c.checkpoint_every = 2;
  c.checkpoint_buffer = CheckpointBuffer::Always;
  return c;
}

fs::path run(const TrainConfig& c, const std::string& name) {
  fs::path d = fs::temp_directory_path() / ("skyisle_wiring_test_" + name);
  fs::remove_all(d);
  Trainer(scenario(), c, d).run(false);
  return d;
}

std::string ckpt(const fs::path& d) { return resolve_checkpoint_path(d.string()); }

int64_t updates_of(const fs::path& d) {
  const SafetensorsFile f = SafetensorsFile::read(ckpt(d));
  int64_t u = 0;
  f.read_i64("red.updates", {1}, &u);
  return u;
}

// Largest |a - b| over a network's parameters.
double max_diff(const Network& a, const Network& b) {
  double d = 0;
  for (size_t k = 0; k < a.num_params(); ++k) d = std::max(d, std::fabs(double(a.params()[k]) - double(b.params()[k])));
  return d;
}

TEST(TrainerWiring, ImportanceWeightsReachTheCriticLoss) {
  // per_beta0 only changes the IS weights w = (N P)^-beta / max: beta 0 gives
  // w = 1, beta 1 the full correction. Sampling is the same, so if the weights
  // never reached the critic loss the two runs would end bit-identical.
  TrainConfig a = small(), b = small();
  a.per_beta0 = 0.0;
  b.per_beta0 = 1.0;
  const fs::path da = run(a, "beta0"), db = run(b, "beta1");
  ASSERT_GT(updates_of(da), 0);
  LoadedPolicy pa = load_policy(ckpt(da)), pb = load_policy(ckpt(db));
  double d = 0;
  for (int i = 0; i < pa.nets->num_agents(); ++i) d = std::max(d, max_diff(*pa.nets->nets(i).critic, *pb.nets->nets(i).critic));
  EXPECT_GT(d, 0.0) << "critics trained with IS weights 1 and with beta = 1 are identical: the weights are ignored";
}

TEST(TrainerWiring, PrioritiesAreWrittenBackAfterEachUpdate) {
  const fs::path d = run(small(), "priorities");
  ASSERT_GT(updates_of(d), 0);
  const SafetensorsFile f = SafetensorsFile::read(ckpt(d));
  const TensorInfo& info = f.info("red.replay.leaves");
  ASSERT_EQ(info.shape.size(), 1u);
  std::vector<double> leaves(size_t(info.shape[0]));
  f.read_f64("red.replay.leaves", info.shape, leaves.data());
  // New transitions enter at the running max priority (1 at the start); only
  // written-back TD errors, (|delta| + eps)^alpha, make the priorities differ.
  const std::set<double> distinct(leaves.begin(), leaves.end());
  EXPECT_GT(distinct.size(), size_t(10)) << "all " << leaves.size()
                                          << " PER priorities are equal: the update's TD errors were not written back";
  double max_p = 0;
  f.read_f64("red.replay.max_priority", {1}, &max_p);
  EXPECT_NE(max_p, 1.0) << "the running max priority never changed from its initial 1";
}

TEST(TrainerWiring, ActorAndCriticLearningRatesReachTheirOptimizers) {
  // Very different rates (1e-6 vs 1e-2). Adam's step is ~lr per parameter
  // (the first step is lr * g / (|g| + eps) exactly, and any step is at most
  // lr (1 - beta1) / sqrt(1 - beta2) ~ 3.2 lr), so after t updates every network
  // has moved by at least ~lr and at most ~3.2 t lr from its initial parameters.
  TrainConfig c = small();
  c.actor_lr = 1e-6;
  c.critic_lr = 1e-2;
  TrainConfig frozen = c;
  frozen.warmup_steps = 1000000;  // same seed, no update: the initial parameters
  const fs::path d0 = run(frozen, "lr_init"), d1 = run(c, "lr_trained");
  ASSERT_EQ(updates_of(d0), 0);
  const int64_t t = updates_of(d1);
  ASSERT_GT(t, 0);
  LoadedPolicy p0 = load_policy(ckpt(d0)), p1 = load_policy(ckpt(d1));
  for (int i = 0; i < p0.nets->num_agents(); ++i) {
    const double da = max_diff(*p0.nets->nets(i).actor, *p1.nets->nets(i).actor);
    const double dc = max_diff(*p0.nets->nets(i).critic, *p1.nets->nets(i).critic);
    EXPECT_GE(da, 0.5 * c.actor_lr) << "agent " << i;
    EXPECT_LE(da, 3.5 * double(t) * c.actor_lr) << "agent " << i << ": the actor moved by the critic's rate";
    EXPECT_GE(dc, 0.5 * c.critic_lr) << "agent " << i << ": the critic moved by the actor's rate";
    EXPECT_LE(dc, 3.5 * double(t) * c.critic_lr) << "agent " << i;
  }
}

}  // namespace
}  // namespace skyisle::rl
