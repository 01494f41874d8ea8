// tests/rl/test_run_folder.cpp — rl/run_folder.h: metrics rows, the resume cut
// of metrics.csv, checkpoint rotation and latest.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "rl/run_folder.h"
#include "tests/rl/rl_test_files.h"

namespace skyisle::rl {
namespace {
namespace fs = std::filesystem;
fs::path fresh_dir(const std::string& name) { return test::fresh_dir("skyisle_run_folder_test", name); }
using test::read_bytes;

TEST(TrainerRunFolderFiles, RowsLeaveLossesEmptyWithoutAnUpdate) {
  EpisodeRow r;
  r.episode = 3;
  r.env_steps = 40;
  r.beta = 1;
  EXPECT_EQ(metrics_row(r), "3,40,0.000000,0.000000,0,0,0,0,,,,1.0000,0.000\n");
  r.updated = true;
  r.actor_loss = 0.5;
  EXPECT_EQ(metrics_row(r), "3,40,0.000000,0.000000,0,0,0,0,0.5,0,0,1.0000,0.000\n");
}

TEST(TrainerRunFolderFiles, CutMetricsKeepsTheCheckpointsRows) {
  RunFolder f(fresh_dir("cut"));
  f.create();
  f.start_metrics();
  {
    MetricsAppender csv(f);
    for (int e = 1; e <= 5; ++e) {
      EpisodeRow r;
      r.episode = e;
      r.avg_reward = e;
      r.win = e % 2;
      csv.append(r);
    }
  }
  RecentEpisodes recent;
  f.cut_metrics(3, recent);
  std::istringstream in(read_bytes(f.dir() / "metrics.csv"));
  std::string line;
  int lines = 0;
  while (std::getline(in, line)) ++lines;
  EXPECT_EQ(lines, 4);  // header + 3 rows
  EXPECT_DOUBLE_EQ(recent.mean_reward(), 2.0);
  EXPECT_DOUBLE_EQ(recent.win_rate(), 2.0 / 3.0);
  EXPECT_THROW(f.cut_metrics(9, recent), TrainError);
}

TEST(TrainerRunFolderFiles, RecentEpisodesHoldsTheLastTen) {
  RecentEpisodes recent;
  for (int e = 1; e <= 15; ++e) {
    EpisodeRow r;
    r.avg_reward = e;
    recent.add(r);
  }
  EXPECT_DOUBLE_EQ(recent.mean_reward(), 10.5);  // episodes 6..15
}

TEST(TrainerRunFolderFiles, CheckpointRotationKeepsTheNewest) {
  RunFolder f(fresh_dir("rotation"));
  f.create();
  EXPECT_FALSE(f.has_run());
  SafetensorsWriter w;
  int64_t x = 1;
  w.add_i64("x", {1}, &x);
  for (int e : {2, 4, 6}) f.write_checkpoint(w, e, 2);
  EXPECT_TRUE(f.has_run());
  EXPECT_FALSE(fs::exists(f.checkpoints() / "ckpt_000002.safetensors"));
  EXPECT_TRUE(fs::exists(f.checkpoints() / "ckpt_000004.safetensors"));
  EXPECT_TRUE(fs::exists(f.checkpoints() / "ckpt_000006.safetensors"));
  EXPECT_EQ(read_bytes(f.checkpoints() / "latest"), "ckpt_000006.safetensors\n");
}

}  // namespace
}  // namespace skyisle::rl
