// rl/entity_net.cpp — forward/backward of the entity actor and critic (the math is
// rl/entity_net.h's header comment).
//
// Conventions are rl/mlp.cpp's: a row-major [N][features] buffer is seen as a
// column-major [features x N] Eigen map, a weight stored [out][in] row-major as a
// column-major [in x out] map Wc, so a layer is Y = Wc^T X + b and its backward is
//   dWc += X D^T,  db += rowsum(D),  dX = Wc D.
// Each slot encoder runs over the B*slots slots of its kind as ONE GEMM. The slots
// of one observation are contiguous but consecutive rows are not, so forward first
// gathers them into a contiguous [B*slots][stride] buffer; that copy is what the
// backward's weight gradient needs anyway, and it makes every GEMM operand a
// 64-byte aligned workspace buffer whatever the caller's pointer, so results do
// not depend on where the caller's rows live (rl/aligned_allocator.h).
// Masked means skip absent slots instead of multiplying them by 0: the sum over
// the present slots is then computed in the same order whatever the number of
// empty slots, so a 50 v 50 network reproduces the 5 v 5 one on the same units.
#include "rl/entity_net.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <iterator>
#include <stdexcept>
#include <string>

namespace skyisle::rl {
namespace {

using MatMap = Eigen::Map<Eigen::MatrixXf>;
using CMatMap = Eigen::Map<const Eigen::MatrixXf>;
using VecMap = Eigen::Map<Eigen::VectorXf>;
using CVecMap = Eigen::Map<const Eigen::VectorXf>;

std::string str(long long v) { return std::to_string(v); }

[[noreturn]] void fail(const std::string& who, const std::string& what) {
  throw std::invalid_argument(who + ": " + what);
}

void check_batch(const char* who, int batch, int max_batch) {
  if (batch <= 0 || batch > max_batch)
    throw std::invalid_argument(std::string(who) + ": batch " + str(batch) + " outside [1, " + str(max_batch) + "]");
}

void check_backward_batch(const char* who, int batch, int last_batch) {
  if (batch != last_batch)
    throw std::invalid_argument(std::string(who) + ": batch " + str(batch) + " differs from the last forward (" +
                                str(last_batch) + ")");
}

// The observation's blocks must add up to its size and tile it (sim/world/observation.cpp
// index map); the strides must be positive because every encoder exists whatever
// the counts (parameters do not depend on the number of units).
void validate_slots(const std::string& who, const EntitySlots& s) {
  if (s.own_size <= 0) fail(who, "own_size must be positive, got " + str(s.own_size));
  if (s.friend_stride <= 0) fail(who, "friend_stride must be positive (the friend encoder exists without friends), got " +
                                          str(s.friend_stride));
  if (s.enemy_stride <= 0) fail(who, "enemy_stride must be positive, got " + str(s.enemy_stride));
  if (s.friend_count < 0 || s.enemy_count < 0 || s.objective_size < 0)
    fail(who, "friend_count, enemy_count and objective_size must be >= 0");
  const long long fr = (long long)s.friend_stride * s.friend_count, en = (long long)s.enemy_stride * s.enemy_count;
  const long long total = s.own_size + fr + en + s.objective_size;
  if (total != s.size)
    fail(who, "observation size " + str(s.size) + " != own " + str(s.own_size) + " + friends " + str(s.friend_count) +
                  "x" + str(s.friend_stride) + " + enemies " + str(s.enemy_count) + "x" + str(s.enemy_stride) +
                  " + objective " + str(s.objective_size) + " = " + str(total));
  struct Block {
    const char* name;
    long long begin, len;
  };
  Block blocks[4] = {{"own", s.own, s.own_size}, {"friends", s.friends, fr}, {"enemies", s.enemies, en},
                     {"objective", s.objective, s.objective_size}};
  for (const Block& b : blocks)
    if (b.len > 0 && (b.begin < 0 || b.begin + b.len > s.size))
      fail(who, std::string(b.name) + " block [" + str(b.begin) + ", " + str(b.begin + b.len) +
                    ") outside the observation [0, " + str(s.size) + ")");
  std::sort(std::begin(blocks), std::end(blocks), [](const Block& a, const Block& b) { return a.begin < b.begin; });
  long long end = 0;
  const char* prev = "";
  for (const Block& b : blocks) {
    if (b.len == 0) continue;
    if (b.begin < end) fail(who, std::string(b.name) + " block overlaps the " + prev + " block");
    end = b.begin + b.len;
    prev = b.name;
  }
}

// rl/env_adapter.h layout: [continuous | radar | jammer | attack], present blocks
// contiguous in that order. The actor's fixed head then covers columns [0, P) with
// the attack "none" at column P-1 = attack.offset, and the per-enemy logits follow.
void validate_heads(const std::string& who, const HeadLayout& h, int attack_size /* -1: any */) {
  if (h.continuous < 0) fail(who, "negative continuous head size");
  int end = h.continuous;
  auto block = [&](const HeadBlock& b, const char* name) {
    if (b.size < 0) fail(who, std::string(name) + " head has negative size");
    if (b.size == 0) return;
    if (b.offset != end)
      fail(who, std::string(name) + " head at offset " + str(b.offset) + ", expected " + str(end) +
                    " (layout continuous | radar | jammer | attack)");
    end += b.size;
  };
  block(h.radar, "radar");
  block(h.jammer, "jammer");
  block(h.attack, "attack");
  if (h.size != end) fail(who, "head size " + str(h.size) + " != sum of the blocks " + str(end));
  if (attack_size >= 0 && h.attack.size > 0 && h.attack.size != attack_size)
    fail(who, "attack head size " + str(h.attack.size) + " != enemy_count + 1 = " + str(attack_size));
}

// Rows of the actor's fixed head: [continuous | radar | jammer | none].
int fixed_size(const HeadLayout& h) {
  return h.continuous + h.radar.size + h.jammer.size + (h.attack.size > 0 ? 1 : 0);
}

// Element-wise kernels over every slot encoding (B*slots columns of W floats), in
// Eigen's packet primitives (AVX2 or SSE2 alike): Eigen 3.4 vectorises neither the
// broadcast (m.colwise() + b).cwiseMax(0) nor select(), and per-column Eigen maps
// pay an alignment peel and a call per 32 floats. Same operations in the same order
// as the scalar expressions, so results depend only on the inputs and shapes.
using Packet = Eigen::internal::packet_traits<float>::type;
constexpr int kLanes = Eigen::internal::packet_traits<float>::size;

// dst column c = ReLU(src column c + b) for n columns of `rows` floats, ld apart.
void add_bias_relu(const float* src, const float* b, float* dst, int rows, int n, int ld) {
  namespace ei = Eigen::internal;
  const Packet zero = ei::pset1<Packet>(0.0f);
  for (int c = 0; c < n; ++c) {
    const float* x = src + size_t(c) * ld;
    float* y = dst + size_t(c) * ld;
    int i = 0;
    if constexpr (kLanes > 1)
      for (; i + kLanes <= rows; i += kLanes)
        ei::pstoreu(y + i, ei::pmax(ei::padd(ei::ploadu<Packet>(x + i), ei::ploadu<Packet>(b + i)), zero));
    for (; i < rows; ++i) y[i] = std::max(x[i] + b[i], 0.0f);
  }
}

// acc[0, n) += x[0, n).
inline void add_to(float* acc, const float* x, int n) {
  namespace ei = Eigen::internal;
  int i = 0;
  if constexpr (kLanes > 1)
    for (; i + kLanes <= n; i += kLanes)
      ei::pstoreu(acc + i, ei::padd(ei::ploadu<Packet>(acc + i), ei::ploadu<Packet>(x + i)));
  for (; i < n; ++i) acc[i] += x[i];
}

// Y [out x n] (columns ld apart, ld >= out) = ReLU(Wc^T X + b) for X [in x n]: one
// shared encoder over n slots, or a hidden layer over n rows.
void dense_relu(const float* w, const float* b, const float* x, int in, int out, int n, float* y, int ld) {
  if (n == 0) return;  // no slots of this kind (the encoder still exists)
  CMatMap Wc(w, in, out);
  CMatMap X(x, in, n);
  Eigen::Map<Eigen::MatrixXf, 0, Eigen::OuterStride<>> Y(y, out, n, Eigen::OuterStride<>(ld));
  Y.noalias() = Wc.transpose() * X;
  add_bias_relu(y, b, y, out, n, ld);
}

// 0/1 masks [B][K] -> each slot's share of its row's masked mean, m_k / max(1, sum m)
// (the pool's derivative, used by the backward's outer products), and inv[b] =
// 1 / max(1, sum m).
void masks_to_shares(float* m, float* inv, int K, int B) {
  for (int b = 0; b < B; ++b) {
    float* mb = m + size_t(b) * K;
    const int n = int(std::count(mb, mb + K, 1.0f));
    inv[b] = 1.0f / float(std::max(1, n));
    for (int k = 0; k < K; ++k) mb[k] *= inv[b];
  }
}

// dst column b (W floats at dst + b*ld) = inv[b] * sum of the present slots' U[:, b*K+k].
// Absent slots are skipped, not added as 0 * u, so the sum runs in the same order
// whatever the number of empty slots.
void masked_mean(const float* u, const float* share, const float* inv, int W, int K, int B, float* dst, int ld) {
  for (int b = 0; b < B; ++b) {
    float* acc = dst + size_t(b) * ld;
    std::fill_n(acc, W, 0.0f);
    for (int k = 0; k < K; ++k)
      if (share[size_t(b) * K + k] != 0.0f) add_to(acc, u + (size_t(b) * K + k) * W, W);
    for (int i = 0; i < W; ++i) acc[i] *= inv[b];
  }
}

// Enemy mask: m_e = 1 if any float of the slot is non-zero (unseen enemies with a
// passive bearing are present).
void enemy_masks(const float* xe, int stride, int E, int B, float* mask) {
  for (size_t c = 0; c < size_t(B) * E; ++c) {
    const float* s = xe + c * stride;
    mask[c] = std::any_of(s, s + stride, [](float v) { return v != 0.0f; }) ? 1.0f : 0.0f;
  }
}

// d[i] = u[i] > 0 ? a[i] : 0 for a post-ReLU u (u > 0 <=> the unit was active); a may
// be d. The mask's AND gives exactly a or +0, the scalar select's bits.
void relu_grad(const float* u, const float* a, float* d, size_t n) {
  namespace ei = Eigen::internal;
  size_t i = 0;
  if constexpr (kLanes > 1) {
    const Packet zero = ei::pset1<Packet>(0.0f);
    for (; i + kLanes <= n; i += kLanes)
      ei::pstoreu(d + i, ei::pand(ei::pcmp_lt(zero, ei::ploadu<Packet>(u + i)), ei::ploadu<Packet>(a + i)));
  }
  for (; i < n; ++i) d[i] = u[i] > 0.0f ? a[i] : 0.0f;
}

// The same over the first `rows` of each of n columns of a column-major buffer (ld apart).
void relu_grad_rows(const float* u, float* d, int rows, int n, int ld) {
  for (int c = 0; c < n; ++c) relu_grad(u + size_t(c) * ld, d + size_t(c) * ld, d + size_t(c) * ld, size_t(rows));
}

// Parameter gradients of Y = Wc^T X + b given D = dL/dY (after the ReLU mask).
template <typename D>
void dense_param_grad(float* dw, float* db, const float* x, int in, int out, int n, const D& d) {
  MatMap dW(dw, in, out);
  VecMap dbias(db, out);
  CMatMap X(x, in, n);
  dW.noalias() += X * d.transpose();
  dbias.noalias() += d.rowwise().sum();
}

// Tensor indices (rl/entity_net.h order; weight 2k, bias 2k+1).
// Both networks start with the same five: the self encoder, the encoder of the
// first pool (friends | allies), the enemy encoder and the two trunk layers.
enum SharedTensor : int { kSelf, kPool, kEnemy, kTrunk0, kTrunk1 };
enum ActorTensor : int { kASelf = kSelf, kAFriend = kPool, kAEnemy = kEnemy, kATrunk0 = kTrunk0,
                         kATrunk1 = kTrunk1, kAHead, kAQuery, kAPointer };
enum CriticTensor : int { kCSelf = kSelf, kCAlly = kPool, kCEnemy = kEnemy, kCTrunk0 = kTrunk0,
                          kCTrunk1 = kTrunk1, kCOut };

// One kind of slot of a batch, gathered: B*K slots of `in` floats, their 0/1
// masks (turned into shares m_k / max(1, sum m) in place), the rows' 1 / max(1,
// sum m), and the encodings [B*K][W].
struct PooledSlots {
  const float* x;
  int in, K;
  float* share;
  float* inv;
  float* u;
};

// z0 rows [0, H) = h = ReLU(W_self s + b_self), rows [H, H + W) the masked mean of
// the first pool's encodings, rows [H + W, H + 2W) that of the enemies' (whose
// masks are computed here: present = any non-zero float). z0 is [B][Z0w].
void encode_and_pool(const FlatParamsNetwork& net, int B, int H, int W, const float* s, int S,
                     const PooledSlots& pool, const PooledSlots& enemies, float* z0, int Z0w) {
  masks_to_shares(pool.share, pool.inv, pool.K, B);
  enemy_masks(enemies.x, enemies.in, enemies.K, B, enemies.share);
  masks_to_shares(enemies.share, enemies.inv, enemies.K, B);
  dense_relu(net.weight(kSelf), net.bias(kSelf), s, S, H, B, z0, Z0w);
  dense_relu(net.weight(kPool), net.bias(kPool), pool.x, pool.in, W, B * pool.K, pool.u, W);
  dense_relu(net.weight(kEnemy), net.bias(kEnemy), enemies.x, enemies.in, W, B * enemies.K, enemies.u, W);
  masked_mean(pool.u, pool.share, pool.inv, W, pool.K, B, z0 + H, Z0w);
  masked_mean(enemies.u, enemies.share, enemies.inv, W, enemies.K, B, z0 + H + W, Z0w);
}

// The first pool's encoder gradients from dz0 [Z0w x B]: through the mean
// (rows [H, H + W)) and the encodings' ReLU; dslot [B*K][W] is scratch.
void pool_param_grad(FlatParamsNetwork& net, int B, int H, int W, const PooledSlots& pool, const float* dz0,
                     int Z0w, float* dslot) {
  if (pool.K == 0) return;
  CMatMap d(dz0, Z0w, B);
  for (int b = 0; b < B; ++b)
    MatMap(dslot + size_t(b) * pool.K * W, W, pool.K).noalias() =
        d.col(b).segment(H, W) * CVecMap(pool.share + size_t(b) * pool.K, pool.K).transpose();
  relu_grad(pool.u, dslot, dslot, size_t(B) * pool.K * W);
  dense_param_grad(net.weight_grad(kPool), net.bias_grad(kPool), pool.x, pool.in, W, B * pool.K,
                   CMatMap(dslot, W, B * pool.K));
}

// What the actor and the critic check alike: agent i's observation slots and
// heads, positive widths and batch.
void validate_network(const std::string& who, const EntitySlots& o, const HeadLayout& heads, int hidden, int width,
                      int max_batch) {
  validate_slots(who, o);
  validate_heads(who, heads, o.enemy_count + 1);
  if (hidden <= 0 || width <= 0)
    fail(who, "hidden " + str(hidden) + " and width " + str(width) + " must be positive");
  if (max_batch <= 0) fail(who, "max_batch must be positive, got " + str(max_batch));
}

int ally_input_width(const EntityCriticShape& s) {
  return s.ally_own + 1 + s.heads.continuous + s.radar_choices + s.jammer_choices + 1;
}

}  // namespace

// ---------------------------------------------------------------------------
// EntityActor

EntityActor::EntityActor(const EntityActorShape& shape, int max_batch, bool forward_only)
    : FlatParamsNetwork(max_batch), shape_(shape), forward_only_(forward_only) {
  validate_network("EntityActor", shape.obs, shape.heads, shape.hidden, shape.width, max_batch);
  const EntitySlots& o = shape.obs;
  const int H = shape.hidden, W = shape.width, F = o.friend_count, E = o.enemy_count;
  const int S = o.own_size + o.objective_size, P = fixed_size(shape.heads);
  const bool attack = shape.heads.attack.size > 0;
  add_linear("self", H, S);
  add_linear("friend", W, o.friend_stride);
  add_linear("enemy", W, o.enemy_stride);
  add_linear("trunk0", H, H + 2 * W);
  add_linear("trunk1", H, H);
  add_linear("head", P, H);
  if (attack) {
    add_linear("query", W, H);
    add_linear("pointer", 1, W);
  }
  allocate_params();
  const size_t MB = size_t(max_batch);
  // A target network only runs forward: no backward buffers.
  allocate_workspace({{&ws_.s, MB * S, false},
                      {&ws_.xf, MB * F * o.friend_stride, false},
                      {&ws_.xe, MB * E * o.enemy_stride, false},
                      {&ws_.mf, MB * F, false},
                      {&ws_.me, MB * E, false},
                      {&ws_.invf, MB, false},
                      {&ws_.inve, MB, false},
                      {&ws_.uf, MB * F * W, false},
                      {&ws_.ue, MB * E * W, false},
                      {&ws_.z0, MB * (H + 2 * W), false},
                      {&ws_.a1, MB * H, false},
                      {&ws_.z, MB * H, false},
                      {&ws_.g, attack ? MB * W : 0, false},
                      {&ws_.re, attack ? size_t(E) * W : 0, false},
                      {&ws_.out, MB * out(), false},
                      {&ws_.dout, MB * out(), true},
                      {&ws_.dg, attack ? MB * W : 0, true},
                      {&ws_.dz, MB * H, true},
                      {&ws_.da1, MB * H, true},
                      {&ws_.dz0, MB * (H + 2 * W), true},
                      {&ws_.dslot, MB * size_t(std::max(E, F)) * W, true}},
                     forward_only);
}

// The actor gathers every slot it reads into its workspace (see the file comment),
// so forward and forward_in_place are the same and neither keeps the caller's x.
const float* EntityActor::forward(const float* x, int batch) { return forward_in_place(x, batch); }

const float* EntityActor::forward_in_place(const float* x, int batch) {
  check_batch("EntityActor::forward", batch, max_batch_);
  const EntitySlots& o = shape_.obs;
  const int B = batch, H = shape_.hidden, W = shape_.width, F = o.friend_count, E = o.enemy_count;
  const int fs = o.friend_stride, es = o.enemy_stride, S = o.own_size + o.objective_size;
  const int P = fixed_size(shape_.heads), Z0w = H + 2 * W, OUT = out();
  const bool attack = shape_.heads.attack.size > 0;
  float* s = ws_.s.data();
  float* xf = ws_.xf.data();
  float* xe = ws_.xe.data();
  float* mf = ws_.mf.data();
  float* invf = ws_.invf.data();

  for (int b = 0; b < B; ++b) {
    const float* r = x + size_t(b) * o.size;
    std::copy_n(r + o.own, o.own_size, s + size_t(b) * S);
    std::copy_n(r + o.objective, o.objective_size, s + size_t(b) * S + o.own_size);
    std::copy_n(r + o.friends, size_t(F) * fs, xf + size_t(b) * F * fs);
    std::copy_n(r + o.enemies, size_t(E) * es, xe + size_t(b) * E * es);
    for (int f = 0; f < F; ++f)  // friend +0 alive
      mf[size_t(b) * F + f] = xf[(size_t(b) * F + f) * fs] != 0.0f ? 1.0f : 0.0f;
  }
  MatMap z0(ws_.z0.data(), Z0w, B);
  const float* ue = ws_.ue.data();
  encode_and_pool(*this, B, H, W, s, S, {xf, fs, F, mf, invf, ws_.uf.data()},
                  {xe, es, E, ws_.me.data(), ws_.inve.data(), ws_.ue.data()}, z0.data(), Z0w);

  MatMap a1(ws_.a1.data(), H, B), z(ws_.z.data(), H, B);
  dense_relu(weight(kATrunk0), bias(kATrunk0), z0.data(), Z0w, H, B, a1.data(), H);
  dense_relu(weight(kATrunk1), bias(kATrunk1), a1.data(), H, H, B, z.data(), H);

  // Fixed head straight into the output rows: its P rows are columns [0, P) of the
  // layout, "none" last (validate_heads).
  MatMap y(ws_.out.data(), OUT, B);
  y.topRows(P).noalias() = CMatMap(weight(kAHead), H, P).transpose() * z;
  y.topRows(P).colwise() += CVecMap(bias(kAHead), P);

  if (attack && E > 0) {
    // Pointer head: logit_e = w_ptr . ReLU(v_e + g) + b_ptr, one GEMV per row.
    MatMap g(ws_.g.data(), W, B);
    g.noalias() = CMatMap(weight(kAQuery), H, W).transpose() * z;
    g.colwise() += CVecMap(bias(kAQuery), W);
    CVecMap wptr(weight(kAPointer), W);
    const float bptr = *bias(kAPointer);
    MatMap re(ws_.re.data(), W, E);
    for (int b = 0; b < B; ++b) {
      add_bias_relu(ue + size_t(b) * E * W, g.col(b).data(), re.data(), W, E, W);
      VecMap logits(ws_.out.data() + size_t(b) * OUT + P, E);
      logits.noalias() = re.transpose() * wptr;
      logits.array() += bptr;
    }
  }
  last_batch_ = B;
  return ws_.out.data();
}

const float* EntityActor::backward(const float* dout, int batch, bool accumulate_param_grads,
                                   bool need_input_grad) {
  if (need_input_grad)
    throw std::logic_error("EntityActor::backward: an actor's input is data; no input gradient (pass need_input_grad=false)");
  if (forward_only_) throw std::logic_error("EntityActor::backward: a forward-only network");
  check_backward_batch("EntityActor::backward", batch, last_batch_);
  if (!accumulate_param_grads) return nullptr;  // nothing else to compute
  const EntitySlots& o = shape_.obs;
  const int B = batch, H = shape_.hidden, W = shape_.width, F = o.friend_count, E = o.enemy_count;
  const int fs = o.friend_stride, es = o.enemy_stride, S = o.own_size + o.objective_size;
  const int P = fixed_size(shape_.heads), Z0w = H + 2 * W, OUT = out();
  const bool attack = shape_.heads.attack.size > 0;

  // Aligned copy of dout (rl/mlp.cpp: reductions must not depend on the caller's address).
  std::memcpy(ws_.dout.data(), dout, sizeof(float) * size_t(OUT) * B);
  MatMap d(ws_.dout.data(), OUT, B);
  CMatMap z(ws_.z.data(), H, B), a1(ws_.a1.data(), H, B), z0(ws_.z0.data(), Z0w, B);
  const float* ue = ws_.ue.data();
  float* dslot = ws_.dslot.data();

  MatMap dz(ws_.dz.data(), H, B);
  dz.noalias() = CMatMap(weight(kAHead), H, P) * d.topRows(P);
  dense_param_grad(weight_grad(kAHead), bias_grad(kAHead), z.data(), H, P, B, d.topRows(P));

  if (attack && E > 0) {
    // Pointer: r_e = ReLU(v_e + g) is recomputed per row (cheaper than keeping
    // B*E*W floats); dv_e (attack part) = dg part = [r_e > 0] w_ptr dlogit_e.
    CMatMap g(ws_.g.data(), W, B);
    CVecMap wptr(weight(kAPointer), W);
    VecMap dwptr(weight_grad(kAPointer), W);
    float dbptr = 0.0f;
    MatMap re(ws_.re.data(), W, E);
    MatMap dg(ws_.dg.data(), W, B);
    for (int b = 0; b < B; ++b) {
      add_bias_relu(ue + size_t(b) * E * W, g.col(b).data(), re.data(), W, E, W);
      CVecMap dl(ws_.dout.data() + size_t(b) * OUT + P, E);
      dwptr.noalias() += re * dl;
      dbptr += dl.sum();
      MatMap ds(dslot + size_t(b) * E * W, W, E);
      ds.noalias() = wptr * dl.transpose();
      relu_grad(re.data(), ds.data(), ds.data(), size_t(W) * E);
      dg.col(b) = ds.rowwise().sum();
    }
    *bias_grad(kAPointer) += dbptr;
    dense_param_grad(weight_grad(kAQuery), bias_grad(kAQuery), z.data(), H, W, B, dg);
    dz.noalias() += CMatMap(weight(kAQuery), H, W) * dg;
  }

  // Trunk: z and a1 are post-ReLU, so > 0 <=> the unit was active.
  relu_grad(z.data(), dz.data(), dz.data(), size_t(H) * B);
  dense_param_grad(weight_grad(kATrunk1), bias_grad(kATrunk1), a1.data(), H, H, B, dz);
  MatMap da1(ws_.da1.data(), H, B);
  da1.noalias() = CMatMap(weight(kATrunk1), H, H) * dz;
  relu_grad(a1.data(), da1.data(), da1.data(), size_t(H) * B);
  dense_param_grad(weight_grad(kATrunk0), bias_grad(kATrunk0), z0.data(), Z0w, H, B, da1);
  MatMap dz0(ws_.dz0.data(), Z0w, B);
  dz0.noalias() = CMatMap(weight(kATrunk0), Z0w, H) * da1;

  // Self encoder.
  relu_grad_rows(z0.data(), dz0.data(), H, B, Z0w);
  dense_param_grad(weight_grad(kASelf), bias_grad(kASelf), ws_.s.data(), S, H, B, dz0.topRows(H));

  // Enemy encoder: dv_e = (m_e / n) dpool (+ the pointer's part already in dslot),
  // through v_e's ReLU; one outer product per row.
  if (E > 0) {
    const float* share = ws_.me.data();
    for (int b = 0; b < B; ++b) {
      MatMap ds(dslot + size_t(b) * E * W, W, E);
      CVecMap sh(share + size_t(b) * E, E);
      if (attack)
        ds.noalias() += dz0.col(b).segment(H + W, W) * sh.transpose();
      else
        ds.noalias() = dz0.col(b).segment(H + W, W) * sh.transpose();
    }
    relu_grad(ue, dslot, dslot, size_t(B) * E * W);
    dense_param_grad(weight_grad(kAEnemy), bias_grad(kAEnemy), ws_.xe.data(), es, W, B * E, CMatMap(dslot, W, B * E));
  }
  // Friend encoder (reuses the delta buffer).
  pool_param_grad(*this, B, H, W, {ws_.xf.data(), fs, F, ws_.mf.data(), ws_.invf.data(), ws_.uf.data()},
                  dz0.data(), Z0w, dslot);
  return nullptr;
}

const float* EntityActor::input_grad_range(const float*, int, int, int) {
  throw std::invalid_argument("EntityActor::input_grad_range: not supported (an actor's input is data)");
}

// ---------------------------------------------------------------------------
// EntityCritic

void EntityCritic::trunk_backward(const float* dout, int B, bool param_grads) {
  const int H = shape_.hidden, W = shape_.width, Z0w = H + 3 * W;
  std::memcpy(ws_.dq.data(), dout, sizeof(float) * size_t(B));
  CMatMap dq(ws_.dq.data(), 1, B);
  CMatMap a2(ws_.a2.data(), H, B), a1(ws_.a1.data(), H, B), z0(ws_.z0.data(), Z0w, B);
  if (param_grads) dense_param_grad(weight_grad(kCOut), bias_grad(kCOut), a2.data(), H, 1, B, dq);
  MatMap da2(ws_.da2.data(), H, B);
  da2.noalias() = CMatMap(weight(kCOut), H, 1) * dq;
  relu_grad(a2.data(), da2.data(), da2.data(), size_t(H) * B);
  if (param_grads) dense_param_grad(weight_grad(kCTrunk1), bias_grad(kCTrunk1), a1.data(), H, H, B, da2);
  MatMap da1(ws_.da1.data(), H, B);
  da1.noalias() = CMatMap(weight(kCTrunk1), H, H) * da2;
  relu_grad(a1.data(), da1.data(), da1.data(), size_t(H) * B);
  if (param_grads) dense_param_grad(weight_grad(kCTrunk0), bias_grad(kCTrunk0), z0.data(), Z0w, H, B, da1);
  MatMap dz0(ws_.dz0.data(), Z0w, B);
  dz0.noalias() = CMatMap(weight(kCTrunk0), Z0w, H) * da1;
  // dh: h = z0's first H rows is post-ReLU.
  relu_grad_rows(z0.data(), dz0.data(), H, B, Z0w);
}

EntityCritic::EntityCritic(const EntityCriticShape& shape, int max_batch, bool forward_only)
    : FlatParamsNetwork(max_batch), shape_(shape), forward_only_(forward_only) {
  const std::string who = "EntityCritic";
  const EntitySlots& o = shape.obs;
  validate_network(who, o, shape.heads, shape.hidden, shape.width, max_batch);
  if (shape.row <= 0) fail(who, "row must be positive, got " + str(shape.row));
  auto inside = [&](long long begin, long long len, const std::string& what) {
    if (begin < 0 || begin + len > shape.row)
      fail(who, what + " [" + str(begin) + ", " + str(begin + len) + ") outside the row [0, " + str(shape.row) + ")");
  };
  inside(shape.obs_offset, o.size, "agent's observation");
  inside(shape.act_offset, shape.heads.size, "agent's action");
  if (shape.ally_own <= 0) fail(who, "ally_own must be positive, got " + str(shape.ally_own));
  if (shape.radar_choices < 0 || shape.jammer_choices < 0) fail(who, "radar/jammer choices must be >= 0");
  for (size_t j = 0; j < shape.allies.size(); ++j) {
    const EntityAlly& al = shape.allies[j];
    const std::string aw = "ally " + str((long long)j);
    if (al.own_size <= 0 || al.own_size > shape.ally_own)
      fail(who, aw + ": own_size " + str(al.own_size) + " outside [1, ally_own = " + str(shape.ally_own) + "]");
    inside(al.obs_offset, al.own_size, aw + " own block");
    validate_heads(who + " " + aw, al.heads, -1);
    inside(al.act_offset, al.heads.size, aw + " action");
    if (al.heads.continuous != shape.heads.continuous)
      fail(who, aw + ": continuous head " + str(al.heads.continuous) + " != the agent's " + str(shape.heads.continuous));
    if (al.heads.radar.size != shape.radar_choices)
      fail(who, aw + ": radar head " + str(al.heads.radar.size) + " != radar_choices " + str(shape.radar_choices));
    if (al.heads.jammer.size != 0 && al.heads.jammer.size != shape.jammer_choices)
      fail(who, aw + ": jammer head " + str(al.heads.jammer.size) + " is neither 0 nor jammer_choices " +
                    str(shape.jammer_choices));
    if (al.recon && (al.heads.jammer.size != 0 || al.heads.attack.size != 0))
      fail(who, aw + ": a recon has no jammer or attack head");
  }
  const int H = shape.hidden, W = shape.width, J = int(shape.allies.size()), E = o.enemy_count;
  const int SC = o.own_size + o.objective_size + fixed_size(shape.heads), Ya = ally_input_width(shape);
  const bool attack = shape.heads.attack.size > 0;
  add_linear("self", H, SC);
  add_linear("ally", W, Ya);
  add_linear("enemy", W, o.enemy_stride);
  add_linear("trunk0", H, H + 3 * W);
  add_linear("trunk1", H, H);
  add_linear("out", 1, H);
  allocate_params();
  const size_t MB = size_t(max_batch);
  allocate_workspace({{&ws_.sc, MB * SC, false},
                      {&ws_.y, MB * J * Ya, false},
                      {&ws_.mj, MB * J, false},
                      {&ws_.invj, MB, false},
                      {&ws_.xe, MB * E * o.enemy_stride, false},
                      {&ws_.me, MB * E, false},
                      {&ws_.inve, MB, false},
                      {&ws_.att, attack ? MB * E : 0, false},
                      {&ws_.uj, MB * J * W, false},
                      {&ws_.ue, MB * E * W, false},
                      {&ws_.z0, MB * (H + 3 * W), false},
                      {&ws_.a1, MB * H, false},
                      {&ws_.a2, MB * H, false},
                      {&ws_.q, MB, false},
                      {&ws_.dq, MB, true},
                      {&ws_.da2, MB * H, true},
                      {&ws_.da1, MB * H, true},
                      {&ws_.dz0, MB * (H + 3 * W), true},
                      {&ws_.dslot, MB * size_t(std::max(J, E)) * W, true},
                      {&ws_.gout, MB * shape.heads.size, true}},
                     forward_only);
}

// Everything the critic reads is gathered into its workspace, so x need not
// outlive the call and both entry points are the same.
const float* EntityCritic::forward(const float* x, int batch) { return forward_in_place(x, batch); }

const float* EntityCritic::forward_in_place(const float* x, int batch) { return forward_impl(x, nullptr, batch); }

const float* EntityCritic::forward_with_action(const float* x, const float* own_action, int batch) {
  if (!own_action) throw std::invalid_argument("EntityCritic::forward_with_action: own_action is null");
  return forward_impl(x, own_action, batch);
}

const float* EntityCritic::forward_impl(const float* x, const float* own_action, int batch) {
  check_batch("EntityCritic::forward", batch, max_batch_);
  const EntityCriticShape& sh = shape_;
  const EntitySlots& o = sh.obs;
  const HeadLayout& hd = sh.heads;
  const int B = batch, H = sh.hidden, W = sh.width, J = int(sh.allies.size()), E = o.enemy_count;
  const int es = o.enemy_stride, P = fixed_size(hd), SC = o.own_size + o.objective_size + P;
  const int Ya = ally_input_width(sh), Z0w = H + 3 * W, C = hd.continuous;
  const bool attack = hd.attack.size > 0;
  float* sc = ws_.sc.data();
  float* y = ws_.y.data();
  float* mj = ws_.mj.data();
  float* invj = ws_.invj.data();
  float* xe = ws_.xe.data();
  float* att = ws_.att.data();

  for (int b = 0; b < B; ++b) {
    const float* r = x + size_t(b) * sh.row;
    const float* oi = r + sh.obs_offset;
    const float* ai = own_action ? own_action + size_t(b) * hd.size : r + sh.act_offset;
    float* s = sc + size_t(b) * SC;
    std::copy_n(oi + o.own, o.own_size, s);
    std::copy_n(oi + o.objective, o.objective_size, s + o.own_size);
    std::copy_n(ai, P, s + o.own_size + o.objective_size);  // a_fix = a_i[0, P): none is last
    std::copy_n(oi + o.enemies, size_t(E) * es, xe + size_t(b) * E * es);
    if (attack) std::copy_n(ai + P, E, att + size_t(b) * E);  // attack entries 1..E
    for (int j = 0; j < J; ++j) {
      const EntityAlly& al = sh.allies[size_t(j)];
      const float* oj = r + al.obs_offset;
      const float* aj = r + al.act_offset;
      float* yj = y + (size_t(b) * J + j) * Ya;
      std::copy_n(oj, al.own_size, yj);
      std::fill(yj + al.own_size, yj + sh.ally_own, 0.0f);
      float* p = yj + sh.ally_own;
      *p++ = al.recon ? 1.0f : 0.0f;
      p = std::copy_n(aj, C, p);
      p = std::copy_n(aj + al.heads.radar.offset, sh.radar_choices, p);
      if (al.heads.jammer.size > 0)
        p = std::copy_n(aj + al.heads.jammer.offset, sh.jammer_choices, p);
      else
        p = std::fill_n(p, sh.jammer_choices, 0.0f);
      *p = al.heads.attack.size > 0 ? 1.0f - aj[al.heads.attack.offset] : 0.0f;  // "attacks someone"
      mj[size_t(b) * J + j] = oj[0] != 0.0f ? 1.0f : 0.0f;  // own +0 alive
    }
  }
  MatMap z0(ws_.z0.data(), Z0w, B);
  const float* ue = ws_.ue.data();
  encode_and_pool(*this, B, H, W, sc, SC, {y, Ya, J, mj, invj, ws_.uj.data()},
                  {xe, es, E, ws_.me.data(), ws_.inve.data(), ws_.ue.data()}, z0.data(), Z0w);
  // t = sum_e a_i[attack e] v_e: the encoding of the enemy agent i attacks.
  for (int b = 0; b < B; ++b) {
    VecMap t(z0.data() + size_t(b) * Z0w + H + 2 * W, W);
    if (attack && E > 0)
      t.noalias() = CMatMap(ue + size_t(b) * E * W, W, E) * CVecMap(att + size_t(b) * E, E);
    else
      t.setZero();
  }

  MatMap a1(ws_.a1.data(), H, B), a2(ws_.a2.data(), H, B);
  dense_relu(weight(kCTrunk0), bias(kCTrunk0), z0.data(), Z0w, H, B, a1.data(), H);
  dense_relu(weight(kCTrunk1), bias(kCTrunk1), a1.data(), H, H, B, a2.data(), H);
  MatMap q(ws_.q.data(), 1, B);
  q.noalias() = CMatMap(weight(kCOut), H, 1).transpose() * a2;
  q.array() += *bias(kCOut);
  last_batch_ = B;
  return ws_.q.data();
}

const float* EntityCritic::backward(const float* dout, int batch, bool accumulate_param_grads,
                                    bool need_input_grad) {
  if (need_input_grad)
    throw std::logic_error("EntityCritic::backward: no full input gradient; use input_grad_range for dQ/d(a_i)");
  if (forward_only_) throw std::logic_error("EntityCritic::backward: a forward-only network");
  check_backward_batch("EntityCritic::backward", batch, last_batch_);
  if (!accumulate_param_grads) return nullptr;
  const EntityCriticShape& sh = shape_;
  const EntitySlots& o = sh.obs;
  const int B = batch, H = sh.hidden, W = sh.width, J = int(sh.allies.size()), E = o.enemy_count;
  const int SC = o.own_size + o.objective_size + fixed_size(sh.heads), Ya = ally_input_width(sh), Z0w = H + 3 * W;
  const bool attack = sh.heads.attack.size > 0;
  trunk_backward(dout, B, true);
  MatMap dz0(ws_.dz0.data(), Z0w, B);
  dense_param_grad(weight_grad(kCSelf), bias_grad(kCSelf), ws_.sc.data(), SC, H, B, dz0.topRows(H));
  float* dslot = ws_.dslot.data();
  pool_param_grad(*this, B, H, W, {ws_.y.data(), Ya, J, ws_.mj.data(), ws_.invj.data(), ws_.uj.data()},
                  dz0.data(), Z0w, dslot);
  if (E > 0) {
    // dv_e = (m_e / n) dpool + a_i[attack e] dt, through v_e's ReLU.
    const float* share = ws_.me.data();
    const float* att = ws_.att.data();
    for (int b = 0; b < B; ++b) {
      MatMap ds(dslot + size_t(b) * E * W, W, E);
      ds.noalias() = dz0.col(b).segment(H + W, W) * CVecMap(share + size_t(b) * E, E).transpose();
      if (attack) ds.noalias() += dz0.col(b).segment(H + 2 * W, W) * CVecMap(att + size_t(b) * E, E).transpose();
    }
    relu_grad(ws_.ue.data(), dslot, dslot, size_t(B) * E * W);
    dense_param_grad(weight_grad(kCEnemy), bias_grad(kCEnemy), ws_.xe.data(), o.enemy_stride, W, B * E, CMatMap(dslot, W, B * E));
  }
  return nullptr;
}

const float* EntityCritic::input_grad_range(const float* dout, int batch, int begin, int count) {
  const EntityCriticShape& sh = shape_;
  if (begin != sh.act_offset || count != sh.heads.size)
    throw std::invalid_argument("EntityCritic::input_grad_range: only the agent's action columns [" +
                                str(sh.act_offset) + ", " + str(sh.act_offset + sh.heads.size) + "), got [" +
                                str(begin) + ", " + str((long long)begin + count) + ")");
  if (forward_only_) throw std::logic_error("EntityCritic::input_grad_range: a forward-only network");
  check_backward_batch("EntityCritic::input_grad_range", batch, last_batch_);
  const EntitySlots& o = sh.obs;
  const int B = batch, H = sh.hidden, W = sh.width, E = o.enemy_count, P = fixed_size(sh.heads);
  const int S = o.own_size + o.objective_size, SC = S + P, Z0w = H + 3 * W;
  trunk_backward(dout, B, false);
  CMatMap dz0(ws_.dz0.data(), Z0w, B);
  float* g = ws_.gout.data();
  // a_fix columns [0, P): through the self encoder's input rows [S, S + P).
  MatMap gm(g, count, B);
  gm.topRows(P).noalias() = CMatMap(weight(kCSelf), SC, H).middleRows(S, P) * dz0.topRows(H);
  // Attack entries 1+e: dQ/da_i[1+e] = dt . v_e.
  if (sh.heads.attack.size > 0 && E > 0) {
    const float* ue = ws_.ue.data();
    for (int b = 0; b < B; ++b)
      VecMap(g + size_t(b) * count + P, E).noalias() =
          CMatMap(ue + size_t(b) * E * W, W, E).transpose() * dz0.col(b).segment(H + 2 * W, W);
  }
  return g;
}

}  // namespace skyisle::rl
