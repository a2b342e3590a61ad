#include "fieldray/fieldray.h"

namespace fieldray {

const char* version() { return FIELDRAY_VERSION; }

}  // namespace fieldray
