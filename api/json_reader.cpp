#include "api/json_reader.h"

#include <cmath>
#include <sstream>

namespace lass::api {

using nlohmann::json;

namespace {

// Compact rendering that stops at `budget` characters and a few levels: json::dump recurses once
// per nesting level, and a hostile document nested 100,000 deep would overflow the stack.
void render(const json& v, int depth, std::string& out, std::size_t budget) {
  if (out.size() >= budget) return;
  if (!v.is_structured()) {
    out += v.dump();
    return;
  }
  const bool array = v.is_array();
  out += array ? '[' : '{';
  if (depth >= 4 && !v.empty()) {
    out += "...";
  } else {
    bool first = true;
    for (auto it = v.begin(); it != v.end() && out.size() < budget; ++it) {
      if (!first) out += ',';
      first = false;
      if (!array) out += json(it.key()).dump() + ':';
      render(*it, depth + 1, out, budget);
    }
  }
  out += array ? ']' : '}';
}

}  // namespace

std::string short_value(const json& v) {
  std::string s;
  render(v, 0, s, 64);
  if (s.size() > 60) {
    // Cut on a UTF-8 character boundary (never before a continuation byte 10xxxxxx): half a
    // character made the message invalid UTF-8, which json::dump refuses (docs/fuzzing.md).
    std::size_t cut = 57;
    while (cut > 0 && (static_cast<unsigned char>(s[cut]) & 0xC0) == 0x80) --cut;
    s = s.substr(0, cut) + "...";
  }
  return s;
}

bool is_finite_number(const json& v) {
  return v.is_number() && std::isfinite(v.get<double>());
}

JsonReader::JsonReader(const json& node, std::string path, std::vector<FieldError>& errors)
    : node_(node), path_(std::move(path)), errors_(&errors) {}

std::string JsonReader::child_path(const std::string& key) const {
  return path_ + "/" + key;
}

bool JsonReader::has(const std::string& key) const {
  return node_.is_object() && node_.contains(key);
}

void JsonReader::fail(const std::string& key, const std::string& message) {
  errors_->push_back({key.empty() ? path_ : child_path(key), message});
}

const json* JsonReader::member(const std::string& key, bool required) {
  seen_.insert(key);
  if (!node_.is_object()) return nullptr;  // the parent's type error was already reported
  const auto it = node_.find(key);
  if (it == node_.end()) {
    if (required) fail(key, "missing: required field");
    return nullptr;
  }
  return &*it;
}

std::optional<double> JsonReader::get_number(const std::string& key) {
  const json* v = member(key, true);
  if (!v) return std::nullopt;
  if (!is_finite_number(*v)) {
    fail(key, short_value(*v) + ": must be a finite number");
    return std::nullopt;
  }
  return v->get<double>();
}

double JsonReader::number(const std::string& key) {
  return get_number(key).value_or(0.0);
}

double JsonReader::positive(const std::string& key) {
  const auto v = get_number(key);
  if (v && !(*v > 0)) fail(key, short_value(*v) + ": must be positive");
  return v.value_or(0.0);
}

double JsonReader::non_negative(const std::string& key) {
  const auto v = get_number(key);
  if (v && *v < 0) fail(key, short_value(*v) + ": must not be negative");
  return v.value_or(0.0);
}

double JsonReader::in_range(const std::string& key, double lo, double hi) {
  const auto v = get_number(key);
  if (v && !(*v >= lo && *v <= hi)) {
    std::ostringstream rule;
    rule << short_value(*v) << ": must be between " << lo << " and " << hi;
    fail(key, rule.str());
  }
  return v.value_or(0.0);
}

std::string JsonReader::string(const std::string& key) {
  const json* v = member(key, true);
  if (!v) return {};
  if (!v->is_string()) {
    fail(key, short_value(*v) + ": must be a string");
    return {};
  }
  return v->get<std::string>();
}

std::string JsonReader::one_of(const std::string& key, const std::vector<std::string>& allowed) {
  const std::size_t before = errors_->size();
  std::string v = string(key);
  if (errors_->size() != before || !has(key)) return v;
  for (const auto& a : allowed)
    if (v == a) return v;
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
  fail(key, short_value(v) + ": must be one of " + list);
  return v;
}

std::vector<double> JsonReader::numbers(const std::string& key, std::size_t min_size) {
  const json* v = member(key, true);
  std::vector<double> out;
  if (!v) return out;
  if (!v->is_array()) {
    fail(key, short_value(*v) + ": must be an array of numbers");
    return out;
  }
  if (v->size() < min_size)
    fail(key, std::to_string(v->size()) + " elements: needs at least " + std::to_string(min_size));
  for (std::size_t i = 0; i < v->size(); ++i) {
    const json& e = (*v)[i];
    if (!is_finite_number(e)) {
      errors_->push_back({child_path(key) + "/" + std::to_string(i),
                          short_value(e) + ": must be a finite number"});
      out.push_back(0.0);
    } else {
      out.push_back(e.get<double>());
    }
  }
  return out;
}

std::vector<double> JsonReader::increasing(const std::string& key, std::size_t min_size) {
  const std::size_t before = errors_->size();
  std::vector<double> v = numbers(key, min_size);
  if (errors_->size() != before) return v;
  for (std::size_t i = 1; i < v.size(); ++i)
    if (!(v[i] > v[i - 1])) {
      errors_->push_back({child_path(key) + "/" + std::to_string(i),
                          short_value(v[i]) + ": break points must be strictly increasing (after " +
                              short_value(v[i - 1]) + ")"});
      break;
    }
  return v;
}

JsonReader JsonReader::object(const std::string& key) {
  // A missing or mistyped object reads as null: its own members then report nothing more.
  static const json kAbsent;
  const json* v = member(key, true);
  if (!v) return JsonReader(kAbsent, child_path(key), *errors_);
  if (!v->is_object()) {
    fail(key, short_value(*v) + ": must be an object");
    return JsonReader(kAbsent, child_path(key), *errors_);
  }
  return JsonReader(*v, child_path(key), *errors_);
}

std::vector<JsonReader> JsonReader::array_of(const std::string& key) {
  const json* v = member(key, true);
  std::vector<JsonReader> out;
  if (!v) return out;
  if (!v->is_array()) {
    fail(key, short_value(*v) + ": must be an array");
    return out;
  }
  for (std::size_t i = 0; i < v->size(); ++i)
    out.emplace_back((*v)[i], child_path(key) + "/" + std::to_string(i), *errors_);
  return out;
}

double JsonReader::number_or(const std::string& key, double fallback) {
  if (!has(key)) {
    seen_.insert(key);
    return fallback;
  }
  return number(key);
}

std::string JsonReader::string_or(const std::string& key, const std::string& fallback) {
  if (!has(key)) {
    seen_.insert(key);
    return fallback;
  }
  return string(key);
}

bool JsonReader::boolean_or(const std::string& key, bool fallback) {
  const json* v = member(key, false);
  if (!v) return fallback;
  if (!v->is_boolean()) {
    fail(key, short_value(*v) + ": must be true or false");
    return fallback;
  }
  return v->get<bool>();
}

const json& JsonReader::raw(const std::string& key) {
  static const json kNull;
  const json* v = member(key, true);
  return v ? *v : kNull;
}

void JsonReader::finish() {
  if (!node_.is_object()) return;
  for (const auto& [key, value] : node_.items())
    if (!seen_.count(key)) fail(key, short_value(value) + ": unknown field");
}

}  // namespace lass::api
