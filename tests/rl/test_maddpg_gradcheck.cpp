// tests/rl/test_maddpg_gradcheck.cpp — finite-difference check of the whole MADDPG
// update's gradients (rl/maddpg.h): the critic loss with non-uniform importance
// weights and n-step targets from the TARGET networks, and the actor loss through
// straight-through Gumbel-softmax heads at a temperature T != 1 plus the logit
// regulariser. The losses are re-implemented here in double from the flat
// parameter buffers (rl/mlp.h layout) and differentiated by central differences;
// Maddpg::compute_gradients gives the analytic float gradients of the same update.
//
// Straight-through estimator: the critic sees the one-hot H0 = onehot(argmax(l+g))
// while the gradient flows through y = softmax((l+g)/T). Its gradient at theta0 is
// exactly the gradient of the smooth function
//   L(theta) = -mean_b Q(o, .., [tanh(c(theta)), H0 + y(theta) - y(theta0)], ..) + reg mean(l^2)
// (H0, y(theta0) held fixed), whose value at theta0 is the loss the update sees.
// That function is what the finite differences differentiate.
//
// Negative controls: a gradient perturbed by hand, an update that ignores the IS
// weights, and one with the wrong temperature must all fail the same check.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

#include "rl/maddpg.h"

namespace skyisle::rl {
namespace {

// Forward of the 64-64-style MLP of rl/mlp.h in double: W_l [out][in] row-major, then b_l.
std::vector<double> mlp_forward(const std::vector<int>& dims, const std::vector<double>& p,
                                const std::vector<double>& x) {
  std::vector<double> cur = x;
  size_t off = 0;
  for (size_t l = 0; l + 1 < dims.size(); ++l) {
    const int in = dims[l], out = dims[l + 1];
    std::vector<double> y(static_cast<size_t>(out));
    for (int o = 0; o < out; ++o) {
      double s = p[off + size_t(in) * size_t(out) + size_t(o)];
      for (int i = 0; i < in; ++i) s += p[off + size_t(o) * size_t(in) + size_t(i)] * cur[size_t(i)];
      y[size_t(o)] = (l + 2 < dims.size()) ? std::max(0.0, s) : s;
    }
    off += size_t(in) * size_t(out) + size_t(out);
    cur = std::move(y);
  }
  return cur;
}

std::vector<double> to_double(const float* p, size_t n) { return std::vector<double>(p, p + n); }

// One softmax row in double.
void softmax(const double* z, int K, double T, double* y) {
  double mx = z[0];
  for (int k = 1; k < K; ++k) mx = std::max(mx, z[k]);
  double s = 0;
  for (int k = 0; k < K; ++k) s += (y[k] = std::exp((z[k] - mx) / T));
  for (int k = 0; k < K; ++k) y[k] /= s;
}

int argmax_d(const double* v, int K) { return int(std::max_element(v, v + K) - v); }

struct Problem {
  std::vector<AgentSpec> agents;
  int B = 6;
  int total_obs = 0, total_act = 0;
  std::vector<float> obs, act, ret, next, disc, w;
};

Problem make_problem() {
  Problem p;
  p.agents = {AgentSpec{5, 2, {3}}, AgentSpec{4, 1, {2, 3}}};
  for (const auto& a : p.agents) {
    p.total_obs += a.obs_dim;
    p.total_act += a.action_dim();
  }
  sim::Rng rng(42);
  const int B = p.B, N = int(p.agents.size());
  p.obs.resize(size_t(B) * p.total_obs);
  p.next.resize(p.obs.size());
  for (float& x : p.obs) x = rng.uniform(-1.0f, 1.0f);
  for (float& x : p.next) x = rng.uniform(-1.0f, 1.0f);
  p.act.assign(size_t(B) * p.total_act, 0.0f);
  for (int r = 0; r < B; ++r) {
    int off = r * p.total_act;
    for (const auto& a : p.agents) {
      for (int c = 0; c < a.continuous; ++c) p.act[size_t(off + c)] = rng.uniform(-1.0f, 1.0f);
      int h = off + a.continuous;
      for (int k : a.discrete_heads) {
        p.act[size_t(h) + size_t(rng.uniform() * float(k)) % size_t(k)] = 1.0f;
        h += k;
      }
      off += a.action_dim();
    }
  }
  p.ret.resize(size_t(B) * N);
  for (float& x : p.ret) x = rng.uniform(-2.0f, 2.0f);
  p.disc = {0.95f, 0.857f, 0.0f, 0.9025f, 0.95f, 0.0f};  // gamma^m, 0 at terminals
  p.w = {1.0f, 0.25f, 0.6f, 1.7f, 0.05f, 0.9f};           // non-uniform IS weights
  return p;
}

MaddpgConfig config(float T) {
  MaddpgConfig c;
  c.hidden = 8;
  c.temperature = T;
  c.logit_reg = 0.05f;  // large enough that a wrong regulariser gradient shows
  c.max_batch = 16;
  c.seed = 9;
  return c;
}

// Targets differ from the online networks, so using the wrong networks shows.
void perturb_targets(Maddpg& m) {
  sim::Rng rng(5);
  for (int i = 0; i < m.num_agents(); ++i) {
    for (Network* net : {m.nets(i).target_actor.get(), m.nets(i).target_critic.get()})
      for (size_t k = 0; k < net->num_params(); ++k) net->params()[k] += rng.uniform(-0.3f, 0.3f);
    for (size_t k = 0; k < m.nets(i).critic->num_params(); ++k)  // nonzero biases too
      m.nets(i).critic->params()[k] += rng.uniform(-0.1f, 0.1f);
  }
}

// The double-precision reference of the update's two losses for agent i.
struct Reference {
  const Problem& p;
  const Maddpg& m;
  double T, reg;
  std::vector<int> obs_off, act_off;
  std::vector<double> y;  // critic targets [B][N]
  // Actor-loss constants for each agent: Gumbel noise, H0 and y(theta0).
  std::vector<std::vector<double>> g, h0, s0;

