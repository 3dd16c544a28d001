#pragma once
#include <string>
#include <nlohmann/json.hpp>
#include "geometry/scene.hpp"

// The resolved scene as data: every field the solver and the measurements
// read, defaults filled in, in a fixed key order. Two scene files that resolve
// to the same scene (a default written out or left implicit, keys in another
// order, a study case or a plain scene) give the same record and hash, and a
// change of any number that affects the run changes the hash. This is what a
// study or an optimizer compares to decide that a finished run can be reused.
namespace studies {

nlohmann::json scene_record(const geometry::Scene& scene);

// 16 hex digits (FNV-1a 64 of the record's compact JSON text). A motion table
// enters by the FNV hash of its file's bytes, so an edited table is a new scene.
std::string scene_hash(const geometry::Scene& scene);

// FNV-1a 64 of a byte string, as 16 hex digits.
std::string fnv1a_hex(const std::string& bytes);

}  // namespace studies
