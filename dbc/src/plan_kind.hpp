// Internal: how the codec reads a signal's raw bits (unsigned, signed, IEEE float or double).
// Inline here because raw_to_physical asks it for every signal it converts; the public
// Signal::plan_kind() (model.cpp) is this function.
#pragma once

#include "zeus/dbc/decode_plan.hpp"
#include "zeus/dbc/model.hpp"

namespace zeus::dbc::detail {

inline PlanKind plan_kind(const Signal& signal) noexcept {
  switch (signal.value_type) {
    case ValueType::kFloat32:
      return PlanKind::kFloat32;
    case ValueType::kFloat64:
      return PlanKind::kFloat64;
    case ValueType::kInteger:
      break;
  }
  return signal.is_signed ? PlanKind::kSigned : PlanKind::kUnsigned;
}

}  // namespace zeus::dbc::detail
