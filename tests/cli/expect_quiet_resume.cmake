# Runs APP on a short cone case to its -max_steps, then resumes it at the same -max_steps (a run
# that solves and factorises nothing) and passes when the resumed run exits 0 without a warning:
# the options cgc sets for itself (MUMPS' scaling) are not reported as the user's unused ones.
file(REMOVE_RECURSE "${WORK_DIR}")
set(case -indenter cone -mesh 10 -max_steps 3 -output_dir "${WORK_DIR}/out")
execute_process(COMMAND "${APP}" ${case} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${APP} ${case}: exit ${rc}\n${out}${err}")
endif()
execute_process(COMMAND "${APP}" ${case} -resume RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${APP} ${case} -resume: exit ${rc}\n${out}${err}")
endif()
string(FIND "${out}${err}" "warning" at)
if(NOT at EQUAL -1)
  message(FATAL_ERROR "${APP} ${case} -resume warned:\n${out}${err}")
endif()
