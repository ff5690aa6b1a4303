# What the test folders share (one copy each): scratch folders, shell commands, whole files,
# the clock, waiting with a deadline, a propriod child process, and the ring read frame by
# frame. tests/CMakeLists.txt adds this folder before the others.
add_library(proprio_test_support STATIC temp_dir.cpp process.cpp ring.cpp)
target_include_directories(proprio_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(proprio_test_support PUBLIC proprio_shm GTest::gtest)
target_compile_definitions(proprio_test_support PRIVATE PROPRIO_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
proprio_warnings(proprio_test_support)
