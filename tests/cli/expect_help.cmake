# Runs APP -help in WORK_DIR and passes when it lists its options and stops: exit 0, OPTION (an
# option with its default, "-gamma_w <1000.") in the output, and no output directory written.
file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")
execute_process(COMMAND "${APP}" -help -output_dir "${WORK_DIR}/out" WORKING_DIRECTORY "${WORK_DIR}"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${APP} -help: exit ${rc}, expected 0\n${out}${err}")
endif()
string(FIND "${out}" "${OPTION}" at)
if(at EQUAL -1)
  message(FATAL_ERROR "${APP} -help: \"${OPTION}\" not listed in:\n${out}${err}")
endif()
if(EXISTS "${WORK_DIR}/out")
  message(FATAL_ERROR "${APP} -help: ran the case (its output directory was created)")
endif()
