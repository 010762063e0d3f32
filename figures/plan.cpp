#include "figures/plan.h"

#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "core/run.h"

namespace shakebox::figures {

namespace fs = std::filesystem;

namespace {

toml::table parseFile(const std::string& path) {
  try {
    return toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    std::ostringstream m;
    m << path << ":" << e.source().begin.line << ":" << e.source().begin.column << ": "
      << e.description();
    throw ConfigError(m.str());
  }
}

std::string leadingComment(const std::string& path) {
  std::ifstream in(path);
  std::string text, line;
  while (std::getline(in, line) && line.rfind("#", 0) == 0) {
    const auto start = line.find_first_not_of("# ");
    if (start == std::string::npos) continue;
    if (!text.empty()) text.push_back(' ');
    text.append(line, start, std::string::npos);
  }
  return text;
}

std::vector<std::uint64_t> seedArray(const toml::node* node, const std::string& key,
                                     const std::string& path) {
  std::vector<std::uint64_t> seeds;
  const toml::array* a = node ? node->as_array() : nullptr;
  if (a == nullptr || a->empty())
    throw ConfigError(path + ": '" + key + "' must be a non-empty array of seeds, e.g. [1, 2, 3]");
  for (const auto& v : *a) {
    const auto s = v.value<std::int64_t>();
    if (!s || *s < 0)
      throw ConfigError(path + ": '" + key + "' holds a value that is not a seed >= 0");
    if (std::count(seeds.begin(), seeds.end(), static_cast<std::uint64_t>(*s)))
      throw ConfigError(path + ": '" + key + "' holds the seed " + std::to_string(*s) + " twice");
    seeds.push_back(static_cast<std::uint64_t>(*s));
  }
  return seeds;
}

std::vector<std::uint64_t> seedList(const toml::table& t, const char* key,
                                    const std::string& path) {
  return seedArray(t.get(key), key, path);
}

// A table's keys must be among `allowed`.
void onlyKeys(const toml::table* t, const std::string& where,
              const std::vector<std::string>& allowed, const std::string& path) {
  if (t == nullptr) return;
  for (const auto& [key, value] : *t) {
    const std::string k(key.str());
    if (std::find(allowed.begin(), allowed.end(), k) != allowed.end()) continue;
    std::string list;
    for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
    throw ConfigError(path + ": unknown key " + where + "." + k + "; did you mean '" +
                      closestName(k, allowed) + "'? (allowed: " + list + ")");
  }
}

template <typename T>
T number(const toml::table& t, const char* section, const char* key, T low, T high,
         const std::string& path) {
  const auto node = t[section][key];
  const auto v = node.value<T>();
  if (!v) throw ConfigError(path + ": missing or mistyped " + section + "." + key);
  if (*v < low || *v > high) {
    std::ostringstream m;
    m << path << ": " << section << "." << key << " = " << *v << " is out of range: allowed " << low
      << ".." << high;
    throw ConfigError(m.str());
  }
  return *v;
}

// A TOML leaf value as the text of a `--set` override.
std::string overrideText(const toml::node& value, const std::string& where) {
  std::ostringstream text;
  text.precision(17);
  if (value.is_string()) {
    text << '"' << *value.value<std::string>() << '"';
  } else if (value.is_boolean()) {
    text << (*value.value<bool>() ? "true" : "false");
  } else if (value.is_integer()) {
    text << *value.value<std::int64_t>();
  } else if (value.is_floating_point()) {
    text << std::showpoint << *value.value<double>();
  } else {
    throw ConfigError(where + " must be a string, number or boolean");
  }
  return text.str();
}

Recipe loadRecipe(const fs::path& file) {
  const std::string path = file.string();
  const toml::table t = parseFile(path);
  Recipe r;
  r.name = file.stem().string();
  r.path = path;
  r.comment = leadingComment(path);
  const toml::table* meta = t["recipe"].as_table();
  if (meta == nullptr) throw ConfigError(path + ": missing the [recipe] table (kind = ...)");
  for (const auto& [key, value] : *meta) {
    const std::string k(key.str());
    if (k == "kind" || k == "packing" || k == "length" || k == "pair") {
      const auto s = value.value<std::string>();
      if (!s) throw ConfigError(path + ": recipe." + k + " must be a string");
      (k == "kind" ? r.kind : k == "packing" ? r.packing : k == "length" ? r.length : r.pair) = *s;
    } else if (k == "onset") {
      const auto b = value.value<bool>();
      if (!b) throw ConfigError(path + ": recipe.onset must be true or false");
      r.onset = *b;
    } else {
      throw ConfigError(path + ": unknown key recipe." + k +
                        " (allowed: kind, packing, length, pair, onset)");
    }
  }
  if (r.kind != "packing" && r.kind != "run")
    throw ConfigError(path + ": recipe.kind = '" + r.kind + "': allowed \"packing\", \"run\"");
  if (r.kind == "run") {
    if (r.packing.empty()) throw ConfigError(path + ": a run recipe needs recipe.packing");
    if (r.length != "window" && r.length != "rise" && r.length != "ramp")
      throw ConfigError(path + ": recipe.length = '" + r.length +
                        "': allowed \"window\", \"rise\", \"ramp\"");
  }
  // Every other table holds config keys: section.key=value overrides, which
  // the config parser checks (and names) like --set.
  for (const auto& [section, node] : t) {
    if (section.str() == "recipe") continue;
    const toml::table* keys = node.as_table();
    if (keys == nullptr)
      throw ConfigError(path + ": '" + std::string(section.str()) + "' must be a table");
    for (const auto& [key, value] : *keys) {
      const std::string name = std::string(section.str()) + "." + std::string(key.str());
      r.overrides.push_back(name + "=" + overrideText(value, path + ": " + name));
    }
  }
  return r;
}

std::string readText(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot read the file");
  return std::string(std::istreambuf_iterator<char>(in), {});
}

}  // namespace

Profile loadProfile(const std::string& figures_dir, const std::string& name) {
  const std::string path = figures_dir + "/profiles/" + name + ".toml";
  if (!fs::exists(path)) {
    std::string known;
    for (const auto& e : fs::directory_iterator(figures_dir + "/profiles"))
      if (e.path().extension() == ".toml")
        known += (known.empty() ? "" : ", ") + e.path().stem().string();
    throw ConfigError("unknown profile '" + name + "' (no " + path + "); known: " + known);
  }
  const toml::table t = parseFile(path);
  Profile p;
  p.name = name;
  p.seeds = seedList(t, "seeds", path);
  p.onset_seeds = t.contains("onset_seeds") ? seedList(t, "onset_seeds", path) : p.seeds;
  p.skip_periods =
      static_cast<int>(number<std::int64_t>(t, "window", "skip_periods", 0, 100000, path));
  p.average_periods =
      static_cast<int>(number<std::int64_t>(t, "window", "average_periods", 1, 100000, path));
  p.rise_s = number<double>(t, "rise", "duration_s", 0.1, 1e6, path);
  p.ramp_s = number<double>(t, "ramp", "ramp_s", 0.1, 1e6, path);
  onlyKeys(t["window"].as_table(), "window", {"skip_periods", "average_periods", "seeds"}, path);
  onlyKeys(t["rise"].as_table(), "rise", {"duration_s", "seeds"}, path);
  onlyKeys(t["ramp"].as_table(), "ramp", {"ramp_s", "seeds"}, path);
  for (const char* length : {"window", "rise", "ramp"})
    if (const toml::node* seeds = t[length]["seeds"].node())
      p.length_seeds[length] = seedArray(seeds, std::string(length) + ".seeds", path);
  if (const toml::table* r = t["recipe_seeds"].as_table())
    for (const auto& [key, value] : *r) {
      if (value.is_table())
        throw ConfigError(path + ": recipe_seeds." + std::string(key.str()) +
                          " is a table: quote a recipe name with a dot, \"onset_r4.0\" = [...]");
      p.recipe_seeds[std::string(key.str())] =
          seedArray(&value, "recipe_seeds." + std::string(key.str()), path);
    }
  if (const toml::table* o = t["override"].as_table())
    for (const auto& [key, value] : *o)
      p.overrides.push_back(std::string(key.str()) + "=" +
                            overrideText(value, path + ": override." + std::string(key.str())));
  for (const auto& [key, value] : t) {
    const std::string k(key.str());
    if (k != "seeds" && k != "onset_seeds" && k != "window" && k != "rise" && k != "ramp" &&
        k != "override" && k != "recipe_seeds")
      throw ConfigError(path + ": unknown key '" + k +
                        "' (allowed: seeds, onset_seeds, [window], [rise], [ramp], [override], "
                        "[recipe_seeds])");
  }
  return p;
}

const std::vector<std::uint64_t>& seedsFor(const Profile& p, const Recipe& r) {
  if (auto it = p.recipe_seeds.find(r.name); it != p.recipe_seeds.end()) return it->second;
  if (auto it = p.length_seeds.find(r.length); it != p.length_seeds.end()) return it->second;
  return r.onset ? p.onset_seeds : p.seeds;
}

Plan makePlan(const std::string& figures_dir, const std::string& profile_name,
              const std::string& cache_dir, const std::vector<std::string>& only) {
  Plan plan;
  plan.figures_dir = figures_dir;
  plan.profile = loadProfile(figures_dir, profile_name);
  const std::string recipes_dir = figures_dir + "/recipes";
  const std::string base_path = recipes_dir + "/base.toml";
  const std::string base_text = readText(base_path);
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(recipes_dir))
    if (e.path().extension() == ".toml" && e.path().stem() != "base") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  for (const auto& f : files) {
    Recipe r = loadRecipe(f);
    plan.recipes.emplace(r.name, std::move(r));
  }
  for (const auto& [name, r] : plan.recipes) {
    if (r.kind != "run") continue;
    const auto p = plan.recipes.find(r.packing);
    if (p == plan.recipes.end() || p->second.kind != "packing")
      throw ConfigError(r.path + ": recipe.packing = '" + r.packing + "' is not a packing recipe");
    if (!r.pair.empty() && !plan.recipes.count(r.pair))
      throw ConfigError(r.path + ": recipe.pair = '" + r.pair + "' is not a recipe");
  }

