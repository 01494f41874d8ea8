// sim/world/types.h — small value types shared by the whole simulation.
// Frame (README "Frame and units"): map units (u), origin bottom-left, x right, y up. Angles are
// radians inside the code, measured counter-clockwise from +x; JSON uses degrees.
#pragma once
#include <cmath>
#include <cstdint>

namespace skyisle::sim {

struct Vec2 {
  double x = 0.0;
  double y = 0.0;
  friend bool operator==(const Vec2&, const Vec2&) = default;
};

inline Vec2 operator+(Vec2 a, Vec2 b) { return {a.x + b.x, a.y + b.y}; }
inline Vec2 operator-(Vec2 a, Vec2 b) { return {a.x - b.x, a.y - b.y}; }
inline Vec2 operator*(Vec2 a, double s) { return {a.x * s, a.y * s}; }
inline double dot(Vec2 a, Vec2 b) { return a.x * b.x + a.y * b.y; }
inline double cross(Vec2 a, Vec2 b) { return a.x * b.y - a.y * b.x; }
inline double length(Vec2 a) { return std::sqrt(dot(a, a)); }

constexpr double kPi = 3.14159265358979323846;
constexpr double deg_to_rad(double d) { return d * kPi / 180.0; }
constexpr double rad_to_deg(double r) { return r * 180.0 / kPi; }

// Wrap an angle to (-pi, pi].
inline double wrap_angle(double a) {
  a = std::fmod(a + kPi, 2.0 * kPi);
  if (a <= 0.0) a += 2.0 * kPi;
  return a - kPi;
}

enum class TeamId : uint8_t { Red = 0, Blue = 1 };
enum class UavType : uint8_t { Fighter = 0, Recon = 1 };

inline int other_team(int team) { return 1 - team; }
// The name replays, JSON output, the CLI and the Python module use for a side.
inline const char* team_name(int team) { return team == 0 ? "red" : "blue"; }

}  // namespace skyisle::sim
