## deal.II-style tests for Ember.
##
## A test is a file NAME.output (expected result) beside what produces it:
##   NAME.prm [+ NAME.args]   a scene run through `ember --deterministic`; the screen
##                            log is compared with NAME.output by numdiff
##   NAME.args alone          ember run with those arguments only (one a line)
##   NAME.cc                  a unit test program linked to the Ember library
## NAME.mpirun=N.output runs the same with N MPI ranks. Tests in a folder whose
## CMakeLists calls ember_pickup_tests(... EXPECT_FAILURE) must fail: NAME.output holds
## the exit status and the one-line error on stderr.
##
## Tests in a folder whose CMakeLists calls ember_pickup_tests(... RESTART) are restart
## tests: NAME.prm runs whole and again from the checkpoint it left, and the two must
## agree to 1e-12 (cmake/restart_check.py).
##
## numdiff tolerances: relative 1e-6, absolute 1e-11 unless NAME.numdiff holds others.

find_program(NUMDIFF_EXECUTABLE numdiff)
if(NOT NUMDIFF_EXECUTABLE)
  message(FATAL_ERROR "numdiff is needed by the tests: run scripts/setup.sh (apt-get install numdiff)")
endif()

set(EMBER_TEST_RUNNER ${CMAKE_SOURCE_DIR}/cmake/run_test.cmake)

function(ember_pickup_tests label)
  cmake_parse_arguments(ARG "EXPECT_FAILURE;RESTART" "" "" ${ARGN})
  file(GLOB _outputs RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS
    ${CMAKE_CURRENT_SOURCE_DIR}/*.output)
  get_filename_component(_group ${CMAKE_CURRENT_SOURCE_DIR} NAME)
  foreach(_output ${_outputs})
    string(REGEX REPLACE "\\.output$" "" _full ${_output})
    set(_ranks 1)
    if(_full MATCHES "^(.*)\\.mpirun=([0-9]+)$")
      set(_name ${CMAKE_MATCH_1})
      set(_ranks ${CMAKE_MATCH_2})
      set(_test ${_group}/${_name}.mpirun=${_ranks})
    else()
      set(_name ${_full})
      set(_test ${_group}/${_name})
    endif()

    set(_source ${CMAKE_CURRENT_SOURCE_DIR}/${_name})
    if(EXISTS ${_source}.cc)
      set(_target test_${_group}_${_name})
      if(NOT TARGET ${_target})
        add_executable(${_target} ${_source}.cc)
        target_link_libraries(${_target} ember_lib)
        deal_ii_setup_target(${_target})
      endif()
      set(_program $<TARGET_FILE:${_target}>)
      set(_kind unit)
    else()
      set(_program $<TARGET_FILE:ember>)
      set(_kind scene)
      if(ARG_RESTART)
        set(_kind restart)
      endif()
    endif()

    set(_work ${CMAKE_CURRENT_BINARY_DIR}/${_full})
    add_test(NAME ${_test}
      COMMAND ${CMAKE_COMMAND}
        -DPROGRAM=${_program} -DKIND=${_kind} -DSOURCE=${_source}
        -DEXPECTED=${CMAKE_CURRENT_SOURCE_DIR}/${_output} -DWORK=${_work}
        -DRANKS=${_ranks} -DMPIEXEC=${DEAL_II_MPIEXEC}
        -DEXPECT_FAILURE=${ARG_EXPECT_FAILURE} -DNUMDIFF=${NUMDIFF_EXECUTABLE}
        -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DBINARY_DIR=${CMAKE_BINARY_DIR}
        -P ${EMBER_TEST_RUNNER})
    set_tests_properties(${_test} PROPERTIES LABELS "${label}" PROCESSORS ${_ranks} TIMEOUT 600)
  endforeach()
endfunction()

## A test that runs SCENE on 1 and on N ranks and requires convergence.csv errors to
## agree to relative TOLERANCE.
function(ember_add_rank_comparison_test name scene ranks tolerance label)
  add_test(NAME ${name}
    COMMAND ${CMAKE_COMMAND}
      -DPROGRAM=$<TARGET_FILE:ember> -DKIND=ranks -DSOURCE=${scene}
      -DWORK=${CMAKE_CURRENT_BINARY_DIR}/${name} -DRANKS=${ranks} -DMPIEXEC=${DEAL_II_MPIEXEC}
      -DTOLERANCE=${tolerance} -DNUMDIFF=${NUMDIFF_EXECUTABLE}
      -P ${EMBER_TEST_RUNNER})
  set_tests_properties(${name} PROPERTIES LABELS "${label}" PROCESSORS ${ranks} TIMEOUT 600)
endfunction()
