#include "study/spec.h"

#include <toml++/toml.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

namespace shakebox::study {

namespace fs = std::filesystem;

namespace {

const std::vector<std::string> kTopKeys = {"name",   "description", "config", "seeds", "measure",
                                           "window", "base",        "cases",  "axes",
                                           "beyond"};
const std::vector<std::string> kBeyondKeys = {"question", "headline"};
const std::vector<std::string> kWindowKeys = {"skip_periods", "average_periods"};

std::string readFile(const std::string& path, const std::string& what) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw ConfigError(path + ": is a directory, not " + what);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path + ": cannot open " + what + ": " + std::strerror(errno));
  return std::string(std::istreambuf_iterator<char>(in), {});
}

std::string at(const std::string& path, const toml::node& node) {
  return path + ":" + std::to_string(node.source().begin.line);
}

// The TOML text of a value, as the config parser reads it back.
std::string tomlText(const toml::node& node) {
  std::ostringstream out;
  node.visit([&](const auto& n) { out << n; });
  return out.str();
}

// The shortest decimal that reads back as `v`.
std::string shortest(double v) {
  char text[40];
  for (int digits = 6; digits <= 17; ++digits) {
    std::snprintf(text, sizeof text, "%.*g", digits, v);
    if (std::strtod(text, nullptr) == v) break;
  }
  return text;
}

AxisValue axisValue(const toml::node& node, const std::string& where) {
  AxisValue v;
  v.where = where;
  v.toml = tomlText(node);
  if (const auto* i = node.as_integer()) {
    v.numeric = true;
    v.number = static_cast<double>(i->get());
    v.label = std::to_string(i->get());
  } else if (const auto* f = node.as_floating_point()) {
    v.numeric = true;
    v.number = f->get();
    v.label = shortest(f->get());
    // A float stays one to the eye: 3.0, not 3.
    if (v.label.find_first_of(".eni") == std::string::npos) v.label += ".0";
  } else if (const auto* s = node.as_string()) {
    v.label = s->get();
  } else if (const auto* b = node.as_boolean()) {
    v.label = b->get() ? "true" : "false";
  } else {
    v.label = v.toml;
  }
  return v;
}

struct Leaf {
  std::string key;  // section.key
  const toml::node* node;
};

// Every leaf of a table whose keys are config keys, written either quoted
// ("box.width_cm" = 40) or in sub-tables ([base.box] width_cm = 40), in file
// order.
void leaves(const toml::table& table, const std::string& prefix, std::vector<Leaf>& out) {
  for (const auto& [key, node] : table) {
    const std::string name = prefix + std::string(key.str());
    if (const toml::table* t = node.as_table())
      leaves(*t, name + ".", out);
    else
      out.push_back({name, &node});
  }
}

std::vector<Leaf> sortedLeaves(const toml::table& table) {
  std::vector<Leaf> out;
  leaves(table, "", out);
  std::stable_sort(out.begin(), out.end(), [](const Leaf& a, const Leaf& b) {
    const auto& pa = a.node->source().begin;
    const auto& pb = b.node->source().begin;
    return pa.line != pb.line ? pa.line < pb.line : pa.column < pb.column;
  });
  return out;
}

void checkSeedKey(const std::string& key, const std::string& where) {
  if (key == "run.seed")
    throw ConfigError(where +
                      ": run.seed is set by the study: write seeds = N or seeds = [...] "
                      "at the top of the file instead");
}

std::vector<std::uint64_t> parseSeeds(const toml::node& node, const std::string& where) {
  std::vector<std::uint64_t> seeds;
  if (const auto* count = node.as_integer()) {
    if (count->get() < 1 || count->get() > 100000)
      throw ConfigError(where + ": seeds = " + std::to_string(count->get()) +
                        " is out of range: allowed 1..100000 (seeds 1..N), or a list of seeds");
    for (std::int64_t s = 1; s <= count->get(); ++s) seeds.push_back(static_cast<std::uint64_t>(s));
    return seeds;
  }
  const toml::array* list = node.as_array();
  if (list == nullptr)
    throw ConfigError(where + ": seeds = " + tomlText(node) +
                      " has the wrong type: expected a count (seeds = 3) or a list of seeds "
                      "(seeds = [1, 2, 7])");
  if (list->empty()) throw ConfigError(where + ": seeds = []: a study needs at least one seed");
  for (const toml::node& s : *list) {
    const auto* i = s.as_integer();
    if (i == nullptr || i->get() < 0)
      throw ConfigError(where + ": seeds holds " + tomlText(s) +
                        ", which is not a seed: seeds are integers >= 0");
    const auto seed = static_cast<std::uint64_t>(i->get());
    if (std::count(seeds.begin(), seeds.end(), seed))
      throw ConfigError(where + ": seeds holds " + std::to_string(seed) +
                        " twice: each seed is one realisation");
    seeds.push_back(seed);
  }
  return seeds;
}

