#include "Parameter.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <sstream>

#include "Errors.h"
#include "Hash.h"
#include "JsonText.h"

namespace skg {
namespace {

using nlohmann::json;

std::string formatNumber(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

// Text echoed in messages: a 100 kB value is not repeated back whole.
std::string quoted(const std::string& text) {
  if (text.size() <= 80) return "'" + text + "'";
  return "'" + text.substr(0, 80) + "...' (" + std::to_string(text.size()) + " characters)";
}

// JSON given as text (--set): bounded in depth like every user document, and
// refused with what was expected rather than parsed half-way.
json jsonFromText(const std::string& text, const char* expected) {
  if (jsonNestingDepth(text, kMaxJsonDepth) > kMaxJsonDepth)
    throw ParamError(std::string("expected ") + expected + ", got JSON nested more than " + std::to_string(kMaxJsonDepth) + " levels deep");
  json parsed = json::parse(text, nullptr, false);
  if (parsed.is_discarded()) throw ParamError(std::string("expected ") + expected + ", got " + quoted(text));
  return parsed;
}

double requireNumber(const json& v, const char* what) {
  if (!v.is_number()) throw ParamError(std::string("expected ") + what + ", got " + jsonForMessage(v));
  const double d = v.get<double>();
  if (!std::isfinite(d)) throw ParamError(std::string("expected a finite ") + what);
  return d;
}

template <int N>
glm::vec<N, double> vecFromJson(const json& v, const char* what) {
  if (!v.is_array() || v.size() != N)
    throw ParamError(std::string("expected ") + what + " as an array of " + std::to_string(N) + " numbers, got " + jsonForMessage(v));
  glm::vec<N, double> out;
  for (int i = 0; i < N; ++i) out[i] = requireNumber(v[i], "a number");
  return out;
}

void checkRange(const ParamSpec& spec, double v) {
  if (spec.min && v < *spec.min)
    throw ParamError(formatNumber(v) + " is below the minimum " + formatNumber(*spec.min));
  if (spec.max && v > *spec.max)
    throw ParamError(formatNumber(v) + " is above the maximum " + formatNumber(*spec.max));
}

std::string joinOptions(const std::vector<std::string>& options) {
  std::string s;
  for (const auto& o : options) s += (s.empty() ? "" : ", ") + o;
  return s;
}

// "1,2,3" or "1 2 3" -> JSON array; anything else returned unchanged.
json listFromText(const std::string& text) {
  std::string t = text;
  for (char& c : t)
    if (c == ',') c = ' ';
  std::istringstream in(t);
  json arr = json::array();
  std::string tok;
  while (in >> tok) {
    try {
      std::size_t used = 0;
      const double d = std::stod(tok, &used);
      if (used != tok.size()) return json(text);
      arr.push_back(d);
    } catch (const std::exception&) {
      return json(text);
    }
  }
  return arr;
}

ParamSpec makeSpec(std::string name, ParamType type, ParamValue def, std::string doc) {
  ParamSpec s;
  s.name = std::move(name);
  s.type = type;
  s.defaultValue = std::move(def);
  s.doc = std::move(doc);
  return s;
}


}  // namespace

std::string_view paramTypeName(ParamType type) {
  switch (type) {
    case ParamType::Bool: return "bool";
    case ParamType::Int: return "int";
    case ParamType::Float: return "float";
    case ParamType::Enum: return "enum";
    case ParamType::String: return "string";
    case ParamType::FilePath: return "file";
    case ParamType::Color: return "color";
    case ParamType::Vec2: return "vec2";
    case ParamType::Vec3: return "vec3";
    case ParamType::Points: return "points";
  }
  return "?";
}

ParamSpec ParamSpec::boolean(std::string name, bool def, std::string doc) {
  return makeSpec(std::move(name), ParamType::Bool, def, std::move(doc));
}
ParamSpec ParamSpec::integer(std::string name, std::int64_t def, std::int64_t min, std::int64_t max, std::string doc) {
  ParamSpec s = makeSpec(std::move(name), ParamType::Int, def, std::move(doc));
  s.min = static_cast<double>(min);
  s.max = static_cast<double>(max);
  return s;
}
ParamSpec ParamSpec::real(std::string name, double def, double min, double max, std::string doc) {
  ParamSpec s = makeSpec(std::move(name), ParamType::Float, def, std::move(doc));
  s.min = min;
  s.max = max;
  return s;
}
ParamSpec ParamSpec::choice(std::string name, std::string def, std::vector<std::string> options, std::string doc) {
  ParamSpec s = makeSpec(std::move(name), ParamType::Enum, std::move(def), std::move(doc));
  s.options = std::move(options);
  return s;
}
ParamSpec ParamSpec::text(std::string name, std::string def, std::string doc) {
  return makeSpec(std::move(name), ParamType::String, std::move(def), std::move(doc));
}
ParamSpec ParamSpec::file(std::string name, std::string def, FileRole role, std::string doc, std::string filter) {
  ParamSpec s = makeSpec(std::move(name), ParamType::FilePath, std::move(def), std::move(doc));
  s.fileRole = role;
  s.fileFilter = std::move(filter);
  return s;
}
ParamSpec ParamSpec::color(std::string name, glm::dvec4 def, std::string doc) {
  return makeSpec(std::move(name), ParamType::Color, def, std::move(doc));
}
ParamSpec ParamSpec::vec2(std::string name, glm::dvec2 def, std::string doc) {
  return makeSpec(std::move(name), ParamType::Vec2, def, std::move(doc));
}
ParamSpec ParamSpec::vec3(std::string name, glm::dvec3 def, std::string doc) {
  return makeSpec(std::move(name), ParamType::Vec3, def, std::move(doc));
}
ParamSpec ParamSpec::points(std::string name, std::vector<NamedPoint> def, std::string doc) {
  return makeSpec(std::move(name), ParamType::Points, std::move(def), std::move(doc));
}

ParamValue paramFromJson(const ParamSpec& spec, const json& v) {
  switch (spec.type) {
    case ParamType::Bool:
      if (!v.is_boolean()) throw ParamError("expected true or false, got " + jsonForMessage(v));
      return v.get<bool>();
    case ParamType::Int: {
      const double d = requireNumber(v, "an integer");
      if (d != std::floor(d)) throw ParamError("expected an integer, got " + jsonForMessage(v));
      checkRange(spec, d);
      return static_cast<std::int64_t>(d);
    }
    case ParamType::Float: {
      const double d = requireNumber(v, "a number");
      checkRange(spec, d);
      return d;
    }
    case ParamType::Enum: {
      if (!v.is_string()) throw ParamError("expected one of " + joinOptions(spec.options) + ", got " + jsonForMessage(v));
      const std::string s = v.get<std::string>();
      for (const auto& o : spec.options)
        if (o == s) return s;
      throw ParamError("'" + s + "' is not one of " + joinOptions(spec.options));
    }
    case ParamType::String:
      if (!v.is_string()) throw ParamError("expected a string, got " + jsonForMessage(v));
      return v.get<std::string>();
    case ParamType::FilePath: {
      if (!v.is_string()) throw ParamError("expected a file path string, got " + jsonForMessage(v));
      std::string s = v.get<std::string>();
      if (s.empty() && !spec.optionalPath) throw ParamError("a file path is required");
      return s;
    }
    case ParamType::Color: {
      if (!v.is_array() || (v.size() != 3 && v.size() != 4))
        throw ParamError("expected a colour as [r, g, b] or [r, g, b, a], got " + jsonForMessage(v));
      glm::dvec4 c(1.0);
      for (std::size_t i = 0; i < v.size(); ++i) c[static_cast<int>(i)] = requireNumber(v[i], "a number");
      for (int i = 0; i < 4; ++i)
        if (c[i] < 0.0) throw ParamError("colour components must not be negative, got " + jsonForMessage(v));
      return c;
    }
    case ParamType::Vec2: return vecFromJson<2>(v, "a 2-D vector");
    case ParamType::Vec3: return vecFromJson<3>(v, "a 3-D vector");
    case ParamType::Points: {
      if (!v.is_array()) throw ParamError("expected a list of points [{\"name\", \"uv\": [u, v]}], got " + jsonForMessage(v));
      std::vector<NamedPoint> pts;
      for (std::size_t i = 0; i < v.size(); ++i) {
        const json& p = v[i];
        const std::string where = "point " + std::to_string(i) + ": ";
        if (!p.is_object() || !p.contains("name") || !p.contains("uv") || !p["name"].is_string())
          throw ParamError(where + "expected {\"name\": \"...\", \"uv\": [u, v]}, got " + jsonForMessage(p));
        NamedPoint np;
        np.name = p["name"].get<std::string>();
        if (np.name.empty()) throw ParamError(where + "the name is empty");
        try {
          np.position = vecFromJson<2>(p["uv"], "uv");
          if (p.contains("weight")) np.weight = requireNumber(p["weight"], "a weight");
        } catch (const ParamError& e) {
          throw ParamError(where + e.what());
        }
        if (np.weight <= 0.0) throw ParamError(where + "the weight must be positive");
        pts.push_back(std::move(np));
      }
      return pts;
    }
  }
  throw ParamError("unknown parameter type");
}

ParamValue paramFromText(const ParamSpec& spec, const std::string& text) {
  switch (spec.type) {
    case ParamType::Bool: {
      if (text == "true" || text == "1" || text == "on" || text == "yes") return true;
      if (text == "false" || text == "0" || text == "off" || text == "no") return false;
      throw ParamError("expected true or false, got " + quoted(text));
    }
    case ParamType::Int:
    case ParamType::Float: {
      const json parsed = listFromText(text);
      if (!parsed.is_array() || parsed.size() != 1) throw ParamError("expected a number, got " + quoted(text));
      return paramFromJson(spec, parsed[0]);
    }
    case ParamType::Enum:
    case ParamType::String:
    case ParamType::FilePath: return paramFromJson(spec, json(text));
    case ParamType::Color:
      if (text.size() == 7 && text[0] == '#') {
        glm::dvec4 c(1.0);
        for (int i = 0; i < 3; ++i) {
          const std::string byte = text.substr(1 + 2 * i, 2);
          char* end = nullptr;
          const long b = std::strtol(byte.c_str(), &end, 16);
          if (end != byte.c_str() + 2) throw ParamError("expected a colour #rrggbb, got " + quoted(text));
          // Hex colours are sRGB-encoded by convention; parameters are linear.
          const double s = b / 255.0;
          c[i] = s <= 0.04045 ? s / 12.92 : std::pow((s + 0.055) / 1.055, 2.4);
        }
        return c;
      }
      [[fallthrough]];
    case ParamType::Vec2:
    case ParamType::Vec3: {
      if (!text.empty() && text.front() == '[') return paramFromJson(spec, jsonFromText(text, "a list of numbers"));
      return paramFromJson(spec, listFromText(text));
    }
    case ParamType::Points: {
      return paramFromJson(spec, jsonFromText(text, "a JSON list of points"));
    }
  }
  throw ParamError("unknown parameter type");
}

json paramToJson(const ParamValue& value) {
  return std::visit(
      [](const auto& v) -> json {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, glm::dvec4>) return json::array({v.x, v.y, v.z, v.w});
        else if constexpr (std::is_same_v<T, glm::dvec2>) return json::array({v.x, v.y});
        else if constexpr (std::is_same_v<T, glm::dvec3>) return json::array({v.x, v.y, v.z});
        else if constexpr (std::is_same_v<T, std::vector<NamedPoint>>) {
          json arr = json::array();
          for (const auto& p : v) {
            json o = {{"name", p.name}, {"uv", {p.position.x, p.position.y}}};
            if (p.weight != 1.0) o["weight"] = p.weight;
            arr.push_back(o);
          }
          return arr;
        } else return json(v);
      },
      value);
}

void validateParam(const ParamSpec& spec, const ParamValue& value) {
  // Round-tripping through JSON keeps one set of rules for every entry point.
  const ParamValue checked = paramFromJson(spec, paramToJson(value));
  if (checked.index() != value.index()) throw ParamError("wrong value type for a " + std::string(paramTypeName(spec.type)) + " parameter");
}

void hashParam(Hasher& h, const ParamValue& value) {
  h.append(static_cast<std::uint64_t>(value.index()));
  std::visit(
      [&h](const auto& v) {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, bool> || std::is_same_v<T, std::int64_t> || std::is_same_v<T, double>) h.append(v);
        else if constexpr (std::is_same_v<T, std::string>) h.append(std::string_view(v));
        else if constexpr (std::is_same_v<T, std::vector<NamedPoint>>) {
          h.append(static_cast<std::uint64_t>(v.size()));
          for (const auto& p : v) {
            h.append(std::string_view(p.name));
            h.append(p.position.x);
            h.append(p.position.y);
            h.append(p.weight);
          }
        } else {
          for (int i = 0; i < T::length(); ++i) h.append(v[i]);
        }
      },
      value);
}

