// Floating-point environment of a render (docs/design.md §7): every render runs in the
// default environment whatever its host process set, so an image is the same bits from the
// CLI, a test or Python.
#pragma once

#include <cfenv>

namespace fieldray {

/// The default floating-point environment (round to nearest, no flush-to-zero, no
/// denormals-are-zero) on the calling thread for its lifetime. A host process may have left
/// another one (inside Python, a library loaded earlier turned on flush-to-zero), and tiny
/// densities would then round differently from the CLI's render.
class DefaultFloatEnvironment {
 public:
  DefaultFloatEnvironment() {
    std::fegetenv(&saved_);
    std::fesetenv(FE_DFL_ENV);
  }
  ~DefaultFloatEnvironment() { std::fesetenv(&saved_); }
  DefaultFloatEnvironment(const DefaultFloatEnvironment&) = delete;
  DefaultFloatEnvironment& operator=(const DefaultFloatEnvironment&) = delete;

 private:
  std::fenv_t saved_;
};

}  // namespace fieldray