std::vector<Measure> parseMeasures(const toml::node& node, const std::string& where) {
  std::vector<const toml::node*> names;
  if (node.is_string()) {
    names.push_back(&node);
  } else if (const toml::array* list = node.as_array()) {
    for (const toml::node& n : *list) names.push_back(&n);
  } else {
    throw ConfigError(where + ": measure = " + tomlText(node) +
                      " has the wrong type: expected a list of names, e.g. measure = "
                      "[\"peak_flux\", \"surface_cm\"]");
  }
  if (names.empty())
    throw ConfigError(where + ": measure = []: name at least one measurement (known: " + [] {
      std::string all;
      for (const auto& n : measureNames()) all += (all.empty() ? "" : ", ") + n;
      return all;
    }() + ")");
  std::vector<Measure> out;
  for (const toml::node* n : names) {
    const auto* s = n->as_string();
    if (s == nullptr)
      throw ConfigError(where + ": measure holds " + tomlText(*n) +
                        ", which is not a name: write measurements as strings, e.g. \"peak_flux\"");
    const MeasureInfo* m = findMeasure(s->get());
    if (m == nullptr) {
      std::string all;
      for (const auto& name : measureNames()) all += (all.empty() ? "" : ", ") + name;
      throw ConfigError(where + ": unknown measurement \"" + s->get() + "\"; did you mean \"" +
                        closestName(s->get(), measureNames()) + "\"? (known: " + all + ")");
    }
    if (std::count(out.begin(), out.end(), m->measure))
      throw ConfigError(where + ": measure names \"" + m->name + "\" twice");
    out.push_back(m->measure);
  }
  return out;
}

int windowInteger(const toml::node& node, const std::string& key, int lo,
                  const std::string& where) {
  const auto* i = node.as_integer();
  if (i == nullptr)
    throw ConfigError(where + ": window." + key + " = " + tomlText(node) +
                      " has the wrong type: expected an integer (periods)");
  if (i->get() < lo || i->get() > 1000000)
    throw ConfigError(where + ": window." + key + " = " + std::to_string(i->get()) +
                      " is out of range: allowed " + std::to_string(lo) + "..1000000");
  return static_cast<int>(i->get());
}

// The qualified config key whose name is closest to `name`.
std::string closestQualifiedKey(const std::string& name) {
  std::vector<std::string> names;
  for (const auto& k : configKeys()) names.push_back(k.name);
  const std::string best = closestName(name, names);
  for (const auto& k : configKeys())
    if (k.name == best) return k.qualified();
  return best;
}

// A key of [base] or [axes]: "section.key", checked for its form here; its
// name and value by the config parser.
void checkKeyForm(const std::string& key, const std::string& table, const std::string& where) {
  if (std::count(key.begin(), key.end(), '.') == 1) return;
  std::string hint;
  if (key.find('.') == std::string::npos)
    hint = " (did you mean '" + closestQualifiedKey(key) + "'?)";
  throw ConfigError(where + ": [" + table + "] key '" + key +
                    "' is not section.key: write config keys as \"box.frequency_hz\" = ..." + hint);
}

