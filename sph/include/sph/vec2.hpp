#pragma once
#include <cmath>

namespace sph {

// A plain 2D vector: the solver's arrays are structure-of-arrays, this is for
// the few places (motion, probes, geometry) where a point is handled as a whole.
struct Vec2 {
  double x = 0.0, y = 0.0;
};

inline Vec2 operator+(Vec2 a, Vec2 b) { return {a.x + b.x, a.y + b.y}; }
inline Vec2 operator-(Vec2 a, Vec2 b) { return {a.x - b.x, a.y - b.y}; }
inline Vec2 operator*(double s, Vec2 a) { return {s * a.x, s * a.y}; }
inline double dot(Vec2 a, Vec2 b) { return a.x * b.x + a.y * b.y; }
inline double norm(Vec2 a) { return std::sqrt(dot(a, a)); }
// k x a for the unit vector k out of the plane.
inline Vec2 perp(Vec2 a) { return {-a.y, a.x}; }

}  // namespace sph
