#include "api/errors.h"

#include <cstdint>

namespace lass::api {
namespace {

// A message may quote bytes from the input (a JSON parser's "last read: ..." of a file that is
// not UTF-8); the server copies messages into JSON, which must be UTF-8. Each byte that does not
// start a well-formed sequence (no overlongs, surrogates or code points past U+10FFFF, as
// nlohmann::json checks) becomes U+FFFD (docs/fuzzing.md).
std::string valid_utf8(const std::string& s) {
  static const std::uint32_t kMin[] = {0, 0, 0x80, 0x800, 0x10000};
  std::string out;
  out.reserve(s.size());
  for (std::size_t i = 0; i < s.size();) {
    const auto c = static_cast<unsigned char>(s[i]);
    const std::size_t n = c < 0x80             ? 1
                          : (c & 0xE0) == 0xC0 ? 2
                          : (c & 0xF0) == 0xE0 ? 3
                          : (c & 0xF8) == 0xF0 ? 4
                                               : 0;
    bool ok = n > 0 && i + n <= s.size();
    std::uint32_t cp = n > 1 ? c & (0x7Fu >> n) : c;
    for (std::size_t k = 1; ok && k < n; ++k) {
      const auto b = static_cast<unsigned char>(s[i + k]);
      ok = (b & 0xC0) == 0x80;
      cp = cp << 6 | (b & 0x3Fu);
    }
    if (ok && n > 1) ok = cp >= kMin[n] && cp <= 0x10FFFF && !(cp >= 0xD800 && cp <= 0xDFFF);
    if (ok) {
      out.append(s, i, n);
      i += n;
    } else {
      out += "\xEF\xBF\xBD";
      ++i;
    }
  }
  return out;
}

std::vector<FieldError> valid_utf8(std::vector<FieldError> errors) {
  for (auto& e : errors) {
    e.path = valid_utf8(e.path);
    e.message = valid_utf8(e.message);
  }
  return errors;
}

std::string summary(const std::string& source, const std::vector<FieldError>& errors) {
  std::string s = source + ": " + std::to_string(errors.size()) + " invalid field(s)";
  if (!errors.empty()) s += "; first " + errors.front().path + ": " + errors.front().message;
  return s;
}

}  // namespace

// The base (what()) is built first, from the messages once made valid UTF-8.
ValidationError::ValidationError(std::string source, std::vector<FieldError> errors)
    : std::runtime_error(summary(source, errors = valid_utf8(std::move(errors)))),
      source_(std::move(source)),
      errors_(std::move(errors)) {}

std::string describe(const ValidationError& e) {
  std::string out;
  for (const auto& err : e.errors())
    out += e.source() + ": " + (err.path.empty() ? "/" : err.path) + ": " + err.message + "\n";
  return out;
}

}  // namespace lass::api
