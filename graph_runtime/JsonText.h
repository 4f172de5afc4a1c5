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

std::string escapeInvalidUtf8(std::string_view bytes);
// Every string and object key in `doc`, escaped in place (iteratively: no
// recursion on the document's depth).
void escapeInvalidUtf8InPlace(nlohmann::json& doc);

}  // namespace skg
