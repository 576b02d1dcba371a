# Runs PROGRAM with ARG and passes only when it exits nonzero and its output
# (stdout + stderr) matches REGEX. Usage:
#   cmake -DPROGRAM=... -DARG=... -DREGEX=... -P expect_failure.cmake
execute_process(COMMAND "${PROGRAM}" "${ARG}" RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message("${out}${err}")
if(rc EQUAL 0)
  message(FATAL_ERROR "expected a nonzero exit status, got 0")
endif()
if(NOT "${out}${err}" MATCHES "${REGEX}")
  message(FATAL_ERROR "output does not match '${REGEX}'")
endif()
# Under ./scripts/test's ASan and UBSan build a sanitizer report fails the
# test even though the program exits nonzero as expected.
if("${out}${err}" MATCHES "Sanitizer|runtime error:")
  message(FATAL_ERROR "a sanitizer reported an error")
endif()
