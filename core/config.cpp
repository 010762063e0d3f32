// Reading, validating and writing the run configuration (core/config.h).
//
// Every key is one row of kKeys below: its section, its name, its type and its
// allowed range. Parsing walks the TOML document in file order, looks each key
// up in that table and checks it on the spot, so that an error names the line
// it comes from; the few checks that relate two keys run once at the end, after
// the overrides. toToml walks the same table, so the order of sections and keys
// is stated once. docs/config.md documents the same table for users.
#include "core/config.h"

#include <toml++/toml.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <sstream>
#include <string_view>
#include <type_traits>
#include <utility>
#include <variant>

#include "core/drive.h"
#include "files/error.h"

namespace shakebox {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// ---------------------------------------------------------------------------
// Text of numbers and strings

// Shortest text that reads back as the same double, e.g. "0.85", "5e-05".
std::string shortestDouble(double v) {
  std::array<char, 32> buf{};
  const auto [end, ec] = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  (void)ec;  // 32 characters always suffice for a double
  return std::string(buf.data(), end);
}

// A double as a TOML float that parses back bit for bit: the shortest
// round-trip form, with ".0" added where it would read as an integer.
std::string tomlFloat(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  std::string s = shortestDouble(v);
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  return s;
}

// A double for messages: integral values without exponent ("100000").
std::string displayNumber(double v) {
  if (std::isfinite(v) && v == std::trunc(v) && std::fabs(v) < 1e15) {
    return std::to_string(static_cast<long long>(v));
  }
  return shortestDouble(v);
}

// A TOML basic string, with the escapes TOML requires.
std::string tomlString(std::string_view s) {
  std::string out = "\"";
  for (const char ch : s) {
    const auto u = static_cast<unsigned char>(ch);
    switch (ch) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      case '\r':
        out += "\\r";
        break;
      default:
        if (u < 0x20 || u == 0x7f) {
          std::array<char, 8> hex{};
          std::snprintf(hex.data(), hex.size(), "\\u%04X", static_cast<unsigned>(u));
          out += hex.data();
        } else {
          out += ch;
        }
    }
  }
  return out + "\"";
}

// True when `s` is well-formed UTF-8 (TOML text must be; a path taken from a
// bare --set value might not be, and toToml could not write it back).
bool validUtf8(std::string_view s) {
  std::size_t i = 0;
  while (i < s.size()) {
    const auto c = static_cast<unsigned char>(s[i]);
    std::size_t n = 0;
    std::uint32_t cp = 0;
    if (c < 0x80) {
      ++i;
      continue;
    } else if ((c & 0xE0) == 0xC0) {
      n = 1;
      cp = c & 0x1Fu;
    } else if ((c & 0xF0) == 0xE0) {
      n = 2;
      cp = c & 0x0Fu;
    } else if ((c & 0xF8) == 0xF0) {
      n = 3;
      cp = c & 0x07u;
    } else {
      return false;
    }
    if (i + n >= s.size()) return false;  // cut short
    for (std::size_t k = 1; k <= n; ++k) {
      const auto d = static_cast<unsigned char>(s[i + k]);
      if ((d & 0xC0) != 0x80) return false;
      cp = (cp << 6) | (d & 0x3Fu);
    }
    // Overlong forms, surrogates and values past U+10FFFF are not UTF-8.
    if ((n == 1 && cp < 0x80) || (n == 2 && cp < 0x800) || (n == 3 && cp < 0x10000) ||
        (cp >= 0xD800 && cp <= 0xDFFF) || cp > 0x10FFFF)
      return false;
    i += n + 1;
  }
  return true;
}

std::string_view trim(std::string_view s) {
  const auto space = [](char c) { return std::isspace(static_cast<unsigned char>(c)) != 0; };
  while (!s.empty() && space(s.front())) s.remove_prefix(1);
  while (!s.empty() && space(s.back())) s.remove_suffix(1);
  return s;
}

// ---------------------------------------------------------------------------
// Allowed ranges

// An interval of doubles; hi = +inf means no upper bound. Every float key must
// also be finite.
struct Range {
  double lo;
  bool lo_open;
  double hi;
  bool hi_open;

  bool contains(double v) const {
    if (!std::isfinite(v)) return false;
    const bool above = lo_open ? v > lo : v >= lo;
    const bool below = hi_open ? v < hi : v <= hi;
    return above && below;
  }
  std::string describe() const {
    std::string s = (lo_open ? "> " : ">= ") + displayNumber(lo);
    if (hi != kInf) s += (hi_open ? " and < " : " and <= ") + displayNumber(hi);
    return s;
  }
};

constexpr Range atLeast(double lo) {
  return {lo, false, kInf, false};
}
constexpr Range above(double lo) {
  return {lo, true, kInf, false};
}
constexpr Range closed(double lo, double hi) {
  return {lo, false, hi, false};
}
constexpr Range aboveUpTo(double lo, double hi) {
  return {lo, true, hi, false};
}

// ---------------------------------------------------------------------------
// The key table

// Accessors into Config; `field<&Config::box, &BoxConfig::width_cm>` is a
// plain function returning a reference to that member.
template <auto Section, auto Member>
auto& field(Config& c) {
  return (c.*Section).*Member;
}
template <auto Section, auto Member>
int enumGet(const Config& c) {
  return static_cast<int>((c.*Section).*Member);
}
template <auto Section, auto Member>
void enumSet(Config& c, int v) {
  using E = std::remove_reference_t<decltype((c.*Section).*Member)>;
  (c.*Section).*Member = static_cast<E>(v);
}

