# Writes OUT, a header defining FLEXGRIP_COMMIT as `git describe --always --dirty` of the source
# tree SRC ("unknown" outside a git clone), for `flexgrip --version`. Run at every build
# (app/CMakeLists.txt); the file is rewritten only when the commit changes, so that a build at
# the same commit recompiles nothing.
execute_process(
  COMMAND git -C "${SRC}" describe --always --dirty --abbrev=12
  OUTPUT_VARIABLE commit
  OUTPUT_STRIP_TRAILING_WHITESPACE
  ERROR_QUIET
  RESULT_VARIABLE rc)
if(NOT rc EQUAL 0 OR commit STREQUAL "")
  set(commit "unknown")
endif()
set(text "#pragma once\n/// @file The commit flexgrip was built from (cmake/GitCommit.cmake writes it).\n#define FLEXGRIP_COMMIT \"${commit}\"\n")
set(old "")
if(EXISTS "${OUT}")
  file(READ "${OUT}" old)
endif()
if(NOT old STREQUAL text)
  file(WRITE "${OUT}" "${text}")
endif()
