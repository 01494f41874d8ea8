// sim/world/rewards.cpp — formulas documented in rewards.h.
#include "sim/world/rewards.h"

#include <algorithm>
#include <cmath>

namespace skyisle::sim {

namespace {

bool shaping_on(const RewardParams& p, const RewardInputs& in) {
  return p.profile == RewardProfile::Mission && in.has_objective && !in.potential.empty() &&
         (p.approach != 0.0 || p.hold != 0.0);
}

float unit_potential(const RewardParams& p, const WorldState& ws, const RewardInputs& in, int s) {
  const UavState& u = ws.uavs[size_t(s)];
  if (!u.alive) return 0.0f;
  const double d = std::hypot(double(u.x) - in.objective.x, double(u.y) - in.objective.y);
  const double close = 1.0 - std::min(d, in.diagonal) / in.diagonal;
  const double progress = ws.capture_holder == int(u.team) ? double(ws.capture_progress) : 0.0;
  return float(p.approach * close + p.hold * progress);
}

}  // namespace

void reset_potential(const RewardParams& p, const WorldState& ws, const RewardInputs& in,
                     std::span<float> potential) {
  const int n = int(ws.uavs.size());
  const bool on = shaping_on(p, in);
  for (int s = 0; s < n && s < int(potential.size()); ++s)
    potential[size_t(s)] = on ? unit_potential(p, ws, in, s) : 0.0f;
}

void compute_rewards(const RewardParams& p, const WorldState& ws, const RewardInputs& in,
                     std::span<float> raw, std::span<float> out) {
  const int n = int(ws.uavs.size());
  std::fill(raw.begin(), raw.begin() + n, 0.0f);
  int captured_team = -1;
  for (const Event& e : in.events) {
    const int s = ws.slot(e.team, e.unit);
    switch (e.type) {
      case EventType::Kill: raw[size_t(s)] += float(p.kill); break;
      case EventType::InvalidAttack:
      case EventType::Miss: raw[size_t(s)] += float(p.failed_attack); break;
      case EventType::Detect: raw[size_t(s)] += float(p.detect); break;
      case EventType::Destroyed: raw[size_t(s)] += float(p.destroyed); break;
      case EventType::Captured: captured_team = e.team; break;
      default: break;
    }
  }
  const bool mission = p.profile == RewardProfile::Mission;
  for (int s = 0; s < n; ++s) {
    const UavState& u = ws.uavs[size_t(s)];
    if (mission && in.episode_end && ws.winner >= 0)
      raw[size_t(s)] += float(int(u.team) == ws.winner ? p.win : p.loss);
    if (!u.alive) continue;
    const bool lost = ws.winner >= 0 && ws.winner != int(u.team);
    if (in.episode_end && !(mission && lost)) raw[size_t(s)] += float(p.survive);
    if (u.team == captured_team) raw[size_t(s)] += float(p.capture);
  }

  switch (p.allocation) {
    case RewardAllocation::Individual:
      std::copy(raw.begin(), raw.begin() + n, out.begin());
      break;
    case RewardAllocation::Team:
      for (int t = 0; t < 2; ++t) {
        const int m = ws.team_size[t];
        if (m == 0) continue;
        double sum = 0;
        for (int u = 0; u < m; ++u) sum += raw[size_t(ws.slot(t, u))];
        const float mean = float(sum / m);
        for (int u = 0; u < m; ++u) out[size_t(ws.slot(t, u))] = mean;
      }
      break;
    case RewardAllocation::Dynamic: {
      std::copy(raw.begin(), raw.begin() + n, out.begin());
      for (const Event& e : in.events) {
        if (e.type != EventType::Kill || in.stride == 0 || in.detected.empty()) continue;
        const int t = e.team;
        int detectors = 0;
        for (int u = 0; u < ws.team_size[t]; ++u)
          detectors += in.detected[size_t(ws.slot(t, u) * in.stride + e.target)] ? 1 : 0;
        for (int u = 0; u < ws.team_size[t]; ++u) {
          if (u == e.unit) continue;  // the shooter's kill is already in r_i
          const int s = ws.slot(t, u);
          if (!in.detected[size_t(s * in.stride + e.target)]) continue;
          out[size_t(s)] += float(detectors == 1 ? p.kill : p.assist);
        }
      }
      if (captured_team >= 0 && !in.inside.empty()) {
        const int t = captured_team;
        int inside = 0, alive = 0, last = -1;
        for (int u = 0; u < ws.team_size[t]; ++u) {
          const int s = ws.slot(t, u);
          if (!ws.uavs[size_t(s)].alive) continue;
          ++alive;
          if (in.inside[size_t(s)]) { ++inside; last = s; }
        }
        if (inside == 1) out[size_t(last)] += float(p.capture * (alive - 1));
      }
      break;
    }
  }

  if (shaping_on(p, in)) {
    for (int s = 0; s < n; ++s) {
      const float next = ws.terminated ? 0.0f : unit_potential(p, ws, in, s);
      out[size_t(s)] += float(p.shaping_gamma) * next - in.potential[size_t(s)];
      in.potential[size_t(s)] = next;
    }
  }
}

}  // namespace skyisle::sim
