// zeusd's memory locking under control.realtime_priority: the control thread (and Cyclone's
// receive threads, which step a command on arrival) must never take a page fault, so every page
// they can touch is faulted in and locked before the loop starts. mlockall(MCL_CURRENT) did that
// for every mapping, and most of zeusd's resident set was then the shared libraries that only
// the camera driver's OpenCV brings (GDAL, FFmpeg and its codecs, ICU, ...: ~250 MB of 290 MB
// of libraries), none of which runs on the control path. Those libraries' read-only segments
// are now locked on first touch instead (MCL_ONFAULT: a page the camera's thread touches is
// then locked and never evicted); everything else, every anonymous and writable mapping, the
// executable and every library the control path can reach, is faulted in and locked as before,
// and every mapping made later is too (MCL_FUTURE).
#pragma once

#include <cstddef>
#include <cstdint>
#include <set>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace zeus::daemon {

// A shared object loaded in this process, as the dynamic linker lists it.
struct LoadedObject {
  std::string path;                 // "" for the executable
  std::string soname;               // DT_SONAME, else the file name of `path`
  std::vector<std::string> needed;  // DT_NEEDED, the sonames it was linked against
  std::vector<std::pair<std::uintptr_t, std::uintptr_t>> segments;  // PT_LOAD [begin, end)
};

// The objects of this process (dl_iterate_phdr), the executable first.
std::vector<LoadedObject> loaded_objects();

// Prefixes of the sonames that only the sensor drivers use (the camera driver's OpenCV).
inline constexpr std::string_view kDriverOnlyLibraries[] = {"libopencv_"};

// Indices of the objects the control path cannot reach: those that only the libraries named by
// `driver_only` prefixes need. Reachable are the roots (the executable, and every object no other
// object needs: what was dlopen'd, Cyclone's security plugins among them, and the vDSO) and,
// transitively, what they need, never entering an object whose soname has a driver-only prefix.
std::set<std::size_t> off_the_control_path(const std::vector<LoadedObject>& objects,
                                           const std::vector<std::string_view>& driver_only);

struct MemoryLockReport {
  std::size_t populated_kib = 0;  // faulted in and locked now
  std::size_t on_fault_kib = 0;   // locked once touched (read-only, off the control path)
  std::size_t off_path_objects = 0;
};

// Locks this process's memory as described above (call it once every thread exists). Throws
// std::system_error with mlockall's or mlock's errno when the kernel refuses.
MemoryLockReport lock_memory(const std::vector<std::string_view>& driver_only = {
                                 std::begin(kDriverOnlyLibraries), std::end(kDriverOnlyLibraries)});

}  // namespace zeus::daemon
