# The layer check (.cmake/check_layers.cmake) over the real tree; the check's own tests, each
# planting one fault in an overlay of the tree (or a copy of the link graph or of the docs) and
# passing only if the check fails naming it; and the documentation of the layers against the
# table.
set(layer_graph -DLINKS=${CMAKE_BINARY_DIR}/layer_links.txt
                -DSOURCES=${CMAKE_BINARY_DIR}/layer_sources.txt)
add_test(NAME Layers.IncludesAndLinksFollowTheTable
  COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} ${layer_graph}
          -P ${PROJECT_SOURCE_DIR}/.cmake/check_layers.cmake)
add_test(NAME Layers.DocMatchesTheTable
  COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR}
          -P ${PROJECT_SOURCE_DIR}/.cmake/layer_doc.cmake)
set_tests_properties(Layers.IncludesAndLinksFollowTheTable Layers.DocMatchesTheTable
  PROPERTIES LABELS unit)

foreach(fault UpwardInclude UnownedPrefix MisplacedHeader FileInNoComponent CycleInALayer
              UpwardLink BareIncludePath DocTableRow DocLayerItem)
  add_test(NAME Layers.NamesAPlanted${fault}
    COMMAND ${CMAKE_COMMAND} -DFAULT=${fault} -DROOT=${PROJECT_SOURCE_DIR} ${layer_graph}
            -DSCRATCH=${CMAKE_CURRENT_BINARY_DIR}/planted/${fault}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/planted_fault.cmake)
  set_tests_properties(Layers.NamesAPlanted${fault} PROPERTIES LABELS unit)
endforeach()
