ember_pickup_tests(quick)

# The same CRK study on 1 and 2 ranks: errors agree to 1e-10 relative.
ember_add_rank_comparison_test(crk/ranks_agree
  ${CMAKE_CURRENT_SOURCE_DIR}/ranks_agree.prm 2 1e-10 quick)
ember_add_rank_comparison_test(crk/ranks_agree_distributed
  ${CMAKE_CURRENT_SOURCE_DIR}/ranks_agree_distributed.prm 2 1e-10 quick)