  Reference(const Problem& pr, const Maddpg& mm, double temp, double r, const std::vector<sim::Rng>& rngs)
      : p(pr), m(mm), T(temp), reg(r) {
    int o = 0, a = 0;
    for (const auto& ag : p.agents) {
      obs_off.push_back(o);
      act_off.push_back(a);
      o += ag.obs_dim;
      a += ag.action_dim();
    }
    const int N = int(p.agents.size()), B = p.B;
    // a'_j = mu'_j(o'_j) deterministic; y_i = R_i + disc Q'_i(o', a').
    std::vector<double> next_in(size_t(B) * D());
    for (int r = 0; r < B; ++r) {
      double* x = next_in.data() + size_t(r) * D();
      for (int k = 0; k < p.total_obs; ++k) x[k] = p.next[size_t(r) * p.total_obs + k];
      for (int j = 0; j < N; ++j) {
        const AgentSpec& ag = p.agents[size_t(j)];
        const auto raw = mlp_forward(actor_dims(j), to_double(m.nets(j).target_actor->params(),
                                                              m.nets(j).target_actor->num_params()),
                                     obs_of(p.next, r, j));
        double* ai = x + p.total_obs + act_off[size_t(j)];
        for (int c = 0; c < ag.continuous; ++c) ai[c] = std::tanh(raw[size_t(c)]);
        int off = ag.continuous;
        for (int k : ag.discrete_heads) {
          const int best = argmax_d(raw.data() + off, k);
          for (int q = 0; q < k; ++q) ai[off + q] = q == best ? 1.0 : 0.0;
          off += k;
        }
      }
    }
    y.resize(size_t(B) * N);
    for (int i = 0; i < N; ++i) {
      const auto tp = to_double(m.nets(i).target_critic->params(), m.nets(i).target_critic->num_params());
      for (int r = 0; r < B; ++r) {
        const std::vector<double> x(next_in.begin() + long(r) * D(), next_in.begin() + long(r + 1) * D());
        y[size_t(r) * N + i] = double(p.ret[size_t(r) * N + i]) + double(p.disc[size_t(r)]) * mlp_forward(critic_dims(), tp, x)[0];
      }
    }
    // Gumbel noise exactly as rl/gumbel_softmax.cpp draws it: per head, B x K
    // uniforms row-major, u clamped to [1e-7, 1 - 1e-7], g = -log(-log(u)).
    for (int i = 0; i < N; ++i) {
      const AgentSpec& ag = p.agents[size_t(i)];
      const int A = ag.action_dim();
      sim::Rng rng = rngs[size_t(i)];
      std::vector<double> gi(size_t(B) * A, 0.0);
      int off = ag.continuous;
      for (int k : ag.discrete_heads) {
        for (int r = 0; r < B; ++r)
          for (int q = 0; q < k; ++q) {
            const float u = std::clamp(rng.uniform(), 1e-7f, 1.0f - 1e-7f);
            gi[size_t(r) * A + size_t(off + q)] = -std::log(-std::log(double(u)));
          }
        off += k;
      }
      g.push_back(gi);
      const auto p0 = to_double(m.nets(i).actor->params(), m.nets(i).actor->num_params());
      std::vector<double> soft(size_t(B) * A, 0.0), hard(size_t(B) * A, 0.0);
      for (int r = 0; r < B; ++r) heads(i, r, p0, soft.data() + size_t(r) * A, hard.data() + size_t(r) * A);
      s0.push_back(soft);
      h0.push_back(hard);
    }
  }

