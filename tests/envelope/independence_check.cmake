# cmake -DDIR=tests/envelope -P independence_check.cmake: fails if the checker's library or CLI
# includes a header of zeus_dbc, zeus_vehicle, zeus_vehicle_adapter or zeus_safety (the tests
# may: they compare).
file(GLOB_RECURSE sources ${DIR}/src/* ${DIR}/include/* ${DIR}/tools/*)
set(found "")
foreach(source ${sources})
  file(STRINGS ${source} lines REGEX "#include [<\"]zeus/(dbc|vehicle|vehicle_adapter|safety)/")
  foreach(line ${lines})
    list(APPEND found "${source}: ${line}")
  endforeach()
endforeach()
if(found)
  list(JOIN found "\n" text)
  message(FATAL_ERROR "the envelope checker must be independent of the product:\n${text}")
endif()
message(STATUS "${DIR}: no product header included")
