// rl/entity_net.h — entity-based actor and critic whose parameters do not depend
// on the number of units (docs/training.md "Entity networks"). Each friend, ally
// and enemy slot of an observation goes through an encoder shared by all slots of
// its kind, and the encodings are mean-pooled over the slots that are present
// (mean-field pooling, Yang et al. 2018 "Mean Field Multi-Agent Reinforcement
// Learning"); the attack head scores each enemy slot from its own encoding
// (a pointer head), so it has one logit per enemy whatever their number. The same
// tensors therefore fly a unit at 5 v 5 and at 50 v 50: MADDPG shares one set per
// unit type across the team (rl/maddpg.h "Entity networks").
//
// Notation (per row; W = entity_width, H = hidden; ReLU after every encoder and
// hidden layer; masked mean over slots: sum(m_k u_k) / max(1, sum m_k)):
//
// EntityActor, input one unit's observation (sim/world/observation.cpp index map):
//   s      = [own block | objective block]
//   h      = ReLU(W_self s + b_self)                                   [H]
//   u_f    = ReLU(W_friend x_f + b_friend), m_f = x_f[0] (alive)       [W] per friend slot
//   v_e    = ReLU(W_enemy x_e + b_enemy),   m_e = 1 if any float of x_e is non-zero   [W]
//   z0     = [h | mean_f u_f | mean_e v_e]                              [H + 2W]
//   z      = ReLU(W_t1 ReLU(W_t0 z0 + b_t0) + b_t1)                     [H]
//   fixed  = W_head z + b_head   = [continuous | radar | jammer | attack "none"]
//            (recon: [continuous | radar]; no jammer, attack or pointer tensors)
//   g      = W_query z + b_query                                       [W]
//   attack logit of enemy slot e = w_ptr . ReLU(v_e + g) + b_ptr        (fighters)
//   output row = rl/env_adapter.h layout: [continuous | radar | jammer | none, e_0 .. e_{E-1}]
//
// EntityCritic, agent i's Q_i over the joint critic row [o_1..o_N | x | a_1..a_N]
// (rl/maddpg.h; the critic-only block x is not read):
//   a_fix  = a_i without its per-enemy attack entries: [continuous | radar | jammer | none]
//   h      = ReLU(W_self [own_i | objective_i | a_fix] + b_self)               [H]
//   y_j    = [own_j zero-padded to ally_own | recon flag | continuous_j | radar_j |
//             jammer_j (zeros for recon) | 1 - none_j (0 for recon)]    for every ally j != i
//   u_j    = ReLU(W_ally y_j + b_ally), m_j = own_j[0] (alive)                 [W]
//   v_e    = ReLU(W_enemy x_e + b_enemy) over o_i's enemy slots, m_e as above  [W]
//   t      = sum_e a_i[attack e] v_e      (the encoding of the enemy i attacks; 0 for recon)
//   z0     = [h | mean_j u_j | mean_e v_e | t]                                 [H + 3W]
//   Q      = w_out ReLU(W_t1 ReLU(W_t0 z0 + b_t0) + b_t1) + b_out
// The actor update needs dQ/d(a_i): input_grad_range over exactly agent i's
// action columns (through h's input and through t); no other input gradient.
//
// Tensor names (in this order; weights [out][in] row-major as in rl/mlp.h):
//   actor : self, friend, enemy, trunk0, trunk1, head, [query, pointer]  .weight / .bias
//   critic: self, ally, enemy, trunk0, trunk1, out                       .weight / .bias
// Masks are read from the input (data), so they carry no gradient.
// Not thread-safe per object (workspace); distinct objects are independent.
#pragma once
#include <vector>

#include "rl/env_adapter.h"
#include "rl/flat_params_network.h"

namespace skyisle::rl {

// Where the slots of one unit's observation are (sim::ObservationLayout's offsets).
struct EntitySlots {
  int own = 0, own_size = 0;
  int friends = 0, friend_stride = 0, friend_count = 0;
  int enemies = 0, enemy_stride = 0, enemy_count = 0;
  int objective = 0, objective_size = 0;
  int size = 0;  // floats of the observation
};

struct EntityActorShape {
  EntitySlots obs;
  HeadLayout heads;       // heads.attack.size == obs.enemy_count + 1 when present
  int hidden = 64;        // H
  int width = 32;         // W, the slot encoders' width
};

// max_batch, workspace_floats, tensors, params, grads and init (Glorot uniform
// weights, zero biases, tensor by tensor as rl/mlp.h): rl/flat_params_network.h.
class EntityActor final : public FlatParamsNetwork {
 public:
  EntityActor() = default;
  // Throws std::invalid_argument for inconsistent shapes (sizes that do not add up,
  // an attack head whose size is not enemy_count + 1, non-positive widths).
  // forward_only: no backward buffers (a target network); backward throws std::logic_error.
  EntityActor(const EntityActorShape& shape, int max_batch, bool forward_only = false);
  const EntityActorShape& shape() const { return shape_; }

  int in() const override { return shape_.obs.size; }
  int out() const override { return shape_.heads.size; }
  const float* forward(const float* x, int batch) override;            // copies x
  const float* forward_in_place(const float* x, int batch) override;
  // need_input_grad must be false (an actor's input is data): std::logic_error otherwise.
  const float* backward(const float* dout, int batch, bool accumulate_param_grads = true,
                        bool need_input_grad = true) override;
  // Not supported: throws std::invalid_argument.
  const float* input_grad_range(const float* dout, int batch, int begin, int count) override;

