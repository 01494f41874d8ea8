// sim/scenario/scenario_json.cpp — scenario files (docs/scenario-reference.md): parse with every problem
// reported by JSON path, then validate; canonical save (every field, fixed key
// order, shortest round-trip numbers) written atomically.
// Angles are degrees in JSON (`*_deg`) and radians in the struct.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <string_view>
#include <type_traits>
#include <utility>
#include <variant>

#include "sim/io/atomic_file.h"
#include "sim/io/close_names.h"
#include "sim/scenario/geometry.h"
#include "sim/scenario/scenario.h"
#include "sim/scenario/scenario_fields.h"

namespace skyisle::sim {

namespace {

using Json = nlohmann::ordered_json;  // ordered: canonical key order on save, file order in messages

constexpr const char* kFormat = "skyisle.scenario";
constexpr int kVersion = 1;
constexpr std::uintmax_t kMaxFileBytes = 64u << 20;  // a scenario is kilobytes; refuse to slurp a disk image

std::string join_path(const std::string& base, const std::string& key) {
  return base.empty() ? key : base + "." + key;
}

std::string fmt_num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

// Reads typed fields out of JSON objects, recording a Problem (never throwing)
// for every wrong type, so one pass reports everything that is wrong.
class Reader {
 public:
  explicit Reader(std::vector<Problem>& out) : out_(out) {}

  void add(const std::string& path, const std::string& msg) { out_.push_back({path, msg}); }

  void type_error(const std::string& path, const char* expected, const Json& got) {
    add(path, std::string("expected ") + expected + ", got " + got.type_name());
  }

  // True when `j` is an object; reports unknown keys with the nearest known one.
  bool object(const Json& j, const std::string& path, const std::vector<const char*>& keys) {
    if (!j.is_object()) {
      type_error(path.empty() ? "(document)" : path, "an object", j);
      return false;
    }
    for (const auto& [k, v] : j.items()) {
      bool known = std::any_of(keys.begin(), keys.end(), [&](const char* key) { return k == key; });
      if (known) continue;
      std::string best;
      size_t best_d = std::numeric_limits<size_t>::max();
      for (const char* key : keys) {
        size_t d = edit_distance(k, key);
        if (d < best_d) best_d = d, best = key;
      }
      const size_t limit = std::max<size_t>(2, k.size() / 3);
      std::string msg = "unknown field";
      if (best_d <= limit) {
        msg += "; did you mean " + best + "?";
      } else {
        msg += " (known fields:";
        for (const char* key : keys) msg += std::string(" ") + key;
        msg += ")";
      }
      add(join_path(path, k), msg);
    }
    return true;
  }

  static const Json* find(const Json& obj, const char* key) {
    auto it = obj.find(key);
    return it == obj.end() ? nullptr : &*it;
  }

  bool number_value(const Json& v, const std::string& path, double& out) {
    if (!v.is_number()) {
      type_error(path, "a number", v);
      return false;
    }
    double d = v.get<double>();
    if (!std::isfinite(d)) {
      add(path, "number out of range");
      return false;
    }
    out = d;
    return true;
  }

  void number(const Json& obj, const std::string& base, const char* key, double& out) {
    if (const Json* v = find(obj, key)) number_value(*v, join_path(base, key), out);
  }

  void degrees(const Json& obj, const std::string& base, const char* key, double& out_rad) {
    double d = 0.0;
    if (const Json* v = find(obj, key); v && number_value(*v, join_path(base, key), d)) out_rad = deg_to_rad(d);
  }

  void integer(const Json& obj, const std::string& base, const char* key, int& out) {
    const Json* v = find(obj, key);
    if (!v) return;
    const std::string path = join_path(base, key);
    if (v->is_number_integer()) {
      // is_number_integer covers both signed and unsigned storage.
      if (v->is_number_unsigned() ? v->get<uint64_t>() > uint64_t(std::numeric_limits<int>::max())
                                  : (v->get<int64_t>() > std::numeric_limits<int>::max() ||
                                     v->get<int64_t>() < std::numeric_limits<int>::min())) {
        add(path, "integer out of range");
        return;
      }
      out = int(v->get<int64_t>());
    } else if (v->is_number_float()) {
      add(path, "expected an integer, got " + fmt_num(v->get<double>()));
    } else {
      type_error(path, "an integer", *v);
    }
  }

