// Parsing of the textual values of scene-file attributes: numbers, number lists
// ("1, 2, 3" or "1 2 3"), booleans.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace ears {

std::string_view trimText(std::string_view s);
// The whole (trimmed) text must be one number, such as "1e3", ".5" or "-2".
// A finite number within the float range; nullopt for malformed text, NaN, inf and
// magnitudes above the largest float.
std::optional<double> parseNumber(std::string_view s);
// Numbers separated by commas and/or whitespace; empty text gives an empty list.
std::optional<std::vector<double>> parseNumberList(std::string_view s);
// true/false (any case), also 1/0.
std::optional<bool> parseBoolean(std::string_view s);

}  // namespace ears
