#pragma once
// CSV as RFC 4180 has it: fields separated by commas; a field holding a comma, a double quote,
// a line break or leading or trailing spaces is enclosed in double quotes, its quotes doubled.
// HOBOS's CSV files end their lines with "\n" alone, which every spreadsheet and CSV reader
// accepts.

#include <string>
#include <string_view>
#include <vector>

namespace hobos::io {

// `text` as one CSV field, quoted only when it needs to be.
[[nodiscard]] std::string csvField(std::string_view text);

// The fields as one CSV line, with its "\n".
[[nodiscard]] std::string csvLine(const std::vector<std::string>& fields);

}  // namespace hobos::io
