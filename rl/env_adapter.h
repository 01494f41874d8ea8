// rl/env_adapter.h — actor outputs <-> sim::UavAction (README "Observations and actions").
//
// One actor output row (and one action vector as the critics see it) is laid out
//   [ roll_rate, thrust | radar (K+1) | jammer (K+2, fighters) | attack (N+1, fighters) ]
// Raw actor outputs are pre-activations: tanh gives the continuous commands, the
// discrete blocks are logits. The action VECTOR stored in replay and fed to the
// critics holds tanh(x) (+ exploration noise, clamped to [-1, 1]) and the one-hot
// of the chosen discrete entry (straight-through Gumbel-softmax, public MADDPG
// code's SoftCategoricalPd with the environment taking the argmax).
#pragma once
#include <array>

#include "sim/world/action.h"
#include "sim/world/random.h"
#include "sim/world/types.h"

namespace skyisle::rl {

struct HeadBlock {
  int offset = 0;
  int size = 0;  // 0 = head absent (recon have no jammer/attack)
};

struct HeadLayout {
  int continuous = 2;                 // columns [0, 2): roll_rate, thrust
  HeadBlock radar, jammer, attack;    // discrete heads after the continuous ones
  int size = 0;                       // total floats per row
  // Discrete heads in layout order; num_discrete of them are present.
  std::array<HeadBlock, 3> discrete{};
  int num_discrete = 0;
};

// Radar for every unit; jammer (when jammer_choices > 0) and attack for fighters.
HeadLayout make_head_layout(const sim::ActionLayout& a, sim::UavType type);

// Deterministic policy output (evaluation): tanh, then one-hot of each argmax.
void deterministic_action(const HeadLayout& h, const float* raw, float* action_vec);

// Exploration (training rollouts): tanh + N(0, noise_std) clamped to [-1, 1]; each
// discrete head draws a Gumbel-softmax sample at `temperature` and takes its
// argmax (= a categorical sample), replaced by a uniform choice with probability
// explore_random. Uses only `rng`, in a fixed order (determinism).
void exploratory_action(const HeadLayout& h, const float* raw, float noise_std, float temperature,
                        float explore_random, sim::Rng& rng, float* action_vec);

// Action vector -> environment command (argmax of each discrete block).
sim::UavAction to_uav_action(const HeadLayout& h, const float* action_vec);
// Environment command -> action vector (behaviour-cloning target; one-hot blocks).
// Out-of-range discrete indices are clamped into the head.
void from_uav_action(const HeadLayout& h, const sim::UavAction& a, float* action_vec);

}  // namespace skyisle::rl
