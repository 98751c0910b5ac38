# Runs APP with ARGS ("|"-separated) in WORK_DIR and passes when it refuses: a non-zero exit and
# MESSAGE (the parameter's name and what is wrong with it) in its output, and no result written.
string(REPLACE "|" ";" args "${ARGS}")
file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")
execute_process(COMMAND "${APP}" ${args} -output_dir "${WORK_DIR}/out" WORKING_DIRECTORY "${WORK_DIR}"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc EQUAL 0)
  message(FATAL_ERROR "${APP} ${args}: exit 0, expected a refusal\n${out}${err}")
endif()
string(FIND "${out}${err}" "${MESSAGE}" at)
if(at EQUAL -1)
  message(FATAL_ERROR "${APP} ${args}: exit ${rc} without \"${MESSAGE}\" in:\n${out}${err}")
endif()
if(EXISTS "${WORK_DIR}/out/curve.csv")
  message(FATAL_ERROR "${APP} ${args}: refused but wrote a curve")
endif()