struct FloatKey {
  double& (*ref)(Config&);
  Range range;
};
struct OptionalFloatKey {
  std::optional<double>& (*ref)(Config&);
  Range range;
  const char* when_absent;  // written as a comment by toToml
};
struct IntKey {
  int& (*ref)(Config&);
  std::int64_t lo, hi;
};
struct SeedKey {
  std::uint64_t& (*ref)(Config&);
};
struct BoolKey {
  bool& (*ref)(Config&);
};
// The enum's values are 0, 1, ... in the order of `names`.
struct EnumKey {
  int (*get)(const Config&);
  void (*set)(Config&, int);
  std::array<std::string_view, 2> names;
};
struct PathKey {
  std::string& (*ref)(Config&);
};
// Free text of one line (a name), at most kMaxTextBytes.
struct TextKey {
  std::string& (*ref)(Config&);
};
constexpr std::size_t kMaxTextBytes = 200;
using KeyType =
    std::variant<FloatKey, OptionalFloatKey, IntKey, SeedKey, BoolKey, EnumKey, PathKey, TextKey>;

struct Key {
  std::string_view section;
  std::string_view name;
  KeyType type;

  std::string qualified() const { return std::string(section) + "." + std::string(name); }
};

// Generous bounds that catch typos and unit mistakes; the physics checks that
// need the packing (time step against contact time, fitting in the box) are
// the engine's.
constexpr double kMaxWidthCm = 1e5;
constexpr double kMaxHeightCm = 1e6;
constexpr double kMaxRadiusCm = 100;
constexpr double kMaxAmplitudeCm = 1e4;
constexpr double kMaxFrequencyHz = 1e4;
constexpr double kMaxTimeS = 1e7;
constexpr double kMaxDensity = 1e6;
constexpr std::int64_t kMaxGrains = 10'000'000;
constexpr std::int64_t kMaxFramesPerPeriod = 10'000;
// Most steps one phase of a run (settling, shaking) may ask for: a tiny dt_s
// with a long time would otherwise overflow the step counter or run for ever
// (10^14 steps: centuries at the engine's speed).
constexpr double kMaxSteps = 1e14;
// Most frames and most track samples one run may write: every series of the
// trajectory then stays readable whole (traj::Reader reads at most 2^28
// values a dataset; the energy audit has four a sample).
constexpr double kMaxSamples = 5e7;
// Largest config file read (a config is a few kilobytes).
constexpr std::uint64_t kMaxConfigBytes = 16u << 20;

using C = Config;
constexpr auto kKeys = std::to_array<Key>({
    {"box", "width_cm", FloatKey{&field<&C::box, &BoxConfig::width_cm>, aboveUpTo(0, kMaxWidthCm)}},
    {"box", "wall_height_cm",
     OptionalFloatKey{&field<&C::box, &BoxConfig::wall_height_cm>, aboveUpTo(0, kMaxHeightCm),
                      "absent: 3x the estimated packing height"}},
    {"box", "amplitude_cm",
     FloatKey{&field<&C::box, &BoxConfig::amplitude_cm>, closed(0, kMaxAmplitudeCm)}},
    {"box", "frequency_hz",
     FloatKey{&field<&C::box, &BoxConfig::frequency_hz>, closed(0, kMaxFrequencyHz)}},
    {"box", "ramp_to_hz",
     FloatKey{&field<&C::box, &BoxConfig::ramp_to_hz>, closed(0, kMaxFrequencyHz)}},
    {"box", "ramp_s", FloatKey{&field<&C::box, &BoxConfig::ramp_s>, closed(0, kMaxTimeS)}},
    {"box", "ramp_back", BoolKey{&field<&C::box, &BoxConfig::ramp_back>}},
    {"box", "walls", BoolKey{&field<&C::box, &BoxConfig::walls>}},
    {"box", "sides",
     EnumKey{&enumGet<&C::box, &BoxConfig::sides>,
             &enumSet<&C::box, &BoxConfig::sides>,
             {"walls", "periodic"}}},
    {"box", "wall_radius_cm",
     FloatKey{&field<&C::box, &BoxConfig::wall_radius_cm>, aboveUpTo(0, kMaxRadiusCm)}},
    {"box", "wall_mass",
     EnumKey{&enumGet<&C::box, &BoxConfig::wall_mass>,
             &enumSet<&C::box, &BoxConfig::wall_mass>,
             {"particle", "infinite"}}},

    {"grains", "count", IntKey{&field<&C::grains, &GrainsConfig::count>, 0, kMaxGrains}},
    {"grains", "radius_min_cm",
     FloatKey{&field<&C::grains, &GrainsConfig::radius_min_cm>, aboveUpTo(0, kMaxRadiusCm)}},
    {"grains", "radius_max_cm",
     FloatKey{&field<&C::grains, &GrainsConfig::radius_max_cm>, aboveUpTo(0, kMaxRadiusCm)}},
    {"grains", "density_g_per_cm2",
     FloatKey{&field<&C::grains, &GrainsConfig::density_g_per_cm2>, aboveUpTo(0, kMaxDensity)}},
    {"grains", "mass_rule",
     EnumKey{&enumGet<&C::grains, &GrainsConfig::mass_rule>,
             &enumSet<&C::grains, &GrainsConfig::mass_rule>,
             {"paper", "disk"}}},

    {"intruder", "radius_cm",
     FloatKey{&field<&C::intruder, &IntruderConfig::radius_cm>, closed(0, kMaxRadiusCm)}},
    {"intruder", "x_cm",
     OptionalFloatKey{&field<&C::intruder, &IntruderConfig::x_cm>, above(0),
                      "absent: the box centre, width_cm / 2"}},
    {"intruder", "y_cm",
     OptionalFloatKey{
         &field<&C::intruder, &IntruderConfig::y_cm>, aboveUpTo(0, kMaxHeightCm),
         "absent: radius_cm + 2.2 radius_max_cm above the floor line (on one row of grains)"}},

    {"contact", "stiffness_g_per_s2",
     FloatKey{&field<&C::contact, &ContactConfig::stiffness_g_per_s2>, above(0)}},
    {"contact", "gamma_n_per_s",
     FloatKey{&field<&C::contact, &ContactConfig::gamma_n_per_s>, atLeast(0)}},
    {"contact", "gamma_s_per_s",
     FloatKey{&field<&C::contact, &ContactConfig::gamma_s_per_s>, atLeast(0)}},
    {"contact", "mu", FloatKey{&field<&C::contact, &ContactConfig::mu>, atLeast(0)}},
    {"contact", "clamp_normal", BoolKey{&field<&C::contact, &ContactConfig::clamp_normal>}},

    {"gravity", "g_cm_per_s2",
     FloatKey{&field<&C::gravity, &GravityConfig::g_cm_per_s2>, atLeast(0)}},

    {"run", "dt_s", FloatKey{&field<&C::run, &RunConfig::dt_s>, aboveUpTo(0, 1)}},
    {"run", "settle_s", FloatKey{&field<&C::run, &RunConfig::settle_s>, closed(0, kMaxTimeS)}},
    {"run", "settle_ke_per_grain_erg",
     FloatKey{&field<&C::run, &RunConfig::settle_ke_per_grain_erg>, atLeast(0)}},
    {"run", "duration_s", FloatKey{&field<&C::run, &RunConfig::duration_s>, closed(0, kMaxTimeS)}},
    {"run", "seed", SeedKey{&field<&C::run, &RunConfig::seed>}},
    {"run", "max_overlap_ratio",
     FloatKey{&field<&C::run, &RunConfig::max_overlap_ratio>, aboveUpTo(0, 1)}},

    {"output", "frames_per_period",
     IntKey{&field<&C::output, &OutputConfig::frames_per_period>, 1, kMaxFramesPerPeriod}},
    {"output", "frame_interval_s",
     FloatKey{&field<&C::output, &OutputConfig::frame_interval_s>, aboveUpTo(0, kMaxTimeS)}},
    {"output", "forces", BoolKey{&field<&C::output, &OutputConfig::forces>}},
    {"output", "contacts", BoolKey{&field<&C::output, &OutputConfig::contacts>}},
    {"output", "track_interval_s",
     FloatKey{&field<&C::output, &OutputConfig::track_interval_s>, aboveUpTo(0, kMaxTimeS)}},
    {"output", "checkpoint_interval_s",
     FloatKey{&field<&C::output, &OutputConfig::checkpoint_interval_s>, closed(0, kMaxTimeS)}},
    {"output", "author", TextKey{&field<&C::output, &OutputConfig::author>}},

    {"initial", "csv", PathKey{&field<&C::initial, &InitialConfig::csv>}},
});

