#pragma once
#include <filesystem>
#include <string>
#include <vector>
#include <nlohmann/json.hpp>
#include "geometry/scene.hpp"
#include "studies/load_stats.hpp"
#include "studies/study_file.hpp"

// Ensembles (docs/ensembles.md): replicas of one scene that differ only by a
// seeded jitter of the initial fluid positions (geometry::EnsembleSpec), run
// as the members of a study, and the spread of their peak statistics.
namespace studies {

// Member k of a case's ensemble is the case "<case>.r<kk>" (two digits, three
// past 100 replicas).
std::string member_name(const std::string& case_name, int k, int replicas);

// A study with every case whose scene asks for replicas > 1 (ensemble.replicas,
// or an override of it) replaced by its members, each the case with
// ensemble.replica set. Other cases, and cases that do not resolve (their
// error comes when the study runs), are kept as they are. The selection
// `cases` is expanded the same way (a case name selects all its members).
struct ExpandedStudy {
  Study study;
  std::vector<std::string> selection;
  bool has_ensembles = false;
};
ExpandedStudy expand_replicas(const Study& study, const std::vector<std::string>& cases,
                              const std::vector<std::string>& overrides);

// The ensemble rows of a study folder: one per case with members, its
// scene facts (from the first member), members/finished/unstable counts,
// the total wall time, and for every <column>_mean_peak, _max_peak and
// _largest of the member rows the replica mean under the same name and
// <name>_sd, <name>_ci95 beside it (members that completed only: an
// unstable member's peaks are of a cut-short run). Member rows carry
// "ensemble" and "replica" (case_row).
std::vector<nlohmann::ordered_json> ensemble_rows(const std::vector<nlohmann::ordered_json>& member_rows);

// For each ensemble of the folder, each probe and load column, raw and
// filtered: the k-th impact peak's spread over the completed members (peak k
// of each member, in time order; n says how many members had a k-th peak),
// recomputed from the members' histories as case_row does.
nlohmann::ordered_json peaks_by_index(const std::filesystem::path& dir,
                                      const std::vector<nlohmann::ordered_json>& member_rows,
                                      const std::vector<geometry::Scene>& member_scenes);

// DIR/ensemble.csv (ensemble_rows) and DIR/ensemble.json (the same rows with
// their peaks_by_index), written atomically.
void write_ensemble_summary(const std::filesystem::path& dir, const Study& study,
                            const std::vector<nlohmann::ordered_json>& member_rows,
                            const std::vector<geometry::Scene>& member_scenes);

}  // namespace studies
