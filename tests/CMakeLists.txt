find_package(GTest REQUIRED)
include(GoogleTest)

# tricert_add_test(NAME SOURCES... [LIBS libs...]): one GoogleTest program, its tests
# discovered into CTest. Tests run from the source tree so they find scenarios/.
# LABELS: ctest labels of every discovered test (tools/test.sh runs the "e2e" ones, which
# fly whole commands through the binary, in the Release build only).
function(tricert_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    TRICERT_SOURCE_DIR="${CMAKE_SOURCE_DIR}" TRICERT_BINARY="$<TARGET_FILE:tricert>")
  set(_labels unit)
  if(T_LABELS)
    set(_labels ${T_LABELS})
  endif()
  gtest_discover_tests(${name} TEST_PREFIX "${name}." WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS "${_labels}")
endfunction()

file(GLOB _subdirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(d IN LISTS _subdirs)
  if(IS_DIRECTORY ${d} AND EXISTS ${d}/CMakeLists.txt)
    add_subdirectory(${d})
  endif()
endforeach()
