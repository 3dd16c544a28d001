#pragma once
// The trade-off page in words (tradeoff_words.cpp): what was studied, a
// design as an engineer names it, how a design was found, and the tables'
// headers and glossaries. An engineer reading the page handed on has neither
// the study file nor the CSV column names in mind.
#include <string>
#include <vector>
#include "geometry/scene.hpp"
#include "html.hpp"
#include "report_pages.hpp"

namespace slosh::pages {

// "1.2 m x 0.6 m tank, 30 % filling".
std::string tank_words(const geometry::Scene& s);
// "roll 8 deg at 3.36 rad/s".
std::string motion_words(const geometry::MotionSpec& m);
// "vertical plate 0.144 m high at x = 0.6 m"; "no baffle" for none.
std::string layout_words(const geometry::Scene& s);
// How a design of front.json got onto the page: a family's search (under
// which budget), or one of the compared designs; whatever its source says.
std::string found_by(const json& front, const json& point);
// The same in a table cell's few words: "search", "paper case13".
std::string source_words(const json& point);

// The front and design tables: each column in words, its CSV column named.
std::vector<html::Column> design_columns(const std::vector<std::string>& ratios, std::size_t excitations);
std::vector<html::Term> design_glossary(const json& front);
// The answer table: one row per budget.
std::vector<html::Column> answer_columns(const json& front);
std::vector<html::Term> answer_glossary(const json& front);

}  // namespace slosh::pages
