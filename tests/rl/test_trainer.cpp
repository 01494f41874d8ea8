// tests/rl/test_trainer.cpp — tiny training runs on the 5v5 scenario: identical
// metrics for identical seeds, checkpoint round trip, bit-exact resume, and
// clear errors for bad checkpoints without half-written files.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <vector>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "rl/checkpoint.h"
#include "rl/trainer.h"
#include "sim/arena.h"
#include "sim/scenario.h"

namespace skyisle::rl {
namespace {
namespace fs = std::filesystem;

sim::Scenario load(const std::string& name) {
  auto l = sim::load_scenario_file(std::string(SKYISLE_SOURCE_DIR) + "/scenarios/" + name);
  EXPECT_TRUE(l.scenario.has_value()) << name;
  return *l.scenario;
}

TrainConfig tiny(const std::string& variant = "rainbow") {
  TrainConfig c;
  c.variant = variant;
  c.episodes = 6;
  c.max_steps = 120;
  c.envs = 2;
  c.threads = 2;
  c.buffer_size = 4000;
  c.batch_size = 32;
  c.warmup_steps = 64;
  c.train_every = 16;
  c.bc_episodes = 2;
  c.bc_epochs = 2;
  c.checkpoint_every = 2;
  return c;
}

fs::path fresh_dir(const std::string& name) {
  fs::path p = fs::temp_directory_path() / ("skyisle_trainer_test_" + name);
  fs::remove_all(p);
  return p;
}

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// metrics.csv without its last column (wall_s, the only timing-dependent one).
std::string metrics_without_wall(const fs::path& dir) {
  std::istringstream in(read(dir / "metrics.csv"));
  std::string line, out;
  while (std::getline(in, line)) out += line.substr(0, line.rfind(',')) + "\n";
  return out;
}

int rows(const std::string& csv) { return int(std::count(csv.begin(), csv.end(), '\n')) - 1; }

bool has_tmp_files(const fs::path& dir) {
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.path().extension() == ".tmp") return true;
  return false;
}

TEST(Trainer, SameSeedGivesIdenticalMetrics) {
  const sim::Scenario s = load("5v5_rectangle.json");
  fs::path a = fresh_dir("same_a"), b = fresh_dir("same_b"), c = fresh_dir("same_c");
  Trainer(s, tiny(), a).run(false);
  Trainer(s, tiny(), b).run(false);
  const std::string ma = metrics_without_wall(a);
  EXPECT_EQ(rows(ma), 6);
  EXPECT_EQ(ma, metrics_without_wall(b));
  // Updates actually happened: the last row's critic loss (column 10) is not 0.
  std::string last = ma.substr(ma.rfind('\n', ma.size() - 2) + 1);
  std::vector<std::string> cols;
  std::stringstream ls(last);
  for (std::string c; std::getline(ls, c, ',');) cols.push_back(c);
  ASSERT_GE(cols.size(), 12u);
  EXPECT_GT(std::stod(cols[9]), 0.0) << last;
  TrainConfig other = tiny();
  other.seed = 2;
  Trainer(s, other, c).run(false);
  EXPECT_NE(ma, metrics_without_wall(c));
  EXPECT_TRUE(fs::exists(a / "config.json"));
  EXPECT_TRUE(fs::exists(a / "summary.json"));
  EXPECT_EQ(read(a / "checkpoints" / "latest"), "ckpt_000006.safetensors\n");
  EXPECT_FALSE(has_tmp_files(a));
}

TEST(Trainer, ResumeAfterKillEndsIdentical) {
  const sim::Scenario s = load("5v5_rectangle.json");
  fs::path full = fresh_dir("resume_full"), cut = fresh_dir("resume_cut");
  Trainer(s, tiny(), full).run(false);
  {
    Trainer t(s, tiny(), cut);
    t.stop_after(4);  // the run "dies" right after its episode-4 checkpoint
    t.run(false);
  }
  {
    // ...and after writing a row the checkpoint does not cover (killed mid-round).
    std::ofstream app(cut / "metrics.csv", std::ios::app);
    app << "5,999,1,1,0,0,0,0,0,0,0,0,0\n";
  }
  TrainSummary sum = Trainer(s, tiny(), cut).run(true);
  EXPECT_TRUE(sum.resumed);
  EXPECT_TRUE(sum.bit_exact_resume);
  EXPECT_EQ(sum.episodes, 6);
  EXPECT_EQ(metrics_without_wall(full), metrics_without_wall(cut));
  // Final networks are identical too.
  LoadedPolicy pa = load_policy(full.string()), pb = load_policy(cut.string());
  for (int i = 0; i < pa.nets->num_agents(); ++i) {
    const Mlp& x = pa.nets->nets(i).actor;
    const Mlp& y = pb.nets->nets(i).actor;
    ASSERT_EQ(x.num_params(), y.num_params());
    EXPECT_EQ(0, std::memcmp(x.params(), y.params(), x.num_params() * sizeof(float))) << "agent " << i;
  }
}

TEST(Trainer, ResumeRefusesAChangedConfigAndFreshRunRefusesAnOldFolder) {
  const sim::Scenario s = load("5v5_rectangle.json");
  fs::path d = fresh_dir("refuse");
  TrainConfig c = tiny("maddpg");
  c.episodes = 2;
  Trainer(s, c, d).run(false);
  EXPECT_THROW(Trainer(s, c, d).run(false), TrainError);
  TrainConfig changed = c;
  changed.episodes = 4;
  changed.hidden = 32;
  try {
    Trainer(s, changed, d).run(true);
    FAIL() << "resume with another network size accepted";
  } catch (const CheckpointError& e) {
    EXPECT_NE(std::string(e.what()).find("hidden"), std::string::npos) << e.what();
  }
  EXPECT_THROW(Trainer(s, c, fresh_dir("nothing")).run(true), TrainError);
}

TEST(Trainer, CheckpointRoundTripAndBadCheckpoints) {
  const sim::Scenario s = load("5v5_rectangle.json");
  fs::path d = fresh_dir("bad");
  TrainConfig c = tiny("maddpg+per");
  c.episodes = 2;
  Trainer(s, c, d).run(false);
  const std::string ckpt = resolve_checkpoint_path(d.string());
  LoadedPolicy lp = load_policy(ckpt);
  EXPECT_EQ(lp.episode, 2);
  EXPECT_EQ(lp.config.variant, "maddpg+per");
  sim::Arena arena(s);
  TeamSpec env = make_team_spec(arena, 0);
  EXPECT_NO_THROW(check_team_compatible(lp.spec, env, ckpt, "5v5"));
  // Same observation through two loads gives the same actor output.
  LoadedPolicy lp2 = load_policy(ckpt);
  std::vector<float> obs(size_t(env.agents[0].obs_dim), 0.25f);
  std::vector<float> o1(size_t(env.agents[0].action_dim()));
  const float* r1 = lp.nets->actor_forward(0, obs.data(), 1);
  std::copy_n(r1, o1.size(), o1.begin());
  const float* r2 = lp2.nets->actor_forward(0, obs.data(), 1);
  for (size_t k = 0; k < o1.size(); ++k) EXPECT_EQ(o1[k], r2[k]);

  // Another scenario's sizes: 7v7 has more units and longer observations.
  sim::Arena big(load("7v7_rectangle.json"));
  try {
    check_team_compatible(lp.spec, make_team_spec(big, 0), ckpt, "7v7_rectangle");
    FAIL();
  } catch (const CheckpointError& e) {
    EXPECT_NE(std::string(e.what()).find("units"), std::string::npos) << e.what();
  }
  TeamSpec wrong_obs = env;
  wrong_obs.agents[1].obs_dim += 3;
  try {
    check_team_compatible(lp.spec, wrong_obs, ckpt, "other");
    FAIL();
  } catch (const CheckpointError& e) {
    EXPECT_NE(std::string(e.what()).find("observation size of unit 1"), std::string::npos) << e.what();
  }

  // Missing, truncated and corrupted files.
  EXPECT_THROW(load_policy((d / "nope.safetensors").string()), CheckpointError);
  const std::string bytes = read(ckpt);
  fs::path trunc = d / "truncated.safetensors";
  std::ofstream(trunc, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  try {
    load_policy(trunc.string());
    FAIL();
  } catch (const CheckpointError& e) {
    EXPECT_NE(std::string(e.what()).find("truncated.safetensors"), std::string::npos) << e.what();
  }
  std::string bad = bytes;
  bad[10] = '#';  // inside the JSON header
  fs::path corrupt = d / "corrupt.safetensors";
  std::ofstream(corrupt, std::ios::binary) << bad;
  EXPECT_THROW(load_policy(corrupt.string()), CheckpointError);

  // Resuming from a truncated latest checkpoint fails clearly and writes nothing half-done.
  std::ofstream(ckpt, std::ios::binary | std::ios::trunc) << bytes.substr(0, 100);
  TrainConfig more = c;
  more.episodes = 4;
  EXPECT_THROW(Trainer(s, more, d).run(true), CheckpointError);
  EXPECT_FALSE(has_tmp_files(d));
  EXPECT_EQ(rows(read(d / "metrics.csv")), 2);
}

TEST(Trainer, BlueMaddpgLearnsAlongside) {
  const sim::Scenario s = load("5v5_rectangle.json");
  fs::path d = fresh_dir("blue_maddpg");
  TrainConfig c = tiny("maddpg");
  c.blue = "maddpg";
  c.episodes = 2;
  TrainSummary sum = Trainer(s, c, d).run(false);
  EXPECT_GT(sum.updates, 0);
  EXPECT_NO_THROW(load_policy(d.string(), "blue"));
  TrainConfig bad = c;
  bad.blue = "no_such_policy";
  EXPECT_THROW(Trainer(s, bad, fresh_dir("blue_bad")), ConfigError);
}

}  // namespace
}  // namespace skyisle::rl

