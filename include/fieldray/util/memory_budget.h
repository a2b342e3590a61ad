// The memory a data set may claim before it is read. Every size a file's header claims is
// checked against the file's real size by its reader, and against this budget before the
// allocation, so a hostile or mistaken header is refused with the size it would need instead
// of ending in an out-of-memory kill.
#pragma once

#include <cstdint>
#include <string>

namespace fieldray {

/// Bytes: FIELDRAY_MEMORY_LIMIT from the environment (bytes, or with a K, M, G or T suffix,
/// powers of 1024), else three quarters of the physical memory. Throws InputError naming the
/// variable when its value is not a size.
std::uint64_t memoryBudgetBytes();

/// "1.5 GiB": a byte count for messages.
std::string formatBytes(double bytes);

/// Throws InputError(file, jsonPath, …) when `bytes` (what `what` needs) exceed the budget; the
/// message names both sizes and how to raise the budget.
void checkMemoryBudget(double bytes, const std::string& what, const std::string& file,
                       const std::string& jsonPath);

}  // namespace fieldray
