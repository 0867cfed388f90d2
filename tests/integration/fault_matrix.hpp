// The fault matrix: each fault, injected into a running stack in each mode the car can be in
// (STANDBY, ARMED, ENGAGED), and what must follow: the end state, within which deadline, and
// what is on the bus. One table drives fault_matrix_test.cpp (the cells run here), names the
// tests elsewhere that cover a cell, marks the cells not yet a test, and is rendered into
// docs/safety.md ("The fault matrix"), which FaultMatrixDoc.* holds to it.
#pragma once

#include <ostream>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace zeus::itest {

enum class CellMode { kStandby, kArmed, kEngaged };
const char* to_string(CellMode mode);

enum class Coverage {
  kMatrix,      // run by fault_matrix_test.cpp as FaultMatrix.Cell/<id>
  kElsewhere,   // an existing test (FaultCell::test) covers it
  kNotYet,      // not a test yet (FaultCell::test says why or what is missing)
  kUntestable,  // cannot be a test on the test machine (FaultCell::test says why)
};

// Where a cell runs: every cell on vbus (a fresh userspace bus per test); a CAN cell (a fault
// of the car's feedback, the ECU, the bus or the driver's inputs on it) also on a kernel vcan,
// the same test with ZEUS_ITEST_CAN_BUS=socketcan:vcan0 inside tests/vm's guest (vm.fault_matrix).
enum class Buses { kVbus, kVbusAndVcan };

struct FaultCell {
  std::string_view id;     // the matrix test's name (kMatrix), unique
  std::string_view fault;  // what is done to the stack
  CellMode mode;           // the mode it is done in
  std::string_view end;    // the state it must end in (and the fault or event named)
  int deadline_ms;         // from the fault to the reaction; 0 = none applies
  std::string_view bus;    // what is on the bus after it
  Coverage coverage;
  std::string_view test;  // kElsewhere: "Suite.Name"; kNotYet: what is missing
  Buses buses = Buses::kVbus;
};

// "vbus", "vbus, kernel vcan (VM)", or "-" for a cell that is no test.
const char* runs_on(const FaultCell& cell);

// gtest prints a cell by its id instead of dumping its bytes.
void PrintTo(const FaultCell& cell, std::ostream* out);

// Every cell, in the order docs/safety.md lists them.
std::span<const FaultCell> fault_matrix();

// The gtest names ("Suite.Name", "FaultMatrix.Cell/<id>") of the cells that run on a kernel
// vcan too, in table order.
std::vector<std::string> kernel_can_tests();

// The markdown table docs/safety.md holds between its fault-matrix markers.
std::string fault_matrix_markdown();
inline constexpr std::string_view kFaultMatrixBegin =
    "<!-- The fault matrix, generated from tests/integration/fault_matrix.cpp "
    "(ZEUS_UPDATE_DOCS=1 zeus_fault_matrix_doc_tests rewrites it): edit that table, not this "
    "one. -->";
inline constexpr std::string_view kFaultMatrixEnd = "<!-- End of the fault matrix. -->";

}  // namespace zeus::itest
