# zeusctl: the manual drive-by-wire CLI, a zeus_client like any other.
# zeusctl_core: the action parser, the session (heartbeat) and the status view, so unit tests
# link the same code the executable runs.
add_library(zeusctl_core STATIC src/view.cpp src/actions.cpp src/session.cpp src/keys_command.cpp)
zeus_target_defaults(zeusctl_core)
target_include_directories(zeusctl_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(zeusctl_core PUBLIC zeus_client PRIVATE fmt::fmt CLI11::CLI11)

zeus_executable(NAME zeusctl SOURCES src/main.cpp LIBS zeusctl_core zeus_client CLI11::CLI11 fmt::fmt)