// [beyond]: question (a non-empty string) and headline (a quantity of the
// study's measurements).
BeyondSpec parseBeyond(const toml::node& node, const std::vector<Measure>& measures,
                       const std::string& path) {
  const toml::table* t = node.as_table();
  if (t == nullptr)
    throw ConfigError(at(path, node) +
                      ": 'beyond' must be a table: [beyond] with question = \"...\" and "
                      "headline = \"<quantity>\"");
  BeyondSpec b;
  b.where = at(path, node);
  std::vector<std::string> known;
  for (Measure m : measures)
    for (const Quantity& q : info(m).quantities) known.push_back(q.name);
  std::string all;
  for (const auto& k : known) all += (all.empty() ? "" : ", ") + k;
  for (const auto& [key, value] : *t) {
    const std::string k(key.str());
    const std::string where = at(path, value);
    if (std::find(kBeyondKeys.begin(), kBeyondKeys.end(), k) == kBeyondKeys.end())
      throw ConfigError(where + ": unknown key beyond." + k + "; did you mean '" +
                        closestName(k, kBeyondKeys) + "'? (allowed: question, headline)");
    const auto* text = value.as_string();
    if (text == nullptr)
      throw ConfigError(where + ": beyond." + k + " = " + tomlText(value) +
                        " has the wrong type: expected a string");
    if (k == "question") {
      b.question = text->get();
      if (b.question.find_first_not_of(" \t") == std::string::npos)
        throw ConfigError(where + ": beyond.question is empty: name the paper's open question");
    } else {
      b.headline = text->get();
      if (std::find(known.begin(), known.end(), b.headline) == known.end())
        throw ConfigError(where + ": beyond.headline = \"" + b.headline +
                          "\" is not a quantity of this study's measurements; did you mean \"" +
                          closestName(b.headline, known) + "\"? (allowed: " + all +
                          "; add its measurement to measure to head with it)");
    }
  }
  if (b.question.empty())
    throw ConfigError(b.where +
                      ": [beyond] needs question = \"...\": the paper's open question it answers");
  if (b.headline.empty())
    throw ConfigError(b.where + ": [beyond] needs headline = \"<quantity>\" (allowed: " + all +
                      ")");
  return b;
}

// "grains.count = 950, box.width_cm = 60": a [[cases]] table's settings.
std::string caseText(const StudySpec& spec, std::size_t k) {
  std::string out;
  for (const Axis& a : spec.axes)
    if (a.linked) out += (out.empty() ? "" : ", ") + a.key + " = " + a.values[k].label;
  return out;
}

// The same values (20 and 20.0 are the same width).
bool sameCase(const StudySpec& spec, std::size_t j, std::size_t k) {
  for (const Axis& a : spec.axes) {
    if (!a.linked) continue;
    const AxisValue &x = a.values[j], &y = a.values[k];
    if (x.numeric && y.numeric ? x.number != y.number : x.label != y.label) return false;
  }
  return true;
}

// [[cases]]: an array of tables, each one case of keys varied together
// (e.g. the box width and the grain count). Every table names the same keys;
// they become linked axes that share one index.
void parseLinkedCases(const toml::node& node, const std::string& path, const std::string& dir,
                      const std::set<std::string>& base_keys, StudySpec& spec) {
  const toml::array* tables = node.as_array();
  if (tables == nullptr || !tables->is_array_of_tables())
    throw ConfigError(at(path, node) +
                      ": 'cases' must be an array of tables: write each case as a [[cases]] "
                      "table of config keys, e.g. [[cases]] \"box.width_cm\" = 120 "
                      "\"grains.count\" = 1900");
  if (tables->empty())
    throw ConfigError(at(path, node) + ": cases = []: write at least one [[cases]] table");
  spec.cases_where = at(path, *tables->get(0));
  std::size_t first_axis = spec.axes.size();
  for (std::size_t k = 0; k < tables->size(); ++k) {
    const toml::table& table = *tables->get(k)->as_table();
    const std::string where_case = at(path, table) + " ([[cases]] " + std::to_string(k + 1) +
                                   " of " + std::to_string(tables->size()) + ")";
    const std::vector<Leaf> keys = sortedLeaves(table);
    if (keys.empty())
      throw ConfigError(where_case +
                        ": an empty case: name the config keys it sets, e.g. "
                        "\"box.width_cm\" = 120");
    std::set<std::string> seen;
    std::vector<ConfigSetting> settings = spec.base;
    for (const Leaf& leaf : keys) {
      const std::string where = at(path, *leaf.node) + " ([[cases]] " + std::to_string(k + 1) +
                                " of " + std::to_string(tables->size()) + ", " + leaf.key + ")";
      checkKeyForm(leaf.key, "cases", where);
      checkSeedKey(leaf.key, where);
      if (base_keys.count(leaf.key))
        throw ConfigError(where + ": \"" + leaf.key +
                          "\" is both in [base] and in [[cases]]: keep it in one of them");
      if (leaf.node->is_array() || leaf.node->is_table())
        throw ConfigError(where + ": " + leaf.key + " = " + tomlText(*leaf.node) +
                          " is not a single value: a case sets one value per key (lists of "
                          "values go in [axes])");
      if (!seen.insert(leaf.key).second)
        throw ConfigError(where + ": \"" + leaf.key + "\" is set twice in this case");
      auto axis = std::find_if(spec.axes.begin() + static_cast<std::ptrdiff_t>(first_axis),
                               spec.axes.end(), [&](const Axis& a) { return a.key == leaf.key; });
      if (axis == spec.axes.end()) {
        if (k > 0)
          throw ConfigError(
              where + ": \"" + leaf.key + "\" is not in the first case (" + spec.cases_where +
              "): every [[cases]] table sets the same keys, here " + caseText(spec, 0));
        Axis a;
        a.key = leaf.key;
        a.where = where;
        a.linked = true;
        spec.axes.push_back(std::move(a));
        axis = spec.axes.end() - 1;
      }
      AxisValue value = axisValue(*leaf.node, where);
      settings.push_back({leaf.key + "=" + value.toml, where, dir});
      axis->values.push_back(std::move(value));
    }
    // The case's values together on the base: a position checked against
    // the case's own width.
    (void)parseConfigSettings(spec.config_text, spec.config_path, settings);
    for (std::size_t a = first_axis; a < spec.axes.size(); ++a)
      if (!seen.count(spec.axes[a].key))
        throw ConfigError(where_case + ": this case does not set \"" + spec.axes[a].key +
                          "\", which the first case (" + spec.cases_where +
                          ") does: every [[cases]] table sets the same keys");
    for (std::size_t j = 0; j < k; ++j)
      if (sameCase(spec, j, k))
        throw ConfigError(where_case + ": the same case as [[cases]] " + std::to_string(j + 1) +
                          " (" + caseText(spec, j) + "): each case is listed once");
  }
  spec.linked_cases = tables->size();
}

}  // namespace

