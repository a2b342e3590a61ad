# Finds the stack of DESIGN §7, all from Debian 12 packages.
list(APPEND CMAKE_MODULE_PATH "/usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/OpenVDB")
find_package(OpenVDB REQUIRED)
find_package(embree 3 REQUIRED)
find_package(OpenImageIO REQUIRED)
find_package(TBB REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(assimp REQUIRED)
# teem's libnrrd (Debian libteem-dev ships a library, no usable CMake target)
find_library(TEEM_LIBRARY teem REQUIRED)
# libsegyio (Debian libsegyio-dev): SEG-Y
find_library(SEGYIO_LIBRARY segyio REQUIRED)
