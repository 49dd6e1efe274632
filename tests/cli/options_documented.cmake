# Every long option that `fitconnect COMMAND --help` lists is documented in DOC (as `--name`,
# the way the reference tables and synopses write it), so the reference cannot fall behind the
# program. Used by tests/CMakeLists.txt:
#   cmake -DEXE=fitconnect -DCOMMAND=reconstruct -DDOC=docs/cli.md -P options_documented.cmake
execute_process(COMMAND "${EXE}" ${COMMAND} --help RESULT_VARIABLE code OUTPUT_VARIABLE help)
if(NOT code EQUAL 0)
  message(FATAL_ERROR "${EXE} ${COMMAND} --help exited with ${code}")
endif()
file(READ "${DOC}" doc)
# Option lines start with two spaces, then "-x," or directly "--name".
string(REGEX MATCHALL "\n  (-[A-Za-z],)?--[a-z][a-z-]*" found "${help}")
set(missing)
set(count 0)
foreach(line IN LISTS found)
  string(REGEX REPLACE ".*(--[a-z][a-z-]*)$" "\\1" option "${line}")
  if(option STREQUAL "--help")
    continue()
  endif()
  math(EXPR count "${count} + 1")
  string(FIND "${doc}" "`${option}" at_code)
  string(FIND "${doc}" ", ${option}" at_short)  # `-o, --output`
  string(FIND "${doc}" "[${option}" at_synopsis)
  if(at_code EQUAL -1 AND at_short EQUAL -1 AND at_synopsis EQUAL -1)
    list(APPEND missing "${option}")
  endif()
endforeach()
if(count EQUAL 0)
  message(FATAL_ERROR "no options found in '${COMMAND} --help':\n${help}")
endif()
if(missing)
  message(FATAL_ERROR "${DOC} does not document these options of '${COMMAND}': ${missing}")
endif()
message(STATUS "${count} options of '${COMMAND}' documented in ${DOC}")
