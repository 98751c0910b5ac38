# Passes when the test cases that tests/CMakeLists.txt read from the sources (CASES, one a line)
# are the cases BINARY lists: a TEST_CASE the configure-time reading missed (its name on another
# line than TEST_CASE, say) would otherwise never run.
# (Catch2 2's listing exits with the number of cases listed, and the runner with 1 for that: the
# exit status says nothing here; an empty or failed listing fails the comparison.)
execute_process(COMMAND "${BINARY}" --list-test-names-only OUTPUT_VARIABLE listed ERROR_VARIABLE err)
file(READ "${CASES}" configured)
foreach(text listed configured)
  string(REGEX REPLACE "\n+$" "" ${text} "${${text}}")
  string(REPLACE "\n" ";" ${text} "${${text}}")
  list(SORT ${text})
endforeach()
if(NOT listed STREQUAL configured)
  set(missing ${listed})
  list(REMOVE_ITEM missing ${configured})
  message(FATAL_ERROR "cgc_mpi's cases without a ctest entry (reconfigure, or put the name on the TEST_CASE line):\n"
                      "  ${missing}\nconfigured: ${configured}\n${err}")
endif()
