# Fails when BINARY has a dynamic dependency (DT_NEEDED) on libtessera.
#   cmake -DBINARY=<executable> -P check_no_tessera_dso.cmake
find_program(READELF readelf REQUIRED)
execute_process(COMMAND "${READELF}" -d "${BINARY}" RESULT_VARIABLE rc OUTPUT_VARIABLE out)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "readelf -d ${BINARY} failed")
endif()
string(REGEX MATCHALL "\\(NEEDED\\)[^\n]*" needed "${out}")
foreach(line IN LISTS needed)
  message("${line}")
endforeach()
if("${out}" MATCHES "libtessera")
  message(FATAL_ERROR "${BINARY} is linked dynamically against libtessera")
endif()
