# Finds OpenCV by component from Debian's per-component packages (libopencv-core-dev,
# libopencv-imgproc-dev, ...). Those ship headers and libraries but not OpenCVConfig.cmake (only the
# libopencv-dev meta package does), so each requested component becomes an imported target
# OpenCV::<component>. Works for native and multiarch cross builds alike.
#
#   find_package(SovOpenCV REQUIRED COMPONENTS core imgproc ...)

find_path(SovOpenCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4)
set(SovOpenCV_VERSION "")
if(SovOpenCV_INCLUDE_DIR AND EXISTS "${SovOpenCV_INCLUDE_DIR}/opencv2/core/version.hpp")
  file(STRINGS "${SovOpenCV_INCLUDE_DIR}/opencv2/core/version.hpp" _sov_cv_ver
       REGEX "^#define CV_VERSION_(MAJOR|MINOR|REVISION) ")
  foreach(_part MAJOR MINOR REVISION)
    string(REGEX REPLACE ".*#define CV_VERSION_${_part} +([0-9]+).*" "\\1" _v_${_part} "${_sov_cv_ver}")
  endforeach()
  set(SovOpenCV_VERSION "${_v_MAJOR}.${_v_MINOR}.${_v_REVISION}")
endif()

set(_sov_cv_required SovOpenCV_INCLUDE_DIR)
foreach(_comp IN LISTS SovOpenCV_FIND_COMPONENTS)
  find_library(SovOpenCV_${_comp}_LIBRARY NAMES opencv_${_comp})
  if(SovOpenCV_${_comp}_LIBRARY AND SovOpenCV_INCLUDE_DIR)
    set(SovOpenCV_${_comp}_FOUND TRUE)
    if(NOT TARGET OpenCV::${_comp})
      add_library(OpenCV::${_comp} UNKNOWN IMPORTED)
      set_target_properties(OpenCV::${_comp} PROPERTIES
        IMPORTED_LOCATION "${SovOpenCV_${_comp}_LIBRARY}"
        INTERFACE_INCLUDE_DIRECTORIES "${SovOpenCV_INCLUDE_DIR}")
    endif()
  endif()
endforeach()

include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(SovOpenCV
  REQUIRED_VARS SovOpenCV_INCLUDE_DIR
  VERSION_VAR SovOpenCV_VERSION
  HANDLE_COMPONENTS)
