cmake_minimum_required(VERSION 3.13)
## Runs one Ember test (see EmberTests.cmake) and compares its result.
## Variables: PROGRAM KIND(scene|unit|ranks|restart) SOURCE EXPECTED WORK RANKS MPIEXEC
##            EXPECT_FAILURE NUMDIFF SOURCE_DIR BINARY_DIR TOLERANCE

set(ENV{OMPI_ALLOW_RUN_AS_ROOT} 1)
set(ENV{OMPI_ALLOW_RUN_AS_ROOT_CONFIRM} 1)
set(ENV{OMPI_MCA_rmaps_base_oversubscribe} 1)
# PETSc and hypre should not start threads of their own beside MPI ranks.
set(ENV{OMP_NUM_THREADS} 1)

file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})

function(launcher ranks out)
  if(ranks GREATER 1)
    set(${out} ${MPIEXEC} -np ${ranks} --bind-to none PARENT_SCOPE)
  else()
    set(${out} "" PARENT_SCOPE)
  endif()
endfunction()

if(KIND STREQUAL "ranks")
  # Same scene on 1 and RANKS ranks: errors must agree to TOLERANCE (relative).
  foreach(n 1 ${RANKS})
    launcher(${n} _launch)
    execute_process(COMMAND ${_launch} ${PROGRAM} --deterministic ${SOURCE} --output-dir ${WORK}/ranks${n}
      RESULT_VARIABLE _rc OUTPUT_VARIABLE _out ERROR_VARIABLE _err)
    if(NOT _rc EQUAL 0)
      message(FATAL_ERROR "run on ${n} ranks failed (${_rc}):\n${_out}\n${_err}")
    endif()
    file(READ ${WORK}/ranks${n}/convergence.csv _csv)
    # Drop the wall-time column, which differs from run to run.
    string(REGEX REPLACE ",[^,\n]*\n" "\n" _csv "${_csv}")
    file(WRITE ${WORK}/errors_${n}.csv "${_csv}")
  endforeach()
  execute_process(COMMAND ${NUMDIFF} -q -r ${TOLERANCE} -a 1e-300 -s ",\n"
    ${WORK}/errors_1.csv ${WORK}/errors_${RANKS}.csv RESULT_VARIABLE _rc OUTPUT_VARIABLE _diff)
  if(NOT _rc EQUAL 0)
    execute_process(COMMAND ${NUMDIFF} -r ${TOLERANCE} -a 1e-300 -s ",\n"
      ${WORK}/errors_1.csv ${WORK}/errors_${RANKS}.csv OUTPUT_VARIABLE _diff)
    message(FATAL_ERROR "errors on 1 and ${RANKS} ranks differ by more than ${TOLERANCE}:\n${_diff}")
  endif()
  message(STATUS "1 and ${RANKS} ranks agree to ${TOLERANCE} relative")
  return()
endif()

if(KIND STREQUAL "restart")
  # The scene whole, then resumed from the checkpoint it left: they must agree
  # to 1e-12; then damaged checkpoints must be refused (cmake/restart_check.py).
  execute_process(COMMAND python3 ${SOURCE_DIR}/cmake/restart_check.py ${PROGRAM} ${SOURCE}.prm ${WORK} ${RANKS}
      ${MPIEXEC} 1e-12
    RESULT_VARIABLE _rc OUTPUT_VARIABLE _result ERROR_VARIABLE _err)
  if(NOT _rc EQUAL 0)
    message(FATAL_ERROR "restart check failed (${_rc}):\n${_result}\n${_err}")
  endif()
else()
# Assemble the command line.
set(_arguments "")
if(EXISTS ${SOURCE}.args)
  file(STRINGS ${SOURCE}.args _lines)
  foreach(_line ${_lines})
    string(REPLACE "<source>" "${SOURCE_DIR}" _line "${_line}")
    list(APPEND _arguments "${_line}")
  endforeach()
endif()
if(KIND STREQUAL "scene")
  set(_arguments --deterministic --output-dir ${WORK}/output ${_arguments})
  if(EXISTS ${SOURCE}.prm)
    list(APPEND _arguments ${SOURCE}.prm)
  endif()
