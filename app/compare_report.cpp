// The report of `shakebox compare`: Markdown for people, JSON for scripts.
#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

#include "analysis/summary.h"
#include "app/compare_files.h"

namespace shakebox::app::compare {

namespace {

using analysis::Agreement;
using analysis::format;

std::string number(double v) {
  if (std::isinf(v)) return v > 0 ? "+inf" : "-inf";
  return format("%.4g", v);
}

std::string sized(int w, int h) {
  return std::to_string(w) + "x" + std::to_string(h);
}

std::string valueWithSigma(const analysis::Measured& m) {
  return m.has_sigma ? number(m.value) + " ± " + number(m.sigma) : number(m.value);
}

void writeTolerances(std::ostringstream& md, const Options& o) {
  md << "Tolerances: images pass with an RMS difference <= " << number(o.tolerance.max_rms)
     << " and no channel off by more than " << o.tolerance.max_channel
     << " (8-bit levels of decoded pixels); a number is consistent when |a - b| <= "
     << number(o.numbers.sigmas) << " sqrt(sa^2 + sb^2), a profile when at least "
     << number(100.0 * o.numbers.min_consistent_fraction) << " % of its lines are.\n\n";
}

void writeImages(std::ostringstream& md, const Outcome& o) {
  if (o.images.empty()) return;
  md << "## Images\n\n| image | size | RMS | max channel | differing pixels | verdict | diff |\n"
     << "|---|---|---|---|---|---|---|\n";
  for (const ImageResult& r : o.images) {
    const auto& d = r.difference;
    md << "| " << r.name << " | ";
    if (!d.same_size) {
      md << sized(r.expected_width, r.expected_height) << " expected, "
         << sized(r.actual_width, r.actual_height) << " actual | - | - | - | size differs | |\n";
      continue;
    }
    md << sized(r.actual_width, r.actual_height) << " | " << format("%.3f", d.rms) << " | "
       << d.max_channel << " | " << d.differing_pixels << " | " << (r.passed ? "pass" : "FAIL")
       << " | " << r.diff_file << " |\n";
  }
  md << "\n";
}

void writeOneSided(std::ostringstream& md, const Outcome& o) {
  if (o.inputs.expected_only.empty() && o.inputs.actual_only.empty()) return;
  md << "## On one side only\n\n";
  for (const auto& n : o.inputs.expected_only) md << "- missing in actual: " << n << "\n";
  for (const auto& n : o.inputs.actual_only) md << "- not in expected: " << n << "\n";
  md << "\n";
}

void writeQuantities(std::ostringstream& md, const analysis::NumbersComparison& c) {
  if (c.quantities.empty()) return;
  md << "| quantity | unit | expected | actual | shift (sigma) | verdict | note |\n"
     << "|---|---|---|---|---|---|---|\n";
  for (const auto& q : c.quantities) {
    md << "| " << q.name << " | " << q.unit << " | "
       << (q.in_expected ? valueWithSigma(q.expected) : "-") << " | "
       << (q.in_actual ? valueWithSigma(q.actual) : "-") << " | ";
    if (q.agreement == Agreement::Consistent || q.agreement == Agreement::Moved) {
      md << format("%+.2f", q.shift_sigmas);
    }
    md << " | "
       << (q.agreement == Agreement::Moved ? "MOVED" : analysis::agreementName(q.agreement))
       << " | " << q.note << " |\n";
  }
  md << "\n";
}

void writeProfiles(std::ostringstream& md, const analysis::NumbersComparison& c) {
  if (c.profiles.empty()) return;
  md << "| profile | lines consistent | largest shift (sigma) | verdict | note |\n"
     << "|---|---|---|---|---|\n";
  for (const auto& p : c.profiles) {
    const bool judged = p.agreement == Agreement::Consistent || p.agreement == Agreement::Moved;
    md << "| " << p.name << " | ";
    if (judged && p.lines > 0) {
      md << p.consistent << " of " << p.lines << " ("
         << format("%.1f %%", 100.0 * p.consistent_fraction) << ")";
      if (p.empty_lines) md << ", " << p.empty_lines << " empty";
      md << " | " << format("%+.1f", p.largest_shift_sigmas) << " at " << p.coordinate << " = "
         << number(p.largest_shift_at);
    } else {
      md << " | ";
    }
    md << " | "
       << (p.agreement == Agreement::Moved ? "MOVED" : analysis::agreementName(p.agreement))
       << " | " << p.note << " |\n";
  }
  md << "\n";
}

void writeNumbers(std::ostringstream& md, const NumbersResult& r) {
  const auto& c = r.comparison;
  md << "## Numbers: " << r.name << " — " << (c.passed() ? "consistent" : "MOVED") << "\n\n";
  const auto moved = c.moved();
  if (!moved.empty()) {
    md << "Moved:\n";
    for (const auto& m : moved) md << "- " << m << "\n";
    md << "\n";
  }
  md << c.count(Agreement::Consistent) << " consistent, " << c.count(Agreement::Moved) << " moved, "
     << c.count(Agreement::OneSided) << " on one side only, " << c.count(Agreement::NotJudged)
     << " not judged (no uncertainty in the files).\n\n";
  writeProfiles(md, c);
  writeQuantities(md, c);
  for (const auto& n : c.notes) md << "Note: " << n << "\n\n";
}

nlohmann::json measured(const analysis::Measured& m, bool present) {
  if (!present) return nullptr;
  nlohmann::json j{{"value", m.value}};
  j["sigma"] = m.has_sigma ? nlohmann::json(m.sigma) : nlohmann::json(nullptr);
  return j;
}

// JSON has no infinity: a shift without any uncertainty is written as null.
nlohmann::json finiteOrNull(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

nlohmann::json quantityJson(const analysis::QuantityComparison& q) {
  const bool judged = q.agreement == Agreement::Consistent || q.agreement == Agreement::Moved;
  return {{"name", q.name},
          {"unit", q.unit},
          {"expected", measured(q.expected, q.in_expected)},
          {"actual", measured(q.actual, q.in_actual)},
          {"combined_sigma", judged ? finiteOrNull(q.combined_sigma) : nullptr},
          {"shift_sigmas", judged ? finiteOrNull(q.shift_sigmas) : nullptr},
          {"agreement", analysis::agreementName(q.agreement)},
          {"note", q.note}};
}

nlohmann::json profileJson(const analysis::ProfileComparison& p) {
  nlohmann::json shifts = nlohmann::json::array();
  for (double s : p.shift_sigmas) shifts.push_back(finiteOrNull(s));
  return {{"name", p.name},
          {"unit", p.unit},
          {"coordinate", p.coordinate},
          {"agreement", analysis::agreementName(p.agreement)},
          {"lines", p.lines},
          {"consistent_lines", p.consistent},
          {"empty_lines", p.empty_lines},
          {"consistent_fraction", p.consistent_fraction},
          {"min_consistent_fraction", p.min_consistent_fraction},
          {"largest_shift_sigmas", finiteOrNull(p.largest_shift_sigmas)},
          {"largest_shift_at", p.largest_shift_at},
          {"shift_sigmas", shifts},
          {"note", p.note}};
}

nlohmann::json imageJson(const ImageResult& r) {
  const auto& d = r.difference;
  return {{"name", r.name},
          {"expected_size", {r.expected_width, r.expected_height}},
          {"actual_size", {r.actual_width, r.actual_height}},
          {"same_size", d.same_size},
          {"rms", d.same_size ? nlohmann::json(d.rms) : nlohmann::json(nullptr)},
          {"max_channel", d.same_size ? nlohmann::json(d.max_channel) : nlohmann::json(nullptr)},
          {"differing_pixels", d.differing_pixels},
          {"passed", r.passed},
          {"diff", r.diff_file.empty() ? nlohmann::json(nullptr) : nlohmann::json(r.diff_file)}};
}

nlohmann::json numbersJson(const NumbersResult& r) {
  nlohmann::json q = nlohmann::json::array(), p = nlohmann::json::array();
  for (const auto& x : r.comparison.quantities) q.push_back(quantityJson(x));
  for (const auto& x : r.comparison.profiles) p.push_back(profileJson(x));
  return {{"name", r.name},
          {"passed", r.comparison.passed()},
          {"moved", r.comparison.moved()},
          {"profiles", p},
          {"quantities", q},
          {"notes", r.comparison.notes}};
}

}  // namespace

std::string markdownReport(const Outcome& o) {
  std::ostringstream md;
  md << "# shakebox compare\n\nExpected: `" << o.inputs.expected_root << "`, actual: `"
     << o.inputs.actual_root << "`.\n\n";
  const std::size_t pairs = o.images.size() + o.numbers.size();
  md << "**" << (o.passed() ? "PASS" : "FAIL") << "**: " << pairs << " pair(s) compared, "
     << o.failures() << " failing (images beyond tolerance, numbers moved, files on one side "
     << "only)";
  if (o.inputs.skipped) md << "; " << o.inputs.skipped << " other file(s) not compared";
  md << ".\n\n";
  writeTolerances(md, o.options);
  writeOneSided(md, o);
  writeImages(md, o);
  for (const NumbersResult& r : o.numbers) writeNumbers(md, r);
  return md.str();
}

std::string jsonReport(const Outcome& o) {
  nlohmann::json images = nlohmann::json::array(), numbers = nlohmann::json::array();
  for (const auto& r : o.images) images.push_back(imageJson(r));
  for (const auto& r : o.numbers) numbers.push_back(numbersJson(r));
  const nlohmann::json j = {
      {"expected", o.inputs.expected_root},
      {"actual", o.inputs.actual_root},
      {"passed", o.passed()},
      {"failures", o.failures()},
      {"tolerance",
       {{"max_rms", o.options.tolerance.max_rms},
        {"max_channel", o.options.tolerance.max_channel},
        {"sigmas", o.options.numbers.sigmas},
        {"min_consistent_fraction", o.options.numbers.min_consistent_fraction}}},
      {"expected_only", o.inputs.expected_only},
      {"actual_only", o.inputs.actual_only},
      {"skipped_files", o.inputs.skipped},
      {"images", images},
      {"numbers", numbers}};
  return j.dump(2) + "\n";
}

}  // namespace shakebox::app::compare
