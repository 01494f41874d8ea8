// tests/rl/test_trainer.cpp — tiny training runs on the 5v5 scenario: identical
// metrics for identical seeds, checkpoint round trip, bit-exact resume, and
// clear errors for bad checkpoints without half-written files.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <vector>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

#include "rl/actor_policy.h"
#include "rl/behaviour_cloning.h"
#include "rl/checkpoint.h"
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
fs::path fresh_dir(const std::string& name) { return test::fresh_dir("skyisle_trainer_test", name); }
using test::read_bytes;
using test::metrics_without_wall;

TrainConfig tiny(const std::string& variant = "rainbow") {
  TrainConfig c;
  c.variant = parse_variant(variant);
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
  EXPECT_EQ(read_bytes(a / "checkpoints" / "latest"), "ckpt_000006.safetensors\n");
  EXPECT_FALSE(has_tmp_files(a));
}

// critic_opponent_obs = 1: the critics read the other side's observations
// (each replay row carries them after red's own), the actors do not, and the
// run stays deterministic and resumes bit for bit.
TEST(Trainer, CriticsThatSeeTheOpponentsResumeIdentically) {
  const sim::Scenario s = load("5v5_rectangle.json");
  TrainConfig c = tiny();
  c.critic_opponent_obs = 1;
  fs::path full = fresh_dir("opp_full"), cut = fresh_dir("opp_cut"), plain = fresh_dir("opp_plain");
  Trainer(s, c, full).run(false);
  {
    Trainer t(s, c, cut);
    t.stop_after(4);
    t.run(false);
  }
  TrainSummary sum = Trainer(s, c, cut).run(true);
  EXPECT_TRUE(sum.bit_exact_resume);
  EXPECT_EQ(metrics_without_wall(full), metrics_without_wall(cut));
  Trainer(s, tiny(), plain).run(false);
  EXPECT_NE(metrics_without_wall(full), metrics_without_wall(plain)) << "the block changed nothing";
  // The stored critics are wider by blue's observations; actors are unchanged in shape.
  sim::Arena arena(s);
  int blue_obs = 0;
  for (int u = 0; u < arena.team_size(1); ++u) blue_obs += arena.obs_size(1, u);
  LoadedPolicy lf = load_policy(full.string()), lp = load_policy(plain.string());
  EXPECT_EQ(lf.nets->critic_input(), lp.nets->critic_input() + blue_obs);
  EXPECT_EQ(lf.nets->nets(0).actor->num_params(), lp.nets->nets(0).actor->num_params());
  // Resuming with the flag flipped is refused, naming the key.
  TrainConfig off = c;
  off.critic_opponent_obs = 0;
  off.episodes = 8;
  try {
    Trainer(s, off, full).run(true);
    FAIL() << "resume with a different critic_opponent_obs was accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("critic_opponent_obs"), std::string::npos) << e.what();
  }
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
    const Network& x = *pa.nets->nets(i).actor;
    const Network& y = *pb.nets->nets(i).actor;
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
  EXPECT_EQ(lp.config.variant, Variant::MaddpgPer);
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
  const std::string bytes = read_bytes(ckpt);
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
  EXPECT_EQ(rows(read_bytes(d / "metrics.csv")), 2);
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
  std::istringstream in(read_bytes(d / "metrics.csv"));
  std::string line;
  std::getline(in, line);
  ASSERT_TRUE(std::getline(in, line));
  EXPECT_NE(line.find(",,,"), std::string::npos) << line;  // actor_loss, critic_loss, mean_q empty
  EXPECT_NE(read_bytes(d / "summary.json").find("\"warning\""), std::string::npos);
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
  EXPECT_EQ(read_bytes(d / "checkpoints" / "latest"), "ckpt_000002.safetensors\n");
  EXPECT_EQ(rows(read_bytes(d / "metrics.csv")), 2);
  EXPECT_NE(read_bytes(d / "summary.json").find("\"interrupted\": true"), std::string::npos);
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

// The rule expert flying red against itself on 5v5_rectangle, cut at max_steps.
Demonstrations rule_demonstrations(int max_steps, int episodes, uint64_t seed) {
  sim::Scenario s = load("5v5_rectangle.json");
  s.max_steps = max_steps;
  auto expert = sim::make_policy("rule");
  auto blue = sim::make_policy("rule");
  DemoOptions opt;
  opt.episodes = episodes;
  opt.seed = seed;
  return collect_demonstrations(s, *expert, *blue, opt);
}

// The BC loss gradient (the term behaviour_clone and the fine-tuning BC term
// minimise) matches central finite differences; the gradient of another label
// set does not (negative control).
TEST(BcTerm, GradientMatchesFiniteDifferences) {
  Demonstrations d = rule_demonstrations(60, 1, 5);
  ASSERT_GT(d.samples(0), 8u);
  MaddpgConfig mc;
  mc.hidden = 16;
  mc.max_batch = 8;
  mc.seed = 9;
  Maddpg m(d.spec.agents, mc, nullptr);
  const int u = 0, b = 8;
  const HeadLayout& h = d.spec.heads[u];
  const int A = d.spec.agents[u].action_dim(), K = h.num_discrete;
  ASSERT_GT(K, 0);
  std::vector<float> yb(size_t(b) * A), db(size_t(b) * A);
  std::vector<int> col(b);
  const float* obs = d.obs[u].data();
  const float* tgt = d.target[u].data();
  std::vector<int> lab(d.labels[u].begin(), d.labels[u].begin() + b * K);
  std::vector<int> wrong = lab;
  for (int r = 0; r < b; ++r) wrong[size_t(r * K)] = (lab[size_t(r * K)] + 1) % h.discrete[0].size;
  Network& net = *m.nets(u).actor;
  const size_t P = net.num_params();
  auto loss_at = [&](const std::vector<int>& l) {
    return bc_loss_gradient(net, h, A, obs, tgt, l.data(), b, yb.data(), db.data(), col.data());
  };
  loss_at(lab);
  std::vector<float> g(net.grads(), net.grads() + P);
  loss_at(wrong);
  std::vector<float> gw(net.grads(), net.grads() + P);
  sim::Rng pick(17);
  double err = 0, err_wrong = 0, scale = 0;
  for (int t = 0; t < 60; ++t) {
    const size_t k = pick.below(uint32_t(P));
    const float keep = net.params()[k];
    const float e = 2e-3f;
    net.params()[k] = keep + e;
    const double lp = loss_at(lab);
    net.params()[k] = keep - e;
    const double lm = loss_at(lab);
    net.params()[k] = keep;
    const double fd = (lp - lm) / (2.0 * e);
    err = std::max(err, std::fabs(fd - g[k]));
    err_wrong = std::max(err_wrong, std::fabs(fd - gw[k]));
    scale = std::max(scale, std::fabs(fd));
  }
  ASSERT_GT(scale, 1e-3);
  EXPECT_LT(err, 0.02 * scale + 1e-4) << "max |fd - analytic| " << err << " of " << scale;
  EXPECT_GT(err_wrong, 0.1 * scale) << "the negative control matched: " << err_wrong;
}

// The interleaved BC term pulls an actor back toward the demonstrations.
TEST(BcTerm, RegulariserStepsLowerTheImitationLoss) {
  Demonstrations d = rule_demonstrations(80, 2, 6);
  MaddpgConfig mc;
  mc.hidden = 32;
  mc.max_batch = 64;
  mc.seed = 2;
  Maddpg m(d.spec.agents, mc, nullptr);
  double acc0 = 0, mse0 = 0, acc1 = 0, mse1 = 0;
  imitation_scores(m, d, &acc0, &mse0);
  BcRegulariser reg(d, m, 64, 3e-3f, 1);
  const double first = reg.step(m);
  double last = first;
  for (int i = 0; i < 150; ++i) last = reg.step(m);
  imitation_scores(m, d, &acc1, &mse1);
  EXPECT_LT(last, 0.6 * first) << first << " -> " << last;
  EXPECT_GT(acc1, acc0 + 0.1) << acc0 << " -> " << acc1;
}

// Self-imitation: own unit-steps added with add_own pull the actor toward the
// actions it flew there (here: every radar choice moved one frequency up from the
// expert's), at own_share 1; at own_share 0 the same ring is ignored (control).
TEST(BcTerm, SelfImitationClonesTheLearnersOwnSteps) {
  Demonstrations d = rule_demonstrations(80, 2, 6);
  // "Own" steps: the expert's states with the radar head's label shifted by one.
  Demonstrations own = d;
  for (size_t u = 0; u < own.obs.size(); ++u) {
    const HeadLayout& h = own.spec.heads[u];
    const int A = own.spec.agents[u].action_dim(), K = h.num_discrete;
    const HeadBlock& radar = h.discrete[0];
    for (size_t r = 0; r < own.samples(int(u)); ++r) {
      int& l = own.labels[u][r * size_t(K)];
      l = (l + 1) % radar.size;
      float* t = own.target[u].data() + r * size_t(A) + radar.offset;
      std::fill(t, t + radar.size, 0.0f);
      t[l] = 1.0f;
    }
  }
  auto radar_accuracy_on_own = [&](double share) {
    MaddpgConfig mc;
    mc.hidden = 32;
    mc.max_batch = 64;
    mc.seed = 2;
    Maddpg m(d.spec.agents, mc, nullptr);
    BcRegulariser reg(d, m, 64, 3e-3f, 1, 4096, share);
    for (size_t u = 0; u < own.obs.size(); ++u) {
      const int O = own.spec.agents[u].obs_dim, A = own.spec.agents[u].action_dim();
      for (size_t r = 0; r < own.samples(int(u)); ++r)
        reg.add_own(int(u), own.obs[u].data() + r * size_t(O), own.target[u].data() + r * size_t(A));
    }
    EXPECT_EQ(reg.own_samples(0), std::min<size_t>(4096, own.samples(0)));
    for (int i = 0; i < 200; ++i) reg.step(m);
    double acc = 0, mse = 0, head[kHeadKinds];
    imitation_scores(m, own, &acc, &mse, head);
    return head[int(HeadKind::Radar)];
  };
  const double with_own = radar_accuracy_on_own(1.0), without = radar_accuracy_on_own(0.0);
  EXPECT_GT(with_own, 0.6) << with_own;
  EXPECT_LT(without, 0.4) << without;
}

// With sil_share > 0 the trainer keeps the unit-steps of won episodes only: the
// number it reports equals the wins in metrics.csv (sil_filter win) or the
// captures (sil_filter capture), and is not 0 against an idle blue.
TEST(TrainerRunFolder, SelfImitationKeepsWonEpisodes) {
  const sim::Scenario s = load("5v5_rectangle.json");
  auto kept = [&](const std::string& filter, const std::string& name, int* wins, int* captures) {
    TrainConfig c = tiny("rainbow");
    c.blue = "idle";
    c.episodes = 4;
    c.max_steps = 500;
    c.bc_episodes = 4;
    c.bc_epochs = 20;
    c.bc_reg_lr = 1e-3;
    c.sil_share = 0.5;
    set_value(c, "sil_filter", filter);
    std::vector<std::string> msgs;
    fs::path dir = fresh_dir(name);
    Trainer(s, c, dir).run(false, {}, [&](const std::string& m) { msgs.push_back(m); });
    std::string said;
    for (const auto& m : msgs)
      if (m.rfind("self-imitation:", 0) == 0) said = m;
    EXPECT_FALSE(said.empty());
    int episodes = -1;
    std::sscanf(said.c_str(), "self-imitation: %d won", &episodes);
    *wins = *captures = 0;
    std::istringstream in(read_bytes(dir / "metrics.csv"));
    std::string line;
    std::getline(in, line);
    while (std::getline(in, line)) {
      std::istringstream ls(line);
      std::string f[6];
      for (auto& x : f) std::getline(ls, x, ',');
      *wins += std::stoi(f[4]);
      *captures += std::stoi(f[5]);
    }
    return episodes;
  };
  int wins = 0, captures = 0;
  const int by_win = kept("win", "sil_win", &wins, &captures);
  EXPECT_GT(by_win, 0);
  EXPECT_EQ(by_win, wins);
  EXPECT_EQ(kept("capture", "sil_capture", &wins, &captures), captures);
  EXPECT_LT(captures, wins);  // the two filters differ here
}

// blue_curriculum: the first stage's episodes are those of a run against that
// opponent (same seed, nothing learned differs yet), the later ones are not;
// bad stages are refused naming the key.
TEST(TrainerRunFolder, BlueCurriculumFliesItsStagesInOrder) {
  const sim::Scenario s = load("5v5_rectangle.json");
  auto rows_of = [&](const std::string& blue, const std::string& curriculum, const std::string& name) {
    TrainConfig c = tiny("maddpg");  // no warm start: its demonstrations face `blue`
    c.episodes = 4;
    c.blue = blue;
    c.blue_curriculum = curriculum;
    fs::path d = fresh_dir(name);
    Trainer(s, c, d).run(false);
    std::istringstream in(metrics_without_wall(d));
    std::vector<std::string> rows;
    std::string line;
    std::getline(in, line);
    while (std::getline(in, line)) rows.push_back(line);
    return rows;
  };
  const auto idle = rows_of("idle", "", "cur_idle");
  const auto staged = rows_of("rule", "idle:2", "cur_staged");
  const auto rule = rows_of("rule", "", "cur_rule");
  ASSERT_EQ(staged.size(), 4u);
  EXPECT_EQ(staged[0], idle[0]);
  EXPECT_EQ(staged[1], idle[1]);
  EXPECT_NE(staged[0], rule[0]);
  EXPECT_NE(staged[2], idle[2]);
  for (const char* bad : {"idle", "idle:0", "idel:5", "idle:5,", "rule:x"}) {
    TrainConfig c = tiny("rainbow");
    c.blue_curriculum = bad;
    EXPECT_THROW(validate_config(c), ConfigError) << bad;
  }
  TrainConfig m = tiny("rainbow");
  m.blue = "maddpg";
  m.blue_curriculum = "idle:5";
  EXPECT_THROW(validate_config(m), ConfigError);
  EXPECT_EQ(curriculum_blue(parse_curriculum("idle:2,random:3"), "rule", 1), "idle");
  EXPECT_EQ(curriculum_blue(parse_curriculum("idle:2,random:3"), "rule", 4), "random");
  EXPECT_EQ(curriculum_blue(parse_curriculum("idle:2,random:3"), "rule", 5), "rule");
}

// reward_overrides trains on the scenario's reward table with those weights
// replaced: the same run as on a scenario file that sets them, another than on
// the file's own; what is not a numeric reward field in range is refused.
TEST(TrainerRunFolder, RewardOverridesTrainAsAScenarioWithThoseWeights) {
  const sim::Scenario s = load("5v5_rectangle.json");
  sim::Scenario edited = s;
  edited.rewards.kill = 5;
  edited.rewards.failed_attack = 0;
  edited.rewards.detect = 3;
  auto rows_of = [&](const sim::Scenario& scen, const std::string& overrides, const std::string& name) {
    TrainConfig c = tiny("maddpg");
    c.episodes = 3;
    c.reward_overrides = overrides;
    fs::path d = fresh_dir(name);
    Trainer(scen, c, d).run(false);
    return metrics_without_wall(d);
  };
  const std::string plain = rows_of(s, "", "rw_plain");
  const std::string over = rows_of(s, "kill=5,failed_attack=0,detect=3", "rw_over");
  const std::string file = rows_of(edited, "", "rw_file");
  EXPECT_EQ(over, file);
  EXPECT_NE(over, plain);
  sim::RewardParams r = s.rewards;
  apply_reward_overrides("failed_attack=-0.5,win=40", r);
  EXPECT_EQ(r.failed_attack, -0.5);
  EXPECT_EQ(r.win, 40);
  EXPECT_EQ(r.kill, s.rewards.kill);
  for (const char* bad : {"kill", "kill=", "kill=x", "kil=5", "kill=5,kill=6", "kill=2e6", "profile=1",
                          "shaping_gamma=0.9", "kill=5,", "kill=nan"}) {
    TrainConfig c = tiny("maddpg");
    c.reward_overrides = bad;
    try {
      validate_config(c);
      ADD_FAILURE() << bad << " accepted";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("config key 'reward_overrides'"), std::string::npos) << e.what();
    }
  }
}