json describeParamSpec(const ParamSpec& spec) {
  json d = {{"name", spec.name}, {"type", paramTypeName(spec.type)}, {"default", paramToJson(spec.defaultValue)}, {"doc", spec.doc}};
  if (spec.min) d["min"] = *spec.min;
  if (spec.max) d["max"] = *spec.max;
  if (spec.type == ParamType::Enum) d["options"] = spec.options;
  if (spec.resolution) d["resolution"] = true;
  if (spec.type == ParamType::FilePath) {
    d["role"] = spec.fileRole == FileRole::Write ? "write" : spec.fileRole == FileRole::ReadFolder ? "read_folder" : "read";
    if (!spec.fileFilter.empty()) d["filter"] = spec.fileFilter;
    if (spec.optionalPath) d["optional"] = true;
  }
  d["label"] = displayLabel(spec);
  if (!spec.group.empty()) d["group"] = spec.group;
  if (!spec.whenParam.empty()) d["shown_when"] = {{"param", spec.whenParam}, {"values", spec.whenValues}};
  return d;
}

std::string displayLabel(const ParamSpec& spec) {
  if (!spec.label.empty()) return spec.label;
  // Words split at '_', a trailing number split off ("lobe0" -> "lobe 0"), units as symbols.
  std::vector<std::string> words;
  std::string word;
  auto flush = [&] {
    if (word.empty()) return;
    std::size_t digits = word.size();
    while (digits > 0 && std::isdigit(static_cast<unsigned char>(word[digits - 1]))) --digits;
    if (digits > 0 && digits < word.size()) {
      words.push_back(word.substr(0, digits));
      words.push_back(word.substr(digits));
    } else {
      words.push_back(word);
    }
    word.clear();
  };
  for (char c : spec.name) {
    if (c == '_') flush();
    else word += c;
  }
  flush();
  std::string out;
  for (std::size_t i = 0; i < words.size(); ++i) {
    std::string w = words[i];
    if (i + 1 == words.size() && i > 0) {
      if (w == "deg") w = "(°)";
      else if (w == "px") w = "(px)";
      else if (w == "mm") w = "(mm)";
      else if (w == "mb") w = "(MiB)";
    }
    if (i == 0 && !w.empty()) w[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(w[0])));
    // A component name after a lobe or light number reads as a symbol ("Lobe 0 Cxy").
    if (i == words.size() - 1 && i >= 2 && std::isdigit(static_cast<unsigned char>(words[i - 1][0])) && words[0] == "lobe")
      w[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(w[0])));
    if (!out.empty()) out += ' ';
    out += w;
  }
  return out;
}

