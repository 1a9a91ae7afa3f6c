message(STATUS "cli: todo")
