/// @file `flexgrip`: sets malloc's huge-page tunable and becomes flexgrip-core, the command line.
///
/// A 3-D hinge's tangent and factor are tens of MB of fresh pages per solve; glibc backs malloc
/// with transparent huge pages when its tunable glibc.malloc.hugetlb asks (K0 of a 3-D hinge
/// 0.57 → 0.20 s, docs/performance.md). glibc reads tunables once, as a process starts, so the
/// command line used to run itself again with the tunable set: its 74 shared libraries (OSMesa's
/// LLVM, PLplot, Open MPI, CGAL's) were loaded twice, 0.07 s of every command. This program links
/// the C library alone, sets the tunable and replaces itself by flexgrip-core, which it looks for
/// beside itself (the build tree) and in the install's libexec folder. FLEXGRIP_NO_HUGEPAGES=1
/// leaves the environment as it is (a debugger, valgrind).

#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include <unistd.h>

#ifndef FLEXGRIP_CORE_FROM_BIN
#define FLEXGRIP_CORE_FROM_BIN "../libexec/flexgrip"
#endif

namespace {

/// Whether the kernel offers transparent huge pages at all ("never" is the only mode without).
bool huge_pages_offered() {
  std::FILE* f = std::fopen("/sys/kernel/mm/transparent_hugepage/enabled", "r");
  if (!f) return false;
  char line[128] = {};
  const bool read = std::fgets(line, sizeof line, f) != nullptr;
  std::fclose(f);
  return read && std::strstr(line, "[never]") == nullptr;
}

void ask_for_huge_pages() {
  if (std::getenv("FLEXGRIP_NO_HUGEPAGES")) return;
  const char* tunables = std::getenv("GLIBC_TUNABLES");
  if (tunables && std::strstr(tunables, "glibc.malloc.hugetlb")) return;
  if (!huge_pages_offered()) return;
  const std::string value = tunables && *tunables ? std::string(tunables) + ":glibc.malloc.hugetlb=1" : "glibc.malloc.hugetlb=1";
  ::setenv("GLIBC_TUNABLES", value.c_str(), 1);
}

}  // namespace

int main(int, char** argv) {
  char self[PATH_MAX];
  const ssize_t n = ::readlink("/proc/self/exe", self, sizeof self - 1);
  if (n <= 0) {
    std::fprintf(stderr, "flexgrip: internal error: cannot read /proc/self/exe: %s\n", std::strerror(errno));
    return 1;
  }
  self[n] = '\0';
  const std::string folder(self, static_cast<std::size_t>(std::strrchr(self, '/') - self));
  ask_for_huge_pages();
  const std::string beside = folder + "/flexgrip-core", installed = folder + "/" FLEXGRIP_CORE_FROM_BIN "/flexgrip-core";
  for (const std::string& core : {beside, installed})
    if (::access(core.c_str(), X_OK) == 0) {
      ::execv(core.c_str(), argv);
      std::fprintf(stderr, "flexgrip: internal error: cannot run %s: %s\n", core.c_str(), std::strerror(errno));
      return 1;
    }
  std::fprintf(stderr, "flexgrip: internal error: flexgrip-core is neither beside %s nor in %s (a broken install)\n", self,
               installed.c_str());
  return 1;
}
