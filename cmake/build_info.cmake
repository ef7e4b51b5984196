## Writes OUTPUT, the definitions of include/ember/base/build_info.h: the source
## tree's git commit and the build type. Run at every build; the file is
## rewritten only when its text changes, so an unchanged tree recompiles nothing.
## Variables: SOURCE_DIR OUTPUT BUILD_TYPE
execute_process(COMMAND git -C ${SOURCE_DIR} describe --always --dirty --abbrev=12
  OUTPUT_VARIABLE _commit OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE _rc ERROR_QUIET)
if(NOT _rc EQUAL 0 OR _commit STREQUAL "")
  set(_commit "unknown")
endif()
set(_text "// Written by cmake/build_info.cmake: do not edit.
#include <ember/base/build_info.h>

const char *
ember::build_info::commit()
{
  return \"${_commit}\";
}

const char *
ember::build_info::build_type()
{
  return \"${BUILD_TYPE}\";
}
")
set(_old "")
if(EXISTS ${OUTPUT})
  file(READ ${OUTPUT} _old)
endif()
if(NOT _old STREQUAL _text)
  file(WRITE ${OUTPUT} "${_text}")
endif()
