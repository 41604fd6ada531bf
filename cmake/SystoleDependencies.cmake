# All dependencies are Debian packages (scripts/install-deps.sh); nothing is
# downloaded at configure time. GMP/MPFR/Arb/Calcium ship no CMake config on
# Debian 12, so they are found here as plain libraries and headers.
function(systole_find_lib var name header)
  find_library(${var}_LIBRARY NAMES ${name} REQUIRED)
  if(header)
    find_path(${var}_INCLUDE_DIR NAMES ${header} REQUIRED)
  endif()
endfunction()

systole_find_lib(SYSTOLE_GMP gmp gmp.h)
systole_find_lib(SYSTOLE_GMPXX gmpxx gmpxx.h)
systole_find_lib(SYSTOLE_MPFR mpfr mpfr.h)
systole_find_lib(SYSTOLE_FLINT flint flint/flint.h)
systole_find_lib(SYSTOLE_ARB flint-arb arb.h)
systole_find_lib(SYSTOLE_CALCIUM calcium calcium/ca.h)
find_path(SYSTOLE_CGAL_INCLUDE_DIR NAMES CGAL/Interval_nt.h REQUIRED)
find_path(SYSTOLE_CLI11_INCLUDE_DIR NAMES CLI/CLI.hpp REQUIRED)
find_path(SYSTOLE_JSON_INCLUDE_DIR NAMES nlohmann/json.hpp REQUIRED)
find_path(SYSTOLE_STB_INCLUDE_DIR NAMES stb/stb_image_write.h REQUIRED)