// blue = self flies snapshots of red's own actors: with the post-warm-start
// snapshot as the only one, the run equals one against that clone loaded as a
// frozen checkpoint; resuming such a run is refused (the pool is not saved).
TEST(TrainerRunFolder, SelfPlayFliesSnapshotsOfRed) {
  const sim::Scenario s = load("5v5_rectangle.json");
  TrainConfig c = tiny("rainbow");
  c.episodes = 2;
  c.bc_checkpoint = 1;
  c.keep_checkpoints = 10;
  const fs::path clone = fresh_dir("sp_clone");
  Trainer(s, c, clone).run(false);
  TrainConfig frozen = c;
  frozen.blue = (clone / "checkpoints" / "ckpt_000000.safetensors").string();
  TrainConfig self = c;
  self.blue = "self";
  self.self_play_pool = 1;
  const fs::path a = fresh_dir("sp_frozen"), b = fresh_dir("sp_self");
  Trainer(s, frozen, a).run(false);
  Trainer(s, self, b).run(false);
  EXPECT_EQ(metrics_without_wall(a), metrics_without_wall(b));
  EXPECT_THROW(Trainer(s, self, b).run(true), TrainError);
}

// explore_discrete = 0 flies the actor's argmax heads in training rollouts: with
// no command noise and no update, explore_random then changes nothing; with the
// default (sampled heads) it does.
TEST(TrainerRunFolder, ExploreDiscreteZeroFliesTheArgmaxHeads) {
  const sim::Scenario s = load("5v5_rectangle.json");
  auto run = [&](double discrete, double random, const std::string& name) {
    TrainConfig c = tiny("rainbow");
    c.episodes = 2;
    c.warmup_steps = 1000000;  // no update: the actors stay the clone
    c.explore_noise = c.explore_noise_final = 0;
    c.explore_discrete = discrete;
    c.explore_random = random;
    fs::path d = fresh_dir(name);
    Trainer(s, c, d).run(false);
    return metrics_without_wall(d);
  };
  EXPECT_EQ(run(0.0, 0.0, "xd_a"), run(0.0, 0.9, "xd_b"));
  EXPECT_NE(run(1.0, 0.0, "xd_c"), run(1.0, 0.9, "xd_d"));
}

