# An outside project using an installed zeus through find_package(zeus) alone: the README's
# autonomy example (zeus::client) and a check that loads the installed vehicle profile with its
# DBC (zeus::vehicle, zeus::dbc), with the CAN HAL's headers and library (zeus::hal_can).
cmake_minimum_required(VERSION 3.25)
project(zeus_consumer LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(zeus 0.1 REQUIRED)

add_executable(zeus-consumer-check check.cpp)
target_link_libraries(zeus-consumer-check PRIVATE zeus::vehicle zeus::dbc zeus::client
                                                  zeus::hal_can)

# The autonomy example, compiled from its source in the zeus tree.
add_executable(zeus-consumer-sine ${ZEUS_EXAMPLE_SOURCE})
target_link_libraries(zeus-consumer-sine PRIVATE zeus::client)
