#pragma once
// Node parameters: their types, specifications (default, range, doc) and the
// one validation path used by graph files, `skingraph-cook --set` and the
// editor's widgets alike, so a value accepted in one place is accepted in all.

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include <glm/glm.hpp>
#include <nlohmann/json.hpp>

namespace skg {

class Hasher;

enum class ParamType { Bool, Int, Float, Enum, String, FilePath, Color, Vec2, Vec3, Points };

std::string_view paramTypeName(ParamType type);

// A named 2-D point, e.g. a region seed in UV space [0,1]^2 with a Voronoi weight.
struct NamedPoint {
  std::string name;
  glm::dvec2 position{0.0};
  double weight = 1.0;
  friend bool operator==(const NamedPoint&, const NamedPoint&) = default;
};

// Bool; Int; Float; Enum/String/FilePath (std::string); Color (RGBA); Vec2; Vec3; Points.
using ParamValue = std::variant<bool, std::int64_t, double, std::string, glm::dvec4, glm::dvec2, glm::dvec3,
                                std::vector<NamedPoint>>;

// What the runtime does with a FilePath parameter's value when hashing:
// Read files are fingerprinted (path, size, mtime; a folder by its entries),
// so editing the file on disk invalidates the node; Write paths are resolved
// against the output folder and hashed as that absolute path.
enum class FileRole { Read, ReadFolder, Write };

class ParamSet;

struct ParamSpec {
  std::string name;
  ParamType type = ParamType::Float;
  ParamValue defaultValue;
  std::string doc;
  std::optional<double> min, max;       // Int and Float (inclusive)
  std::vector<std::string> options;     // Enum
  FileRole fileRole = FileRole::Read;   // FilePath
  std::string fileFilter;               // FilePath, for file pickers: e.g. "Images (*.png *.exr)"
  bool optionalPath = false;            // FilePath: an empty value is allowed
  // Int and Float: a size in pixels or texels of what the node creates (an
  // output's width, a patch, a margin, a curve's wavelength). A proxy cook
  // scales every such value (graph_runtime/Proxy.h); nothing else reads it.
  bool resolution = false;
  // How the editor's inspector presents it (nothing else reads these):
  std::string label;  // shown name; empty: derived from the name (displayLabel)
  std::string group;  // a heading it is listed under ("Camera", "Lobes"); consecutive specs share one
  // Shown only while another parameter (an Enum or a Bool, by its text
  // "true"/"false") has one of these values: Synthesize's `search` only with
  // `method` wei_levoy. Empty `whenParam`: always shown.
  std::string whenParam;
  std::vector<std::string> whenValues;

  ParamSpec asResolution() && {
    resolution = true;
    return std::move(*this);
  }
  ParamSpec labelled(std::string text) && {
    label = std::move(text);
    return std::move(*this);
  }
  ParamSpec inGroup(std::string name) && {
    group = std::move(name);
    return std::move(*this);
  }
  ParamSpec shownWhen(std::string param, std::vector<std::string> values) && {
    whenParam = std::move(param);
    whenValues = std::move(values);
    return std::move(*this);
  }

  // Builders that keep node declarations short and readable.
  static ParamSpec boolean(std::string name, bool def, std::string doc);
  static ParamSpec integer(std::string name, std::int64_t def, std::int64_t min, std::int64_t max, std::string doc);
  static ParamSpec real(std::string name, double def, double min, double max, std::string doc);
  static ParamSpec choice(std::string name, std::string def, std::vector<std::string> options, std::string doc);
  static ParamSpec text(std::string name, std::string def, std::string doc);
  static ParamSpec file(std::string name, std::string def, FileRole role, std::string doc, std::string filter = {});
  static ParamSpec color(std::string name, glm::dvec4 def, std::string doc);
  static ParamSpec vec2(std::string name, glm::dvec2 def, std::string doc);
  static ParamSpec vec3(std::string name, glm::dvec3 def, std::string doc);
  static ParamSpec points(std::string name, std::vector<NamedPoint> def, std::string doc);
};

// Validates a JSON value against a spec and converts it. The message of the
// thrown ParamError says what is wrong but not where; callers prefix the node
// and parameter (see describeParam()).
ParamValue paramFromJson(const ParamSpec& spec, const nlohmann::json& value);
// Parses command-line text (`--set node.param=TEXT`): plain words and numbers,
// "x,y,z" lists, "#rrggbb" colours, or JSON for anything compound.
ParamValue paramFromText(const ParamSpec& spec, const std::string& text);
nlohmann::json paramToJson(const ParamValue& value);
// Checks a value already in memory (from the editor) against the spec.
void validateParam(const ParamSpec& spec, const ParamValue& value);
void hashParam(Hasher& h, const ParamValue& value);

nlohmann::json describeParamSpec(const ParamSpec& spec);

// The label the inspector shows: the spec's own, or its name made readable
// ("curvature_deg" -> "Curvature (°)", "lobe0_cxy" -> "Lobe 0 Cxy",
// "light1_position" -> "Light 1 position").
std::string displayLabel(const ParamSpec& spec);
// Whether the spec applies given the node's other values (whenParam).
bool paramApplies(const ParamSpec& spec, const ParamSet& values);

// A node's parameter values by name, with typed getters for kernels. Getters
// throw std::logic_error when the name or type is wrong: that is a bug in the
// node, since values were validated on the way in.
class ParamSet {
public:
  void set(const std::string& name, ParamValue value) { values_[name] = std::move(value); }
  const ParamValue* find(const std::string& name) const;
  const std::map<std::string, ParamValue>& values() const { return values_; }

  bool getBool(const std::string& name) const;
  std::int64_t getInt(const std::string& name) const;
  double getFloat(const std::string& name) const;
  const std::string& getString(const std::string& name) const;  // Enum, String and FilePath
  glm::dvec4 getColor(const std::string& name) const;
  glm::dvec2 getVec2(const std::string& name) const;
  glm::dvec3 getVec3(const std::string& name) const;
  const std::vector<NamedPoint>& getPoints(const std::string& name) const;

private:
  template <class T>
  const T& get(const std::string& name) const;
  std::map<std::string, ParamValue> values_;
};

}  // namespace skg
