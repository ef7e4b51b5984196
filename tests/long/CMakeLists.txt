ember_pickup_tests(long)
