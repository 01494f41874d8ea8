// sim/world/metrics.h — per-episode metrics (paper 3.4).
#pragma once
#include "sim/world/world.h"

namespace skyisle::sim {

struct EpisodeMetrics {
  // Average reward = sum of the side's agents' episode rewards / M agents (paper 3.4).
  double average_reward = 0;
  // Combat power preservation rate = survivors / initial UAVs (paper 3.4).
  double preservation = 0;
  Outcome outcome = Outcome::Draw;  // from this team's point of view
  bool captured = false;            // this team captured the objective
  int kills = 0;                    // enemies destroyed by this team
  int losses = 0;                   // own UAVs destroyed (combat or crash)
  int shots = 0, hits = 0, failed_attacks = 0, detections = 0;
  int length = 0;                   // steps in the episode
  EndReason end_reason = EndReason::None;
};

// Every metric as (key, value) in the one order and spelling that replays, JSON
// output and the Python module use: doubles, bools and ints as they are,
// outcome and end_reason as their names (sim/world/world.h).
template <typename F>
void for_each_metric(const EpisodeMetrics& m, F&& f) {
  f("average_reward", m.average_reward);
  f("preservation", m.preservation);
  f("outcome", outcome_name(m.outcome));
  f("captured", m.captured);
  f("kills", m.kills);
  f("losses", m.losses);
  f("shots", m.shots);
  f("hits", m.hits);
  f("failed_attacks", m.failed_attacks);
  f("detections", m.detections);
  f("length", m.length);
  f("end_reason", end_reason_name(m.end_reason));
}

}  // namespace skyisle::sim
