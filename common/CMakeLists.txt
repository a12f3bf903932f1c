find_package(Threads REQUIRED)  # parallel.cc: the checks beside a flight run at once
# rng.h: Random123's Philox4x32-10 (Debian's librandom123-dev, header-only; no CMake config).
find_path(TRICERT_RANDOM123_INCLUDE_DIR Random123/philox.h REQUIRED
          DOC "Random123 headers (apt-get install librandom123-dev)")
add_library(tricert_common config_reader.cc validate.cc rng.cc atomic_file.cc output_folder.cc interrupt.cc parallel.cc)
target_include_directories(tricert_common SYSTEM PUBLIC ${TRICERT_RANDOM123_INCLUDE_DIR})
target_link_libraries(tricert_common PUBLIC Threads::Threads PRIVATE tomlplusplus::tomlplusplus)

# The rigorous interval types: common/interval.h (MPFR transcendental bounds, the mode saved
# and restored per operation: the controller scalar list's in test builds, and the reference
# of the tests) and common/upward_interval.h (the decay proof's inner loop: one upward mode
# per proof, double-precision cos/sin with a proven error; doc 02 s2, issue 10).
find_package(PkgConfig REQUIRED)
# (prefix TricertMpfr, not MPFR: CGAL's FindMPFR reads MPFR_LIBRARIES as a single path)
pkg_check_modules(TricertMpfr REQUIRED IMPORTED_TARGET GLOBAL mpfr)
pkg_check_modules(TricertGmp REQUIRED IMPORTED_TARGET GLOBAL gmp)
add_library(tricert_interval interval.cc upward_interval.cc)
target_link_libraries(tricert_interval PUBLIC Boost::headers PRIVATE PkgConfig::TricertMpfr)
# Directed rounding must not be optimised away in interval code (doc 02 s2); users of the
# arithmetic add it to their own files (verify/: per file; the extended list: below).
target_compile_options(tricert_interval PRIVATE -frounding-math)

# The extended controller scalar list (common/scalars.h): the interval and MPFR types.
# Linked PRIVATE by the controller (its .cc files then instantiate on them) and by the
# tests; everything else sees the flight list (double, float) only. Empty when the option
# is off (then the tests run on double and float).
add_library(tricert_extended_scalars INTERFACE)
if(TRICERT_EXTENDED_SCALARS)
  target_compile_definitions(tricert_extended_scalars INTERFACE TRICERT_EXTENDED_SCALARS=1)
  # -frounding-math changes no result in the default rounding mode; it only forbids the
  # optimisations that assume it, which the interval instantiations need.
  target_compile_options(tricert_extended_scalars INTERFACE -frounding-math)
  target_link_libraries(tricert_extended_scalars INTERFACE tricert_interval PkgConfig::TricertMpfr
                        PkgConfig::TricertGmp)
endif()
