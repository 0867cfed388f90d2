# Pieces shared by every hal driver: health reporting, the bounded hand-off queue and the
# reading thread that can be abandoned when a device read hangs.
add_library(zeus_hal_common INTERFACE)
target_include_directories(zeus_hal_common INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(zeus_hal_common INTERFACE cxx_std_20)
