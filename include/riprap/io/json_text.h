#pragma once

#include <string>
#include <utility>
#include <vector>

namespace riprap {
  /// A JSON string literal, with the characters JSON requires escaped.
  std::string json_string(const std::string &text);

  /// A JSON number, to 12 significant digits; null for NaN and infinities.
  std::string json_number(double value);

  /// A JSON object of members whose values are JSON texts already, one per line,
  /// indented by @p indent spaces.
  std::string json_object(const std::vector<std::pair<std::string, std::string>> &members,
                          unsigned int indent = 0);

  /// A JSON array of elements that are JSON texts already.
  std::string json_array(const std::vector<std::string> &elements,
                         unsigned int                    indent = 0);
} // namespace riprap
