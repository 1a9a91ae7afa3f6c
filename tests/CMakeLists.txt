message(STATUS "tests: todo")
