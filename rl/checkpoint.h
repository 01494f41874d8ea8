// rl/checkpoint.h — MADDPG networks and training state <-> safetensors.
// Tensor names (Python: safetensors.safe_open), one set per agent i in agent order,
// and within an agent in this order (the table in checkpoint.cpp, walked by
// save and load alike):
//   {side}.agent{i}.{actor|critic|target_actor|target_critic}.{tensor}.{weight|bias}  F32 [out, in] / [out]
//   {side}.agent{i}.{actor|critic}_opt.{m|v}  F32 [n],  .t  I64 [1]   (Adam state)
//   {side}.agent{i}.rng  U64 [2]    (PCG32 state, increment of the update noise)
//   {side}.updates       I64 [1]
// {tensor} is the network's own tensor list (rl/network.h tensors()):
//   paper networks (arch = paper, per-agent MLPs, rl/mlp.h): layer0 .. layer{L},
//     one per Linear layer, so each maps 1:1 onto a torch nn.Sequential;
//   entity networks (arch = entity, rl/entity_net.h): the actor's self, friend,
//     enemy, trunk0, trunk1, head (and query, pointer for a unit with an attack
//     head), the critic's self, ally, enemy, trunk0, trunk1, out. All units of a
//     type share one set of tensors (rl/maddpg.h "Entity networks"), and every
//     agent still writes its copy under its own agent{i} name.
// Which parts a file holds is TeamContents: exported policies the actors only,
// inference loads the actors, critics and {side}.updates, a checkpoint to resume
// from everything above. The trainer adds its own tensors beside these (the
// replay buffer, rl/replay_state_io.h).
// Metadata: format kCheckpointFormat, version kCheckpointVersion, "{side}.spec"
// (JSON: per unit type and observation size, the action layout), and the trainer
// adds the config, scenario and counters. A checkpoint for another scenario's
// observation or action sizes is refused with a message naming both sizes.
#pragma once
#include <memory>
#include <stdexcept>
#include <string>

#include "rl/actor_policy.h"
#include "rl/maddpg.h"
#include "rl/safetensors.h"
#include "rl/train_config.h"

namespace skyisle::rl {

// Metadata "format" and "version" of every checkpoint and policy file.
inline constexpr const char* kCheckpointFormat = "skyisle.checkpoint";
inline constexpr const char* kCheckpointVersion = "1";

class CheckpointError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// with_slots: also each unit's observation slots (entity networks rebuild from them).
std::string team_spec_to_json(const TeamSpec& s, bool with_slots = false);
TeamSpec team_spec_from_json(const std::string& text, const std::string& source);
// Throws CheckpointError when the units' types, observation sizes or heads differ.
void check_team_compatible(const TeamSpec& ckpt, const TeamSpec& env, const std::string& source,
                           const std::string& what);

// What of a team a file holds, each a superset of the one before.
enum class TeamContents : uint8_t {
  Actors,         // the actors (`skyisle policy export`)
  Networks,       // the actors, critics and the update count
  TrainingState,  // also targets, Adam moments and steps, update RNGs
};
void add_team_tensors(SafetensorsWriter& w, const std::string& side, const Maddpg& m, TeamContents what);
void read_team_tensors(const SafetensorsFile& f, const std::string& side, Maddpg& m, TeamContents what);
// training_state: TrainingState, else Networks.
void add_team_tensors(SafetensorsWriter& w, const std::string& side, const Maddpg& m, bool training_state);
void read_team_tensors(const SafetensorsFile& f, const std::string& side, Maddpg& m, bool training_state);

// Actor-only policy files (`skyisle policy export`): metadata "contents" =
// "actors", the red actors' tensors only (TeamContents::Actors), and the metadata
// needed to fly them (config, scenario, red.spec, episode, variant, the source
// checkpoint). load_policy reads them like full checkpoints (critics stay at their init).
// Writes the red actors of `checkpoint` (file or run folder) to `out` atomically.
void export_policy(const std::string& checkpoint, const std::string& out);

// A directory (a run folder or its checkpoints/) resolves to the latest checkpoint.
std::string resolve_checkpoint_path(const std::string& path);

struct LoadedPolicy {
  std::string path;
  TeamSpec spec;
  TrainConfig config;
  std::unique_ptr<Maddpg> nets;
  int64_t episode = 0;
  bool actors_only = false;   // an exported policy file (no critics stored)
  std::string scenario_json;  // metadata "scenario" (canonical scenario JSON), empty when absent
  int max_batch = 1;
};
// Loads one side's actors (and critics) for inference. Throws CheckpointError
// (missing, truncated, corrupted, not a skyisle checkpoint, no such side,
// sizes beyond the limits or disagreeing with the stored tensors) naming the
// file and the metadata key, before building any network.
LoadedPolicy load_policy(const std::string& path, const std::string& side = "red",
                         int max_batch = 256);
// Makes `lp` fly the team `env` (`what` names it in messages): paper networks
// must match it unit for unit (check_team_compatible); entity networks are rebuilt
// for env's units from the checkpoint's per-type tensors (transfer across team
// sizes, docs/training.md "Entity networks"). Throws CheckpointError.
void fit_policy_to(LoadedPolicy& lp, const TeamSpec& env, const std::string& what);

}  // namespace skyisle::rl
