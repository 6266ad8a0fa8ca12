#pragma once
// The commit `sbs` was built from, for `sbs --version`. Defined in a file the build writes
// (cmake/build_commit.cmake), so that a new commit recompiles that one file only.

namespace sbs {

/// The source tree's git commit (12 hex digits) at build time, or "unknown" outside a checkout.
extern const char* const build_commit;

}  // namespace sbs