 private:
  EntityActorShape shape_;
  bool forward_only_ = false;
  // Workspace, sized for B = max_batch at construction (F friends, E enemies).
  // Forward activations, then the buffers only backward uses.
  struct Workspace {
    AlignedFloats s;      // [B][own + objective]
    AlignedFloats xf;     // [B*F][friend_stride]
    AlignedFloats xe;     // [B*E][enemy_stride]
    AlignedFloats mf;     // [B*F] friend shares m_f / max(1, sum m)
    AlignedFloats me;     // [B*E] enemy shares
    AlignedFloats invf;   // [B] 1 / max(1, friends present)
    AlignedFloats inve;   // [B]
    AlignedFloats uf;     // [B*F][W] friend encodings
    AlignedFloats ue;     // [B*E][W] enemy encodings v_e
    AlignedFloats z0;     // [B][H + 2W]
    AlignedFloats a1;     // [B][H]
    AlignedFloats z;      // [B][H]
    AlignedFloats g;      // [B][W] pointer query
    AlignedFloats re;     // [E][W] ReLU(v_e + g) of one row (recomputed in backward)
    AlignedFloats out;    // [B][out]
    AlignedFloats dout;   // [B][out] aligned copy of dout
    AlignedFloats dg;     // [B][W]
    AlignedFloats dz;     // [B][H]
    AlignedFloats da1;    // [B][H]
    AlignedFloats dz0;    // [B][H + 2W]
    AlignedFloats dslot;  // [B*max(E,F)][W] encoder deltas, enemies then friends
  } ws_;
};

// One ally of agent i in the joint critic row.
struct EntityAlly {
  int obs_offset = 0;     // of the ally's observation in the row
  int own_size = 0;       // its own block (at the start of its observation)
  bool recon = false;
  int act_offset = 0;     // of its action vector in the row
  HeadLayout heads;
};

struct EntityCriticShape {
  int row = 0;                 // D, floats of the joint critic row
  int obs_offset = 0;          // agent i's observation in the row
  EntitySlots obs;             // agent i's observation layout
  int act_offset = 0;          // agent i's action vector in the row
  HeadLayout heads;            // agent i's heads
  std::vector<EntityAlly> allies;  // every other learning unit of the team
  int ally_own = 15;           // own-block width of the ally encoder (the widest type's)
  int radar_choices = 0;       // K + 1, of every ally's radar head
  int jammer_choices = 0;      // K + 2, the ally encoder's jammer columns
  int hidden = 64;             // H
  int width = 32;              // W
};

class EntityCritic final : public FlatParamsNetwork {
 public:
  EntityCritic() = default;
  // Throws std::invalid_argument for inconsistent shapes (offsets outside the row,
  // an ally whose radar or jammer head does not match, ...).
  // forward_only: as for EntityActor.
  EntityCritic(const EntityCriticShape& shape, int max_batch, bool forward_only = false);
  const EntityCriticShape& shape() const { return shape_; }

  int in() const override { return shape_.row; }
  int out() const override { return 1; }
  // Both read x in place (the row is wide; the critic keeps only what it derives).
  const float* forward(const float* x, int batch) override;
  const float* forward_in_place(const float* x, int batch) override;
  // The same with agent i's action read from own_action [batch][heads.size]
  // instead of the row (the actor loss: Q_i(o, a_1..mu_i(o_i)..a_N) without a
  // copy of the wide row); backward and input_grad_range then refer to it.
  const float* forward_with_action(const float* x, const float* own_action, int batch);
  // need_input_grad must be false: std::logic_error otherwise.
  const float* backward(const float* dout, int batch, bool accumulate_param_grads = true,
                        bool need_input_grad = true) override;
  // Only [act_offset, act_offset + heads.size): dQ/d(a_i). Other ranges throw
  // std::invalid_argument.
  const float* input_grad_range(const float* dout, int batch, int begin, int count) override;

 private:
  const float* forward_impl(const float* x, const float* own_action, int batch);
  // Q's backward from dQ [B] to dz0; the out and trunk parameter gradients only
  // when param_grads (input_grad_range leaves grads() untouched).
  void trunk_backward(const float* dout, int B, bool param_grads);
  EntityCriticShape shape_;
  bool forward_only_ = false;
  // Workspace, sized for B = max_batch at construction (J allies, E enemies).
  // Forward activations, then the buffers only backward uses.
  struct Workspace {
    AlignedFloats sc;     // [B][own + objective + a_fix]
    AlignedFloats y;      // [B*J][ally input]
    AlignedFloats mj;     // [B*J] ally shares m_j / max(1, sum m)
    AlignedFloats invj;   // [B]
    AlignedFloats xe;     // [B*E][enemy_stride]
    AlignedFloats me;     // [B*E] enemy shares
    AlignedFloats inve;   // [B]
    AlignedFloats att;    // [B][E] a_i's per-enemy attack entries
    AlignedFloats uj;     // [B*J][W]
    AlignedFloats ue;     // [B*E][W]
    AlignedFloats z0;     // [B][H + 3W]
    AlignedFloats a1;     // [B][H]
    AlignedFloats a2;     // [B][H]
    AlignedFloats q;      // [B]
    AlignedFloats dq;     // [B]
    AlignedFloats da2;    // [B][H]
    AlignedFloats da1;    // [B][H]
    AlignedFloats dz0;    // [B][H + 3W]
    AlignedFloats dslot;  // [B*max(J,E)][W]
    AlignedFloats gout;   // [B][heads.size] dQ/d(a_i)
  } ws_;
};

}  // namespace skyisle::rl