bool isSection(std::string_view name) {
  return std::any_of(kKeys.begin(), kKeys.end(), [&](const Key& k) { return k.section == name; });
}

const Key* findKey(std::string_view section, std::string_view name) {
  for (const Key& k : kKeys) {
    if (k.section == section && k.name == name) return &k;
  }
  return nullptr;
}

// The sections in the order of kKeys.
std::vector<std::string_view> sections() {
  std::vector<std::string_view> out;
  for (const Key& k : kKeys) {
    if (out.empty() || out.back() != k.section) out.push_back(k.section);
  }
  return out;
}

// ---------------------------------------------------------------------------
// Closest valid name

// Optimal string alignment distance (Levenshtein plus adjacent
// transpositions), ignoring ASCII case.
std::size_t optimalAlignmentDistance(std::string_view a, std::string_view b) {
  const auto lower = [](char c) {
    return static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  };
  const std::size_t n = a.size(), m = b.size();
  std::vector<std::size_t> d((n + 1) * (m + 1));
  const auto at = [&](std::size_t i, std::size_t j) -> std::size_t& { return d[i * (m + 1) + j]; };
  for (std::size_t i = 0; i <= n; ++i) at(i, 0) = i;
  for (std::size_t j = 0; j <= m; ++j) at(0, j) = j;
  for (std::size_t i = 1; i <= n; ++i) {
    for (std::size_t j = 1; j <= m; ++j) {
      const std::size_t cost = lower(a[i - 1]) == lower(b[j - 1]) ? 0 : 1;
      at(i, j) = std::min({at(i - 1, j) + 1, at(i, j - 1) + 1, at(i - 1, j - 1) + cost});
      if (i > 1 && j > 1 && lower(a[i - 1]) == lower(b[j - 2]) &&
          lower(a[i - 2]) == lower(b[j - 1])) {
        at(i, j) = std::min(at(i, j), at(i - 2, j - 2) + 1);
      }
    }
  }
  return at(n, m);
}

// A key's name without its unit suffix: "width_cm" -> "width". Users often
// leave the unit out.
std::string_view stem(std::string_view name) {
  for (const std::string_view unit :
       {"_cm_per_s2", "_g_per_cm2", "_g_per_s2", "_per_s", "_erg", "_hz", "_cm", "_s"}) {
    if (name.size() > unit.size() && name.substr(name.size() - unit.size()) == unit) {
      return name.substr(0, name.size() - unit.size());
    }
  }
  return name;
}

bool containsIgnoringCase(std::string_view haystack, std::string_view needle) {
  const auto same = [](char a, char b) {
    return std::tolower(static_cast<unsigned char>(a)) ==
           std::tolower(static_cast<unsigned char>(b));
  };
  return std::search(haystack.begin(), haystack.end(), needle.begin(), needle.end(), same) !=
         haystack.end();
}