  int D() const { return p.total_obs + p.total_act; }
  std::vector<int> critic_dims() const { return {D(), m.config().hidden, m.config().hidden, 1}; }
  std::vector<int> actor_dims(int i) const {
    return {p.agents[size_t(i)].obs_dim, m.config().hidden, m.config().hidden, p.agents[size_t(i)].action_dim()};
  }
  std::vector<double> obs_of(const std::vector<float>& o, int r, int j) const {
    const float* s = o.data() + size_t(r) * p.total_obs + obs_off[size_t(j)];
    return std::vector<double>(s, s + p.agents[size_t(j)].obs_dim);
  }
  std::vector<double> critic_input(int r) const {
    std::vector<double> x(static_cast<size_t>(D()));
    for (int k = 0; k < p.total_obs; ++k) x[size_t(k)] = p.obs[size_t(r) * p.total_obs + k];
    for (int k = 0; k < p.total_act; ++k) x[size_t(p.total_obs + k)] = p.act[size_t(r) * p.total_act + k];
    return x;
  }
  // Soft heads y(theta) = [tanh(c), softmax((l+g)/T)] and the one-hot of the discrete part.
  void heads(int i, int r, const std::vector<double>& ap, double* soft, double* hard) const {
    const AgentSpec& ag = p.agents[size_t(i)];
    const int A = ag.action_dim();
    const auto raw = mlp_forward(actor_dims(i), ap, obs_of(p.obs, r, i));
    for (int c = 0; c < ag.continuous; ++c) soft[c] = hard[c] = std::tanh(raw[size_t(c)]);
    int off = ag.continuous;
    for (int k : ag.discrete_heads) {
      std::vector<double> z(static_cast<size_t>(k));
      for (int q = 0; q < k; ++q) z[size_t(q)] = raw[size_t(off + q)] + (g.empty() ? 0.0 : g[size_t(i)][size_t(r) * A + size_t(off + q)]);
      softmax(z.data(), k, T, soft + off);
      const int best = argmax_d(soft + off, k);
      for (int q = 0; q < k; ++q) hard[off + q] = q == best ? 1.0 : 0.0;
      off += k;
    }
  }

  // L_Q,i = mean_b w_b (Q_i(o, a) - y_i)^2 as a function of critic i's parameters.
  double critic_loss(int i, const std::vector<double>& cp) const {
    const int N = int(p.agents.size());
    double s = 0;
    for (int r = 0; r < p.B; ++r) {
      const double d = mlp_forward(critic_dims(), cp, critic_input(r))[0] - y[size_t(r) * N + i];
      s += double(p.w[size_t(r)]) * d * d;
    }
    return s / p.B;
  }