// critic_warmup_updates trains the critics on the demonstrations and leaves the
// cloned actors bit-identical; bc_reg_lr changes the fine-tuned actors and
// refuses --resume.
TEST(TrainerRunFolder, CriticWarmupKeepsTheCloneAndBcTermRefusesResume) {
  const sim::Scenario s = load("5v5_rectangle.json");
  TrainConfig c = tiny("rainbow");
  c.episodes = 2;
  c.bc_episodes = 3;
  c.bc_checkpoint = 1;
  c.keep_checkpoints = 10;
  fs::path plain = fresh_dir("cw_plain");
  Trainer(s, c, plain).run(false);
  TrainConfig w = c;
  w.critic_warmup_updates = 5;
  std::vector<std::string> msgs;
  fs::path warm = fresh_dir("cw_warm");
  Trainer(s, w, warm).run(false, {}, [&](const std::string& m) { msgs.push_back(m); });
  bool said = false;
  for (const auto& m : msgs) said = said || m.rfind("critic warm-up: 5 updates", 0) == 0;
  EXPECT_TRUE(said);
  LoadedPolicy a = load_policy((plain / "checkpoints" / "ckpt_000000.safetensors").string());
  LoadedPolicy b = load_policy((warm / "checkpoints" / "ckpt_000000.safetensors").string());
  for (int i = 0; i < a.nets->num_agents(); ++i) {
    const Network& aa = *a.nets->nets(i).actor;
    const Network& ba = *b.nets->nets(i).actor;
    ASSERT_EQ(aa.num_params(), ba.num_params());
    EXPECT_EQ(0, std::memcmp(aa.params(), ba.params(), aa.num_params() * sizeof(float))) << "actor " << i;
    EXPECT_NE(0, std::memcmp(a.nets->nets(i).critic->params(), b.nets->nets(i).critic->params(),
                             a.nets->nets(i).critic->num_params() * sizeof(float)))
        << "critic " << i;
  }

  TrainConfig r = c;
  r.bc_reg_lr = 1e-3;
  fs::path reg = fresh_dir("bc_reg");
  Trainer(s, r, reg).run(false);
  LoadedPolicy pa = load_policy(resolve_checkpoint_path(plain.string()));
  LoadedPolicy pr = load_policy(resolve_checkpoint_path(reg.string()));
  EXPECT_NE(0, std::memcmp(pa.nets->nets(0).actor->params(), pr.nets->nets(0).actor->params(),
                           pa.nets->nets(0).actor->num_params() * sizeof(float)));
  TrainConfig more = r;
  more.episodes = 4;
  try {
    Trainer(s, more, reg).run(true);
    FAIL() << "resume with bc_reg_lr must be refused";
  } catch (const TrainError& e) {
    EXPECT_NE(std::string(e.what()).find("bc_reg_lr"), std::string::npos) << e.what();
  }
}