// How far `name` is from the key `k`, in half edits: a missing unit suffix
// counts half an edit, a name that is part of the key ("height_cm" in
// "wall_height_cm") one edit.
std::size_t keyDistance(std::string_view name, std::string_view k) {
  std::size_t d = std::min(2 * optimalAlignmentDistance(name, k),
                           2 * optimalAlignmentDistance(name, stem(k)) + 1);
  if (name.size() >= 3 && containsIgnoringCase(k, name)) d = std::min<std::size_t>(d, 2);
  return d;
}

// The valid key closest to `name` written in [section], across all sections;
// a key of another section must be more than one edit closer to win. Returned as it should be
// written: bare within the same section, "section.key" otherwise.
std::string closestKey(std::string_view section, std::string_view name) {
  const Key* best = nullptr;
  std::size_t best_score = std::numeric_limits<std::size_t>::max();
  for (const Key& k : kKeys) {
    const std::size_t score = 2 * keyDistance(name, k.name) + (k.section == section ? 0 : 5);
    if (score < best_score) {
      best = &k;
      best_score = score;
    }
  }
  return best->section == section ? std::string(best->name) : best->qualified();
}

// The valid "section.key" closest to a qualified name.
std::string closestQualified(std::string_view qualified) {
  std::string best;
  std::size_t best_d = std::numeric_limits<std::size_t>::max();
  for (const Key& k : kKeys) {
    const std::size_t d = optimalAlignmentDistance(qualified, k.qualified());
    if (d < best_d) {
      best = k.qualified();
      best_d = d;
    }
  }
  return best;
}

std::string closestSection(std::string_view name) {
  std::string_view best;
  std::size_t best_d = std::numeric_limits<std::size_t>::max();
  for (const std::string_view s : sections()) {
    const std::size_t d = optimalAlignmentDistance(name, s);
    if (d < best_d) {
      best = s;
      best_d = d;
    }
  }
  return std::string(best);
}

// ---------------------------------------------------------------------------
// TOML values in messages

std::string typeName(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a float";
    case toml::node_type::boolean:
      return "a boolean";
    case toml::node_type::date:
      return "a date";
    case toml::node_type::time:
      return "a time";
    case toml::node_type::date_time:
      return "a date-time";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::table:
      return "a table";
    default:
      return "nothing";
  }
}

std::string valueText(const toml::node& n) {
  if (const auto* s = n.as_string()) return tomlString(s->get());
  if (const auto* i = n.as_integer()) return std::to_string(i->get());
  if (const auto* f = n.as_floating_point()) return tomlFloat(f->get());
  if (const auto* b = n.as_boolean()) return b->get() ? "true" : "false";
  if (n.is_array()) return "[...]";
  if (n.is_table()) return "{...}";
  std::ostringstream out;
  n.visit([&](const auto& v) { out << v; });
  return out.str();
}

std::string expectedType(const KeyType& type) {
  return std::visit(
      [](const auto& k) -> std::string {
        using K = std::decay_t<decltype(k)>;
        if constexpr (std::is_same_v<K, FloatKey> || std::is_same_v<K, OptionalFloatKey>) {
          return "a number (float or integer)";
        } else if constexpr (std::is_same_v<K, IntKey> || std::is_same_v<K, SeedKey>) {
          return "an integer";
        } else if constexpr (std::is_same_v<K, BoolKey>) {
          return "a boolean (true or false)";
        } else if constexpr (std::is_same_v<K, EnumKey>) {
          return "a string, \"" + std::string(k.names[0]) + "\" or \"" + std::string(k.names[1]) +
                 "\"";
        } else if constexpr (std::is_same_v<K, TextKey>) {
          return "a string";
        } else {
          return "a string (a file path)";
        }
      },
      type);
}

// ---------------------------------------------------------------------------
// The parser

// Where a key's value came from, for messages; `order` ranks the assignments.
struct Origin {
  std::string where;  // "config.toml:12" or "--set box.width_cm=40"
  int order;
};

class Parser {
 public:
  Parser(Config& config, std::string file) : c_(config), file_(std::move(file)) {}

  // Applies one value to `key`. `where` prefixes every message; relative
  // paths resolve against `base_dir` (empty: the working directory); `raw` is
  // the override's text, used as the string for a string key whose value did
  // not parse as a TOML string.
  void apply(const Key& key, const toml::node& node, const std::string& where,
             const std::filesystem::path& base_dir, std::optional<std::string_view> raw) {
    std::visit([&](const auto& k) { set(key, k, node, where, base_dir, raw); }, key.type);
    origins_[key.qualified()] = {where, next_order_++};
  }