  // The straight-through surrogate of L_mu,i (header comment) in actor i's parameters.
  double actor_loss(int i, const std::vector<double>& ap) const {
    const AgentSpec& ag = p.agents[size_t(i)];
    const int A = ag.action_dim();
    const auto cp = to_double(m.nets(i).critic->params(), m.nets(i).critic->num_params());
    double q = 0, l2 = 0;
    std::vector<double> soft(static_cast<size_t>(A)), hard(static_cast<size_t>(A));
    for (int r = 0; r < p.B; ++r) {
      heads(i, r, ap, soft.data(), hard.data());
      std::vector<double> x = critic_input(r);
      for (int c = 0; c < A; ++c) {
        const double st = c < ag.continuous ? soft[size_t(c)]
                                            : h0[size_t(i)][size_t(r) * A + size_t(c)] + soft[size_t(c)] -
                                                  s0[size_t(i)][size_t(r) * A + size_t(c)];
        x[size_t(p.total_obs + act_off[size_t(i)] + c)] = st;
      }
      q += mlp_forward(critic_dims(), cp, x)[0];
      const auto raw = mlp_forward(actor_dims(i), ap, obs_of(p.obs, r, i));
      for (double v : raw) l2 += v * v;
    }
    return -q / p.B + reg * l2 / (double(p.B) * A);
  }
};

std::vector<double> central_differences(const std::function<double(const std::vector<double>&)>& f,
                                        std::vector<double> theta) {
  const double h = 1e-6;
  std::vector<double> g(theta.size());
  for (size_t k = 0; k < theta.size(); ++k) {
    const double t0 = theta[k];
    theta[k] = t0 + h;
    const double fp = f(theta);
    theta[k] = t0 - h;
    const double fm = f(theta);
    theta[k] = t0;
    g[k] = (fp - fm) / (2 * h);
  }
  return g;
}

// Worst |analytic - fd| / (1e-3 |fd| + 1e-4 max|fd|) over the buffer; <= 1 passes.
// Float rounding of the analytic gradient is ~1e-6 relative; a real bug (a
// missing weight, factor or temperature) is >= 1e-2 relative.
double check_ratio(const float* analytic, const std::vector<double>& fd) {
  double scale = 0;
  for (double v : fd) scale = std::max(scale, std::fabs(v));
  double worst = 0;
  for (size_t k = 0; k < fd.size(); ++k)
    worst = std::max(worst, std::fabs(double(analytic[k]) - fd[k]) / (1e-3 * std::fabs(fd[k]) + 1e-4 * scale));
  return worst;
}

struct Checked {
  double critic = 0, actor = 0;  // worst ratio over agents
  double critic_scale = 0, actor_scale = 0;
  std::vector<std::vector<double>> fd_critic, fd_actor;
};

// Builds the problem, runs `mutate` on the analytic gradients (negative controls),
// and compares against the finite differences of the reference at temperature T_ref.
Checked run_check(float T_impl, double T_ref, bool impl_uses_weights,
                  const std::function<void(Maddpg&)>& mutate = {}) {
  const Problem p = make_problem();
  Maddpg m(p.agents, config(T_impl), nullptr);
  perturb_targets(m);
  std::vector<sim::Rng> rngs;
  for (int i = 0; i < m.num_agents(); ++i) rngs.push_back(m.nets(i).rng);
  const Reference ref(p, m, T_ref, m.config().logit_reg, rngs);
  MaddpgBatch b{p.B, p.obs.data(), p.act.data(), p.ret.data(), p.next.data(), p.disc.data(),
                impl_uses_weights ? p.w.data() : nullptr};
  m.compute_gradients(b);
  if (mutate) mutate(m);
  Checked c;
  for (int i = 0; i < m.num_agents(); ++i) {
    const auto cp = to_double(m.nets(i).critic->params(), m.nets(i).critic->num_params());
    const auto ap = to_double(m.nets(i).actor->params(), m.nets(i).actor->num_params());
    auto fdc = central_differences([&](const std::vector<double>& t) { return ref.critic_loss(i, t); }, cp);
    auto fda = central_differences([&](const std::vector<double>& t) { return ref.actor_loss(i, t); }, ap);
    c.critic = std::max(c.critic, check_ratio(m.nets(i).critic->grads(), fdc));
    c.actor = std::max(c.actor, check_ratio(m.nets(i).actor->grads(), fda));
    for (double v : fdc) c.critic_scale = std::max(c.critic_scale, std::fabs(v));
    for (double v : fda) c.actor_scale = std::max(c.actor_scale, std::fabs(v));
    c.fd_critic.push_back(fdc);
    c.fd_actor.push_back(fda);
  }
  return c;
}

TEST(MaddpgGradCheck, WholeUpdateMatchesFiniteDifferences) {
  const Checked c = run_check(0.7f, 0.7, true);
  // The gradients are not trivially zero (every piece contributes).
  EXPECT_GT(c.critic_scale, 1e-3);
  EXPECT_GT(c.actor_scale, 1e-4);
  EXPECT_LE(c.critic, 1.0) << "critic gradient (IS-weighted TD loss) disagrees with finite differences";
  EXPECT_LE(c.actor, 1.0) << "actor gradient (Gumbel-softmax at T = 0.7) disagrees with finite differences";
}

TEST(MaddpgGradCheck, NegativeControlPerturbedGradientFails) {
  // One actor weight and one critic weight off by 2 % of the largest gradient entry.
  const Checked c = run_check(0.7f, 0.7, true, [](Maddpg& m) {
    float* ga = m.nets(1).actor->grads();
    float* gc = m.nets(0).critic->grads();
    float amax = 0, cmax = 0;
    for (size_t k = 0; k < m.nets(1).actor->num_params(); ++k) amax = std::max(amax, std::fabs(ga[k]));
    for (size_t k = 0; k < m.nets(0).critic->num_params(); ++k) cmax = std::max(cmax, std::fabs(gc[k]));
    ga[7] += 0.02f * amax;
    gc[11] += 0.02f * cmax;
  });
  EXPECT_GT(c.actor, 1.0);
  EXPECT_GT(c.critic, 1.0);
}

TEST(MaddpgGradCheck, NegativeControlIgnoredWeightsAndWrongTemperatureFail) {
  // An update that drops the IS weights fails the critic check ...
  const Checked w = run_check(0.7f, 0.7, false);
  EXPECT_GT(w.critic, 1.0);
  // ... and one at T = 1 fails the actor check against the T = 0.7 loss.
  const Checked t = run_check(1.0f, 0.7, true);
  EXPECT_GT(t.actor, 1.0);
}

TEST(MaddpgGradCheck, PerTensorClippingClipsEveryTensorGlobalNormTheWhole) {
  // clip_mode: PerTensor is the public MADDPG code's clip_by_norm per variable,
  // GlobalNorm one norm per network (rl/maddpg.h). A tiny clip makes both act.
  const Problem p = make_problem();
  for (ClipMode mode : {ClipMode::PerTensor, ClipMode::GlobalNorm}) {
    MaddpgConfig c = config(0.7f);
    c.grad_clip = 1e-4f;
    c.clip_mode = mode;
    Maddpg m(p.agents, c, nullptr);
    MaddpgBatch b{p.B, p.obs.data(), p.act.data(), p.ret.data(), p.next.data(), p.disc.data(), p.w.data()};
    m.compute_gradients(b);
    for (int i = 0; i < m.num_agents(); ++i) {
      Network& net = *m.nets(i).critic;
      m.nets(i).critic_opt.step(net.params(), net.grads());  // clips the gradient in place
      double total = 0;
      for (const MlpTensor& t : net.tensors()) {
        double s = 0;
        for (size_t k = 0; k < t.size; ++k) s += double(net.grads()[t.offset + k]) * net.grads()[t.offset + k];
        total += s;
        if (mode == ClipMode::PerTensor) {
          EXPECT_LE(std::sqrt(s), 1e-4 * (1 + 1e-4)) << t.name;
        }
      }
      if (mode == ClipMode::PerTensor) {
        EXPECT_GT(std::sqrt(total), 1.5e-4);  // several tensors at the clip: more than one norm's worth
      } else {
        EXPECT_NEAR(std::sqrt(total), 1e-4, 1e-8);
      }
    }
  }
}

}  // namespace
}  // namespace skyisle::rl