namespace skyisle::rl {
namespace {

// A run that never reaches the warm-up: empty loss cells, a warning in summary.json.
TEST(TrainerRunFolder, NoUpdateLeavesLossesEmptyAndWarns) {
  const sim::Scenario s = load("5v5_rectangle.json");
  fs::path d = fresh_dir("no_update");
  TrainConfig c = tiny("maddpg");
  c.episodes = 2;
  c.warmup_steps = 1000000;
  std::vector<std::string> msgs;
  TrainSummary sum = Trainer(s, c, d).run(false, {}, [&](const std::string& m) { msgs.push_back(m); });
  EXPECT_EQ(sum.updates, 0);
  std::istringstream in(read(d / "metrics.csv"));
  std::string line;
  std::getline(in, line);
  ASSERT_TRUE(std::getline(in, line));
  EXPECT_NE(line.find(",,,"), std::string::npos) << line;  // actor_loss, critic_loss, mean_q empty
  EXPECT_NE(read(d / "summary.json").find("\"warning\""), std::string::npos);
  bool warned = false;
  for (const auto& m : msgs) warned |= m.find("0 updates") != std::string::npos;
  EXPECT_TRUE(warned);
}

// After --resume the recent-10 figures cover the true last ten episodes.
TEST(TrainerRunFolder, ResumedRecentTenCoversEpisodesBeforeTheResume) {
  const sim::Scenario s = load("5v5_rectangle.json");
  fs::path a = fresh_dir("recent_a"), b = fresh_dir("recent_b");
  TrainConfig c = tiny("maddpg");
  c.episodes = 12;
  c.checkpoint_every = 6;
  TrainSummary full = Trainer(s, c, a).run(false);
  {
    Trainer t(s, c, b);
    t.stop_after(6);
    t.run(false);
  }
  TrainSummary resumed = Trainer(s, c, b).run(true);
  // Episodes before the resume are read back from metrics.csv (6 decimals).
  EXPECT_NEAR(resumed.recent_reward, full.recent_reward, 1e-5);
  EXPECT_NEAR(resumed.recent_preservation, full.recent_preservation, 1e-5);
}

// A stop flag set (as the SIGINT handler does) ends the run at a round with a checkpoint.
TEST(TrainerRunFolder, StopFlagCheckpointsTheRoundAndWritesTheSummary) {
  const sim::Scenario s = load("5v5_rectangle.json");
  fs::path d = fresh_dir("stop_flag");
  TrainConfig c = tiny("maddpg");
  c.checkpoint_every = 100;
  std::atomic<bool> stop{false};
  Trainer t(s, c, d);
  t.stop_when(&stop);
  TrainSummary sum = t.run(false, [&](const EpisodeRow& r, const TrainProgress&) {
    if (r.episode == 2) stop = true;
  });
  EXPECT_TRUE(sum.interrupted);
  EXPECT_EQ(sum.episodes, 2);
  EXPECT_EQ(read(d / "checkpoints" / "latest"), "ckpt_000002.safetensors\n");
  EXPECT_EQ(rows(read(d / "metrics.csv")), 2);
  EXPECT_NE(read(d / "summary.json").find("\"interrupted\": true"), std::string::npos);
}

// Settings that cannot fit in memory are refused before allocating, with the figure.
TEST(TrainerRunFolder, RefusesABufferThatCannotFit) {
  const sim::Scenario s = load("5v5_rectangle.json");
  TrainConfig c = tiny("maddpg");
  c.buffer_size = int64_t(1) << 40;
  try {
    Trainer t(s, c, fresh_dir("memory"));
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("GB"), std::string::npos) << w;
    EXPECT_NE(w.find("buffer_size"), std::string::npos) << w;
  }
}

// DAgger aggregates the clone's own states; accuracy is reported per head kind.
TEST(TrainerRunFolder, DaggerReportsPerHeadAccuracy) {
  const sim::Scenario s = load("5v5_rectangle.json");
  TrainConfig c = tiny("rainbow");
  c.episodes = 2;
  c.bc_dagger_iters = 1;
  c.bc_dagger_episodes = 1;
  std::vector<std::string> msgs;
  Trainer(s, c, fresh_dir("dagger")).run(false, {}, [&](const std::string& m) { msgs.push_back(m); });
  bool dagger = false;
  for (const auto& m : msgs)
    if (m.rfind("DAgger 1", 0) == 0) {
      dagger = true;
      EXPECT_NE(m.find("radar"), std::string::npos) << m;
      EXPECT_NE(m.find("attack"), std::string::npos) << m;
      EXPECT_NE(m.find("3/3 episodes"), std::string::npos) << m;  // 2 demos + 1 DAgger, aggregated
    }
  EXPECT_TRUE(dagger);
}

}  // namespace
}  // namespace skyisle::rl
