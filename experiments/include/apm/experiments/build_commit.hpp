#pragma once
// The commit the running code was built from ("<sha>", "<sha>+dirty" with uncommitted changes to
// tracked files, "unknown" outside a git checkout); stored with every result.
namespace apm::experiments {

[[nodiscard]] const char* buildCommit();

}  // namespace apm::experiments
