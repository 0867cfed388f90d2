#include "zeus/daemon/memory_lock.hpp"

#include <elf.h>
#include <link.h>
#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cinttypes>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <fstream>
#include <map>
#include <system_error>

namespace zeus::daemon {

namespace {

std::uintptr_t page_floor(std::uintptr_t a, std::uintptr_t page) {
  return a & ~(page - 1);
}
std::uintptr_t page_ceil(std::uintptr_t a, std::uintptr_t page) {
  return (a + page - 1) & ~(page - 1);
}

int add_object(dl_phdr_info* info, std::size_t, void* data) {
  auto& objects = *static_cast<std::vector<LoadedObject>*>(data);
  const auto page = static_cast<std::uintptr_t>(::sysconf(_SC_PAGESIZE));
  LoadedObject object;
  object.path = info->dlpi_name != nullptr ? info->dlpi_name : "";
  const ElfW(Dyn)* dynamic = nullptr;
  for (ElfW(Half) i = 0; i < info->dlpi_phnum; ++i) {
    const ElfW(Phdr)& ph = info->dlpi_phdr[i];
    const std::uintptr_t start = info->dlpi_addr + ph.p_vaddr;
    if (ph.p_type == PT_LOAD)
      object.segments.emplace_back(page_floor(start, page), page_ceil(start + ph.p_memsz, page));
    if (ph.p_type == PT_DYNAMIC) dynamic = reinterpret_cast<const ElfW(Dyn)*>(start);
  }
  if (dynamic != nullptr) {
    std::uintptr_t strtab = 0;
    std::vector<ElfW(Xword)> needed;
    ElfW(Xword) soname = 0;
    bool has_soname = false;
    for (const ElfW(Dyn)* d = dynamic; d->d_tag != DT_NULL; ++d) {
      if (d->d_tag == DT_STRTAB) strtab = d->d_un.d_ptr;
      if (d->d_tag == DT_NEEDED) needed.push_back(d->d_un.d_val);
      if (d->d_tag == DT_SONAME) {
        soname = d->d_un.d_val;
        has_soname = true;
      }
    }
    // The dynamic linker relocates DT_STRTAB in place in the objects it loaded; the vDSO's
    // (and an unrelocated one's) is still relative to the load address.
    if (strtab != 0 && strtab < info->dlpi_addr) strtab += info->dlpi_addr;
    if (strtab != 0) {
      const char* strings = reinterpret_cast<const char*>(strtab);
      for (const ElfW(Xword) n : needed) object.needed.emplace_back(strings + n);
      if (has_soname) object.soname = strings + soname;
    }
  }
  if (object.soname.empty()) object.soname = std::filesystem::path(object.path).filename();
  objects.push_back(std::move(object));
  return 0;
}

struct Mapping {
  std::uintptr_t begin = 0, end = 0;
  bool writable = false, accessible = false;
  std::string name;
};

std::vector<Mapping> mappings() {
  std::vector<Mapping> out;
  std::ifstream maps("/proc/self/maps");
  std::string line;
  while (std::getline(maps, line)) {
    Mapping m;
    char perms[8] = {};
    int name_at = 0;
    if (std::sscanf(line.c_str(), "%" SCNxPTR "-%" SCNxPTR " %7s %*s %*s %*s %n", &m.begin, &m.end,
                    perms, &name_at) < 3)
      continue;
    m.writable = perms[1] == 'w';
    m.accessible = perms[0] == 'r' || perms[1] == 'w' || perms[2] == 'x';
    if (name_at > 0 && static_cast<std::size_t>(name_at) <= line.size())
      m.name = line.substr(name_at);
    out.push_back(std::move(m));
  }
  return out;
}

void check(int rc, const char* what) {
  if (rc != 0) throw std::system_error(errno, std::generic_category(), what);
}

}  // namespace

std::vector<LoadedObject> loaded_objects() {
  std::vector<LoadedObject> objects;
  ::dl_iterate_phdr(add_object, &objects);
  return objects;
}

std::set<std::size_t> off_the_control_path(const std::vector<LoadedObject>& objects,
                                           const std::vector<std::string_view>& driver_only) {
  std::map<std::string, std::size_t> by_soname;
  for (std::size_t i = 0; i < objects.size(); ++i) by_soname.emplace(objects[i].soname, i);
  std::vector<bool> needed_by_another(objects.size(), false);
  for (std::size_t i = 0; i < objects.size(); ++i)
    for (const std::string& n : objects[i].needed)
      if (const auto it = by_soname.find(n); it != by_soname.end() && it->second != i)
        needed_by_another[it->second] = true;
  const auto driver_only_object = [&](std::size_t i) {
    return std::any_of(driver_only.begin(), driver_only.end(), [&](std::string_view prefix) {
      return objects[i].soname.starts_with(prefix);
    });
  };
  std::vector<bool> reached(objects.size(), false);
  std::deque<std::size_t> next;
  for (std::size_t i = 0; i < objects.size(); ++i)
    if ((objects[i].path.empty() || !needed_by_another[i]) && !driver_only_object(i)) {
      reached[i] = true;
      next.push_back(i);
    }
  while (!next.empty()) {
    const std::size_t i = next.front();
    next.pop_front();
    for (const std::string& n : objects[i].needed) {
      const auto it = by_soname.find(n);
      if (it == by_soname.end() || reached[it->second] || driver_only_object(it->second)) continue;
      reached[it->second] = true;
      next.push_back(it->second);
    }
  }
  std::set<std::size_t> off;
  for (std::size_t i = 0; i < objects.size(); ++i)
    if (!reached[i]) off.insert(i);
  return off;
}

MemoryLockReport lock_memory(const std::vector<std::string_view>& driver_only) {
  // Every page present now is locked, and every other one once touched; mappings made while
  // this runs too (other threads are running), until they are faulted in below.
  check(::mlockall(MCL_CURRENT | MCL_FUTURE | MCL_ONFAULT), "mlockall");
  const std::vector<LoadedObject> objects = loaded_objects();
  std::vector<std::pair<std::uintptr_t, std::uintptr_t>> on_fault;  // off-path segments
  MemoryLockReport report;
  for (const std::size_t i : off_the_control_path(objects, driver_only)) {
    on_fault.insert(on_fault.end(), objects[i].segments.begin(), objects[i].segments.end());
    ++report.off_path_objects;
  }
  const auto off_path = [&](const Mapping& m) {
    return std::any_of(on_fault.begin(), on_fault.end(),
                       [&](const auto& s) { return m.begin >= s.first && m.begin < s.second; });
  };
  std::set<std::pair<std::uintptr_t, std::uintptr_t>> done;
  const auto fault_in = [&] {
    for (const Mapping& m : mappings()) {
      if (m.name == "[vsyscall]" || !done.emplace(m.begin, m.end).second) continue;
      if (!m.writable && off_path(m)) {
        if (m.accessible) report.on_fault_kib += (m.end - m.begin) / 1024;
        continue;
      }
      // mlock(2) faults the range in and clears "on fault" for it. On a PROT_NONE mapping (a
      // guard page, a heap arena's reserve) it fails with ENOMEM after marking it locked, as
      // MCL_CURRENT does, so a part made accessible later is faulted in then; ENOMEM also means
      // a mapping another thread removed since it was listed.
      if (::mlock(reinterpret_cast<const void*>(m.begin), m.end - m.begin) != 0) {
        if (errno == ENOMEM) continue;
        check(-1, "mlock");
      }
      if (m.accessible) report.populated_kib += (m.end - m.begin) / 1024;
    }
  };
  fault_in();
  // From here every new mapping is faulted in and locked when it is made; a second pass takes
  // what was mapped during the first.
  check(::mlockall(MCL_FUTURE), "mlockall");
  fault_in();
  return report;
}

}  // namespace zeus::daemon
