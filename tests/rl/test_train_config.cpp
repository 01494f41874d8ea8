// tests/rl/test_train_config.cpp — defaults are the paper's Table 2; --set and
// JSON parsing check keys and types; the key table's ranges, warnings about keys
// without effect, the generated reference and the shipped recipes.
#include <gtest/gtest.h>

#include <fstream>
#include <initializer_list>
#include <sstream>

#include "rl/train_config.h"
#include "rl/train_recipe.h"

namespace skyisle::rl {
namespace {

TEST(TrainConfig, DefaultsArePaperTable2) {
  TrainConfig c;
  EXPECT_EQ(c.episodes, 100);
  EXPECT_EQ(c.max_steps, 13000);
  EXPECT_DOUBLE_EQ(c.actor_lr, 1e-4);
  EXPECT_DOUBLE_EQ(c.critic_lr, 1e-3);
  EXPECT_DOUBLE_EQ(c.gamma, 0.95);
  EXPECT_DOUBLE_EQ(c.tau, 0.01);
  EXPECT_EQ(c.buffer_size, 0);  // sized for the scenario: 5e5 up to 10 v 10
  EXPECT_EQ(c.batch_size, 256);
  EXPECT_DOUBLE_EQ(c.per_alpha, 0.6);
  EXPECT_DOUBLE_EQ(c.per_beta0, 0.4);
  EXPECT_EQ(c.nstep, 3);
  EXPECT_EQ(c.hidden, 64);
  EXPECT_DOUBLE_EQ(c.grad_clip, 0.5);
  EXPECT_DOUBLE_EQ(c.logit_reg, 1e-3);
  EXPECT_NO_THROW(validate_config(c));
}

TEST(TrainConfig, VariantSwitchPicksComponents) {
  TrainConfig c;
  c.variant = Variant::Maddpg;
  EXPECT_FALSE(c.uses_per());
  EXPECT_FALSE(c.uses_nstep());
  EXPECT_FALSE(c.uses_bc());
  EXPECT_EQ(c.effective_nstep(), 1);
  c.variant = Variant::MaddpgPer;
  EXPECT_TRUE(c.uses_per());
  EXPECT_EQ(c.effective_nstep(), 1);
  c.variant = Variant::MaddpgPerNstep;
  EXPECT_TRUE(c.uses_nstep());
  EXPECT_FALSE(c.uses_bc());
  EXPECT_EQ(c.effective_nstep(), 3);
  c.variant = Variant::Rainbow;
  EXPECT_TRUE(c.uses_per() && c.uses_nstep() && c.uses_bc());
  try {
    set_value(c, "variant", "rainbo");
    FAIL() << "a misspelt variant was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("must be maddpg, maddpg+per, maddpg+per+nstep or rainbow, got 'rainbo'"),
              std::string::npos)
        << e.what();
  }
  EXPECT_EQ(c.variant, Variant::Rainbow);
}

TEST(TrainConfig, SetParsesEachType) {
  TrainConfig c;
  apply_setting(c, "batch_size=64");
  apply_setting(c, "gamma=0.9");
  apply_setting(c, "priority_mode=max");
  apply_setting(c, "seed=18446744073709551615");
  apply_setting(c, "buffer_size=1000");
  EXPECT_EQ(c.batch_size, 64);
  EXPECT_DOUBLE_EQ(c.gamma, 0.9);
  EXPECT_EQ(c.priority_mode, PriorityMode::Max);
  EXPECT_EQ(c.seed, 18446744073709551615ull);
  EXPECT_EQ(c.buffer_size, 1000);
}

TEST(TrainConfig, SetRejectsBadInput) {
  TrainConfig c;
  EXPECT_THROW(apply_setting(c, "batch_size=abc"), ConfigError);
  EXPECT_THROW(apply_setting(c, "batch_size=2.5"), ConfigError);
  EXPECT_THROW(apply_setting(c, "gamma=x"), ConfigError);
  EXPECT_THROW(apply_setting(c, "gamma"), ConfigError);
  EXPECT_THROW(apply_setting(c, "=3"), ConfigError);
  EXPECT_EQ(c.batch_size, 256);  // untouched by the failures
  try {
    apply_setting(c, "bach_size=3");
    FAIL() << "unknown key accepted";
  } catch (const ConfigError& e) {
    std::string m = e.what();
    EXPECT_NE(m.find("unknown config key 'bach_size'"), std::string::npos) << m;
    EXPECT_NE(m.find("batch_size"), std::string::npos) << m;  // suggested
  }
  auto close = close_keys("actor_rl");
  ASSERT_FALSE(close.empty());
  EXPECT_EQ(close.front(), "actor_lr");
}

TEST(TrainConfig, ValidationNamesTheKey) {
  TrainConfig c;
  c.gamma = 1.5;
  try {
    validate_config(c);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("gamma"), std::string::npos);
  }
  c = TrainConfig{};
  EXPECT_THROW(set_value(c, "priority_mode", "median"), ConfigError);
  EXPECT_THROW(set_value(c, "sil_filter", "wins"), ConfigError);
  EXPECT_THROW(set_value(c, "reward_allocation", "teams"), ConfigError);
  EXPECT_THROW(set_value(c, "checkpoint_buffer", "sometimes"), ConfigError);
  c = TrainConfig{};
  c.batch_size = 1000;
  c.buffer_size = 100;
  EXPECT_THROW(validate_config(c), ConfigError);
}

