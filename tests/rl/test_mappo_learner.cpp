// tests/rl/test_mappo_learner.cpp — MAPPO behind the Learner interface
// (rl/mappo_learner.h) in tiny training runs on the 5v5 scenario: it trains
// (updates, moving actors and log-std), the same seed gives the same run for 1
// and 2 threads, a resume is bit-exact, the checkpoint flies through
// load_policy, and the config refuses what MAPPO cannot do.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "rl/checkpoint.h"
#include "rl/safetensors.h"
#include "rl/trainer.h"
#include "sim/scenario.h"

namespace skyisle::rl {
namespace {
namespace fs = std::filesystem;

sim::Scenario load(const std::string& name) {
  auto l = sim::load_scenario_file(std::string(SKYISLE_SOURCE_DIR) + "/scenarios/" + name);
  EXPECT_TRUE(l.scenario.has_value()) << name;
  return *l.scenario;
}

TrainConfig tiny_mappo() {
  TrainConfig c;
  c.algo = Algorithm::Mappo;
  c.arch = Architecture::Entity;
  c.bc_episodes = 0;
  c.episodes = 6;
  c.max_steps = 80;
  c.envs = 2;
  c.threads = 2;
  c.batch_size = 64;
  c.ppo_epochs = 2;
  c.ppo_minibatches = 2;
  c.checkpoint_every = 2;
  return c;
}

fs::path fresh_dir(const std::string& name) {
  fs::path p = fs::temp_directory_path() / ("skyisle_mappo_test_" + name);
  fs::remove_all(p);
  return p;
}

std::string metrics_without_wall(const fs::path& dir) {
  std::ifstream in(dir / "metrics.csv");
  std::string line, out;
  while (std::getline(in, line)) out += line.substr(0, line.rfind(',')) + "\n";
  return out;
}

bool same_actors(const fs::path& a, const fs::path& b) {
  LoadedPolicy pa = load_policy(a.string()), pb = load_policy(b.string());
  for (int i = 0; i < pa.nets->num_agents(); ++i) {
    const Network& x = *pa.nets->nets(i).actor;
    const Network& y = *pb.nets->nets(i).actor;
    if (x.num_params() != y.num_params() || std::memcmp(x.params(), y.params(), x.num_params() * sizeof(float)))
      return false;
  }
  return true;
}

TEST(Mappo, TrainsAndFliesThroughLoadPolicy) {
  const sim::Scenario s = load("5v5_rectangle.json");
  fs::path d = fresh_dir("trains");
  TrainSummary sum = Trainer(s, tiny_mappo(), d).run(false);
  EXPECT_EQ(sum.episodes, 6);
  // 3 rounds x 2 epochs x 2 minibatches.
  EXPECT_EQ(sum.updates, 12);
  LoadedPolicy p = load_policy(d.string());
  EXPECT_TRUE(p.nets->entity());
  EXPECT_EQ(p.nets->updates(), 12);
  // The learned log-std moved from its initial value and is in the checkpoint.
  SafetensorsFile f = SafetensorsFile::read(resolve_checkpoint_path(d.string()));
  float ls[2];
  f.read_f32("red.mappo.type0.log_std", {2}, ls);
  EXPECT_NE(ls[0], -0.5f);
  double vn[3];
  f.read_f64("red.mappo.value_norm", {3}, vn);
  EXPECT_GT(vn[0], 0.0);  // the value normaliser saw the targets
}

TEST(Mappo, SameSeedSameRunForOneAndTwoThreads) {
  const sim::Scenario s = load("5v5_rectangle.json");
  fs::path a = fresh_dir("det_a"), b = fresh_dir("det_b"), c = fresh_dir("det_c");
  TrainConfig one = tiny_mappo();
  one.threads = 1;
  Trainer(s, tiny_mappo(), a).run(false);
  Trainer(s, tiny_mappo(), b).run(false);
  Trainer(s, one, c).run(false);
  EXPECT_EQ(metrics_without_wall(a), metrics_without_wall(b));
  EXPECT_EQ(metrics_without_wall(a), metrics_without_wall(c));
  EXPECT_TRUE(same_actors(a, b));
  EXPECT_TRUE(same_actors(a, c));
}

TEST(Mappo, ResumeIsBitExact) {
  const sim::Scenario s = load("5v5_rectangle.json");
  fs::path full = fresh_dir("resume_full"), cut = fresh_dir("resume_cut");
  Trainer(s, tiny_mappo(), full).run(false);
  {
    Trainer t(s, tiny_mappo(), cut);
    t.stop_after(2);
    t.run(false);
  }
  TrainSummary sum = Trainer(s, tiny_mappo(), cut).run(true);
  EXPECT_TRUE(sum.resumed);
  EXPECT_TRUE(sum.bit_exact_resume);
  EXPECT_EQ(metrics_without_wall(full), metrics_without_wall(cut));
  EXPECT_TRUE(same_actors(full, cut));
}

TEST(Mappo, ConfigRefusesWhatMappoCannotDo) {
  TrainConfig c = tiny_mappo();
  c.arch = Architecture::Paper;
  try {
    validate_config(c);
    FAIL() << "arch=paper accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("'algo'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("arch=entity"), std::string::npos) << e.what();
  }
  c = tiny_mappo();
  c.bc_episodes = 8;  // variant rainbow's warm start
  EXPECT_THROW(validate_config(c), ConfigError);
  c = tiny_mappo();
  c.blue = "maddpg";
  EXPECT_THROW(validate_config(c), ConfigError);
  EXPECT_NO_THROW(validate_config(tiny_mappo()));
}

TEST(Mappo, PpoKeysHaveNoEffectUnderMaddpg) {
  TrainConfig c;
  apply_setting(c, "ppo_clip=0.3");
  const auto w = ineffective_settings(c, {"ppo_clip"});
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("ppo_clip=0.3 has no effect: PPO is off (algo=maddpg)"), std::string::npos) << w[0];
  apply_setting(c, "algo=mappo");
  EXPECT_TRUE(ineffective_settings(c, {"ppo_clip"}).empty());
  EXPECT_EQ(config_value_text(c, "algo"), "mappo");
  EXPECT_THROW(apply_setting(c, "algo=ppo"), ConfigError);
}

}  // namespace
}  // namespace skyisle::rl