endif()

launcher(${RANKS} _launch)
execute_process(COMMAND ${_launch} ${PROGRAM} ${_arguments}
  WORKING_DIRECTORY ${WORK}
  RESULT_VARIABLE _rc OUTPUT_VARIABLE _stdout ERROR_VARIABLE _stderr)

if(EXPECT_FAILURE)
  if(_rc EQUAL 0)
    message(FATAL_ERROR "expected a failure, but the run succeeded:\n${_stdout}")
  endif()
  set(_summary "none")
  if(EXISTS ${WORK}/output/summary.json)
    file(READ ${WORK}/output/summary.json _json)
    string(REGEX MATCH "\"status\": \"[a-z]+\"" _summary "${_json}")
  endif()
  # Only Ember's own one-line messages: mpirun adds its own lines, which vary.
  # (";" separates CMake list items: keep the messages' own apart.)
  string(REPLACE ";" "<semicolon>" _stderr "${_stderr}")
  string(REGEX MATCHALL "ember: [^\n]*" _messages "${_stderr}")
  string(REPLACE ";" "\n" _messages "${_messages}")
  string(REPLACE "<semicolon>" ";" _messages "${_messages}")
  set(_result "exit status: ${_rc}\nsummary.json: ${_summary}\n${_messages}\n")
else()
  if(NOT _rc EQUAL 0)
    message(FATAL_ERROR "the run failed with status ${_rc}:\n${_stdout}\n${_stderr}")
  endif()
  set(_result "${_stdout}")
  # What summary.json says ran: status, physics and timed sections (not the times).
  if(EXISTS ${WORK}/output/summary.json)
    file(READ ${WORK}/output/summary.json _json)
    string(REGEX MATCH "\"status\": \"[a-z]+\"" _status "${_json}")
    string(REGEX MATCH "\"physics\": [^\n]*" _physics "${_json}")
    string(REGEX REPLACE ",$" "" _physics "${_physics}")
    string(REGEX MATCH "\"timers\": {[^}]*}" _timers "${_json}")
    string(REPLACE "\"timers\":" "" _timers "${_timers}")
    string(REGEX MATCHALL "\"[^\"]+\":" _sections "${_timers}")
    string(REPLACE ";" " " _sections "${_sections}")
    string(APPEND _result "summary.json: ${_status}, ${_physics}, sections ${_sections}\n")
    # ... and the run's key numbers: the flat members of its results object.
    string(REGEX MATCH "\"results\": {.*" _results "${_json}")
    string(REGEX MATCHALL "\n    \"[^\"]+\": [-+0-9.eE]+" _numbers "${_results}")
    foreach(_number ${_numbers})
      string(STRIP "${_number}" _number)
      string(APPEND _result "  results ${_number}\n")
    endforeach()
  endif()
endif()

endif()

# Paths differ between machines and builds.
string(REPLACE "${WORK}" "<work>" _result "${_result}")
string(REPLACE "${SOURCE_DIR}" "<source>" _result "${_result}")
file(WRITE ${WORK}/result "${_result}")

set(_tolerances -r 1e-6 -a 1e-11)
if(EXISTS ${SOURCE}.numdiff)
  file(STRINGS ${SOURCE}.numdiff _tolerances)
  separate_arguments(_tolerances UNIX_COMMAND "${_tolerances}")
endif()
execute_process(COMMAND ${NUMDIFF} -q ${_tolerances} -s " \t\n:=,()[]" ${EXPECTED} ${WORK}/result
  RESULT_VARIABLE _rc)
if(NOT _rc EQUAL 0)
  execute_process(COMMAND ${NUMDIFF} ${_tolerances} -s " \t\n:=,()[]" ${EXPECTED} ${WORK}/result
    OUTPUT_VARIABLE _diff)
  message(FATAL_ERROR "result differs from ${EXPECTED}:\n${_diff}\n(result in ${WORK}/result)")
endif()
