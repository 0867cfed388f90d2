# The README shows autonomy/client/examples/sine.cpp verbatim; fail when the two drift apart.
file(READ "${README}" readme)
file(READ "${EXAMPLE}" example)
string(FIND "${readme}" "```cpp\n${example}```" at)
if(at EQUAL -1)
  message(FATAL_ERROR "README.md does not contain ${EXAMPLE} verbatim in a ```cpp block; "
                      "copy the file into the README again")
endif()
