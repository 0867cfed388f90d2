# zeusctl: the manual drive-by-wire CLI, a zeus_client like any other.
add_library(zeusctl_view STATIC src/view.cpp)
zeus_target_defaults(zeusctl_view)
target_include_directories(zeusctl_view PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(zeusctl_view PUBLIC zeus_client PRIVATE fmt::fmt)

zeus_executable(NAME zeusctl SOURCES src/main.cpp LIBS zeusctl_view zeus_client CLI11::CLI11 fmt::fmt)
