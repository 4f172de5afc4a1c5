#include "JsonText.h"

#include <algorithm>
#include <vector>

#include "Errors.h"

namespace skg {
namespace {

// Length of the valid UTF-8 sequence at s[i], or 0 (RFC 3629: no overlongs,
// no surrogates, nothing above U+10FFFF).
std::size_t validSequenceAt(std::string_view s, std::size_t i) {
  const auto b = [&](std::size_t k) { return static_cast<unsigned char>(s[i + k]); };
  const unsigned char c = b(0);
  if (c < 0x80) return 1;
  std::size_t n = 0;
  unsigned char lo = 0x80, hi = 0xBF;
  if (c >= 0xC2 && c <= 0xDF) n = 2;
  else if (c >= 0xE0 && c <= 0xEF) {
    n = 3;
    if (c == 0xE0) lo = 0xA0;
    if (c == 0xED) hi = 0x9F;
  } else if (c >= 0xF0 && c <= 0xF4) {
    n = 4;
    if (c == 0xF0) lo = 0x90;
    if (c == 0xF4) hi = 0x8F;
  } else {
    return 0;
  }
  if (i + n > s.size()) return 0;
  if (b(1) < lo || b(1) > hi) return 0;
  for (std::size_t k = 2; k < n; ++k)
    if (b(k) < 0x80 || b(k) > 0xBF) return 0;
  return n;
}

}  // namespace

std::size_t jsonNestingDepth(std::string_view text, std::size_t limit, std::size_t* overAt) {
  std::size_t depth = 0, deepest = 0;
  bool inString = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (inString) {
      if (c == '\\') ++i;
      else if (c == '"') inString = false;
      continue;
    }
    if (c == '"') inString = true;
    else if (c == '[' || c == '{') {
      deepest = std::max(deepest, ++depth);
      if (depth > limit) {
        if (overAt) *overAt = i;
        return depth;
      }
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
  return deepest;
}

nlohmann::json parseJsonDocument(std::string_view text, const std::string& source) {
  std::size_t at = 0;
  if (jsonNestingDepth(text, kMaxJsonDepth, &at) > kMaxJsonDepth)
    throw GraphError(source + ": JSON nested more than " + std::to_string(kMaxJsonDepth) + " levels deep (at byte " +
                     std::to_string(at) + "); SkinGraph's documents nest a few levels");
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw GraphError(source + ": invalid JSON: " + e.what());
  }
}

std::string escapeInvalidUtf8(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (std::size_t i = 0; i < s.size();) {
    const std::size_t n = validSequenceAt(s, i);
    if (n > 0) {
      out.append(s.substr(i, n));
      i += n;
      continue;
    }
    static const char* hex = "0123456789abcdef";
    const auto c = static_cast<unsigned char>(s[i++]);
    out += "\\x";
    out.push_back(hex[c >> 4]);
    out.push_back(hex[c & 15]);
  }
  return out;
}

std::string jsonForMessage(const nlohmann::json& value, std::size_t maxChars) {
  nlohmann::json copy = value;
  escapeInvalidUtf8InPlace(copy);
  std::string text = copy.dump();
  if (text.size() > maxChars) text = text.substr(0, maxChars) + "...";
  return text;
}

void escapeInvalidUtf8InPlace(nlohmann::json& doc) {
  std::vector<nlohmann::json*> stack{&doc};
  while (!stack.empty()) {
    nlohmann::json* j = stack.back();
    stack.pop_back();
    if (j->is_string()) {
      *j = escapeInvalidUtf8(j->get_ref<const std::string&>());
    } else if (j->is_array()) {
      for (auto& e : *j) stack.push_back(&e);
    } else if (j->is_object()) {
      bool keysClean = true;
      for (auto it = j->begin(); it != j->end(); ++it)
        if (escapeInvalidUtf8(it.key()) != it.key()) keysClean = false;
      if (!keysClean) {
        nlohmann::json rebuilt = nlohmann::json::object();
        for (auto it = j->begin(); it != j->end(); ++it) rebuilt[escapeInvalidUtf8(it.key())] = std::move(it.value());
        *j = std::move(rebuilt);
      }
      for (auto& e : *j) stack.push_back(&e);
    }
  }
}

}  // namespace skg