  // The runs wanted, with their pairs; then the packings they need.
  std::set<std::string> wanted;
  for (const auto& [name, r] : plan.recipes)
    if (r.kind == "run" && (only.empty() || std::count(only.begin(), only.end(), name))) {
      wanted.insert(name);
      if (!r.pair.empty()) wanted.insert(r.pair);
    }
  for (const auto& name : only)
    if (!plan.recipes.count(name)) throw ConfigError("--only: no recipe named '" + name + "'");
  for (const auto& [name, seeds] : plan.profile.recipe_seeds)
    if (!plan.recipes.count(name))
      throw ConfigError(figures_dir + "/profiles/" + profile_name + ".toml: recipe_seeds names '" +
                        name + "', which is not a recipe");

  const Profile& prof = plan.profile;
  // A run carries its packing's keys too, so that its config describes the
  // particles it starts from.
  auto resolve = [&](const Recipe& r, std::uint64_t seed, std::vector<std::string> extra) {
    std::vector<std::string> overrides = plan.recipes.at(r.packing).overrides;
    overrides.insert(overrides.end(), r.overrides.begin(), r.overrides.end());
    overrides.insert(overrides.end(), prof.overrides.begin(), prof.overrides.end());
    overrides.push_back("run.seed=" + std::to_string(seed));
    for (auto& e : extra) overrides.push_back(std::move(e));
    return parseConfig(base_text, base_path, overrides);
  };
  std::vector<study::WantedRun> runs;
  for (const auto& name : wanted) {
    const Recipe& r = plan.recipes.at(name);
    for (std::uint64_t seed : seedsFor(prof, r)) {
      study::WantedRun w;
      w.name = name + "@s" + std::to_string(seed);
      w.group = name;
      w.packing_name = r.packing + "@s" + std::to_string(seed);
      w.packing_group = r.packing;
      w.description = r.comment;
      // Lengths come from the profile, so that one recipe serves both.
      const Config probe = resolve(r, seed, {});
      std::vector<std::string> extra;
      if (r.length == "window") {
        const double f = probe.box.frequency_hz;
        const int periods = prof.skip_periods + prof.average_periods + 1;
        // A few steps beyond the last strobe frame so that it is written.
        extra.push_back("run.duration_s=" + std::to_string(periods / f + 0.01));
      } else if (r.length == "rise") {
        extra.push_back("run.duration_s=" + std::to_string(prof.rise_s));
      } else {
        extra.push_back("box.ramp_s=" + std::to_string(prof.ramp_s));
        extra.push_back("run.duration_s=" +
                        std::to_string(prof.ramp_s * (probe.box.ramp_back ? 2.0 : 1.0)));
      }
      w.config = resolve(r, seed, extra);
      if (!r.pair.empty()) {
        const auto& pair_seeds = seedsFor(prof, plan.recipes.at(r.pair));
        if (std::count(pair_seeds.begin(), pair_seeds.end(), seed))
          w.pair = r.pair + "@s" + std::to_string(seed);
      }
      runs.push_back(std::move(w));
    }
  }
  // The packing recipes' descriptions, for the progress lines.
  static_cast<study::Plan&>(plan) = study::planRuns(runs, cache_dir);
  for (Job& j : plan.jobs)
    if (j.kind == Job::Kind::Packing) j.description = plan.recipes.at(j.group).comment;
  return plan;
}

}  // namespace shakebox::figures
