#include "api/fields.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string_view>

namespace lass::api {

using nlohmann::json;

namespace {

// The keys of a field path ("launch/azimuth_deg") between its '/': none for "", no empty last
// key after a final '/'. Views into `path`: every scenario read walks ~200 of them.
std::vector<std::string_view> split(std::string_view path) {
  std::vector<std::string_view> out;
  for (std::size_t at = 0; at < path.size();) {
    const std::size_t end = std::min(path.find('/', at), path.size());
    out.push_back(path.substr(at, end - at));
    at = end + 1;
  }
  return out;
}

std::string number_text(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// The schema of an object (or array of objects) row, created on first use.
json& object_node(json& properties, const std::string& key) {
  if (!properties.contains(key))
    properties[key] = {{"type", "object"}, {"additionalProperties", false}, {"properties", {}}};
  json& n = properties[key];
  return n.contains("items") ? n["items"] : n;
}

json leaf_schema(const FieldSpec& f) {
  json s = json::object();
  auto type = [&](const char* t) { s["type"] = f.nullable ? json::array({t, "null"}) : json(t); };
  auto bounds = [&](json& n) {
    if (std::isfinite(f.lo)) n[f.lo_open ? "exclusiveMinimum" : "minimum"] = f.lo;
    if (std::isfinite(f.hi)) n[f.hi_open ? "exclusiveMaximum" : "maximum"] = f.hi;
  };
  switch (f.type) {
    case FieldType::kNumber:
      type("number");
      bounds(s);
      break;
    case FieldType::kInteger:
      type("integer");
      bounds(s);
      break;
    case FieldType::kBoolean:
      type("boolean");
      break;
    case FieldType::kString:
      type("string");
      break;
    case FieldType::kEnum: {
      json values = json::array();
      for (const auto& v : f.values) values.push_back(v);
      if (f.nullable) values.push_back(nullptr);
      s["enum"] = values;
      break;
    }
    case FieldType::kNumbers: {
      type("array");
      json item = {{"type", "number"}};
      bounds(item);
      s["items"] = item;
      if (f.min_items) s["minItems"] = f.min_items;
      if (f.max_items) s["maxItems"] = f.max_items;
      break;
    }
    case FieldType::kNumberPairs:
      type("array");
      s["items"] = {
          {"type", "array"}, {"items", {{"type", "number"}}}, {"minItems", 2}, {"maxItems", 2}};
      break;
    case FieldType::kObject:
    case FieldType::kObjects:
      break;
  }
  return s;
}

std::string type_text(const FieldSpec& f) {
  switch (f.type) {
    case FieldType::kNumber:
      return "number";
    case FieldType::kInteger:
      return "integer";
    case FieldType::kBoolean:
      return "boolean";
    case FieldType::kString:
      return "string";
    case FieldType::kEnum:
      return "enum";
    case FieldType::kNumbers:
      return "number[]";
    case FieldType::kNumberPairs:
      return "[number, number][]";
    case FieldType::kObject:
      return "object";
    case FieldType::kObjects:
      return "object[]";
  }
  return "";
}

}  // namespace

FieldSpec field(std::string path, FieldType type, std::string meaning) {
  FieldSpec f;
  f.path = std::move(path);
  f.type = type;
  f.meaning = std::move(meaning);
  return f;
}

FieldSpec one_of(std::string path, std::vector<json> values, std::string meaning) {
  FieldSpec f = field(std::move(path), FieldType::kEnum, std::move(meaning));
  f.values = std::move(values);
  return f;
}

FieldSpec FieldSpec::def(json v) const {
  FieldSpec f = *this;
  f.default_value = std::move(v);
  return f;
}
FieldSpec FieldSpec::between(double l, double h) const {
  return range(l, false, h, false);
}
FieldSpec FieldSpec::range(double l, bool l_open, double h, bool h_open) const {
  FieldSpec f = *this;
  f.lo = l;
  f.lo_open = l_open;
  f.hi = h;
  f.hi_open = h_open;
  return f;
}
FieldSpec FieldSpec::above(double l) const {
  return range(l, true, hi, hi_open);
}
FieldSpec FieldSpec::at_least(double l) const {
  return range(l, false, hi, hi_open);
}
FieldSpec FieldSpec::null_ok() const {
  FieldSpec f = *this;
  f.nullable = true;
  return f;
}
FieldSpec FieldSpec::req() const {
  FieldSpec f = *this;
  f.required = true;
  return f;
}
FieldSpec FieldSpec::opt() const {
  FieldSpec f = *this;
  f.optional = true;
  return f;
}
FieldSpec FieldSpec::items(std::size_t min, std::size_t max) const {
  FieldSpec f = *this;
  f.min_items = min;
  f.max_items = max;
  return f;
}

bool in_range(const FieldSpec& f, double v) {
  const bool lo_ok = f.lo_open ? v > f.lo : v >= f.lo;
  const bool hi_ok = f.hi_open ? v < f.hi : v <= f.hi;
  return lo_ok && hi_ok;
}

std::string rule_text(const FieldSpec& f) {
  if (f.type == FieldType::kEnum) {
    std::string s = "one of ";
    for (std::size_t i = 0; i < f.values.size(); ++i)
      s += (i ? ", `" : "`") +
           (f.values[i].is_string() ? f.values[i].get<std::string>() : f.values[i].dump()) + "`";
    return s + (f.nullable ? ", or null" : "");
  }
  const bool has_lo = std::isfinite(f.lo), has_hi = std::isfinite(f.hi);
  std::string s;
  if (has_lo && has_hi)
    s = std::string(f.lo_open ? "(" : "[") + number_text(f.lo) + ", " + number_text(f.hi) +
        (f.hi_open ? ")" : "]");
  else if (has_lo)
    s = std::string(f.lo_open ? "> " : "≥ ") + number_text(f.lo);
  else if (has_hi)
    s = std::string(f.hi_open ? "< " : "≤ ") + number_text(f.hi);
  if (f.type == FieldType::kNumbers && !s.empty()) s = "each " + s;
  if (f.min_items && f.min_items == f.max_items)
    s += (s.empty() ? "" : ", ") + std::to_string(f.min_items) + " values";
  else if (f.min_items)
    s += (s.empty() ? "" : ", ") + std::string("at least ") + std::to_string(f.min_items) +
         " values";
  if (f.nullable) s += (s.empty() ? "" : ", ") + std::string("or null");
  return s;
}

std::string range_message(const FieldSpec& f) {
  const bool has_lo = std::isfinite(f.lo), has_hi = std::isfinite(f.hi);
  if (has_lo && has_hi && !f.lo_open && !f.hi_open)
    return "must be between " + number_text(f.lo) + " and " + number_text(f.hi);
  if (has_lo && has_hi) return "must be in " + rule_text(f);
  if (has_lo && f.lo == 0) return f.lo_open ? "must be positive" : "must not be negative";
  if (has_lo) return (f.lo_open ? "must be above " : "must be at least ") + number_text(f.lo);
  if (has_hi) return (f.hi_open ? "must be below " : "must be at most ") + number_text(f.hi);
  return "";
}

const json* at_path(const json& doc, const std::string& path) {
  const json* node = &doc;
  for (const auto& key : split(path)) {
    if (!node->is_object()) return nullptr;
    const auto it = node->find(key);
    if (it == node->end()) return nullptr;
    node = &*it;
  }
  return node;
}

json with_defaults(const json& doc, const std::vector<FieldSpec>& fields) {
  json out = doc;
  for (const auto& f : fields) {
    if (!f.default_value) continue;
    const auto keys = split(f.path);
    json* node = &out;
    bool ok = true;
    for (std::size_t i = 0; i + 1 < keys.size() && ok; ++i) {
      const std::string key(keys[i]);
      if (!node->contains(key)) (*node)[key] = json::object();
      node = &(*node)[key];
      ok = node->is_object();
    }
    if (ok && !node->contains(keys.back())) (*node)[std::string(keys.back())] = *f.default_value;
  }
  return out;
}

json json_schema(const std::vector<FieldSpec>& fields, bool outputs, const std::string& description,
                 const json& defaults) {
  json root = {{"type", "object"},
               {"description", description},
               {"additionalProperties", false},
               {"properties", json::object()}};
  for (const auto& f : fields) {
    const auto parts = split(f.path);
    const std::vector<std::string> keys(parts.begin(), parts.end());
    json* parent = &root;
    for (std::size_t i = 0; i + 1 < keys.size(); ++i)
      parent = &object_node((*parent)["properties"], keys[i]);
    const std::string& key = keys.back();
    json* node;
    if (f.type == FieldType::kObject || f.type == FieldType::kObjects) {
      const json obj = object_node((*parent)["properties"], key);
      json& slot = (*parent)["properties"][key];
      if (f.type == FieldType::kObjects && !slot.contains("items"))
        slot = {{"type", "array"}, {"items", obj}};
      node = &(*parent)["properties"][key];
      if (f.nullable) (*node)["type"] = json::array({(*node)["type"], "null"});
    } else {
      (*parent)["properties"][key] = leaf_schema(f);
      node = &(*parent)["properties"][key];
    }
    if (!f.meaning.empty()) (*node)["description"] = f.meaning;
    if (f.default_value) {
      (*node)["default"] = *f.default_value;
    } else if (!defaults.is_null()) {
      const json* d = at_path(defaults, f.path);
      if (d && !d->is_object()) (*node)["default"] = *d;
    }
    if (f.required || (outputs && !f.optional)) (*parent)["required"].push_back(key);
  }
  return root;
}

std::string markdown_table(const std::vector<FieldSpec>& fields, const std::string& prefix,
                           const std::vector<std::string>& skip, const json& defaults) {
  auto under = [](const std::string& path, const std::string& p) {
    return path == p || path.rfind(p + "/", 0) == 0;
  };
  std::string out = "| field | type | rule | default | meaning |\n|---|---|---|---|---|\n";
  for (const auto& f : fields) {
    if (!prefix.empty() && !under(f.path, prefix)) continue;
    bool skipped = false;
    for (const auto& s : skip) skipped |= f.path.rfind(s, 0) == 0;
    if (skipped) continue;
    std::string def;
    const json* d = f.default_value ? &*f.default_value
                                    : (defaults.is_null() ? nullptr : at_path(defaults, f.path));
    if (d && !d->is_object()) def = "`" + d->dump() + "`";
    if (d && d->is_array() && def.size() > 40) def = "see `lass scenario nominal`";
    std::string meaning = f.meaning;
    for (std::size_t i = meaning.find('|'); i != std::string::npos; i = meaning.find('|', i + 2))
      meaning.replace(i, 1, "\\|");
    out += "| `" + f.path + "` | " + type_text(f) + " | " + rule_text(f) + " | " + def + " | " +
           meaning + " |\n";
  }
  return out;
}

}  // namespace lass::api
