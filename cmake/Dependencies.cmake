# Finds the stack of docs/design.md §9, all from Debian 12 packages.
list(APPEND CMAKE_MODULE_PATH "/usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/OpenVDB")
find_package(OpenVDB REQUIRED)
find_package(embree 3 REQUIRED)
find_package(OpenImageIO REQUIRED)
find_package(TBB REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(assimp REQUIRED)
find_package(pugixml REQUIRED)
find_package(ZLIB REQUIRED)
find_package(PNG REQUIRED)
# EXR output in the core (src/io/image/exr_file.h)
find_package(OpenEXR 3 REQUIRED)
# teem's libnrrd (Debian libteem-dev ships a library, no usable CMake target)
find_library(TEEM_LIBRARY teem REQUIRED)
# niftilib (Debian libnifti2-dev; reads NIfTI-1 and NIfTI-2) and its zlib wrapper znz: NIfTI
find_library(NIFTI2_LIBRARY nifti2 REQUIRED)
find_library(ZNZ_LIBRARY znz REQUIRED)
find_path(NIFTI_INCLUDE_DIR nifti2_io.h PATH_SUFFIXES nifti REQUIRED)  # it includes "znzlib.h"
# GDCM (Debian libgdcm-dev): DICOM. Found by hand: GDCMConfig.cmake asks for VTK.
find_path(GDCM_INCLUDE_DIR gdcmImageReader.h PATH_SUFFIXES gdcm-3.0 REQUIRED)
set(GDCM_LIBRARIES)
foreach(lib gdcmMSFF gdcmDSED gdcmCommon)
  find_library(GDCM_${lib} ${lib} REQUIRED)
  list(APPEND GDCM_LIBRARIES ${GDCM_${lib}})
endforeach()
# libsegyio (Debian libsegyio-dev): SEG-Y
find_library(SEGYIO_LIBRARY segyio REQUIRED)
# FFTW (Debian libfftw3-dev): the SEG-Y envelope (Hilbert transform per trace)
find_library(FFTW3_LIBRARY fftw3 REQUIRED)
# libmicrohttpd (Debian libmicrohttpd-dev): the viewer's HTTP server. It bounds what a client
# can make it hold (docs/design.md §11); Debian's cpp-httplib 0.11 read chunked bodies whole.
find_package(PkgConfig REQUIRED)
pkg_check_modules(MICROHTTPD REQUIRED libmicrohttpd)