  // The checks that relate two keys, on the final values.
  void checkCrossKeys() const {
    const GrainsConfig& g = c_.grains;
    if (g.radius_max_cm < g.radius_min_cm) {
      if (order("grains.radius_min_cm") > order("grains.radius_max_cm")) {
        fail("grains.radius_min_cm", tomlFloat(g.radius_min_cm),
             "> 0 and <= grains.radius_max_cm (here " + displayNumber(g.radius_max_cm) + ")");
      }
      fail("grains.radius_max_cm", tomlFloat(g.radius_max_cm),
           ">= grains.radius_min_cm (here " + displayNumber(g.radius_min_cm) +
               ") and <= " + displayNumber(kMaxRadiusCm));
    }
    const BoxConfig& b = c_.box;
    if (c_.intruder.x_cm && !(*c_.intruder.x_cm < b.width_cm)) {
      fail("intruder.x_cm", tomlFloat(*c_.intruder.x_cm),
           "> 0 and < box.width_cm (here " + displayNumber(b.width_cm) + ")");
    }
    if (b.sides == Sides::Periodic) {
      // The floor that spans the period is made of particles: without them
      // nothing holds the grains up.
      if (!b.walls)
        fail(order("box.walls") > order("box.sides") ? "box.walls" : "box.sides", "box.walls",
             "false", "true when box.sides = \"periodic\" (the floor is made of particles)");
      // One image of the intruder must not reach round the period to the
      // grains beside its other side.
      const double d = 2.0 * c_.intruder.radius_cm;
      if (d > 0.5 * b.width_cm)
        fail(order("box.width_cm") > order("intruder.radius_cm") ? "box.width_cm"
                                                                 : "intruder.radius_cm",
             "intruder.radius_cm", tomlFloat(c_.intruder.radius_cm),
             "a diameter of at most box.width_cm / 2 (here " + displayNumber(0.5 * b.width_cm) +
                 " cm) when box.sides = \"periodic\"");
    }
    checkIntruderBetweenWalls();
    if (b.amplitude_cm > 0 && !(b.frequency_hz > 0)) {
      fail("box.frequency_hz", tomlFloat(b.frequency_hz),
           "> 0 when box.amplitude_cm > 0 (here " + displayNumber(b.amplitude_cm) + ")");
    }
    if (b.ramp_s > 0 && !(b.ramp_to_hz > 0)) {
      fail(order("box.ramp_to_hz") >= 0 ? "box.ramp_to_hz" : "box.ramp_s", "box.ramp_to_hz",
           tomlFloat(b.ramp_to_hz),
           "> 0 when box.ramp_s > 0 (here " + displayNumber(b.ramp_s) + ")");
    }
    const RunConfig& r = c_.run;
    for (const auto& [qualified, time_s] :
         {std::pair<const char*, double>{"run.settle_s", r.settle_s},
          std::pair<const char*, double>{"run.duration_s", r.duration_s}}) {
      const double steps = time_s / r.dt_s;
      if (steps <= kMaxSteps) continue;
      // Blame whichever of the two was set last.
      const std::string key = order("run.dt_s") > order(qualified) ? "run.dt_s" : qualified;
      const std::string value = key == "run.dt_s" ? tomlFloat(r.dt_s) : tomlFloat(time_s);
      const std::string note = order(key) < 0 ? " (default)" : "";
      throw ConfigError(
          where(key) + ": " + key + " = " + value + note + " asks for too many steps: " +
          qualified + " / run.dt_s = " + displayNumber(time_s) + " / " + shortestDouble(r.dt_s) +
          " = " + shortestDouble(steps) + " steps; allowed at most " + displayNumber(kMaxSteps) +
          " (run.dt_s >= " + shortestDouble(time_s / kMaxSteps) + " for this " + qualified + ")");
    }
    checkSampleCounts();
  }

  // Frames and track samples the shaking would write: at most one a step,
  // and at most kMaxSamples of each.
  void checkSampleCounts() const {
    const RunConfig& r = c_.run;
    const OutputConfig& o = c_.output;
    const double steps = std::floor(r.duration_s / r.dt_s);
    const bool driven = c_.box.amplitude_cm > 0;
    DriveSpec drive{c_.box.amplitude_cm, c_.box.frequency_hz, c_.box.ramp_to_hz, c_.box.ramp_s,
                    c_.box.ramp_back};
    const double frames =
        driven ? Drive(drive).phase_rad(r.duration_s) / (2.0 * M_PI) * o.frames_per_period
               : r.duration_s / o.frame_interval_s;
    const std::string frame_key = driven ? "output.frames_per_period" : "output.frame_interval_s";
    const std::string frame_value =
        driven ? std::to_string(o.frames_per_period) : tomlFloat(o.frame_interval_s);
    refuseTooMany("frames", frame_key, frame_value, std::min(steps, std::floor(frames)) + 1);
    refuseTooMany("track samples", "output.track_interval_s", tomlFloat(o.track_interval_s),
                  std::min(steps, std::floor(r.duration_s / o.track_interval_s)) + 1);
  }

  void refuseTooMany(const char* what, const std::string& key, const std::string& value,
                     double count) const {
    if (count <= kMaxSamples) return;
    // Blame whichever of the two was set last.
    const bool blame_duration = order("run.duration_s") > order(key);
    const std::string blamed = blame_duration ? "run.duration_s" : key;
    const std::string note = order(blamed) < 0 ? " (default)" : "";
    throw ConfigError(
        where(blamed) + ": " + key + " = " + value + " with run.duration_s = " +
        displayNumber(c_.run.duration_s) + note + " asks for " + shortestDouble(count) + " " +
        what + " (at most one a step); allowed at most " + displayNumber(kMaxSamples) +
        " (so that every series stays readable): lower run.duration_s, or " +
        (key == "output.frames_per_period" ? "output.frames_per_period" : "raise " + key));
  }

 private:
  [[noreturn]] static void typeError(const Key& key, const toml::node& node,
                                     const std::string& where) {
    throw ConfigError(where + ": " + key.qualified() + " = " + valueText(node) +
                      " has the wrong type: expected " + expectedType(key.type) + ", got " +
                      typeName(node));
  }
  [[noreturn]] static void rangeError(const Key& key, const std::string& value,
                                      const std::string& allowed, const std::string& where) {
    throw ConfigError(where + ": " + key.qualified() + " = " + value +
                      " is out of range: allowed " + allowed);
  }

  static std::optional<double> number(const toml::node& node) {
    if (const auto* f = node.as_floating_point()) return f->get();
    if (const auto* i = node.as_integer()) return static_cast<double>(i->get());
    return std::nullopt;
  }
  static double checkedFloat(const Key& key, const Range& range, const toml::node& node,
                             const std::string& where) {
    const std::optional<double> v = number(node);
    if (!v) typeError(key, node, where);
    if (!range.contains(*v)) {
      const std::string allowed =
          std::isfinite(*v) ? range.describe() : range.describe() + " (finite)";
      rangeError(key, valueText(node), allowed, where);
    }
    return *v;
  }
  static std::optional<std::string> stringValue(const toml::node& node,
                                                std::optional<std::string_view> raw) {
    if (const auto* s = node.as_string()) return s->get();
    if (raw) return std::string(*raw);
    return std::nullopt;
  }

