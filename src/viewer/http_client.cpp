// Opening the HTTP module (http_module.h says why it is a module).
#include "fieldray/util/plugin_module.h"
#include "http_module.h"

namespace fieldray::viewer {

const HttpModule& httpModule() {
  return pluginModule<HttpModule>(kHttpModuleFile, kHttpModuleEntry);
}

}  // namespace fieldray::viewer