// Residual actors on the rule expert: before the actors learn, the saved policy
// fights exactly the rule expert's battles (same outcomes, lengths, rewards),
// blue and red alike; while critic_warmup_updates lasts, online updates leave
// the actors unchanged; the settings that contradict it are refused by name.
TEST(TrainerRunFolder, ResidualActorsStartAsTheRuleExpert) {
  sim::Scenario s = load("5v5_rectangle.json");
  s.max_steps = 300;
  TrainConfig c = tiny("rainbow");
  c.residual = Residual::Rule;
  c.bc_episodes = 0;
  c.episodes = 4;
  c.critic_warmup_updates = 1000000;  // every update of this run is critic-only
  fs::path dir = fresh_dir("residual");
  TrainSummary sum = Trainer(s, c, dir).run(false);
  EXPECT_GT(sum.updates, 0);
  LoadedPolicy lp = load_policy(dir.string());
  EXPECT_EQ(lp.spec.expert, "rule");
  sim::Arena arena(s);
  EXPECT_EQ(lp.spec.agents[0].obs_dim, arena.obs_size(0, 0) + lp.spec.agents[0].action_dim());
  ActorPolicy residual(*lp.nets, lp.spec);
  auto rule_red = sim::make_policy("rule"), rule_blue = sim::make_policy("rule");
  ActorPolicy residual_blue(*lp.nets, lp.spec);
  auto rule_red2 = sim::make_policy("rule"), rule_blue2 = sim::make_policy("rule");
  int differ_from_random = 0;
  for (int e = 0; e < 6; ++e) {
    const sim::EpisodeSeeds seeds = sim::episode_seeds(77, uint64_t(e));
    const sim::EpisodeResult a = sim::run_episode(arena, residual, *rule_blue, seeds);
    const sim::EpisodeResult b = sim::run_episode(arena, *rule_red, *rule_blue, seeds);
    EXPECT_EQ(a.winner, b.winner) << "episode " << e;
    EXPECT_EQ(a.metrics[0].length, b.metrics[0].length) << "episode " << e;
    EXPECT_DOUBLE_EQ(a.metrics[0].average_reward, b.metrics[0].average_reward) << "episode " << e;
    // Red's actors fly blue through the side-symmetric frame, with the expert beside them.
    const sim::EpisodeResult c2 = sim::run_episode(arena, *rule_red2, residual_blue, seeds);
    const sim::EpisodeResult d = sim::run_episode(arena, *rule_red2, *rule_blue2, seeds);
    EXPECT_EQ(c2.winner, d.winner) << "blue, episode " << e;
    EXPECT_EQ(c2.metrics[1].length, d.metrics[1].length) << "blue, episode " << e;
    auto rnd = sim::make_policy("random");
    const sim::EpisodeResult r = sim::run_episode(arena, *rnd, *rule_blue, seeds);
    differ_from_random += r.metrics[0].length != b.metrics[0].length || r.winner != b.winner;
  }
  EXPECT_GE(differ_from_random, 3) << "the comparison cannot tell policies apart";
  // Frozen actors: the last layer is still all zeros after the critic-only updates.
  const Network& actor = *lp.nets->nets(0).actor;
  const MlpTensor& bias = actor.tensors().back();
  for (size_t k = 0; k < bias.size; ++k) EXPECT_EQ(actor.params()[bias.offset + k], 0.0f);
  // With the actors learning, they leave the expert.
  TrainConfig learn = c;
  learn.critic_warmup_updates = 0;
  fs::path dir2 = fresh_dir("residual_learn");
  Trainer(s, learn, dir2).run(false);
  LoadedPolicy lq = load_policy(dir2.string());
  const Network& la = *lq.nets->nets(0).actor;
  float moved = 0;
  for (size_t k = 0; k < la.tensors().back().size; ++k) moved += std::fabs(la.params()[la.tensors().back().offset + k]);
  EXPECT_GT(moved, 0.0f);
  // Contradictory settings are refused, naming the key.
  for (auto bad : {std::function<void(TrainConfig&)>([](TrainConfig& t) { t.bc_episodes = 2; }),
                   std::function<void(TrainConfig&)>([](TrainConfig& t) { t.blue = "self"; })}) {
    TrainConfig b = c;
    bad(b);
    try {
      Trainer(s, b, fresh_dir("residual_bad")).run(false);
      FAIL() << "accepted";
    } catch (const std::exception& e) {
      EXPECT_NE(std::string(e.what()).find("residual"), std::string::npos) << e.what();
    }
  }
}