bool Axis::numeric() const {
  return std::all_of(values.begin(), values.end(), [](const AxisValue& v) { return v.numeric; });
}

StudySpec parseStudySpec(const std::string& text, const std::string& path) {
  StudySpec spec;
  spec.path = path;
  spec.text = text;
  spec.name = fs::path(path).stem().string();
  const std::string dir = fs::path(path).parent_path().string();
  toml::table root;
  try {
    root = toml::parse(text, path);
  } catch (const toml::parse_error& e) {
    throw ConfigError(path + ":" + std::to_string(e.source().begin.line) + ":" +
                      std::to_string(e.source().begin.column) +
                      ": TOML syntax error: " + std::string(e.description()));
  }
  for (const auto& [key, node] : root) {
    const std::string k(key.str());
    if (std::find(kTopKeys.begin(), kTopKeys.end(), k) == kTopKeys.end())
      throw ConfigError(at(path, node) + ": unknown key '" + k +
                        "' in the study file; did you "
                        "mean '" +
                        closestName(k, kTopKeys) +
                        "'? (allowed: name, description, config, seeds, measure, [window], "
                        "[base], [[cases]], [axes], [beyond]; config keys go under [base], "
                        "[[cases]] or [axes])");
  }
  auto text_of = [&](const char* key) -> std::string {
    const toml::node* n = root.get(key);
    if (n == nullptr) return "";
    if (!n->is_string())
      throw ConfigError(at(path, *n) + ": " + key + " = " + tomlText(*n) +
                        " has the wrong type: expected a string");
    return n->as_string()->get();
  };
  if (const std::string name = text_of("name"); !name.empty()) spec.name = name;
  spec.description = text_of("description");
  if (const std::string config = text_of("config"); !config.empty()) {
    fs::path p(config);
    if (p.is_relative()) p = fs::path(dir) / p;
    spec.config_path = p.lexically_normal().string();
    spec.config_text = readFile(spec.config_path, "the run config named by config = \"" + config +
                                                      "\" (" + at(path, *root.get("config")) + ")");
  }

  const toml::node* seeds = root.get("seeds");
  if (seeds == nullptr)
    throw ConfigError(path + ": missing seeds: write seeds = 3 (seeds 1, 2, 3) or seeds = [...]");
  spec.seeds = parseSeeds(*seeds, at(path, *seeds));

  const toml::node* measure = root.get("measure");
  if (measure == nullptr)
    throw ConfigError(path +
                      ": missing measure: name what each run measures, e.g. measure = "
                      "[\"peak_flux\", \"surface_cm\"]");
  spec.measure_where = at(path, *measure);
  spec.measures = parseMeasures(*measure, spec.measure_where);

  if (const toml::node* w = root.get("window")) {
    const toml::table* t = w->as_table();
    if (t == nullptr) throw ConfigError(at(path, *w) + ": 'window' must be a table ([window])");
    for (const auto& [key, node] : *t) {
      const std::string k(key.str());
      if (k == "skip_periods")
        spec.window.skip_periods = windowInteger(node, k, 0, at(path, node));
      else if (k == "average_periods")
        spec.window.average_periods = windowInteger(node, k, 1, at(path, node));
      else
        throw ConfigError(at(path, node) + ": unknown key window." + k + "; did you mean '" +
                          closestName(k, kWindowKeys) +
                          "'? (allowed: skip_periods, average_periods)");
    }
  }

  if (const toml::node* b = root.get("beyond")) spec.beyond = parseBeyond(*b, spec.measures, path);

  std::set<std::string> base_keys;
  if (const toml::node* b = root.get("base")) {
    const toml::table* t = b->as_table();
    if (t == nullptr) throw ConfigError(at(path, *b) + ": 'base' must be a table ([base])");
    for (const Leaf& leaf : sortedLeaves(*t)) {
      const std::string where = at(path, *leaf.node) + " ([base])";
      checkKeyForm(leaf.key, "base", where);
      checkSeedKey(leaf.key, where);
      spec.base.push_back({leaf.key + "=" + tomlText(*leaf.node), where, dir});
      base_keys.insert(leaf.key);
    }
  }
  // The base alone, so that its mistakes are named before any case's.
  (void)parseConfigSettings(spec.config_text, spec.config_path, spec.base);
  if (const toml::node* c = root.get("cases")) parseLinkedCases(*c, path, dir, base_keys, spec);
  if (const toml::node* a = root.get("axes")) {
    const toml::table* t = a->as_table();
    if (t == nullptr) throw ConfigError(at(path, *a) + ": 'axes' must be a table ([axes])");
    for (const Leaf& leaf : sortedLeaves(*t)) {
      const std::string where = at(path, *leaf.node);
      checkKeyForm(leaf.key, "axes", where + " ([axes])");
      checkSeedKey(leaf.key, where + " ([axes])");
      if (base_keys.count(leaf.key))
        throw ConfigError(where + ": \"" + leaf.key +
                          "\" is both in [base] and in [axes]: keep it in one of them");
      for (const Axis& other : spec.axes)
        if (other.key == leaf.key)
          throw ConfigError(other.linked
                                ? where + ": \"" + leaf.key + "\" is both in [[cases]] (" +
                                      other.where + ") and in [axes]: keep it in one of them"
                                : where + ": the axis \"" + leaf.key + "\" is given twice");
      const toml::array* values = leaf.node->as_array();
      if (values == nullptr)
        throw ConfigError(where + ": [axes] \"" + leaf.key + "\" = " + tomlText(*leaf.node) +
                          " is not a list: an axis is a list of values, e.g. \"" + leaf.key +
                          "\" = [" + tomlText(*leaf.node) + ", ...]");
      if (values->empty())
        throw ConfigError(where + ": [axes] \"" + leaf.key +
                          "\" = [] is empty: an axis needs at least one value");
      Axis axis;
      axis.key = leaf.key;
      axis.where = where;
      std::set<std::string> seen;
      for (std::size_t k = 0; k < values->size(); ++k) {
        const toml::node& v = *values->get(k);
        const std::string vwhere = at(path, v) + " ([axes] " + leaf.key + ", value " +
                                   std::to_string(k + 1) + " of " + std::to_string(values->size()) +
                                   ")";
        if (v.is_array() || v.is_table())
          throw ConfigError(vwhere + ": " + tomlText(v) +
                            " is not a single value: an axis lists numbers, strings or booleans");
        AxisValue value = axisValue(v, vwhere);
        if (!seen.insert(value.label).second)
          throw ConfigError(vwhere + ": the value " + value.label + " is listed twice");
        // The value's type and range, alone on the base: a clear message
        // here rather than in the first case that uses it.
        std::vector<ConfigSetting> settings = spec.base;
        settings.push_back({leaf.key + "=" + value.toml, vwhere, dir});
        (void)parseConfigSettings(spec.config_text, spec.config_path, settings);
        axis.values.push_back(std::move(value));
      }
      spec.axes.push_back(std::move(axis));
    }
  }
  return spec;
}

StudySpec loadStudySpec(const std::string& path) {
  return parseStudySpec(readFile(path, "a study file"), path);
}

}  // namespace shakebox::study
