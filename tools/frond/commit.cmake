# Run at every build (tools/frond/CMakeLists.txt): writes OUT, a source file naming the commit
# the build came from, "-dirty" when the work tree differs from it, "unknown" outside git.
# OUT is rewritten only when that changes, so an unchanged build relinks nothing.
execute_process(COMMAND git rev-parse --short HEAD WORKING_DIRECTORY "${SRC}" RESULT_VARIABLE failed
                OUTPUT_VARIABLE commit OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(failed OR NOT commit)
  set(commit "unknown")
else()
  execute_process(COMMAND git diff --quiet HEAD -- WORKING_DIRECTORY "${SRC}" RESULT_VARIABLE dirty ERROR_QUIET)
  if(dirty)
    string(APPEND commit "-dirty")
  endif()
endif()
file(WRITE "${OUT}.new" "// Written by tools/frond/commit.cmake at build time.\n#include \"commit.h\"\n\n"
                        "const char* const frond::cli::kCommit = \"${commit}\";\n")
file(COPY_FILE "${OUT}.new" "${OUT}" ONLY_IF_DIFFERENT)
file(REMOVE "${OUT}.new")