TEST(TrainConfig, JsonRoundTripAndErrors) {
  TrainConfig c;
  c.episodes = 7;
  c.actor_lr = 3e-4;
  c.variant = Variant::MaddpgPer;
  c.seed = 99;
  std::string j = config_to_json(c);
  TrainConfig d = config_from_json(j, "cfg.json");
  EXPECT_EQ(d.episodes, 7);
  EXPECT_DOUBLE_EQ(d.actor_lr, 3e-4);
  EXPECT_EQ(d.variant, Variant::MaddpgPer);
  EXPECT_NE(j.find("\"variant\": \"maddpg+per\""), std::string::npos) << j;
  EXPECT_EQ(d.seed, 99u);
  EXPECT_EQ(config_to_json(d), j);
  try {
    config_from_json(R"({"episodes": "ten"})", "cfg.json");
    FAIL();
  } catch (const ConfigError& e) {
    std::string m = e.what();
    EXPECT_NE(m.find("cfg.json"), std::string::npos);
    EXPECT_NE(m.find("episodes"), std::string::npos);
  }
  EXPECT_THROW(config_from_json(R"({"epsiodes": 3})", "cfg.json"), ConfigError);
  EXPECT_THROW(config_from_json("{", "cfg.json"), ConfigError);
  // A number beyond double is nlohmann's out_of_range, not a parse_error: still a
  // ConfigError naming the file.
  try {
    config_from_json(R"({"gamma": 1e999})", "cfg.json");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("cfg.json: not valid JSON"), std::string::npos) << e.what();
  }
  EXPECT_THROW(config_from_json(R"({"gamma": 2})", "cfg.json"), ConfigError);
  // Integers beyond the key's type are out of range, not wrapped: 2^64 - 1 read as
  // int64 would be -1 and draw "must be >= 1" (episodes) or "must be 0 or >= 16".
  // A config refused with a message holding every one of `parts`.
  auto expect_refused = [](const char* bad, std::initializer_list<const char*> parts) {
    try {
      config_from_json(bad, "cfg.json");
      ADD_FAILURE() << bad;
    } catch (const ConfigError& e) {
      const std::string m = e.what();
      for (const char* p : parts) EXPECT_NE(m.find(p), std::string::npos) << m;
    }
  };
  for (const char* bad : {R"({"episodes": 18446744073709551615})", R"({"episodes": 9223372036854775808})",
                          R"({"buffer_size": 18446744073709551615})", R"({"episodes": 4294967297})"})
    expect_refused(bad, {"cfg.json: ", "is out of range"});
  // Enumerations are names: a wrong name or a number names the file, the key and the choices.
  for (const char* bad : {R"({"priority_mode": "median"})", R"({"priority_mode": 1})"})
    expect_refused(bad, {"cfg.json: ", "priority_mode", "mean or max"});
}

