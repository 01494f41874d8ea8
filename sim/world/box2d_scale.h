// sim/world/box2d_scale.h — the fixed map-unit <-> Box2D-metre scale of the arena.
// Why 1 m = 10 u: Box2D 2.4 is tuned for bodies of 0.1-10 m (b2_linearSlop 5 mm,
// b2_aabbExtension 0.1 m, b2_maxTranslation 2 m per step). At this scale a UAV
// (radius 3 u) is 0.3 m, the default island (160 x 100 u) 16 x 10 m, the map
// 80 x 50 m, and the top speed 6 u/step is 0.6 m per step — well below the 2 m
// translation clamp. A move of 0.6 m exceeds the 0.1 m AABB margin, but Box2D
// 2.4 extends each fat AABB by 4x the displacement along the motion
// (b2_aabbMultiplier), so a steadily flying UAV is re-inserted into the broad
// phase only every few steps. A smaller scale (1 m = 100 u) would keep moves
// inside the margin but shrink UAVs to 3 cm, under Box2D's comfort range.
// One env step is one Box2D second (time step 1), so a velocity in m/s is the
// flight model's u/step divided by kUnitsPerMeter.
#pragma once

namespace skyisle::sim {

constexpr double kUnitsPerMeter = 10.0;
constexpr float kBox2dTimeStep = 1.0f;
// Collision radius of a UAV body (ours; MaCA treats UAVs as points).
constexpr double kUavRadius = 3.0;

inline float to_b2(double units) { return float(units / kUnitsPerMeter); }
inline double from_b2(float metres) { return double(metres) * kUnitsPerMeter; }

}  // namespace skyisle::sim
