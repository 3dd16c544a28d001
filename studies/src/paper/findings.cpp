// The paper's findings (section 3.2), each a comparison between named
// designs, checked against our Table 4 scores with their uncertainties.
#include <cmath>
#include <initializer_list>
#include <map>
#include <fmt/format.h>
#include "report_parts.hpp"

namespace studies::paper {

namespace {

std::string verdict(bool any_against, bool any_tie) {
  return any_against ? std::string("disagrees") : any_tie ? std::string("tied within resolution error")
                                                         : std::string("agrees");
}

// The paper's findings are comparisons between named designs; a finding
// whose designs are not all scored is left out.
class FindingChecks {
 public:
  explicit FindingChecks(const std::vector<DesignScore>& d) {
    for (const auto& x : d) by_[x.name] = &x;
  }
  bool have(std::initializer_list<const char*> cases) const {
    for (const char* c : cases)
      if (!by_.count(c)) return false;
    return true;
  }
  const DesignScore& design(const char* c) const { return *by_.at(c); }
  // "case-number value" of a design's measure m.
  std::string value(const char* c, int m) const {
    return fmt::format("{} {}", case_number(c), three_decimals(value_of(design(c), m)));
  }
  // a < b beyond the error: +1; b < a beyond it: -1; tied: 0.
  int compare(const char* a, const char* b, int m) const {
    const DesignScore &x = design(a), &y = design(b);
    if (tied(value_of(x, m), error_of(x, m), value_of(y, m), error_of(y, m))) return 0;
    return value_of(x, m) < value_of(y, m) ? 1 : -1;
  }
  // Strictly increasing along the list.
  void increasing(const std::string& text, std::initializer_list<const char*> cases, int m) {
    ordered(text, cases, m, false);
  }
  // The first is below each of the others.
  void lowest(const std::string& text, std::initializer_list<const char*> cases, int m) {
    ordered(text, cases, m, true);
  }
  void add(Finding f) { found_.push_back(std::move(f)); }
  const std::vector<Finding>& found() const { return found_; }

 private:
  // Each design against the one before it (increasing) or against the first
  // (lowest): smaller is "for", a tie within the resolution error neither.
  void ordered(const std::string& text, std::initializer_list<const char*> cases, int m, bool against_first) {
    const std::vector<const char*> v(cases);
    for (const char* c : v)
      if (!by_.count(c)) return;
    bool against = false, tie = false;
    std::string ours;
    for (std::size_t k = 0; k < v.size(); ++k) {
      if (k) ours += ", ";
      ours += value(v[k], m);
      if (k) {
        const int c = compare(against_first ? v[0] : v[k - 1], v[k], m);
        against = against || c < 0;
        tie = tie || c == 0;
      }
    }
    found_.push_back({text, kMeasureNames[m], ours, verdict(against, tie)});
  }

  std::map<std::string, const DesignScore*> by_;
  std::vector<Finding> found_;
};

// The right-wall forces at H_b = D against the paper's 0.3 and 0.28 kN.
void check_force_levels(FindingChecks& f) {
  if (!f.have({"case10", "case13"})) return;
  const auto kn = [&](const char* c) { return f.design(c).right.value / 1000.0; };
  const bool close = std::abs(kn("case10") / 0.3 - 1) <= 0.25 && std::abs(kn("case13") / 0.28 - 1) <= 0.25;
  f.add({"H_b = D: vertical and T alike, right-wall force peaks about 0.3 kN (T about 0.28 kN)",
         "right-wall force mean peak / kN", fmt::format("10 {:.3f}, 13 {:.3f} kN", kn("case10"), kn("case13")),
         close ? "agrees (within 25%)" : "differs by more than 25%"});
}

void check_horizontal_poorest(FindingChecks& f) {
  if (!f.have({"case16", "case10", "case13"})) return;
  bool against = false, tie = false;
  for (const char* o : {"case10", "case13"}) {
    const int c = f.compare(o, "case16", 3);
    against = against || c < 0;
    tie = tie || c == 0;
  }
  f.add({"Horizontal baffles at the liquid level (H_b = D) are the poorest of the three types", kMeasureNames[3],
         fmt::format("{}, {}, {}", f.value("case16", 3), f.value("case10", 3), f.value("case13", 3)),
         verdict(against, tie)});
}

void check_double_vertical(FindingChecks& f) {
  if (!f.have({"case20", "case21"})) return;
  const int c = f.compare("case21", "case20", 1);
  f.add({"Double vertical + horizontal is not clearly better than vertical + horizontal", kMeasureNames[1],
         fmt::format("{}, {}", f.value("case21", 1), f.value("case20", 1)),
         c > 0 ? "disagrees" : c == 0 ? "agrees (tied within resolution error)" : "agrees"});
}

void check_recommended(FindingChecks& f, const std::vector<DesignScore>& d, const std::vector<Ranked>& ranked) {
  if (!f.have({"case19"})) return;
  std::string label;
  for (const auto& r : ranked)
    if (d[r.index].name == "case19") label = r.label;
  f.add({"Recommended design: double T", kMeasureNames[3], fmt::format("case 19 ranks {} of {}", label, d.size()),
         label == "1" ? "agrees" : label == "1=" ? "tied first" : "not first"});
}

}  // namespace

std::vector<Finding> paper_findings(const std::vector<DesignScore>& d, const std::vector<Ranked>& ranked) {
  FindingChecks f(d);
  for (int m : {1, 0}) {
    f.increasing("For a given type, a lower baffle gives larger peaks: vertical D < 0.8D < 0.6D",
                 {"case10", "case11", "case12"}, m);
    f.increasing("... T D < 0.8D < 0.6D", {"case13", "case14", "case15"}, m);
    f.increasing("... horizontal D < 0.8D < 0.6D", {"case16", "case17", "case18"}, m);
  }
  check_force_levels(f);
  f.lowest("H_b = 0.8D: the vertical baffle suppresses best (of vertical, T, horizontal)",
           {"case11", "case14", "case17"}, 0);
  f.lowest("H_b = 0.6D: the T baffle is better than the vertical", {"case15", "case12"}, 0);
  check_horizontal_poorest(f);
  f.lowest("Combined baffles: triple vertical slightly lower at P3 than double T", {"case22", "case19"}, 1);
  check_double_vertical(f);
  f.lowest("Double T best reduces the bottom impact (of the combined baffles)",
           {"case19", "case20", "case21", "case22"}, 2);
  check_recommended(f, d, ranked);
  return f.found();
}

std::string findings_table(const std::vector<Finding>& findings, const std::string& reference) {
  std::string md = "\n### The paper's findings (section 3.2) against ours\n\n";
  md += "Each finding as the paper states it, the measure it is checked on (ratios to " + reference +
        "), our values, and whether ours agree; a difference smaller than the resolution error counts as a tie, "
        "neither for nor against.\n\n";
  md += md_row({"finding", "measure", "ours", "verdict"}) + md_rule(4);
  for (const auto& f : findings) md += md_row({f.text, f.measure, f.ours, f.verdict});
  return md;
}

}  // namespace studies::paper
