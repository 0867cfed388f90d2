# Helpers every test folder may use (header-only): the DDS domain allocator.
add_library(zeus_test_common INTERFACE)
target_include_directories(zeus_test_common INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
