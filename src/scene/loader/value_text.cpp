#include "scene/loader/value_text.h"

#include <cmath>
#include <limits>

#include <cctype>
#include <cstdlib>

namespace ears {

std::string_view trimText(std::string_view s) {
    while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
    while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
    return s;
}

std::optional<double> parseNumber(std::string_view s) {
    s = trimText(s);
    if (s.empty()) return std::nullopt;
    // strtod needs a terminated string; values are short.
    const std::string text(s);
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (end != text.c_str() + text.size()) return std::nullopt;
    // NaN, inf and overflowing literals (1e400) are no usable scene values: the callers
    // report them with the file, line and parameter, like any other malformed number.
    // Scene values are stored as floats, so a number beyond the float range (1e39) would
    // become inf there.
    if (!std::isfinite(v) || std::fabs(v) > double(std::numeric_limits<float>::max()))
        return std::nullopt;
    return v;
}

std::optional<std::vector<double>> parseNumberList(std::string_view s) {
    std::vector<double> out;
    size_t i = 0;
    const auto isSeparator = [](char c) {
        return c == ',' || std::isspace(static_cast<unsigned char>(c));
    };
    while (i < s.size()) {
        while (i < s.size() && isSeparator(s[i])) ++i;
        if (i >= s.size()) break;
        size_t j = i;
        while (j < s.size() && !isSeparator(s[j])) ++j;
        const auto v = parseNumber(s.substr(i, j - i));
        if (!v) return std::nullopt;
        out.push_back(*v);
        i = j;
    }
    return out;
}

std::optional<bool> parseBoolean(std::string_view s) {
    s = trimText(s);
    std::string lower;
    for (char c : s) lower += char(std::tolower(static_cast<unsigned char>(c)));
    if (lower == "true" || lower == "1") return true;
    if (lower == "false" || lower == "0") return false;
    return std::nullopt;
}

}  // namespace ears