  void set(const Key& key, const FloatKey& k, const toml::node& node, const std::string& where,
           const std::filesystem::path&, std::optional<std::string_view>) {
    k.ref(c_) = checkedFloat(key, k.range, node, where);
  }
  void set(const Key& key, const OptionalFloatKey& k, const toml::node& node,
           const std::string& where, const std::filesystem::path&,
           std::optional<std::string_view>) {
    k.ref(c_) = checkedFloat(key, k.range, node, where);
  }
  void set(const Key& key, const IntKey& k, const toml::node& node, const std::string& where,
           const std::filesystem::path&, std::optional<std::string_view>) {
    const auto* i = node.as_integer();
    if (!i) typeError(key, node, where);
    if (i->get() < k.lo || i->get() > k.hi) {
      rangeError(key, valueText(node), std::to_string(k.lo) + ".." + std::to_string(k.hi), where);
    }
    k.ref(c_) = static_cast<int>(i->get());
  }
  void set(const Key& key, const SeedKey& k, const toml::node& node, const std::string& where,
           const std::filesystem::path&, std::optional<std::string_view>) {
    const auto* i = node.as_integer();
    if (!i) typeError(key, node, where);
    if (i->get() < 0) {
      rangeError(key, valueText(node),
                 "0.." + std::to_string(std::numeric_limits<std::int64_t>::max()), where);
    }
    k.ref(c_) = static_cast<std::uint64_t>(i->get());
  }
  void set(const Key& key, const BoolKey& k, const toml::node& node, const std::string& where,
           const std::filesystem::path&, std::optional<std::string_view>) {
    const auto* b = node.as_boolean();
    if (!b) typeError(key, node, where);
    k.ref(c_) = b->get();
  }
  void set(const Key& key, const EnumKey& k, const toml::node& node, const std::string& where,
           const std::filesystem::path&, std::optional<std::string_view> raw) {
    const std::optional<std::string> s = stringValue(node, raw);
    if (!s) typeError(key, node, where);
    for (std::size_t i = 0; i < k.names.size(); ++i) {
      if (*s == k.names[i]) {
        k.set(c_, static_cast<int>(i));
        return;
      }
    }
    throw ConfigError(where + ": " + key.qualified() + " = " + tomlString(*s) +
                      " is not allowed: expected \"" + std::string(k.names[0]) + "\" or \"" +
                      std::string(k.names[1]) + "\"");
  }
  void set(const Key& key, const TextKey& k, const toml::node& node, const std::string& where,
           const std::filesystem::path&, std::optional<std::string_view> raw) {
    const std::optional<std::string> s = stringValue(node, raw);
    if (!s) typeError(key, node, where);
    const bool control = std::any_of(s->begin(), s->end(), [](char c) {
      return static_cast<unsigned char>(c) < 0x20 || c == '\x7f';
    });
    if (!validUtf8(*s) || control || s->size() > kMaxTextBytes)
      throw ConfigError(where + ": " + key.qualified() + " = " + tomlString(*s) +
                        " is not allowed: expected one line of UTF-8 text, at most " +
                        std::to_string(kMaxTextBytes) + " bytes");
    k.ref(c_) = *s;
  }
  void set(const Key& key, const PathKey& k, const toml::node& node, const std::string& where,
           const std::filesystem::path& base_dir, std::optional<std::string_view> raw) {
    const std::optional<std::string> s = stringValue(node, raw);
    if (!s) typeError(key, node, where);
    if (s->empty()) {
      k.ref(c_).clear();
      return;
    }
    if (!validUtf8(*s)) {
      throw ConfigError(where + ": " + key.qualified() + " = " + tomlString(*s) +
                        " is not valid UTF-8: a path must be UTF-8 text to be stored in the "
                        "trajectory's config");
    }
    std::filesystem::path p(*s);
    if (p.is_relative()) p = base_dir / p;  // an empty base_dir: the working directory
    std::error_code ec;
    const std::filesystem::path resolved = std::filesystem::absolute(p, ec);
    if (ec) {
      throw ConfigError(where + ": " + key.qualified() + " = " + tomlString(*s) +
                        " cannot be resolved: " + ec.message());
    }
    k.ref(c_) = resolved.lexically_normal().string();
  }

  int order(const std::string& qualified) const {
    const auto it = origins_.find(qualified);
    return it == origins_.end() ? -1 : it->second.order;
  }
  std::string where(const std::string& qualified) const {
    const auto it = origins_.find(qualified);
    return it == origins_.end() ? file_ : it->second.where;
  }
  // Between side walls the intruder must fit: radius_cm <= x_cm <= W - radius_cm.
  void checkIntruderBetweenWalls() const {
    const double r = c_.intruder.radius_cm, w = c_.box.width_cm;
    if (!c_.box.walls || c_.box.sides == Sides::Periodic || !c_.intruder.x_cm || !(r > 0.0))
      return;
    const double x = *c_.intruder.x_cm;
    if (x >= r && x <= w - r) return;
    // Blame whichever of the three was set last.
    std::string blame = "intruder.x_cm";
    for (const char* other : {"intruder.radius_cm", "box.width_cm"})
      if (order(other) > order(blame)) blame = other;
    fail(blame, "intruder.x_cm", tomlFloat(x),
         "intruder.radius_cm..box.width_cm - intruder.radius_cm with side walls, so that the "
         "intruder fits between them (here " +
             displayNumber(r) + ".." + displayNumber(w - r) + ")");
  }