// residual=rule-capture records and flies the expert with the capture doctrine:
// the untrained policy fights rule-capture's battles, captures included.
TEST(TrainerRunFolder, ResidualOnTheCaptureDoctrineStartsAsThatExpert) {
  sim::Scenario s = load("5v5_rectangle.json");
  s.max_steps = 600;
  TrainConfig c = tiny("rainbow");
  c.residual = Residual::RuleCapture;
  c.bc_episodes = 0;
  c.episodes = 2;
  c.critic_warmup_updates = 1000000;
  fs::path dir = fresh_dir("residual_capture");
  Trainer(s, c, dir).run(false);
  LoadedPolicy lp = load_policy(dir.string());
  EXPECT_EQ(lp.spec.expert, "rule-capture");
  ActorPolicy residual(*lp.nets, lp.spec);
  auto expert = sim::make_policy("rule-capture"), blue = sim::make_policy("rule");
  sim::Arena arena(s);
  int captures = 0;
  for (int e = 0; e < 12; ++e) {
    const sim::EpisodeSeeds seeds = sim::episode_seeds(91, uint64_t(e));
    const sim::EpisodeResult a = sim::run_episode(arena, residual, *blue, seeds);
    const bool captured = arena.state().end_reason == sim::EndReason::Capture;
    const sim::EpisodeResult b = sim::run_episode(arena, *expert, *blue, seeds);
    EXPECT_EQ(captured, arena.state().end_reason == sim::EndReason::Capture) << "episode " << e;
    EXPECT_EQ(a.winner, b.winner) << "episode " << e;
    EXPECT_EQ(a.metrics[0].length, b.metrics[0].length) << "episode " << e;
    captures += captured;
  }
  EXPECT_GT(captures, 0) << "no capture in 12 battles: the comparison does not reach the doctrine";
}

}  // namespace
}  // namespace skyisle::rl
