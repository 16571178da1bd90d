# Writes OUTPUT (granmod/version.hpp) from INPUT with the current git revision; run at every
# build (see src/granmod/CMakeLists.txt), and the file is rewritten only when it changes, so
# results always record the revision they were built from.
execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY ${SOURCE_DIR}
  OUTPUT_VARIABLE GRANMOD_GIT_REVISION OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT GRANMOD_GIT_REVISION)
  set(GRANMOD_GIT_REVISION "unknown")
endif()
execute_process(COMMAND git status --porcelain --untracked-files=no WORKING_DIRECTORY ${SOURCE_DIR}
  OUTPUT_VARIABLE _dirty OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(_dirty)
  set(GRANMOD_GIT_REVISION "${GRANMOD_GIT_REVISION}-dirty")
endif()
configure_file(${INPUT} ${OUTPUT} @ONLY)
