# DBC toolkit (owned by the dbc engineer; this placeholder keeps the tree configurable).
add_library(zeus_dbc INTERFACE)
target_include_directories(zeus_dbc INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
