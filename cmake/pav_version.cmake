# Run at every build (cmake -P): writes the version source for the commit of the tree being built, and only
# when that text changes, so an unchanged commit rebuilds nothing.
# In: GIT (the git executable, may be empty), SOURCE_DIR, VERSION, OUTPUT.
set(commit "unknown")
if(GIT)
  execute_process(COMMAND "${GIT}" rev-parse --short=12 HEAD WORKING_DIRECTORY "${SOURCE_DIR}"
                  OUTPUT_VARIABLE head RESULT_VARIABLE rc OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(rc EQUAL 0 AND head)
    set(commit "${head}")
    # Tracked files only: build folders and outputs that .gitignore misses must not mark a clean tree dirty.
    # (git status also refreshes the index, so a touched but unchanged file is not a change.)
    execute_process(COMMAND "${GIT}" status --porcelain --untracked-files=no WORKING_DIRECTORY "${SOURCE_DIR}"
                    OUTPUT_VARIABLE changes RESULT_VARIABLE rc ERROR_QUIET)
    if(NOT rc EQUAL 0 OR changes)
      string(APPEND commit "-dirty")
    endif()
  endif()
endif()

set(text "// Written by cmake/pav_version.cmake at build time; do not edit.
#include \"trainer/version/version.hpp\"

namespace pav::trainer {
const char* const kVersion = \"${VERSION}\";
const char* const kCommit = \"${commit}\";
}  // namespace pav::trainer
")
set(old "")
if(EXISTS "${OUTPUT}")
  file(READ "${OUTPUT}" old)
endif()
if(NOT old STREQUAL text)
  file(WRITE "${OUTPUT}" "${text}")
  message(STATUS "pavtrainer ${VERSION} (${commit})")
endif()
