// rl/run_state.cpp — see run_state.h.
#include "rl/run_state.h"

#include <nlohmann/json.hpp>

#include "rl/checkpoint.h"

namespace skyisle::rl {

namespace {
// algo and league change what the checkpoint holds (another learner's tensors,
// the league's); the others change the shapes or the meaning of its state.
constexpr const char* kResumeKeys[] = {"algo", "league", "variant", "blue", "blue_curriculum", "seed", "envs",
                                       "hidden", "arch", "entity_width", "buffer_size", "batch_size", "nstep", "max_steps",
                                       "reward_allocation", "reward_overrides", "train_every", "critic_opponent_obs", "residual",
                                       "residual_logit", "updates_per_round", "warmup_steps"};
}  // namespace

std::span<const char* const> resume_keys() { return kResumeKeys; }

void save_rngs(SafetensorsWriter& w, const std::string& name, const std::vector<const sim::Rng*>& rngs) {
  std::vector<uint64_t> raw;
  for (const sim::Rng* r : rngs) {
    raw.push_back(r->state());
    raw.push_back(r->increment());
  }
  w.add_u64(name, {int64_t(raw.size() / 2), 2}, raw.data());
}

void load_rngs(const SafetensorsFile& f, const std::string& name, const std::vector<sim::Rng*>& rngs) {
  std::vector<uint64_t> raw(rngs.size() * 2);
  f.read_u64(name, {int64_t(raw.size() / 2), 2}, raw.data());
  for (size_t i = 0; i < rngs.size(); ++i) rngs[i]->set_raw(raw[2 * i], raw[2 * i + 1]);
}

bool checkpoint_holds_buffer(const TrainConfig& cfg, const std::vector<const Learner*>& learners) {
  if (cfg.checkpoint_buffer != CheckpointBuffer::Auto) return cfg.checkpoint_buffer == CheckpointBuffer::Always;
  size_t bytes = 0;
  for (const Learner* l : learners) bytes += l->buffer_bytes();
  return bytes <= size_t(cfg.checkpoint_buffer_max_mb) * 1024u * 1024u;
}

SafetensorsWriter save_run_state(const TrainConfig& cfg, const sim::Scenario& scenario, const RunCounters& c,
                                 const std::vector<const Learner*>& learners,
                                 const std::vector<const CheckpointPart*>& parts) {
  return save_run_state(cfg, scenario, c, learners, parts, checkpoint_holds_buffer(cfg, learners));
}

void drop_checkpoint_buffer(const std::string& path) {
  try {
    const SafetensorsFile f = SafetensorsFile::read(path);
    if (f.metadata_value("replay_included") != "1") return;
    SafetensorsWriter w;
    for (const auto& [key, value] : f.metadata()) w.set_metadata(key, value);
    w.set_metadata("replay_included", "0");
    // The buffer's tensors are SIDE.replay.* (MaddpgLearner::save).
    for (const std::string& name : f.names()) {
      if (name.find(".replay.") != std::string::npos) continue;
      const TensorInfo& t = f.info(name);
      const std::span<const uint8_t> b = f.bytes(name);
      w.add_view(name, t.dtype, t.shape, b.data(), b.size());
    }
    w.write(path);
  } catch (const SafetensorsError& e) {
    throw CheckpointError(e.what());
  }
}

SafetensorsWriter save_run_state(const TrainConfig& cfg, const sim::Scenario& scenario, const RunCounters& c,
                                 const std::vector<const Learner*>& learners,
                                 const std::vector<const CheckpointPart*>& parts, bool with_buffer) {
  SafetensorsWriter w;
  w.set_metadata("format", kCheckpointFormat);
  w.set_metadata("version", kCheckpointVersion);
  w.set_metadata("config", config_to_json(cfg));
  w.set_metadata("scenario", sim::scenario_to_json(scenario));
  w.set_metadata("episode", std::to_string(c.episodes_done));
  w.set_metadata("env_steps", std::to_string(c.env_steps));
  w.set_metadata("variant", variant_name(cfg.variant));
  for (const Learner* l : learners) l->save_spec(w);
  w.set_metadata("replay_included", with_buffer ? "1" : "0");
  int64_t counters[3] = {c.episodes_done, c.env_steps, c.steps_since_update};
  w.add_i64("trainer.counters", {3}, counters);
  for (const Learner* l : learners) l->save(w, with_buffer);
  for (const CheckpointPart* p : parts) p->save(w);
  return w;
}

bool load_run_state(const std::string& path, const TrainConfig& cfg, RunCounters& c,
                    const std::vector<Learner*>& learners, const std::vector<CheckpointPart*>& parts) {
  SafetensorsFile f;
  try {
    f = SafetensorsFile::read(path);
  } catch (const SafetensorsError& e) {
    throw CheckpointError(e.what());
  }
  try {
    if (f.metadata_value("format") != kCheckpointFormat)
      throw CheckpointError(path + ": not a skyisle checkpoint (metadata format)");
    TrainConfig saved = config_from_json(f.metadata_value("config"), path + " (metadata config)");
    nlohmann::json a = nlohmann::json::parse(config_to_json(saved));
    nlohmann::json b = nlohmann::json::parse(config_to_json(cfg));
    for (const char* k : kResumeKeys)
      if (a[k] != b[k])
        throw CheckpointError(path + ": config key '" + k + "' is " + a[k].dump() + " in the checkpoint but " +
                              b[k].dump() + " now; a resumed run must keep it");
    for (const Learner* l : learners) l->check_spec(f, path);
    const bool with_buffer = f.metadata_value("replay_included") == "1";
    int64_t counters[3];
    f.read_i64("trainer.counters", {3}, counters);
    c.episodes_done = int(counters[0]);
    c.env_steps = counters[1];
    c.steps_since_update = counters[2];
    for (Learner* l : learners) l->load(f, with_buffer);
    for (CheckpointPart* p : parts) p->load(f, path);
    return with_buffer;
  } catch (const SafetensorsError& e) {
    throw CheckpointError(e.what());
  } catch (const ConfigError& e) {
    throw CheckpointError(e.what());
  }
}

}  // namespace skyisle::rl
