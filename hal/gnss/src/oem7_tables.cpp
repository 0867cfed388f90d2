// OEM7 enumerations as printed in ASCII logs (NovAtel OEM7 Commands and Logs Reference).
#include <algorithm>

#include "oem7_layouts.hpp"

namespace zeus::gnss::oem7::detail {
namespace {

constexpr EnumEntry kSolStatusEntries[] = {
    {0, "SOL_COMPUTED"}, {1, "INSUFFICIENT_OBS"}, {2, "NO_CONVERGENCE"},     {3, "SINGULARITY"},
    {4, "COV_TRACE"},    {5, "TEST_DIST"},        {6, "COLD_START"},         {7, "V_H_LIMIT"},
    {8, "VARIANCE"},     {9, "RESIDUALS"},        {13, "INTEGRITY_WARNING"}, {18, "PENDING"},
    {19, "INVALID_FIX"}, {20, "UNAUTHORIZED"},    {22, "INVALID_RATE"},
};
constexpr EnumEntry kPosTypeEntries[] = {
    {0, "NONE"},
    {1, "FIXEDPOS"},
    {2, "FIXEDHEIGHT"},
    {8, "DOPPLER_VELOCITY"},
    {16, "SINGLE"},
    {17, "PSRDIFF"},
    {18, "WAAS"},
    {19, "PROPAGATED"},
    {32, "L1_FLOAT"},
    {34, "NARROW_FLOAT"},
    {48, "L1_INT"},
    {49, "WIDE_INT"},
    {50, "NARROW_INT"},
    {51, "RTK_DIRECT_INS"},
    {52, "INS_SBAS"},
    {53, "INS_PSRSP"},
    {54, "INS_PSRDIFF"},
    {55, "INS_RTKFLOAT"},
    {56, "INS_RTKFIXED"},
    {68, "PPP_CONVERGING"},
    {69, "PPP"},
    {70, "OPERATIONAL"},
    {71, "WARNING"},
    {72, "OUT_OF_BOUNDS"},
    {73, "INS_PPP_CONVERGING"},
    {74, "INS_PPP"},
    {77, "PPP_BASIC_CONVERGING"},
    {78, "PPP_BASIC"},
    {79, "INS_PPP_BASIC_CONVERGING"},
    {80, "INS_PPP_BASIC"},
};
constexpr EnumEntry kInsStatusEntries[] = {
    {0, "INS_INACTIVE"},
    {1, "INS_ALIGNING"},
    {2, "INS_HIGH_VARIANCE"},
    {3, "INS_SOLUTION_GOOD"},
    {6, "INS_SOLUTION_FREE"},
    {7, "INS_ALIGNMENT_COMPLETE"},
    {8, "DETERMINING_ORIENTATION"},
    {9, "WAITING_INITIALPOS"},
    {10, "WAITING_AZIMUTH"},
    {11, "INITIALIZING_BIASES"},
    {12, "MOTION_DETECT"},
    {14, "WAITING_ALIGNMENTORIENTATION"},
};
constexpr EnumEntry kDatumEntries[] = {{61, "WGS84"}, {63, "USER"}};
constexpr EnumEntry kClockStatusEntries[] = {
    {0, "VALID"}, {1, "CONVERGING"}, {2, "ITERATING"}, {3, "INVALID"}};
constexpr EnumEntry kUtcStatusEntries[] = {{0, "INVALID"}, {1, "VALID"}, {2, "WARNING"}};
constexpr EnumEntry kSystemEntries[] = {{0, "GPS"},    {1, "GLONASS"}, {2, "GALILEO"},
                                        {3, "BEIDOU"}, {4, "NAVIC"},   {99, "AUTO"}};
constexpr EnumEntry kTimeStatusEntries[] = {
    {20, "UNKNOWN"},        {60, "APPROXIMATE"},     {80, "COARSEADJUSTING"},
    {100, "COARSE"},        {120, "COARSESTEERING"}, {130, "FREEWHEELING"},
    {140, "FINEADJUSTING"}, {160, "FINE"},           {170, "FINEBACKUPSTEERING"},
    {180, "FINESTEERING"},  {200, "SATTIME"},
};

}  // namespace

const EnumTable kSolStatus{kSolStatusEntries};
const EnumTable kPosType{kPosTypeEntries};
const EnumTable kInsStatus{kInsStatusEntries};
const EnumTable kDatum{kDatumEntries};
const EnumTable kClockStatus{kClockStatusEntries};
const EnumTable kUtcStatus{kUtcStatusEntries};
const EnumTable kSystem{kSystemEntries};
const EnumTable kTimeStatus{kTimeStatusEntries};

std::string_view enum_name(EnumTable table, std::uint32_t value) {
  const auto it = std::find_if(table.begin(), table.end(),
                               [&](const EnumEntry& e) { return e.value == value; });
  return it == table.end() ? std::string_view{} : it->name;
}

bool enum_value(EnumTable table, std::string_view name, std::uint32_t& value) {
  const auto it =
      std::find_if(table.begin(), table.end(), [&](const EnumEntry& e) { return e.name == name; });
  if (it == table.end()) return false;
  value = it->value;
  return true;
}

}  // namespace zeus::gnss::oem7::detail