  void unsigned64(const Json& obj, const std::string& base, const char* key, uint64_t& out) {
    const Json* v = find(obj, key);
    if (!v) return;
    const std::string path = join_path(base, key);
    if (v->is_number_unsigned()) {
      out = v->get<uint64_t>();
    } else if (v->is_number_integer()) {
      add(path, "expected a non-negative integer, got " + std::to_string(v->get<int64_t>()));
    } else {
      type_error(path, "a non-negative integer", *v);
    }
  }

  void boolean(const Json& obj, const std::string& base, const char* key, bool& out) {
    const Json* v = find(obj, key);
    if (!v) return;
    if (v->is_boolean()) {
      out = v->get<bool>();
    } else {
      type_error(join_path(base, key), "true or false", *v);
    }
  }

  void string(const Json& obj, const std::string& base, const char* key, std::string& out) {
    const Json* v = find(obj, key);
    if (!v) return;
    if (v->is_string()) {
      out = v->get<std::string>();
    } else {
      type_error(join_path(base, key), "a string", *v);
    }
  }

  // Sets *out to the index of the name; reports unknown names with the choices.
  bool enumeration(const Json& obj, const std::string& base, const char* key, int& out, EnumNames names) {
    const Json* v = find(obj, key);
    if (!v) return true;
    const std::string path = join_path(base, key);
    if (!v->is_string()) {
      type_error(path, "a string", *v);
      return false;
    }
    const std::string s = v->get<std::string>();
    std::string choices;
    for (size_t i = 0; i < names.size(); ++i) {
      if (s == names[i]) {
        out = int(i);
        return true;
      }
      choices += choices.empty() ? "" : ", ";
      choices += std::string("\"") + names[i] + "\"";
    }
    add(path, "unknown value \"" + s + "\"; expected one of " + choices);
    return false;
  }

  bool vec2_value(const Json& v, const std::string& path, Vec2& out) {
    if (!v.is_array() || v.size() != 2) {
      if (v.is_array())
        add(path, "expected [x, y], got an array of " + std::to_string(v.size()));
      else
        type_error(path, "[x, y]", v);
      return false;
    }
    Vec2 r;
    bool ok = number_value(v[0], path + "[0]", r.x);
    ok = number_value(v[1], path + "[1]", r.y) && ok;
    if (ok) out = r;
    return ok;
  }

  void vec2(const Json& obj, const std::string& base, const char* key, Vec2& out) {
    if (const Json* v = find(obj, key)) vec2_value(*v, join_path(base, key), out);
  }

  // Returns the sub-object when present and an object (unknown keys reported).
  const Json* section(const Json& obj, const std::string& base, const char* key,
                      const std::vector<const char*>& keys) {
    const Json* v = find(obj, key);
    if (!v) return nullptr;
    return object(*v, join_path(base, key), keys) ? v : nullptr;
  }