  // An out-of-range error for `qualified` (whose value may be a default),
  // located where `blame` was set.
  [[noreturn]] void fail(const std::string& blame, const std::string& qualified,
                         const std::string& value, const std::string& allowed) const {
    const std::string note = order(qualified) < 0 ? " (default)" : "";
    throw ConfigError(where(blame) + ": " + qualified + " = " + value + note +
                      " is out of range: allowed " + allowed);
  }
  [[noreturn]] void fail(const std::string& qualified, const std::string& value,
                         const std::string& allowed) const {
    fail(qualified, qualified, value, allowed);
  }

  Config& c_;
  std::string file_;
  std::map<std::string, Origin> origins_;
  int next_order_ = 0;
};

// One key = value of the file, with where it was written.
struct Entry {
  toml::source_position pos;
  std::string section;  // "" for a key outside any section
  std::string name;
  const toml::node* node;
};

// Every top-level and second-level entry of the document, in file order.
std::vector<Entry> entriesInFileOrder(const toml::table& root) {
  std::vector<Entry> out;
  for (const auto& [k, node] : root) {
    out.push_back({k.source().begin, "", std::string(k.str()), &node});
    if (const toml::table* t = node.as_table(); t && isSection(k.str())) {
      for (const auto& [k2, node2] : *t) {
        out.push_back({k2.source().begin, std::string(k.str()), std::string(k2.str()), &node2});
      }
    }
  }
  std::stable_sort(out.begin(), out.end(), [](const Entry& a, const Entry& b) {
    return a.pos.line != b.pos.line ? a.pos.line < b.pos.line : a.pos.column < b.pos.column;
  });
  return out;
}

void applyFile(Parser& parser, const toml::table& root, const std::string& file,
               const std::filesystem::path& base_dir) {
  for (const Entry& e : entriesInFileOrder(root)) {
    const std::string where = file + ":" + std::to_string(e.pos.line);
    if (e.section.empty()) {
      if (!isSection(e.name)) {
        if (e.node->is_table()) {
          throw ConfigError(where + ": unknown section [" + e.name + "]; did you mean [" +
                            closestSection(e.name) + "]?");
        }
        const std::string suggestion = closestKey("", e.name);
        throw ConfigError(where + ": key '" + e.name + "' is outside any section; did you mean '" +
                          suggestion + "' (under [" + suggestion.substr(0, suggestion.find('.')) +
                          "])?");
      }
      if (!e.node->is_table()) {
        throw ConfigError(where + ": '" + e.name + "' must be a section ([" + e.name + "]), got " +
                          typeName(*e.node));
      }
      continue;
    }
    const Key* key = findKey(e.section, e.name);
    if (!key) {
      throw ConfigError(where + ": unknown key '" + e.name + "' in [" + e.section +
                        "]; did you mean '" + closestKey(e.section, e.name) + "'?");
    }
    parser.apply(*key, *e.node, where, base_dir, std::nullopt);
  }
}

void applyOverride(Parser& parser, const std::string& spec, const std::string& where,
                   const std::filesystem::path& base_dir) {
  const auto malformed = [&](const std::string& why) {
    return ConfigError(where + ": malformed override: " + why +
                       "; expected section.key=value, e.g. box.frequency_hz=3.0");
  };
  const std::size_t eq = spec.find('=');
  if (eq == std::string::npos) throw malformed("no '='");
  const std::string_view lhs = trim(std::string_view(spec).substr(0, eq));
  const std::string_view rhs = trim(std::string_view(spec).substr(eq + 1));
  const std::size_t dot = lhs.find('.');
  if (lhs.empty()) throw malformed("no key before '='");
  if (dot == std::string_view::npos || dot == 0 || dot + 1 == lhs.size()) {
    throw ConfigError(where + ": malformed override: '" + std::string(lhs) +
                      "' has no section; expected section.key=value (did you mean '" +
                      closestKey("", lhs.substr(dot == std::string_view::npos ? 0 : dot + 1)) +
                      "'?)");
  }
  if (rhs.empty()) throw malformed("no value after '='");
  const std::string_view section = lhs.substr(0, dot);
  const std::string_view name = lhs.substr(dot + 1);
  if (!isSection(section)) {
    throw ConfigError(where + ": unknown section [" + std::string(section) + "]; did you mean '" +
                      closestQualified(lhs) + "'?");
  }
  const Key* key = findKey(section, name);
  if (!key) {
    throw ConfigError(where + ": unknown key '" + std::string(name) + "' in [" +
                      std::string(section) + "]; did you mean '" + closestKey(section, name) +
                      "'?");
  }
  // The value as TOML; a value that is not TOML (a bare word or path) is a
  // string.
  std::optional<toml::table> parsed;
  try {
    parsed = toml::parse("v = " + std::string(rhs) + "\n");
  } catch (const toml::parse_error&) {
    parsed.reset();
  }
  if (parsed && (parsed->size() != 1 || !parsed->contains("v"))) {
    throw malformed("the value '" + std::string(rhs) + "' is more than one TOML value");
  }
  const toml::value<std::string> bare{std::string(rhs)};
  const toml::node& node = parsed ? *parsed->get("v") : static_cast<const toml::node&>(bare);
  parser.apply(*key, node, where, base_dir, rhs);
}

// The whole config file: a regular file (a FIFO only when asked) of at most
// kMaxConfigBytes, read with the stop flag checked.
std::string readFile(const std::string& path, const files::InputOptions& options) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw ConfigError(path + ": is a directory, not a config file");
  try {
    files::InputFile in(path, "config file", kMaxConfigBytes, options);
    return in.readAll();
  } catch (const files::Error& e) {
    throw ConfigError(e.what());
  }
}

}  // namespace

