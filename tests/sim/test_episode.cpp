// tests/sim/test_episode.cpp — the one battle loop (sim/world/episode.h): its seed
// derivation, determinism, the observer, and that it spawns the battle of the
// committed replay fixture recorded by `skyisle simulate` (tests/data/replays/README.md).
#include <gtest/gtest.h>

#include <filesystem>
#include <vector>

#include "sim/world/episode.h"
#include "sim/recording/recording.h"

namespace skyisle::sim {
namespace {

Scenario load(const std::string& name) {
  const ScenarioLoad l = load_scenario_file(std::string(SKYISLE_TEST_DATA) + "/../../scenarios/" + name);
  EXPECT_TRUE(l.scenario.has_value()) << name;
  return l.scenario ? *l.scenario : Scenario{};
}

TEST(Episode, SeedDerivationIsTheDocumentedOne) {
  const EpisodeSeeds s = episode_seeds(42, 3);
  EXPECT_EQ(s.arena, mix_seed(42, 3));
  EXPECT_EQ(s.red, mix_seed(s.arena, 101));
  EXPECT_EQ(s.blue, mix_seed(s.arena, 202));
  EXPECT_NE(episode_seeds(42, 4).arena, s.arena);
  EXPECT_NE(episode_seeds(43, 3).arena, s.arena);
}

TEST(Episode, SameSeedsSameBattleOtherSeedsOtherBattle) {
  Scenario sc = load("5v5_rectangle.json");
  sc.max_steps = 150;
  Arena arena(sc);
  auto red = make_policy("rule"), blue = make_policy("random");
  auto run = [&](uint64_t base, uint64_t e, int* steps) {
    std::vector<int> seen;
    uint64_t hash = 1469598103934665603ULL;
    const EpisodeResult r = run_episode(arena, *red, *blue, episode_seeds(base, e),
                                        [&](const Arena& a, int step, std::span<const UavAction> act) {
                                          seen.push_back(step);
                                          EXPECT_EQ(act.size(), step == 0 ? 0u : size_t(a.num_uavs()));
                                          for (const auto& u : a.state().uavs)
                                            hash = (hash ^ uint64_t(int64_t(u.x * 1000.0f + u.y))) * 1099511628211ULL;
                                        });
    *steps = int(seen.size()) - 1;
    for (size_t i = 0; i < seen.size(); ++i) EXPECT_EQ(seen[i], int(i));
    EXPECT_EQ(r.metrics[0].length, *steps);
    return std::make_pair(hash, r);
  };
  int n1 = 0, n2 = 0, n3 = 0;
  auto [h1, r1] = run(9, 2, &n1);
  auto [h2, r2] = run(9, 2, &n2);
  auto [h3, r3] = run(9, 3, &n3);
  EXPECT_EQ(h1, h2);
  EXPECT_EQ(n1, n2);
  EXPECT_EQ(r1.winner, r2.winner);
  EXPECT_EQ(r1.metrics[0].average_reward, r2.metrics[0].average_reward);
  EXPECT_EQ(r1.metrics[1].kills, r2.metrics[1].kills);
  EXPECT_NE(h1, h3);
  EXPECT_EQ(r1.seeds.arena, episode_seeds(9, 2).arena);
}

// The fixture was recorded by `skyisle simulate scenarios/default.json --red rule
// --blue rule --seed 1 --max-steps 50`: run_episode with episode 0 of seed 1 and a
// recording observer must write the same bytes.
TEST(Episode, ReproducesTheSimulateReplayFixture) {
  const std::string fixture = std::string(SKYISLE_TEST_DATA) + "/replays/mid_battle_7v7.skyrep";
  Scenario sc = load("default.json");
  sc.max_steps = 50;
  Arena arena(sc);
  auto red = make_policy("rule"), blue = make_policy("rule");
  const std::string out = (std::filesystem::temp_directory_path() / "skyisle_test_episode.skyrep").string();
  RecordingWriter w;
  run_episode(arena, *red, *blue, episode_seeds(1, 0), [&](const Arena& a, int step, std::span<const UavAction> act) {
    if (step == 0)
      w.open(out, a, "rule", "rule");
    else
      w.add_step(a, act);
  });
  w.finish(arena);
  // The spawn frame (header row + one row per UAV): it depends only on the arena
  // seed, so this pins the seed derivation simulate used when it recorded the
  // fixture. Later frames also depend on the rule policy, which may change.
  auto first_frame = [&](const std::string& csv) {
    size_t pos = 0;
    for (int i = 0; i <= arena.num_uavs() && pos != std::string::npos; ++i) pos = csv.find('\n', pos + 1);
    return csv.substr(0, pos);
  };
  const std::string want = first_frame(recording_to_csv(read_recording(fixture)));
  const std::string got = first_frame(recording_to_csv(read_recording(out)));
  ASSERT_FALSE(want.empty());
  EXPECT_EQ(got, want) << "run_episode no longer uses the seeds `simulate` recorded the fixture with";
  std::filesystem::remove(out);
}

}  // namespace
}  // namespace skyisle::sim
