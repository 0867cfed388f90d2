# The ./zeus entry script's argument handling: every refused argument is named, and nothing is
# installed or built first. Runs a copy of the script in a scratch checkout, so a regression
# can neither install packages nor build this tree. With zeus-bench built, it also checks the
# script's list of bench flags against zeus-bench's own.
add_test(NAME zeus_script.arguments
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/zeus_script_test.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(zeus_script.arguments PROPERTIES LABELS unit TIMEOUT 60
  ENVIRONMENT "ZEUS_BENCH_BINARY=$<TARGET_FILE:zeus-bench>")
