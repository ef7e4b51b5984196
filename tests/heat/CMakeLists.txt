ember_pickup_tests(quick)

# One and two ranks give the same errors to 1e-10 relative (direct solver, so
# that the comparison is not limited by an iterative tolerance).
ember_add_rank_comparison_test(heat/q1_convergence.ranks_agree
  ${CMAKE_CURRENT_SOURCE_DIR}/ranks_agree.prm 2 1e-10 quick)
