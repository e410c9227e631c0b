#pragma once

namespace riprap {
  /// `git describe --always --dirty` of the sources when riprap was built
  /// ("unknown" outside a git checkout).
  const char *version();
} // namespace riprap
