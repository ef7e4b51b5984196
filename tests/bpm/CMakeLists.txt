ember_pickup_tests(quick)