 private:
  std::vector<Problem>& out_;
};

template <class S>
std::vector<const char*> keys_of(const std::vector<Field<S>>& fields) {
  std::vector<const char*> k;
  for (const Field<S>& f : fields) k.push_back(f.key);
  return k;
}

// One typed read of a table row; a wrong type is reported and the default kept.
template <class S>
void read_field(Reader& r, const Json& obj, const std::string& base, const Field<S>& f, S& s) {
  const Json* v = Reader::find(obj, f.key);
  if (!v) return;
  const std::string path = join_path(base, f.key);
  std::visit(
      [&](auto m) {
        using M = decltype(m);
        if constexpr (std::is_same_v<M, double S::*>) {
          if (f.degrees)
            r.degrees(obj, base, f.key, s.*m);
          else
            r.number(obj, base, f.key, s.*m);
        } else if constexpr (std::is_same_v<M, int S::*>) {
          r.integer(obj, base, f.key, s.*m);
        } else if constexpr (std::is_same_v<M, uint64_t S::*>) {
          r.unsigned64(obj, base, f.key, s.*m);
        } else if constexpr (std::is_same_v<M, bool S::*>) {
          r.boolean(obj, base, f.key, s.*m);
        } else if constexpr (std::is_same_v<M, std::string S::*>) {
          r.string(obj, base, f.key, s.*m);
        } else if constexpr (std::is_same_v<M, Vec2 S::*>) {
          r.vec2(obj, base, f.key, s.*m);
        } else if constexpr (std::is_same_v<M, Vec2Component<S>>) {
          r.number(obj, base, f.key, m.axis == 0 ? (s.*m.vec).x : (s.*m.vec).y);
        } else if constexpr (std::is_same_v<M, std::optional<Vec2> S::*>) {
          Vec2 c;
          if (v->is_null())
            (s.*m).reset();  // null = the documented default
          else if (r.vec2_value(*v, path, c))
            s.*m = c;
        } else if constexpr (std::is_same_v<M, std::vector<Vec2> S::*>) {
          if (!v->is_array()) {
            r.type_error(path, "an array of [x, y]", *v);
            return;
          }
          auto& out = s.*m;
          out.clear();
          out.reserve(std::min<size_t>(v->size(), 4096));
          for (size_t k = 0; k < v->size(); ++k) {
            Vec2 p;
            if (r.vec2_value((*v)[k], path + "[" + std::to_string(k) + "]", p)) out.push_back(p);
          }
        } else {
          static_assert(std::is_same_v<M, EnumMember<S>>);
          int value = m.get(s);
          if (r.enumeration(obj, base, f.key, value, m.names)) m.set(s, value);
        }
      },
      f.member);
}

template <class S>
void read_fields(Reader& r, const Json& obj, const std::string& base, const std::vector<Field<S>>& fields, S& s) {
  for (const Field<S>& f : fields) read_field(r, obj, base, f, s);
}

void read_island(Reader& r, const Json& j, const std::string& path, Island& is) {
  if (!r.object(j, path, keys_of(island_fields()))) return;
  // The shape decides which fields apply, so it is read first; when it is not
  // a known name nothing is said about the fields that depend on it.
  for (const Field<Island>& f : island_fields())
    if (std::string_view(f.key) == "shape") read_field(r, j, path, f, is);
  const bool polygon = is.shape == IslandShape::Polygon;
  for (const Field<Island>& f : island_fields()) {
    if (std::string_view(f.key) == "shape") continue;
    const bool given = Reader::find(j, f.key) != nullptr;
    if (given && f.applies == Applies::Primitive && polygon) {
      r.add(join_path(path, f.key), "only used when shape is a primitive (ellipse, rectangle, triangle); a "
                                    "polygon is placed by its absolute vertices");
      continue;
    }
    // Polygon-only fields of a primitive are read: saved primitives carry an
    // empty "vertices", and validate_scenario reports a non-empty one.
    read_field(r, j, path, f, is);
  }
}

// The JSON object of a section ("teams.red" -> doc.teams.red), or null when
// absent or not an object. Intermediate objects are checked once each.
const Json* section_json(Reader& r, const Json& doc, const std::string& path, std::set<std::string>& checked) {
  if (path.empty()) return &doc;
  const Json* cur = &doc;
  std::string at;
  size_t pos = 0;
  while (true) {
    const size_t dot = path.find('.', pos);
    const std::string key = path.substr(pos, dot == std::string::npos ? std::string::npos : dot - pos);
    const Json* next = Reader::find(*cur, key.c_str());
    if (!next) return nullptr;
    const std::string here = join_path(at, key);
    // Known keys of this object: the next path component of every section below it.
    std::vector<std::string> names;
    std::vector<const char*> keys;
    bool leaf = dot == std::string::npos;
    if (leaf) {
      bool found = false;
      for_each_section([&](const auto& sec) {
        if (!found && here == sec.path) {
          keys = keys_of(*sec.fields);
          found = true;
        }
      });
    } else {
      for_each_section([&](const auto& sec) {
        const std::string p = sec.path;
        if (p.size() > here.size() && p.compare(0, here.size(), here) == 0 && p[here.size()] == '.')
          names.push_back(p.substr(here.size() + 1, p.find('.', here.size() + 1) - here.size() - 1));
      });
      for (const std::string& n : names) keys.push_back(n.c_str());
    }
    if (checked.insert(here).second) {
      if (!r.object(*next, here, keys)) return nullptr;
    } else if (!next->is_object()) {
      return nullptr;
    }
    if (leaf) return next;
    cur = next;
    at = here;
    pos = dot + 1;
  }
}

// Profiles zero the fields they do not use unless the file sets them
// (docs/training.md): `table1` has no capture bonus (paper Table 1), and only
// `mission` has the outcome and shaping terms.
void apply_reward_profile(const Json& w, RewardParams& rw) {
  if (rw.profile == RewardProfile::Table1 && !w.contains("capture")) rw.capture = 0.0;
  if (rw.profile != RewardProfile::Mission) {
    for (auto [key, field] : {std::pair{"win", &RewardParams::win}, std::pair{"loss", &RewardParams::loss},
                              std::pair{"approach", &RewardParams::approach}, std::pair{"hold", &RewardParams::hold}})
      if (!w.contains(key)) rw.*field = 0.0;
  }
}

void read_islands(Reader& r, const Json& doc, Scenario& s) {
  bool any_objective_key = false;
  if (const Json* isl = Reader::find(doc, "islands")) {
    if (!isl->is_array()) {
      r.type_error("islands", "an array", *isl);
    } else {
      s.islands.assign(isl->size(), Island{});
      for (size_t i = 0; i < isl->size(); ++i) {
        const Json& ij = (*isl)[i];
        if (ij.is_object() && ij.contains("objective")) any_objective_key = true;
        read_island(r, ij, "islands[" + std::to_string(i) + "]", s.islands[i]);
      }
    }
  }
  // The objective is the central island by default. When the file
  // says nothing about objectives, the island nearest the map centre is it;
  // saving writes the flags explicitly, so this applies to hand-written files only.
  if (!any_objective_key && !s.islands.empty()) {
    const Vec2 mid = s.map_size * 0.5;
    size_t best = 0;
    double best_d = std::numeric_limits<double>::infinity();
    for (size_t i = 0; i < s.islands.size(); ++i) {
      const Island& is = s.islands[i];
      Vec2 c = is.center;
      if (is.shape == IslandShape::Polygon && !is.vertices.empty()) {
        c = {0.0, 0.0};
        for (Vec2 v : is.vertices) c = c + v;
        c = c * (1.0 / double(is.vertices.size()));
      }
      const double d = length(c - mid);
      if (d < best_d) best_d = d, best = i;
    }
    if (!s.islands[best].solid) s.islands[best].objective = true;
  }
}

void read_document(Reader& r, const Json& doc, Scenario& s) {
  if (!r.object(doc, "", document_keys())) return;
  // Format and version first: a file of another kind should say so, not list
  // fifty unknown fields.
  if (const Json* f = Reader::find(doc, "format")) {
    if (!f->is_string())
      r.type_error("format", "a string", *f);
    else if (f->get<std::string>() != kFormat)
      r.add("format", "expected \"" + std::string(kFormat) + "\", got \"" + f->get<std::string>() + "\"");
  } else {
    r.add("format", "missing; a scenario file starts with \"format\": \"" + std::string(kFormat) + "\"");
  }
  if (const Json* v = Reader::find(doc, "version")) {
    if (!v->is_number_integer())
      r.type_error("version", "an integer", *v);
    else if (v->get<int64_t>() != kVersion)
      r.add("version", "unsupported version " + std::to_string(v->get<int64_t>()) + " (this build reads version " +
                           std::to_string(kVersion) + ")");
  } else {
    r.add("version", "missing; expected \"version\": " + std::to_string(kVersion));
  }

  std::set<std::string> checked;
  for_each_section([&](const auto& sec) {
    using S = std::remove_reference_t<decltype(sec.get(s))>;
    if (const Json* j = section_json(r, doc, sec.path, checked)) {
      S& target = sec.get(s);
      read_fields(r, *j, sec.path, *sec.fields, target);
      if constexpr (std::is_same_v<S, RewardParams>) apply_reward_profile(*j, target);
    }
    // Islands come after the map: the default objective is the one nearest its centre.
    if (std::string_view(sec.path) == "map") read_islands(r, doc, s);
  });
}

// Line and column (1-based) of a byte offset, for JSON syntax errors.
std::pair<size_t, size_t> line_col(const std::string& text, size_t byte) {
  size_t line = 1, col = 1;
  const size_t end = std::min(byte, text.size());
  for (size_t i = 0; i < end; ++i) {
    if (text[i] == '\n') {
      ++line;
      col = 1;
    } else {
      ++col;
    }
  }
  return {line, col};
}

// nlohmann keeps the last of two equal keys silently; a scenario that sets a
// field twice is almost always an editing mistake, so the parser callback
// tracks the JSON path of every key and reports repeats.
class DuplicateKeyFinder {
 public:
  static constexpr int kMaxDepth = 32;
  struct TooDeep {};