Config parseConfigSettings(const std::string& toml_text, const std::string& path,
                           const std::vector<ConfigSetting>& settings) {
  const std::string file = path.empty() ? "<config>" : path;
  toml::table root;
  try {
    root = toml::parse(toml_text, path);
  } catch (const toml::parse_error& e) {
    throw ConfigError(file + ":" + std::to_string(e.source().begin.line) + ":" +
                      std::to_string(e.source().begin.column) +
                      ": TOML syntax error: " + std::string(e.description()));
  }
  Config config;
  config.source_path = path;
  Parser parser(config, file);
  applyFile(parser, root, file, std::filesystem::path(path).parent_path());
  for (const ConfigSetting& s : settings)
    applyOverride(parser, s.spec, s.where, std::filesystem::path(s.base_dir));
  parser.checkCrossKeys();
  return config;
}

Config parseConfig(const std::string& toml_text, const std::string& path,
                   const std::vector<std::string>& overrides) {
  std::vector<ConfigSetting> settings;
  for (const std::string& spec : overrides) settings.push_back({spec, "--set " + spec, ""});
  return parseConfigSettings(toml_text, path, settings);
}

std::size_t editDistance(std::string_view a, std::string_view b) {
  return optimalAlignmentDistance(a, b);
}

std::string closestName(std::string_view name, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_d = std::numeric_limits<std::size_t>::max();
  for (const std::string& c : candidates) {
    const std::size_t d = optimalAlignmentDistance(name, c);
    if (d < best_d) {
      best = c;
      best_d = d;
    }
  }
  return best;
}

Config loadConfig(const std::string& path, const std::vector<std::string>& overrides,
                  const files::InputOptions& options) {
  return parseConfig(readFile(path, options), path, overrides);
}

std::string toToml(const Config& config) {
  Config c = config;  // the accessors take a mutable Config
  std::string out = "# shakebox configuration: every key, cgs units (README.md)\n";
  if (!c.source_path.empty()) out += "# read from " + tomlString(c.source_path) + "\n";
  std::string_view section;
  for (const Key& key : kKeys) {
    if (key.section != section) {
      section = key.section;
      out += "\n[" + std::string(section) + "]\n";
    }
    const std::string name(key.name);
    std::visit(
        [&](const auto& k) {
          using K = std::decay_t<decltype(k)>;
          if constexpr (std::is_same_v<K, FloatKey>) {
            out += name + " = " + tomlFloat(k.ref(c)) + "\n";
          } else if constexpr (std::is_same_v<K, OptionalFloatKey>) {
            const std::optional<double>& v = k.ref(c);
            out += v ? name + " = " + tomlFloat(*v) + "\n"
                     : "# " + name + " = (" + k.when_absent + ")\n";
          } else if constexpr (std::is_same_v<K, IntKey>) {
            out += name + " = " + std::to_string(k.ref(c)) + "\n";
          } else if constexpr (std::is_same_v<K, SeedKey>) {
            out += name + " = " + std::to_string(k.ref(c)) + "\n";
          } else if constexpr (std::is_same_v<K, BoolKey>) {
            out += name + " = " + (k.ref(c) ? "true" : "false") + "\n";
          } else if constexpr (std::is_same_v<K, EnumKey>) {
            out += name + " = " + tomlString(k.names[static_cast<std::size_t>(k.get(c))]) + "\n";
          } else {
            out += name + " = " + tomlString(k.ref(c)) + "\n";
          }
        },
        key.type);
  }
  return out;
}

std::vector<ConfigKeyInfo> configKeys() {
  std::vector<ConfigKeyInfo> out;
  for (const Key& key : kKeys) {
    ConfigKeyInfo info;
    info.section = std::string(key.section);
    info.name = std::string(key.name);
    std::visit(
        [&](const auto& k) {
          using K = std::decay_t<decltype(k)>;
          if constexpr (std::is_same_v<K, FloatKey> || std::is_same_v<K, OptionalFloatKey>) {
            info.type = std::is_same_v<K, FloatKey> ? ConfigKeyInfo::Type::Float
                                                    : ConfigKeyInfo::Type::OptionalFloat;
            info.lo = k.range.lo;
            info.hi = k.range.hi;
            info.lo_open = k.range.lo_open;
            info.hi_open = k.range.hi_open;
            info.allowed = k.range.describe();
          } else if constexpr (std::is_same_v<K, IntKey>) {
            info.type = ConfigKeyInfo::Type::Integer;
            info.lo = static_cast<double>(k.lo);
            info.hi = static_cast<double>(k.hi);
            info.allowed = std::to_string(k.lo) + ".." + std::to_string(k.hi);
          } else if constexpr (std::is_same_v<K, SeedKey>) {
            info.type = ConfigKeyInfo::Type::Integer;
            constexpr std::int64_t kMax = std::numeric_limits<std::int64_t>::max();
            info.lo = 0.0;
            info.hi = static_cast<double>(kMax);
            info.allowed = "0.." + std::to_string(kMax);
          } else if constexpr (std::is_same_v<K, BoolKey>) {
            info.type = ConfigKeyInfo::Type::Boolean;
            info.allowed = "true or false";
          } else if constexpr (std::is_same_v<K, EnumKey>) {
            info.type = ConfigKeyInfo::Type::Choice;
            for (const std::string_view n : k.names) info.choices.emplace_back(n);
            info.allowed = "\"" + info.choices[0] + "\" or \"" + info.choices[1] + "\"";
          } else if constexpr (std::is_same_v<K, TextKey>) {
            info.type = ConfigKeyInfo::Type::Text;
            info.allowed = "one line of text, at most " + std::to_string(kMaxTextBytes) + " bytes";
          } else {
            info.type = ConfigKeyInfo::Type::Path;
            info.allowed = "a file path, or \"\"";
          }
        },
        key.type);
    out.push_back(std::move(info));
  }
  return out;
}

}  // namespace shakebox
