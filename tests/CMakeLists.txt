# tests are added by cmake/EmberTests.cmake helpers