bool paramApplies(const ParamSpec& spec, const ParamSet& values) {
  if (spec.whenParam.empty()) return true;
  const ParamValue* v = values.find(spec.whenParam);
  if (!v) return true;
  std::string text;
  if (const auto* s = std::get_if<std::string>(v)) text = *s;
  else if (const auto* b = std::get_if<bool>(v)) text = *b ? "true" : "false";
  else return true;
  return std::find(spec.whenValues.begin(), spec.whenValues.end(), text) != spec.whenValues.end();
}

const ParamValue* ParamSet::find(const std::string& name) const {
  auto it = values_.find(name);
  return it == values_.end() ? nullptr : &it->second;
}

template <class T>
const T& ParamSet::get(const std::string& name) const {
  const ParamValue* v = find(name);
  if (!v) throw std::logic_error("node asked for undeclared parameter '" + name + "'");
  const T* t = std::get_if<T>(v);
  if (!t) throw std::logic_error("node asked for parameter '" + name + "' with the wrong type");
  return *t;
}

bool ParamSet::getBool(const std::string& n) const { return get<bool>(n); }
std::int64_t ParamSet::getInt(const std::string& n) const { return get<std::int64_t>(n); }
double ParamSet::getFloat(const std::string& n) const { return get<double>(n); }
const std::string& ParamSet::getString(const std::string& n) const { return get<std::string>(n); }
glm::dvec4 ParamSet::getColor(const std::string& n) const { return get<glm::dvec4>(n); }
glm::dvec2 ParamSet::getVec2(const std::string& n) const { return get<glm::dvec2>(n); }
glm::dvec3 ParamSet::getVec3(const std::string& n) const { return get<glm::dvec3>(n); }
const std::vector<NamedPoint>& ParamSet::getPoints(const std::string& n) const { return get<std::vector<NamedPoint>>(n); }

}  // namespace skg
