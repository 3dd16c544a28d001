// The parts of a run's summary.json (private to studies/src; run.cpp
// assembles them).
#pragma once

#include <map>
#include <string>

#include <nlohmann/json.hpp>

#include "geometry/scene.hpp"
#include "sph/solver.hpp"
#include "studies/reference.hpp"
#include "studies/run.hpp"

namespace studies {

// summary.json's account of the run itself: scene, counts, steps, health, time.
nlohmann::json run_record(const geometry::Scene& scene, const sph::Solver& solver, const RunResult& r, double mass0,
                          double period);

// The typed peak statistics of every probe and load of r (r.probe_peaks,
// r.load_peaks), and the same as summary.json's "probes" and "loads", with
// each probe's error against its reference data.
void measure_peaks(const geometry::Scene& scene, const std::map<std::string, ReferenceSeries>& reference_series,
                   double period, RunResult& r);

}  // namespace studies
