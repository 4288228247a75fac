# The ICD must load where no X or Wayland client library is installed: it opens them with
# dlopen when a surface needs them, so none may be among its NEEDED libraries.
find_program(READELF readelf REQUIRED)
execute_process(COMMAND ${READELF} -d ${ICD_LIB} RESULT_VARIABLE rc OUTPUT_VARIABLE out)
if(NOT rc EQUAL 0 OR NOT out MATCHES "NEEDED")
  message(FATAL_ERROR "readelf -d ${ICD_LIB} failed:\n${out}")
endif()
string(REGEX MATCHALL "NEEDED[^\n]*(libxcb|libX11|libwayland)[^\n]*" bad "${out}")
if(bad)
  message(FATAL_ERROR "the ICD links window-system libraries:\n${bad}")
endif()
