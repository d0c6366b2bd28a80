// The commit this build of frond came from (short hash, "-dirty" when the work tree differed,
// "unknown" outside git), for --version and the bench report; written at every build.
#pragma once

namespace frond::cli {

extern const char* const kCommit;

}  // namespace frond::cli
