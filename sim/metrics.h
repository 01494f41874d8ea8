// sim/metrics.h — per-episode metrics (paper 3.4).
#pragma once
#include "sim/world.h"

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

}  // namespace skyisle::sim
