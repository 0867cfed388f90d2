# Helpers every test folder may use (header-only): the DDS domain allocator, the frame
# collector, running a command-line tool, and the message of a thrown error.
add_library(zeus_test_common INTERFACE)
target_include_directories(zeus_test_common INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)

# A counting global operator new for "allocates nothing" tests (replaces it in whatever links it).
add_library(zeus_test_counting_new STATIC src/counting_new.cpp)
zeus_target_defaults(zeus_test_counting_new)
target_link_libraries(zeus_test_counting_new PUBLIC zeus_test_common)

# The README's client example is the compiled, tested example file, character for character.
add_test(NAME Docs.ReadmeShowsTheCompiledClientExample
  COMMAND ${CMAKE_COMMAND} -DREADME=${PROJECT_SOURCE_DIR}/README.md
          -DEXAMPLE=${PROJECT_SOURCE_DIR}/autonomy/client/examples/sine.cpp
          -P ${CMAKE_CURRENT_SOURCE_DIR}/readme_example_check.cmake)
set_tests_properties(Docs.ReadmeShowsTheCompiledClientExample PROPERTIES LABELS unit)
