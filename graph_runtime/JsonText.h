#pragma once
// JSON text that can always be written. nlohmann::json refuses to dump a
// string that is not valid UTF-8, and file names and messages on Linux are
// arbitrary bytes: these helpers keep every valid UTF-8 sequence and write
// each invalid byte as the four characters "\xNN", so nothing is lost or
// silently replaced and the result always dumps.

#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace skg {

// How deep user-supplied JSON may nest. SkinGraph's own documents nest a few
// levels (a graph's deepest value is a point list inside a parameter); the
// limit keeps every recursive step a JSON library takes (copying, comparing,
// dumping a value) far from the stack's end.
inline constexpr std::size_t kMaxJsonDepth = 64;

// Nesting depth of JSON text, counted without parsing or recursing (strings
// and their escapes skipped). Returns the depth, or stops at the first byte
// that goes past `limit` and reports it in *overAt.
std::size_t jsonNestingDepth(std::string_view text, std::size_t limit, std::size_t* overAt = nullptr);

// Parses user-supplied JSON: nesting beyond kMaxJsonDepth is refused before
// parsing, and every library error (syntax, a number that overflows such as
// 1e400) becomes a GraphError whose message starts with `source`.
nlohmann::json parseJsonDocument(std::string_view text, const std::string& source);

std::string escapeInvalidUtf8(std::string_view bytes);
// A value as it appears in an error message: invalid UTF-8 escaped (a value
// from --set may hold any bytes, and a message must never throw), at most
// `maxChars` characters.
std::string jsonForMessage(const nlohmann::json& value, std::size_t maxChars = 200);

// Every string and object key in `doc`, escaped in place (iteratively: no
// recursion on the document's depth).
void escapeInvalidUtf8InPlace(nlohmann::json& doc);

}  // namespace skg
