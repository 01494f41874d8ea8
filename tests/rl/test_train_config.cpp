// tests/rl/test_train_config.cpp — defaults are the paper's Table 2; --set and
// JSON parsing check keys and types.
#include <gtest/gtest.h>

#include "rl/train_config.h"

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
  EXPECT_THROW(config_from_json(R"({"gamma": 2})", "cfg.json"), ConfigError);
  // Enumerations are names: a wrong name or a number names the file, the key and the choices.
  for (const char* bad : {R"({"priority_mode": "median"})", R"({"priority_mode": 1})"}) {
    try {
      config_from_json(bad, "cfg.json");
      FAIL() << bad;
    } catch (const ConfigError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("cfg.json: "), std::string::npos) << m;
      EXPECT_NE(m.find("priority_mode"), std::string::npos) << m;
      EXPECT_NE(m.find("mean or max"), std::string::npos) << m;
    }
  }
}

}  // namespace
}  // namespace skyisle::rl
