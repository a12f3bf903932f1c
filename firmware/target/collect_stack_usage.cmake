# cmake -DOUT=ELF.su -DOBJECTS="a.obj;b.obj" -P collect_stack_usage.cmake: the -fstack-usage
# files of an ELF's objects (GCC writes x.su beside x.obj) concatenated into one.
set(_all "")
foreach(obj IN LISTS OBJECTS)
  string(REGEX REPLACE "\\.(obj|o)$" ".su" su "${obj}")
  if(NOT EXISTS "${su}")
    message(FATAL_ERROR "collect_stack_usage: ${su} missing (is -fstack-usage on?)")
  endif()
  file(READ "${su}" _text)
  string(APPEND _all "${_text}")
endforeach()
file(WRITE "${OUT}" "${_all}")
