ember_pickup_tests(quick)

# doc/parameters.md must be what `ember --print-parameters markdown` prints now;
# regenerate it with `cmake --build build --target parameters-doc`.
add_test(NAME cli/parameters_doc_is_current
  COMMAND ${CMAKE_COMMAND}
    -DPROGRAM=$<TARGET_FILE:ember> -DKIND=plain -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/parameters_doc
    -DEXPECTED=${CMAKE_SOURCE_DIR}/doc/parameters.md -DWORK=${CMAKE_CURRENT_BINARY_DIR}/parameters_doc
    -DRANKS=1 -DNUMDIFF=${NUMDIFF_EXECUTABLE} -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
    -P ${EMBER_TEST_RUNNER})
set_tests_properties(cli/parameters_doc_is_current PROPERTIES LABELS quick)
