#pragma once
#include <string>
#include <vector>
#include "geometry/scene.hpp"
#include "sph/vec2.hpp"

// Baffle layouts: validity, material, exposed faces and dummy particles of the
// plates. Everything here is in the tank frame, metres. docs/geometry.md.
namespace geometry {

// The thinnest plate this dx can represent: fluid on the two faces of a plate
// must not see each other through it, thickness + dx >= 3h with h = h_factor dx
// (the kernel support is 3h; a fluid particle stands dx/2 off each face).
double min_plate_thickness(double dx, double h_factor);

// "baffles[1] (b1)": how messages name a baffle.
std::string baffle_label(const Scene& scene, std::size_t index);

// Check the baffle layout of a scene before any particle is made: every plate
// inside the tank, no plate of one baffle touching or overlapping a plate of
// another, no gap narrower than dx between two plates or between a plate and a
// tank wall, every plate at least min_plate_thickness thick and dx long, names
// unique, no probe inside a plate. Throws SceneError (one line, naming the
// baffle by index and name and the dimension). parse_scene and build_problem
// call it.
void check_layout(const Scene& scene);

// Material of a layout: plate cross-section area per metre of tank (m^2/m;
// where plates of one baffle overlap the area counts once) and total plate
// length (m; each plate's long dimension, as laid out).
struct Material {
  double area = 0.0;
  double length = 0.0;
};
Material material(const Baffle& baffle);
Material material(const Scene& scene);

// A face of a baffle exposed to the fluid: the segment a..b with the unit
// normal n pointing out of the plate into the fluid. Parts of plate faces that
// lie against another plate of the same baffle, inside it, or against a tank
// wall are not exposed.
struct Face {
  sph::Vec2 a, b, n;
  std::size_t plate = 0;  // index into Baffle::plates
  double length() const;
};
std::vector<Face> exposed_faces(const Baffle& baffle, const TankSpec& tank);

// Dummy particle positions of one plate: n = max(1, round(extent/dx)) layers
// along each axis at spacing extent/n, half a spacing inside the surfaces.
std::vector<sph::Vec2> plate_lattice(const Plate& plate, double dx);

// Dummy particles of a whole baffle: each plate's lattice, leaving out points
// already inside an earlier plate of the baffle (joined plates overlap), each
// with the normal of its nearest exposed face (ties, at corners, average).
//
// A plate a few layers thick gives each face only the layers up to its
// mid-plane (the rest belong to the other face and carry the other side's
// pressure). A 3-layer plate (0.024 m at dx = 0.008) left one face a single
// layer and fluid was pushed into the plate within about one roll period. So
// each exposed face of a plate thinner than tank.wall_layers layers also gets
// copies of the lattice points of its first wall_layers / 2 layers that belong
// to the other face: far-side layers, with the face's normal and a reach that
// ends at the mid-plane, seen only by that face's fluid (docs/geometry.md).
//
// reach: how far behind the dummy (along n) a fluid particle may lie and still
// interact with it: 1.5 dx for the plate's own dummies, T/2 - depth for copies.
struct BaffleDummies {
  std::vector<sph::Vec2> X, n;
  std::vector<double> reach;
  std::vector<bool> far_side;  // a far-side layer, outside the plate
};
BaffleDummies baffle_dummies(const Baffle& baffle, const TankSpec& tank, double dx);

// Euclidean distance from a point to a plate (0 inside it).
double distance_to_plate(sph::Vec2 p, const Plate& plate);

}  // namespace geometry
