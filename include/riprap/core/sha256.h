#pragma once

#include <string>

namespace riprap {
  /// The SHA-256 digest (FIPS 180-4) of @p bytes as 64 lowercase hex digits, as
  /// `sha256sum` prints it: run summaries name their scene file by it.
  std::string sha256_hex(const std::string &bytes);
} // namespace riprap
