# Writes OUTPUT, the source of riprap::version(), from `git describe` of SOURCE_DIR;
# the file is rewritten only when the text changes, so that a build recompiles it
# only after a commit.
execute_process(COMMAND git describe --always --dirty
  WORKING_DIRECTORY ${SOURCE_DIR}
  OUTPUT_VARIABLE version OUTPUT_STRIP_TRAILING_WHITESPACE
  RESULT_VARIABLE result ERROR_QUIET)
if(NOT result EQUAL 0 OR version STREQUAL "")
  set(version "unknown")
endif()
set(text "#include <riprap/core/version.h>\n\nconst char *riprap::version()\n{\n  return \"${version}\";\n}\n")
set(old "")
if(EXISTS ${OUTPUT})
  file(READ ${OUTPUT} old)
endif()
if(NOT old STREQUAL text)
  file(WRITE ${OUTPUT} "${text}")
endif()