TEST(TrainConfig, RangesComeFromTheTable) {
  auto message = [](const char* kv) {
    TrainConfig c;
    apply_setting(c, kv);
    try {
      validate_config(c);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(message("envs=0"), "config key 'envs': must be in 1..256");
  EXPECT_EQ(message("gamma=0"), "config key 'gamma': must be in (0, 1]");
  EXPECT_EQ(message("per_beta0=1.5"), "config key 'per_beta0': must be in [0, 1]");
  EXPECT_EQ(message("actor_lr=0"), "config key 'actor_lr': must be > 0");
  EXPECT_EQ(message("episodes=0"), "config key 'episodes': must be >= 1");
  EXPECT_EQ(message("bc_checkpoint=2"), "config key 'bc_checkpoint': must be 0 or 1");
  EXPECT_EQ(message("buffer_size=5"), "config key 'buffer_size': must be 0 (sized for the scenario) or >= 16");
  EXPECT_EQ(message("grad_clip=-1"), "config key 'grad_clip': must be >= 0 (0 disables clipping)");
  EXPECT_EQ(message("buffer_size=0"), "accepted");
  EXPECT_EQ(message("grad_clip=0"), "accepted");
  // Cross-key refusals stay.
  EXPECT_EQ(message("sil_share=0.5"),
            "config key 'sil_share': needs bc_reg_lr > 0 (self-imitation is part of the BC term)");
}

TEST(TrainConfig, ValueTextIsHowSetSpellsIt) {
  TrainConfig c;
  EXPECT_EQ(config_value_text(c, "variant"), "rainbow");
  EXPECT_EQ(config_value_text(c, "nstep"), "3");
  EXPECT_EQ(config_value_text(c, "actor_lr"), "0.0001");
  EXPECT_EQ(config_value_text(c, "blue"), "rule");
  EXPECT_THROW(config_value_text(c, "nstpe"), ConfigError);
}

TEST(TrainConfig, ResidualExpertIsThePolicyName) {
  TrainConfig c;
  EXPECT_EQ(residual_expert(c), "");
  set_value(c, "residual", "rule-capture");
  EXPECT_EQ(residual_expert(c), "rule-capture");
  set_value(c, "residual", "rule");
  EXPECT_EQ(residual_expert(c), "rule");
}

TEST(TrainConfig, WarnsAboutKeysWithoutEffect) {
  TrainConfig c;
  EXPECT_TRUE(ineffective_settings(c, {}).empty());
  // The defaults under another variant: nothing was set, nothing to say.
  c.variant = Variant::Maddpg;
  EXPECT_TRUE(ineffective_settings(c, {"variant"}).empty());
  // A changed value, or a key named on the command line, while its group is off.
  c.nstep = 5;
  EXPECT_EQ(ineffective_settings(c, {}),
            std::vector<std::string>{"nstep=5 has no effect: n-step returns are off for variant maddpg"});
  c.nstep = 3;
  EXPECT_EQ(ineffective_settings(c, {"nstep"}),
            std::vector<std::string>{"nstep=3 has no effect: n-step returns are off for variant maddpg"});
  apply_setting(c, "per_alpha=0.7");
  apply_setting(c, "bc_epochs=5");
  const auto w = ineffective_settings(c, {});
  ASSERT_EQ(w.size(), 2u);
  EXPECT_EQ(w[0], "per_alpha=0.7 has no effect: prioritized replay is off for variant maddpg");
  EXPECT_EQ(w[1], "bc_epochs=5 has no effect: the behaviour-cloning warm start is off for variant maddpg");
  // Conditions that hang on other keys.
  TrainConfig r;
  apply_setting(r, "residual_logit=20");
  apply_setting(r, "bc_dagger_episodes=4");
  apply_setting(r, "sil_capacity=10");
  apply_setting(r, "self_play_pool=3");
  apply_setting(r, "update_agents=8");
  EXPECT_EQ(ineffective_settings(r, {}),
            (std::vector<std::string>{"self_play_pool=3 has no effect: self-play is off (blue=rule)",
                                      "update_agents=8 has no effect: entity networks are off (arch=paper)",
                                      "bc_dagger_episodes=4 has no effect: DAgger is off (bc_dagger_iters=0)",
                                      "sil_capacity=10 has no effect: the BC term is off (bc_reg_lr=0)",
                                      "residual_logit=20.0 has no effect: residual actors are off (residual=none)"}));
  apply_setting(r, "bc_episodes=0");
  EXPECT_EQ(ineffective_settings(r, {"bc_epochs"})[2],
            "bc_epochs=30 has no effect: the behaviour-cloning warm start is off (bc_episodes=0)");
}

// docs/train-config-reference.md is generated from the table; regenerate it with
// `skyisle train --config-reference > docs/train-config-reference.md`.
TEST(TrainConfig, ReferencePageIsInSyncWithTheTable) {
  std::ifstream in(std::string(SKYISLE_TEST_DATA) + "/../../docs/train-config-reference.md");
  ASSERT_TRUE(in) << "docs/train-config-reference.md missing";
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string doc = config_reference_markdown();
  EXPECT_EQ(ss.str(), doc)
      << "docs/train-config-reference.md is stale: run `skyisle train --config-reference > docs/train-config-reference.md`";
  for (const std::string& k : config_keys()) EXPECT_NE(doc.find("| `" + k + "` |"), std::string::npos) << k;
}

TEST(TrainConfig, JsonLayersOnAConfig) {
  TrainConfig c;
  std::vector<std::string> given;
  apply_config_json(c, R"({"nstep": 5, "variant": "maddpg"})", "part.json", &given);
  EXPECT_EQ(c.nstep, 5);
  EXPECT_EQ(c.variant, Variant::Maddpg);
  EXPECT_EQ(c.episodes, 100);  // not in the file: unchanged
  EXPECT_EQ(given, (std::vector<std::string>{"nstep", "variant"}));
  EXPECT_THROW(apply_config_json(c, R"({"description": "x"})", "part.json"), ConfigError);
  std::string d;
  apply_config_json(c, R"({"description": "x"})", "recipe.json", nullptr, &d);
  EXPECT_EQ(d, "x");
}

TEST(TrainRecipe, PaperTable2IsTheDefaults) {
  TrainConfig c;
  std::vector<std::string> given;
  apply_recipe(c, find_recipe("paper-table2"), &given);
  EXPECT_EQ(config_to_json(c), config_to_json(TrainConfig{}));
  EXPECT_FALSE(given.empty());
}

// The shipped residual policies' commands (assets/policies/README.md "How each
// was produced"), minus scenario and out, are the residual-capture recipes (seed
// 12 included, so the default `train SCEN` reproduces the shipped file).
TEST(TrainRecipe, ResidualCaptureIsTheShippedCommand) {
  for (const char* gamma : {"0.999", "0.99"}) {
    TrainConfig by_set;
    for (const char* kv : {"variant=rainbow", "blue=rule", "seed=12", "episodes=1500", "max_steps=1000", "threads=1", "envs=2",
                           "nstep=5", "train_every=10", "residual=rule-capture", "residual_logit=20",
                           "bc_episodes=0", "warmup_steps=5000", "critic_warmup_updates=3000", "explore_noise=0.1",
                           "actor_lr=1e-5", "checkpoint_every=125", "keep_checkpoints=20"})
      apply_setting(by_set, kv);
    apply_setting(by_set, std::string("gamma=") + gamma);
    TrainConfig by_recipe;
    apply_recipe(by_recipe, find_recipe(std::string(gamma) == "0.999" ? "residual-capture-5v5" : "residual-capture-7v7"));
    EXPECT_EQ(config_to_json(by_recipe), config_to_json(by_set)) << gamma;
  }
}

TEST(TrainRecipe, ShippedRecipesAreValidAndDescribed) {
  const auto recipes = shipped_recipes();
  std::vector<std::string> names;
  for (const Recipe& r : recipes) {
    names.push_back(r.name);
    EXPECT_FALSE(r.description.empty()) << r.name;
    EXPECT_EQ(r.description.find('\n'), std::string::npos) << r.name << ": one line";
    TrainConfig c;
    std::vector<std::string> given;
    apply_recipe(c, r, &given);
    EXPECT_NO_THROW(validate_config(c)) << r.name;
    // A recipe sets only keys that have an effect under it.
    EXPECT_TRUE(ineffective_settings(c, given).empty()) << r.name << ": " << ineffective_settings(c, given)[0];
  }
  for (const char* n : {"entity-50v50", "paper-table2", "residual-capture", "residual-capture-5v5", "residual-capture-7v7",
                        "scratch-mappo", "scratch-mappo-7v7"})
    EXPECT_NE(std::find(names.begin(), names.end(), n), names.end()) << n;
  try {
    find_recipe("paper-table");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown recipe 'paper-table' (shipped: entity-50v50, paper-table2"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(find_recipe("no/such/recipe.json"), ConfigError);
}

}  // namespace
}  // namespace skyisle::rl
