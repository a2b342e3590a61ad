#include "fieldray/util/memory_budget.h"

#include <unistd.h>

#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "fieldray/util/error.h"

namespace fieldray {

std::uint64_t memoryBudgetBytes() {
  if (const char* text = std::getenv("FIELDRAY_MEMORY_LIMIT"); text && *text) {
    char* end = nullptr;
    const double number = std::strtod(text, &end);
    double scale = 1;
    constexpr const char* kUnits = "KMGT";  // powers of 1024
    if (const char* unit = *end ? std::strchr(kUnits, std::toupper(*end)) : nullptr) {
      scale = std::pow(1024.0, double(unit - kUnits + 1));
      ++end;
    }
    if (*end == 'B' || *end == 'b') ++end;
    if (end == text || *end != '\0' || !(number > 0) || !std::isfinite(number * scale) ||
        number * scale > 1e19)
      throw InputError("", "FIELDRAY_MEMORY_LIMIT",
                       std::string("\"") + text + "\" is not a size (e.g. 8G, 512M, 1e9)");
    return std::uint64_t(number * scale);
  }
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGESIZE);
  if (pages <= 0 || page <= 0) return std::uint64_t(16) << 30;
  return std::uint64_t(pages) * std::uint64_t(page) / 4 * 3;
}

std::string formatBytes(double bytes) {
  const char* units[] = {"bytes", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
  int u = 0;
  while (bytes >= 1024 && u < 6) {
    bytes /= 1024;
    ++u;
  }
  char text[48];
  std::snprintf(text, sizeof text, u == 0 ? "%.0f %s" : "%.1f %s", bytes, units[u]);
  return text;
}

void checkMemoryBudget(double bytes, const std::string& what, const std::string& file,
                       const std::string& jsonPath) {
  const double budget = double(memoryBudgetBytes());
  if (bytes > budget)
    throw InputError(file, jsonPath,
                     what + " needs " + formatBytes(bytes) + ", over the memory budget of " +
                         formatBytes(budget) + " (set FIELDRAY_MEMORY_LIMIT to raise it)");
}

}  // namespace fieldray