  explicit DuplicateKeyFinder(std::vector<Problem>& out) : out_(out) {}

  bool operator()(int depth, nlohmann::json::parse_event_t event, Json& parsed) {
    using E = nlohmann::json::parse_event_t;
    // A scenario nests 5 levels; refusing absurd depth keeps the path strings
    // (and nlohmann's own recursion when destroying values) bounded.
    if (depth > kMaxDepth) throw TooDeep{};
    switch (event) {
      case E::object_start:
      case E::array_start:
        frames_.push_back({event == E::array_start, 0, element_path(), {}, {}});
        break;
      case E::key:
        if (!frames_.empty() && parsed.is_string()) {
          Frame& f = frames_.back();
          f.key = parsed.get<std::string>();
          if (!f.keys.insert(f.key).second)
            out_.push_back({join_path(f.path, f.key), "duplicate field (set twice in the same object)"});
        }
        break;
      case E::value:
        if (!frames_.empty() && frames_.back().array) ++frames_.back().index;
        break;
      case E::object_end:
      case E::array_end:
        if (!frames_.empty()) frames_.pop_back();
        if (!frames_.empty() && frames_.back().array) ++frames_.back().index;
        break;
    }
    return true;
  }

 private:
  struct Frame {
    bool array;
    size_t index;
    std::string path;
    std::string key;
    std::set<std::string> keys;
  };
  std::string element_path() const {
    if (frames_.empty()) return "";
    const Frame& f = frames_.back();
    return f.array ? f.path + "[" + std::to_string(f.index) + "]" : join_path(f.path, f.key);
  }
  std::vector<Frame> frames_;
  std::vector<Problem>& out_;
};

// Shortest decimal string that parses back to exactly `v`.
std::string shortest(double v) {
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

// Degrees for a stored angle such that deg_to_rad(degrees) == rad exactly, so
// load -> save -> load is the identity. Any angle that came from a JSON file
// has such a value (its own); among the candidates a few ulps around
// rad_to_deg(rad) we keep the shortest decimal, so 30 degrees saves as 30.
double degrees_for(double rad) {
  const double d0 = rad_to_deg(rad);
  double best = d0;
  size_t best_len = std::numeric_limits<size_t>::max();
  for (int dir : {1, -1}) {
    double d = d0;
    for (int k = 0; k < 64; ++k) {
      if (deg_to_rad(d) == rad) {
        const size_t len = shortest(d).size();
        if (len < best_len) best_len = len, best = d;
      }
      d = std::nextafter(d, dir > 0 ? std::numeric_limits<double>::infinity()
                                    : -std::numeric_limits<double>::infinity());
    }
  }
  return best;
}

Json vec2_json(Vec2 v) { return Json::array({v.x, v.y}); }

template <class S>
Json field_json(const Field<S>& f, const S& s) {
  return std::visit(
      [&](auto m) -> Json {
        using M = decltype(m);
        if constexpr (std::is_same_v<M, double S::*>) {
          return f.degrees ? degrees_for(s.*m) : s.*m;
        } else if constexpr (std::is_same_v<M, Vec2 S::*>) {
          return vec2_json(s.*m);
        } else if constexpr (std::is_same_v<M, Vec2Component<S>>) {
          return m.axis == 0 ? (s.*m.vec).x : (s.*m.vec).y;
        } else if constexpr (std::is_same_v<M, std::optional<Vec2> S::*>) {
          return s.*m ? vec2_json(*(s.*m)) : Json(nullptr);
        } else if constexpr (std::is_same_v<M, std::vector<Vec2> S::*>) {
          Json a = Json::array();
          for (Vec2 v : s.*m) a.push_back(vec2_json(v));
          return a;
        } else if constexpr (std::is_same_v<M, EnumMember<S>>) {
          const int v = m.get(s);
          return v >= 0 && size_t(v) < m.names.size() ? m.names[size_t(v)] : "?";
        } else {
          return s.*m;
        }
      },
      f.member);
}

// Every field of a section into `j`, in table order.
template <class S>
void write_fields(Json& j, const std::vector<Field<S>>& fields, const S& s) {
  for (const Field<S>& f : fields) j[f.key] = field_json(f, s);
}

Json& json_at(Json& root, const std::string& path) {
  Json* cur = &root;
  size_t pos = 0;
  while (pos <= path.size() && !path.empty()) {
    const size_t dot = path.find('.', pos);
    cur = &(*cur)[path.substr(pos, dot == std::string::npos ? std::string::npos : dot - pos)];
    if (dot == std::string::npos) break;
    pos = dot + 1;
  }
  return *cur;
}

}  // namespace

ScenarioLoad parse_scenario(const std::string& json_text, const std::string& source) {
  (void)source;  // messages carry JSON paths; the caller prefixes the file (format_problem)
  ScenarioLoad result;
  Json doc;
  std::vector<Problem> duplicates;
  try {
    doc = Json::parse(json_text, DuplicateKeyFinder(duplicates));
  } catch (const nlohmann::json::parse_error& e) {
    auto [line, col] = line_col(json_text, e.byte == 0 ? 0 : e.byte - 1);
    // nlohmann's message starts "[json.exception.parse_error.101] parse error at
    // line L, column C: ..."; keep only the part after our own position.
    std::string what = e.what();
    if (auto p = what.find(": "); p != std::string::npos) what = what.substr(p + 2);
    result.problems.push_back(
        {"line " + std::to_string(line) + ", column " + std::to_string(col), "invalid JSON: " + what});
    return result;
  } catch (const DuplicateKeyFinder::TooDeep&) {
    result.problems.push_back({"", "invalid scenario: JSON nested deeper than " +
                                       std::to_string(DuplicateKeyFinder::kMaxDepth) + " levels"});
    return result;
  } catch (const std::exception& e) {
    result.problems.push_back({"", std::string("invalid JSON: ") + e.what()});
    return result;
  }
  result.problems = std::move(duplicates);
  Scenario s;
  Reader r(result.problems);
  try {
    read_document(r, doc, s);
  } catch (const std::exception& e) {
    // Reader checks every type before converting, so this is a bug guard only.
    result.problems.push_back({"", std::string("internal error while reading: ") + e.what()});
    return result;
  }
  // A field whose type was wrong kept its default and so cannot fail again, but
  // the container holding it can (a polygon that lost a vertex). Drop semantic
  // problems about a path that already has a read problem inside it; everything
  // else is reported, in a stable order (reading order, then rules).
  const size_t read_count = result.problems.size();
  for (Problem& p : validate_scenario(s)) {
    bool covered = false;
    for (size_t i = 0; i < read_count && !covered; ++i) {
      const std::string& rp = result.problems[i].path;
      covered = rp.size() > p.path.size() && rp.compare(0, p.path.size(), p.path) == 0 &&
                (rp[p.path.size()] == '.' || rp[p.path.size()] == '[');
      // An island whose shape could not be read was checked as the default
      // shape: whatever that says about the island follows from the first error.
      const std::string shape_suffix = ".shape";
      if (!covered && rp.size() > shape_suffix.size() && rp.compare(0, 8, "islands[") == 0 &&
          rp.compare(rp.size() - shape_suffix.size(), shape_suffix.size(), shape_suffix) == 0) {
        const std::string island = rp.substr(0, rp.size() - shape_suffix.size());
        covered = p.path.compare(0, island.size(), island) == 0 &&
                  (p.path.size() == island.size() || p.path[island.size()] == '.' || p.path[island.size()] == '[');
      }
    }
    if (!covered) result.problems.push_back(std::move(p));
  }
  if (result.problems.empty())
    result.scenario = s;
  if (doc.is_object()) result.draft = std::move(s);
  return result;
}

ScenarioLoad load_scenario_file(const std::string& path) {
  ScenarioLoad result;
  std::error_code ec;
  const auto st = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(st)) {
    result.problems.push_back({"", "cannot read file: no such file"});
    return result;
  }
  if (!std::filesystem::is_regular_file(st)) {
    result.problems.push_back({"", "cannot read file: not a regular file"});
    return result;
  }
  const auto size = std::filesystem::file_size(path, ec);
  if (!ec && size > kMaxFileBytes) {
    result.problems.push_back({"", "file is too large for a scenario (" + std::to_string(size) + " bytes)"});
    return result;
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    result.problems.push_back({"", std::string("cannot read file: ") + std::strerror(errno)});
    return result;
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) {
    result.problems.push_back({"", "cannot read file: read error"});
    return result;
  }
  return parse_scenario(ss.str(), path);
}

std::string scenario_to_json(const Scenario& s) {
  Json j;
  // Canonical key order first (ordered_json keeps the first insertion's place).
  for (const char* k : document_keys()) j[k] = nullptr;
  j["format"] = kFormat;
  j["version"] = kVersion;
  for_each_section([&](const auto& sec) {
    Json& at = json_at(j, sec.path);
    write_fields(at, *sec.fields, sec.cget(s));
  });
  Json islands = Json::array();
  for (const Island& is : s.islands) {
    Json ij;
    const bool polygon = is.shape == IslandShape::Polygon;
    for (const Field<Island>& f : island_fields()) {
      // A polygon has no centre, size or rotation (the reader refuses them);
      // primitives keep an empty "vertices" as they always have.
      if (f.applies == Applies::Primitive && polygon) continue;
      ij[f.key] = field_json(f, is);
    }
    islands.push_back(std::move(ij));
  }
  j["islands"] = std::move(islands);
  // `replace`: a name typed in the editor with broken UTF-8 must not make saving throw.
  return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

bool save_scenario_file(const Scenario& s, const std::string& path, std::string* error) {
  // PATH.tmp renamed over PATH (sim/io/atomic_file.h): a crash or a full disk leaves
  // the old file (or none), never a half-written scenario.
  try {
    write_file_atomic(path, scenario_to_json(s));
  } catch (const FileError& e) {
    if (error) *error = e.what();
    return false;
  }
  return true;
}

}  // namespace skyisle::sim
