// rl/prioritized_replay.cpp — joint PER buffer with next-observation-by-index
// and n-step returns at sample time. Design notes live in the header.
#include "rl/prioritized_replay.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

#include "rl/float16.h"
#include "rl/nstep.h"

namespace skyisle::rl {

namespace {

constexpr int kMaxNStep = 16;

// Element type of the vector a column member points to.
template <class M>
struct ColumnElement;
template <class V, class R>
struct ColumnElement<V R::*> {
  using type = typename V::value_type;
};

template <class V>
void assign_column(V& v, size_t n, uint64_t fill) {
  v.assign(n, typename V::value_type(fill));
}

template <class V>
void fill_column(V& v, uint64_t fill) {
  std::fill(v.begin(), v.end(), typename V::value_type(fill));
}

}  // namespace

int AgentSpec::action_dim() const {
  int d = continuous;
  for (int h : discrete_heads) d += h;
  return d;
}

ReplayRowSizes replay_row_sizes(const std::vector<AgentSpec>& agents, size_t critic_obs, bool soft_actions) {
  ReplayRowSizes s;
  s.obs = critic_obs;
  for (const AgentSpec& a : agents) {
    s.obs += size_t(a.obs_dim);
    s.act += size_t(a.action_dim());
    s.cont += size_t(a.continuous);
    s.heads += a.discrete_heads.size();
  }
  s.agents = agents.size();
  s.soft_actions = soft_actions;
  return s;
}

ReplayBatchStorage::ReplayBatchStorage(int B, size_t total_obs, size_t total_act, int num_agents)
    : batch(B),
      obs(size_t(B) * total_obs),
      actions(size_t(B) * total_act),
      next_obs(size_t(B) * total_obs),
      returns(size_t(B) * num_agents),
      team_return(B),
      discount(B),
      weights(B),
      indices(B),
      steps(B) {}

ReplayBatch ReplayBatchStorage::view() {
  return {obs.data(),      actions.data(), next_obs.data(), returns.data(), team_return.data(),
          discount.data(), weights.data(), indices.data(),  steps.data()};
}

PrioritizedReplay::PrioritizedReplay(const ReplayConfig& cfg) : cfg_(cfg) {
  auto fail = [](const std::string& m) { throw std::invalid_argument("replay config: " + m); };
  if (cfg.agents.empty()) fail("agents: at least one learning agent is required");
  if (cfg.capacity < 2 || cfg.capacity >= kNone) fail("capacity must be in [2, 2^32-1)");
  if (cfg.n_step < 1 || cfg.n_step > kMaxNStep) fail("n_step must be in [1, 16]");
  if (cfg.num_streams < 1 || cfg.num_streams > 65535) fail("num_streams must be in [1, 65535]");
  if (!(cfg.gamma >= 0.0f && cfg.gamma <= 1.0f)) fail("gamma must be in [0, 1]");
  if (!(cfg.alpha >= 0.0)) fail("alpha must be >= 0");
  if (!(cfg.priority_eps > 0.0)) fail("priority_eps must be > 0");
  size_t obs_off = 0, act_off = 0;
  for (size_t a = 0; a < cfg.agents.size(); ++a) {
    const AgentSpec& s = cfg.agents[a];
    const std::string where = "agents[" + std::to_string(a) + "]";
    if (s.obs_dim <= 0) fail(where + ".obs_dim must be positive");
    if (s.continuous < 0) fail(where + ".continuous must be >= 0");
    for (int h : s.discrete_heads)
      if (h < 1 || h > 256) fail(where + ".discrete_heads: each head needs 1..256 choices");
    obs_off_.push_back(obs_off);
    act_off_.push_back(act_off);
    obs_off += size_t(s.obs_dim);
    act_off += size_t(s.action_dim());
  }
  if (act_off == 0) fail("agents have no action outputs");
  if (cfg.critic_obs < 0 || cfg.critic_obs > (1 << 20)) fail("critic_obs must be in 0..1048576");
  sizes_ = replay_row_sizes(cfg.agents, size_t(cfg.critic_obs), cfg.store_soft_actions);
  const size_t C = cfg.capacity;
  // assign() zero-fills, touching every page now, so the peak RSS is reached at
  // construction and stays flat during training.
  for (const Column& c : columns())
    visit_column(*this, c, [&](auto& v) { assign_column(v, C * c.width(sizes_), c.fill); });
  tree_ = SumTree(C);
  streams_.resize(cfg.num_streams);
  for (Stream& s : streams_) {
    s.pending.assign(cfg.n_step + 1, kNone);
    s.pending_seq.assign(cfg.n_step + 1, 0);
  }
}

const std::vector<PrioritizedReplay::Column>& PrioritizedReplay::columns() {
  using R = PrioritizedReplay;
  using S = ReplayRowSizes;
  auto one = [](const S&) { return size_t(1); };
  static const std::vector<Column> c = {
      {"obs", DType::F16, &R::obs_, [](const S& s) { return s.obs; }, false, 0, false,
       "the joint observation s_t, float16 (an episode's final observation fills an obs-only slot)"},
      {"act_half", DType::F16, &R::act_half_, [](const S& s) { return s.soft_actions ? s.act : s.cont; }, false, 0,
       false, "the continuous action floats, or all action floats with store_soft_actions, float16"},
      {"act_idx", DType::U8, &R::act_idx_, [](const S& s) { return s.soft_actions ? size_t(0) : s.heads; }, false, 0,
       false, "the argmax index of each discrete head (none with store_soft_actions)"},
      {"rew", DType::F32, &R::rew_, [](const S& s) { return s.agents; }, false, 0, false, "per-agent rewards r_t"},
      {"next", DType::U32, &R::next_, one, true, kNone, true, "the slot of the stream's next observation"},
      {"flags", DType::U8, &R::flags_, one, true, 0, true, "Flags: transition, terminated, truncated"},
      {"stream", DType::U16, &R::stream_, one, true, 0, false, "the env stream that wrote the slot"},
      {"seq", DType::U64, &R::seq_, one, true, 0, true, "global write counter (a slot overwritten since is skipped)"},
  };
  return c;
}

size_t PrioritizedReplay::Column::element_bytes() const {
  return std::visit([](auto m) { return sizeof(typename ColumnElement<decltype(m)>::type); }, member);
}

size_t PrioritizedReplay::memory_bytes() const {
  size_t bytes = tree_.memory_bytes();
  for (const Column& c : columns()) visit_column(*this, c, [&](const auto& v) { bytes += v.size() * c.element_bytes(); });
  return bytes;
}

double PrioritizedReplay::slot_bytes(const std::vector<AgentSpec>& agents, bool prioritized, double critic_obs) {
  const ReplayRowSizes s = replay_row_sizes(agents, size_t(critic_obs), false);
  double bytes = 0;
  for (const Column& c : columns()) bytes += double(c.width(s) * c.element_bytes());
  return bytes + (prioritized ? 16.0 : 0.0);
}

void PrioritizedReplay::clear() {
  for (const Column& c : columns())
    if (c.reset) visit_column(*this, c, [&](auto& v) { fill_column(v, c.fill); });
  tree_.clear();
  for (Stream& s : streams_) {
    s.last = kNone;
    s.head = s.count = 0;
  }
  write_ = 0;
  size_ = 0;
  seq_counter_ = steps_added_ = 0;
  max_priority_ = 1.0;
}

uint32_t PrioritizedReplay::alloc_slot() {
  const uint32_t s = write_;
  write_ = uint32_t((size_t(write_) + 1) % cfg_.capacity);
  if (tree_.get(s) > 0.0) tree_.set(s, 0.0);  // evict the oldest slot
  size_ = std::min(size_ + 1, cfg_.capacity);
  seq_[s] = ++seq_counter_;
  next_[s] = kNone;
  flags_[s] = 0;
  return s;
}

void PrioritizedReplay::mark_ready(uint32_t slot) {
  // New samples get the running max priority (Schaul et al. 2016, Algorithm 1).
  tree_.set(slot, cfg_.prioritized ? std::pow(max_priority_, cfg_.alpha) : 1.0);
}

void PrioritizedReplay::add(int stream, const float* obs, const float* action, const float* rewards,
                            bool terminated, bool truncated, const float* final_obs) {
  if (stream < 0 || stream >= cfg_.num_streams)
    throw std::invalid_argument("PrioritizedReplay::add: stream " + std::to_string(stream) +
                                " outside [0, " + std::to_string(cfg_.num_streams) + ")");
  if (truncated && !terminated && final_obs == nullptr)
    throw std::invalid_argument(
        "PrioritizedReplay::add: a truncated episode needs its final observation to bootstrap");
  Stream& st = streams_[stream];
  const int n = cfg_.n_step;
  const int A = num_agents();

  const uint32_t s = alloc_slot();
  floats_to_halves(obs, sizes_.obs, obs_.data() + size_t(s) * sizes_.obs);
  if (cfg_.store_soft_actions) {
    floats_to_halves(action, sizes_.act, act_half_.data() + size_t(s) * sizes_.act);
  } else {
    uint16_t* h = act_half_.data() + size_t(s) * sizes_.cont;
    uint8_t* idx = act_idx_.data() + size_t(s) * sizes_.heads;
    for (int a = 0; a < A; ++a) {
      const AgentSpec& spec = cfg_.agents[a];
      const float* row = action + act_off_[a];
      floats_to_halves(row, size_t(spec.continuous), h);
      h += spec.continuous;
      const float* head = row + spec.continuous;
      for (int k : spec.discrete_heads) {
        int best = 0;
        for (int j = 1; j < k; ++j)
          if (head[j] > head[best]) best = j;
        *idx++ = uint8_t(best);
        head += k;
      }
    }
  }
  std::memcpy(rew_.data() + size_t(s) * A, rewards, sizeof(float) * A);
  flags_[s] = uint8_t(kTransition | (terminated ? kTerminated : 0) | (truncated ? kTruncated : 0));
  stream_[s] = uint16_t(stream);
  ++steps_added_;

  if (st.last != kNone && seq_[st.last] == st.last_seq) next_[st.last] = s;
  st.last = s;
  st.last_seq = seq_[s];

  // Pending ring of capacity n+1: the oldest entry becomes sampleable once it has
  // n successors (its whole window and bootstrap state exist).
  const int ring = n + 1;
  const int tail = (st.head + st.count) % ring;
  st.pending[tail] = s;
  st.pending_seq[tail] = seq_[s];
  ++st.count;
  auto pop_ready = [&]() {
    const uint32_t p = st.pending[st.head];
    if (seq_[p] == st.pending_seq[st.head]) mark_ready(p);
    st.head = (st.head + 1) % ring;
    --st.count;
  };
  while (st.count > n) pop_ready();

  if (terminated || truncated) {
    if (final_obs != nullptr) {
      const uint32_t f = alloc_slot();  // obs-only slot: flags 0, never sampled
      floats_to_halves(final_obs, sizes_.obs, obs_.data() + size_t(f) * sizes_.obs);
      stream_[f] = uint16_t(stream);
      if (seq_[s] == st.last_seq) next_[s] = f;
    }
    // The episode end cuts every pending window (nstep.h), so all are complete.
    while (st.count > 0) pop_ready();
    st.last = kNone;
    st.head = 0;
  }
}

void PrioritizedReplay::gather(uint32_t slot, int row, const ReplayBatch& out) const {
  if (slot >= cfg_.capacity || !(flags_[slot] & kTransition))
    throw std::invalid_argument("PrioritizedReplay::gather: slot " + std::to_string(slot) +
                                " holds no transition");
  const int A = num_agents();
  const int n = cfg_.n_step;
  if (out.obs) halves_to_floats(obs_.data() + size_t(slot) * sizes_.obs, sizes_.obs, out.obs + size_t(row) * sizes_.obs);
  if (out.actions) {
    float* dst = out.actions + size_t(row) * sizes_.act;
    if (cfg_.store_soft_actions) {
      halves_to_floats(act_half_.data() + size_t(slot) * sizes_.act, sizes_.act, dst);
    } else {
      const uint16_t* h = act_half_.data() + size_t(slot) * sizes_.cont;
      const uint8_t* idx = act_idx_.data() + size_t(slot) * sizes_.heads;
      for (int a = 0; a < A; ++a) {
        const AgentSpec& spec = cfg_.agents[a];
        float* d = dst + act_off_[a];
        halves_to_floats(h, size_t(spec.continuous), d);
        h += spec.continuous;
        d += spec.continuous;
        for (int k : spec.discrete_heads) {
          std::fill_n(d, k, 0.0f);
          d[*idx++] = 1.0f;
          d += k;
        }
      }
    }
  }
  // Walk the stream's chain for the n-step window (nstep.h).
  NStepStep win[kMaxNStep];
  int len = 0;
  uint32_t cur = slot;
  for (;;) {
    const uint8_t f = flags_[cur];
    win[len++] = {rew_.data() + size_t(cur) * A, (f & kTerminated) != 0, (f & kTruncated) != 0};
    if ((f & (kTerminated | kTruncated)) || len == n) break;
    cur = next_[cur];
    if (cur == kNone || !(flags_[cur] & kTransition))
      throw std::logic_error("PrioritizedReplay::gather: broken n-step chain at slot " + std::to_string(slot));
  }
  const uint32_t boot = next_[cur];
  float team = 0.0f;
  const NStepResult r = nstep_returns(std::span<const NStepStep>(win, size_t(len)), n, A, cfg_.gamma,
                                      out.returns ? out.returns + size_t(row) * A : nullptr, &team);
  if (out.team_return) out.team_return[row] = team;
  if (out.discount) out.discount[row] = r.discount;
  if (out.steps) out.steps[row] = r.steps;
  if (out.next_obs) {
    float* d = out.next_obs + size_t(row) * sizes_.obs;
    if (boot != kNone)
      halves_to_floats(obs_.data() + size_t(boot) * sizes_.obs, sizes_.obs, d);
    else
      std::fill_n(d, sizes_.obs, 0.0f);  // terminated without a stored final obs: discount is 0
  }
}

void PrioritizedReplay::sample(int B, double beta, sim::Rng& rng, const ReplayBatch& out) const {
  if (B <= 0) throw std::invalid_argument("PrioritizedReplay::sample: batch must be positive");
  if (out.indices == nullptr)
    throw std::invalid_argument("PrioritizedReplay::sample: out.indices is required");
  if (tree_.count_nonzero() == 0)
    throw std::logic_error("PrioritizedReplay::sample: no sampleable timestep yet");
  stratified_sample(tree_, B, cfg_.prioritized ? beta : 0.0, rng, out.indices, out.weights);
  if (!cfg_.prioritized && out.weights) std::fill_n(out.weights, B, 1.0f);
  for (int j = 0; j < B; ++j) gather(out.indices[j], j, out);
}

void PrioritizedReplay::update_priorities(const uint32_t* indices, const float* td_abs, int B) {
  if (!cfg_.prioritized) return;
  for (int j = 0; j < B; ++j) {
    const float td = td_abs[j];
    if (!std::isfinite(td))
      throw std::invalid_argument("PrioritizedReplay::update_priorities: non-finite TD error in row " +
                                  std::to_string(j));
    const uint32_t s = indices[j];
    if (s >= cfg_.capacity || tree_.get(s) <= 0.0) continue;
    const double p = double(std::fabs(td)) + cfg_.priority_eps;  // paper eq. (3): |delta| + eps
    max_priority_ = std::max(max_priority_, p);
    tree_.set(s, std::pow(p, cfg_.alpha));
  }
}

}  // namespace skyisle::rl
