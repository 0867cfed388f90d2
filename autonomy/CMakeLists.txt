# client/ is what an outside stack links (with hal/interface's IDL and DDS configuration);
# zeusctl/ is the manual CLI, a client like any other; bench/ runs the whole bench (layer 8).
add_subdirectory(client)
add_subdirectory(zeusctl)
add_subdirectory(bench)
# reference/ is the reference autonomy's pipeline: pure libraries, one per stage.
add_subdirectory(reference)
