#include "studies/reference.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <fmt/format.h>
#include "sph/csv.hpp"

namespace studies {

namespace {

sph::io::CsvTable read_table(const std::filesystem::path& csv) {
  try {
    return sph::io::CsvTable::read(csv, sph::io::CsvHeader::optional);
  } catch (const sph::io::CsvError& e) {
    if (e.line() == 0) throw std::runtime_error(fmt::format("reference series {}: cannot be read", csv.string()));
    throw std::runtime_error(fmt::format("reference series {}", e.what()));
  }
}

}  // namespace

ReferenceSeries read_reference_series(const std::filesystem::path& csv) {
  const sph::io::CsvTable table = read_table(csv);
  auto not_two_numbers = [&](std::size_t r) {
    return std::runtime_error(fmt::format("reference series {}: line {}: expected two numbers 't, value', got '{}'",
                                          csv.string(), table.line(r), table.text(r)));
  };
  if (table.rows() > 0 && table.width() < 2) throw not_two_numbers(0);
  ReferenceSeries s;
  for (std::size_t r = 0; r < table.rows(); ++r) {
    double t = 0, v = 0;
    try {
      t = table.number(r, 0);
      v = table.number(r, 1);
    } catch (const sph::io::CsvError&) {
      throw not_two_numbers(r);
    }
    if (!s.t.empty() && t <= s.t.back())
      throw std::runtime_error(fmt::format("reference series {}: line {}: t = {} does not increase (previous {})",
                                           csv.string(), table.line(r), t, s.t.back()));
    s.t.push_back(t);
    s.v.push_back(v);
  }
  if (s.t.size() < 2) throw std::runtime_error(fmt::format("reference series {}: fewer than two samples", csv.string()));
  return s;
}

nlohmann::json SeriesError::to_json() const {
  return {{"samples", samples}, {"rms", rms}, {"bias", bias}, {"max_abs", max_abs}, {"nrms", nrms}};
}

SeriesError compare_series(const std::vector<double>& t, const std::vector<double>& v, const ReferenceSeries& ref) {
  SeriesError e;
  if (t.size() < 2) return e;
  double sum2 = 0, sum = 0, refmax = 0;
  std::size_t j = 0;
  for (std::size_t k = 0; k < ref.t.size(); ++k) {
    const double tr = ref.t[k];
    if (tr < t.front() || tr > t.back()) continue;
    while (j + 1 < t.size() - 1 && t[j + 1] < tr) ++j;
    const double a = (t[j + 1] > t[j]) ? (tr - t[j]) / (t[j + 1] - t[j]) : 0.0;
    const double ours = v[j] + std::clamp(a, 0.0, 1.0) * (v[j + 1] - v[j]);
    const double d = ours - ref.v[k];
    sum += d;
    sum2 += d * d;
    e.max_abs = std::max(e.max_abs, std::abs(d));
    refmax = std::max(refmax, std::abs(ref.v[k]));
    ++e.samples;
  }
  if (e.samples == 0) return e;
  e.rms = std::sqrt(sum2 / static_cast<double>(e.samples));
  e.bias = sum / static_cast<double>(e.samples);
  e.nrms = refmax > 0 ? e.rms / refmax : 0.0;
  return e;
}

nlohmann::json compare_peaks(const nlohmann::json& peaks, const std::vector<double>& reference) {
  nlohmann::json out;
  nlohmann::json rows = nlohmann::json::array();
  double abs_sum = 0, ours_sum = 0, ref_sum = 0;
  std::size_t n = 0;
  for (std::size_t k = 0; k < reference.size(); ++k) {
    nlohmann::json row = {{"k", k + 1}, {"reference", reference[k]}};
    if (peaks.is_array() && k < peaks.size()) {
      const double v = peaks[k]["value"].get<double>();
      const double err = 100.0 * (v - reference[k]) / reference[k];
      row["value"] = v;
      row["error_pct"] = err;
      abs_sum += std::abs(err);
      ours_sum += v;
      ref_sum += reference[k];
      ++n;
    }
    rows.push_back(row);
  }
  out["peaks"] = rows;
  out["compared"] = n;
  if (n > 0) {
    out["mean_abs_error_pct"] = abs_sum / static_cast<double>(n);
    out["mean_peak_error_pct"] = 100.0 * (ours_sum - ref_sum) / ref_sum;
  }
  return out;
}

}  // namespace studies
