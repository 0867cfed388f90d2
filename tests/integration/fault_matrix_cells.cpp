// zeus_fault_matrix_cells --kernel-can: the gtest names of the fault matrix's cells that run on a
// kernel vcan too, one a line, from the one table (fault_matrix.cpp), so tests/vm's guest runs
// exactly the cells docs/safety.md says run there.
#include <cstdio>
#include <cstring>

#include "fault_matrix.hpp"

int main(int argc, char** argv) {
  if (argc != 2 || std::strcmp(argv[1], "--kernel-can") != 0) {
    std::fprintf(stderr, "usage: %s --kernel-can\n", argv[0]);
    return 2;
  }
  for (const auto& name : zeus::itest::kernel_can_tests()) std::puts(name.c_str());
  return 0;
}
