// `fieldray color`: the input is a property image (.exr) with its recorded scene, read and
// re-mapped into colour with the scene's own colour block.
#include "fieldray/session/recolor.h"
#include "fuzz_support.h"

// A property image costs more time per byte than a field (decompression, conversion, the
// channel split and the colour mapping): 64 MiB of claims keep the largest under 3 s in ASan.
extern "C" int LLVMFuzzerInitialize(int*, char***) {
  ::setenv("FIELDRAY_MEMORY_LIMIT", "64M", 0);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string file = fieldray::fuzz::inputFolder().write(data, size, ".exr");
  try {
    fieldray::SavedProperties saved = fieldray::readSavedProperties(file);
    (void)fieldray::recolor(saved.properties, saved.scene, file, std::move(saved.kept));
  } catch (const fieldray::InputError&) {
  }
  return 0;
}
