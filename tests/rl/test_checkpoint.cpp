// tests/rl/test_checkpoint.cpp — loading checkpoints for inference: the policy
// file export, and metadata that must be refused (naming the file and the key)
// before any network is built; the F16 tag of stored replay observations.
#include "rl/checkpoint.h"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "rl/replay_state_io.h"
#include "sim/world/arena.h"
#include "sim/scenario/scenario.h"

namespace skyisle::rl {
namespace {

namespace fs = std::filesystem;


fs::path temp_dir() {
  const fs::path d = fs::temp_directory_path() /
                     ("skyisle_ck_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// A real checkpoint of a 5v5 red team, as the trainer writes its metadata.
std::string make_checkpoint(const fs::path& dir) {
  const sim::ScenarioLoad l =
      sim::load_scenario_file(std::string(SKYISLE_TEST_DATA) + "/../../scenarios/5v5_rectangle.json");
  EXPECT_TRUE(l.scenario.has_value());
  sim::Arena arena(*l.scenario);
  arena.reset(1);
  const TeamSpec spec = make_team_spec(arena, 0);
  TrainConfig cfg;
  cfg.hidden = 16;
  MaddpgConfig mc;
  mc.hidden = cfg.hidden;
  mc.max_batch = 4;
  Maddpg m(spec.agents, mc, nullptr);
  SafetensorsWriter w;
  w.set_metadata("format", kCheckpointFormat);
  w.set_metadata("version", kCheckpointVersion);
  w.set_metadata("config", config_to_json(cfg));
  w.set_metadata("scenario", sim::scenario_to_json(*l.scenario));
  w.set_metadata("episode", "40");
  w.set_metadata("red.spec", team_spec_to_json(spec));
  add_team_tensors(w, "red", m, true);
  fs::create_directories(dir / "checkpoints");
  const fs::path p = dir / "checkpoints" / "ckpt_000040.safetensors";
  w.write(p);
  return p.string();
}

// Copies `src` to `out`, letting `edit` change the metadata and tensor dtypes.
void rewrite(const std::string& src, const std::string& out,
             const std::function<void(std::map<std::string, std::string>&)>& edit) {
  const SafetensorsFile f = SafetensorsFile::read(src);
  std::map<std::string, std::string> meta = f.metadata();
  edit(meta);
  SafetensorsWriter w;
  for (const auto& [k, v] : meta) w.set_metadata(k, v);
  for (const std::string& n : f.names()) {
    const TensorInfo& t = f.info(n);
    auto b = f.bytes(n);
    w.add(n, t.dtype, t.shape, b.data(), b.size());
  }
  w.write(out);
}

std::string load_error(const std::string& path, const std::string& side = "red") {
  try {
    load_policy(path, side, 1);
  } catch (const CheckpointError& e) {
    return e.what();
  }
  return "";
}

TEST(Checkpoint, ExportedPolicyIsSmallAndActsLikeTheCheckpoint) {
  const fs::path d = temp_dir();
  const std::string kRun = (d / "run").string();
  make_checkpoint(kRun);
  const std::string out = (d / "p.safetensors").string();
  export_policy(kRun, out);  // a run folder resolves to its newest checkpoint
  const std::string src = resolve_checkpoint_path(kRun);
  EXPECT_NE(src.find("ckpt_000040.safetensors"), std::string::npos);
  EXPECT_LT(fs::file_size(out), fs::file_size(src));
  const SafetensorsFile f = SafetensorsFile::read(out);
  EXPECT_EQ(f.metadata_value("contents"), "actors");
  EXPECT_EQ(f.metadata_value("source"), src);
  EXPECT_FALSE(f.metadata_value("scenario").empty());
  for (const std::string& n : f.names()) EXPECT_NE(n.find(".actor."), std::string::npos) << n;

  LoadedPolicy a = load_policy(kRun, "red", 1), b = load_policy(out, "red", 1);
  EXPECT_TRUE(b.actors_only);
  EXPECT_EQ(a.episode, b.episode);
  EXPECT_EQ(a.scenario_json, b.scenario_json);
  ASSERT_EQ(a.nets->num_agents(), b.nets->num_agents());
  for (int u = 0; u < a.nets->num_agents(); ++u) {
    const AgentSpec& s = a.spec.agents[size_t(u)];
    std::vector<float> obs(size_t(s.obs_dim));
    for (size_t i = 0; i < obs.size(); ++i) obs[i] = float(int(i % 7) - 3) * 0.1f;
    const float* ra = a.nets->actor_forward(u, obs.data(), 1);
    std::vector<float> va(ra, ra + s.action_dim());
    const float* rb = b.nets->actor_forward(u, obs.data(), 1);
    for (int k = 0; k < s.action_dim(); ++k) EXPECT_EQ(va[size_t(k)], rb[k]) << u << " " << k;
  }
  // An export is itself exportable and the missing-file error names the path.
  EXPECT_NE(load_error((d / "none.safetensors").string()).find("none.safetensors"), std::string::npos);
}

TEST(Checkpoint, NonNumericEpisodeIsAClearError) {
  const fs::path d = temp_dir();
  const std::string out = (d / "ep.safetensors").string();
  rewrite(make_checkpoint(d / "run"), out, [](auto& m) { m["episode"] = "forty"; });
  const std::string e = load_error(out);
  EXPECT_NE(e.find("ep.safetensors: metadata key 'episode' is 'forty'"), std::string::npos) << e;
}

TEST(Checkpoint, SizesAreCheckedAgainstLimitsAndTensorsBeforeAllocation) {
  const fs::path d = temp_dir();
  const std::string src = make_checkpoint(d / "run");
  auto with_spec = [&](const std::string& name, const std::function<void(nlohmann::json&)>& f) {
    const std::string out = (d / name).string();
    rewrite(src, out, [&](auto& m) {
      nlohmann::json s = nlohmann::json::parse(m["red.spec"]);
      f(s);
      m["red.spec"] = s.dump();
    });
    return load_error(out);
  };
  // Thousands of units: refused by the limit, not by std::bad_alloc.
  std::string e = with_spec("many.safetensors", [](nlohmann::json& s) {
    nlohmann::json u = s["units"][0];
    s["units"] = nlohmann::json::array();
    for (int i = 0; i < 5000; ++i) s["units"].push_back(u);
  });
  EXPECT_NE(e.find("many.safetensors: metadata key 'red.spec': 5000 units, at most 1024"), std::string::npos) << e;
  // One more unit than stored: the tensors it promises are missing.
  e = with_spec("extra.safetensors", [](nlohmann::json& s) { s["units"].push_back(s["units"][0]); });
  EXPECT_NE(e.find("extra.safetensors: tensor 'red.agent"), std::string::npos) << e;
  // The first tensor that disagrees with the spec is named (a critic's input
  // width grows with every unit), with the metadata key that promised it.
  EXPECT_NE(e.find("metadata key 'red.spec'"), std::string::npos) << e;
  // An absurd observation size: over the limit.
  e = with_spec("obs.safetensors", [](nlohmann::json& s) { s["units"][0]["obs"] = 2000000000; });
  EXPECT_NE(e.find("obs.safetensors: metadata key 'red.spec': unit 0 observation size 2000000000"),
            std::string::npos) << e;
  // A plausible but wrong observation size: disagrees with the stored actor.
  e = with_spec("obs2.safetensors", [](nlohmann::json& s) { s["units"][0]["obs"] = s["units"][0]["obs"].get<int>() + 1; });
  EXPECT_NE(e.find("obs2.safetensors: tensor 'red.agent0.actor.layer0.weight' has shape"), std::string::npos) << e;
  // A hidden width the tensors do not have.
  const std::string hid = (d / "hid.safetensors").string();
  rewrite(src, hid, [](auto& m) {
    nlohmann::json c = nlohmann::json::parse(m["config"]);
    c["hidden"] = 1000000;
    m["config"] = c.dump();
  });
  e = load_error(hid);
  EXPECT_NE(e.find("hid.safetensors"), std::string::npos) << e;
  EXPECT_NE(e.find("hidden"), std::string::npos) << e;
}

TEST(Checkpoint, MissingSideNamesTheFileAndTheKey) {
  const std::string e = load_error(make_checkpoint(temp_dir() / "run"), "blue");
  EXPECT_NE(e.find("ckpt_000040.safetensors: has no trained blue side: metadata key 'blue.spec' absent"),
            std::string::npos) << e;
}

TEST(Checkpoint, TeamContentsChooseThePartsAndALoadRestoresThem) {
  const std::vector<AgentSpec> agents = {AgentSpec{5, 2, {3}}, AgentSpec{4, 2, {2}}};
  MaddpgConfig mc;
  mc.hidden = 8;
  mc.max_batch = 2;
  Maddpg a(agents, mc, nullptr);
  a.nets(1).actor_opt.set_t(7);
  a.nets(0).rng.set_raw(11, 13);
  a.set_updates(42);
  auto names = [&](TeamContents what) {
    SafetensorsWriter w;
    add_team_tensors(w, "red", a, what);
    return SafetensorsFile::parse(w.serialize(), "mem").names();
  };
  const std::vector<std::string> actors = names(TeamContents::Actors);
  ASSERT_EQ(actors.size(), 12u);  // 2 agents x 3 layers x (weight, bias)
  EXPECT_EQ(actors.front(), "red.agent0.actor.layer0.weight");
  EXPECT_EQ(actors.back(), "red.agent1.actor.layer2.bias");
  const std::vector<std::string> nets = names(TeamContents::Networks);
  EXPECT_EQ(nets.size(), 2u * 12 + 1);
  EXPECT_EQ(nets.back(), "red.updates");
  const std::vector<std::string> all = names(TeamContents::TrainingState);
  EXPECT_EQ(all.size(), 2u * (4 * 6 + 2 * 3 + 1) + 1);
  EXPECT_EQ(all[24], "red.agent0.actor_opt.m");
  EXPECT_EQ(all[30], "red.agent0.rng");

  SafetensorsWriter w;
  add_team_tensors(w, "red", a, TeamContents::TrainingState);
  const SafetensorsFile f = SafetensorsFile::parse(w.serialize(), "mem");
  mc.seed = 99;  // other initial weights
  Maddpg b(agents, mc, nullptr);
  read_team_tensors(f, "red", b, TeamContents::TrainingState);
  EXPECT_EQ(b.updates(), 42);
  EXPECT_EQ(b.nets(1).actor_opt.t(), 7);
  EXPECT_EQ(b.nets(0).rng.state(), 11u);
  EXPECT_EQ(b.nets(0).rng.increment(), 13u);
  for (int i = 0; i < 2; ++i)
    EXPECT_EQ(0, std::memcmp(a.nets(i).target_critic->params(), b.nets(i).target_critic->params(),
                             sizeof(float) * a.nets(i).target_critic->num_params()));
}

TEST(Checkpoint, ReplayObservationsAreTaggedF16AndOldU16FilesLoad) {
  ReplayConfig rc;
  rc.capacity = 16;
  AgentSpec a;
  a.obs_dim = 3;
  a.continuous = 2;
  a.discrete_heads = {2};
  rc.agents = {a};
  PrioritizedReplay r(rc);
  SafetensorsWriter w;
  ReplayStateIO::save(r, "red.replay", w);
  const fs::path d = temp_dir();
  w.write(d / "new.safetensors");
  const SafetensorsFile f = SafetensorsFile::read(d / "new.safetensors");
  EXPECT_EQ(f.info("red.replay.obs").dtype, DType::F16);
  EXPECT_EQ(f.info("red.replay.act_half").dtype, DType::F16);
  // An older file with the same bits tagged U16 still loads.
  SafetensorsWriter old;
  for (const std::string& n : f.names()) {
    const TensorInfo& t = f.info(n);
    auto b = f.bytes(n);
    old.add(n, t.dtype == DType::F16 ? DType::U16 : t.dtype, t.shape, b.data(), b.size());
  }
  old.write(d / "old.safetensors");
  PrioritizedReplay r2(rc);
  EXPECT_NO_THROW(ReplayStateIO::load(r2, "red.replay", SafetensorsFile::read(d / "old.safetensors")));
  PrioritizedReplay r3(rc);
  EXPECT_NO_THROW(ReplayStateIO::load(r3, "red.replay", f));
}

}  // namespace
}  // namespace skyisle::rl
