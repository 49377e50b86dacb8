# Runs an example with ARGS in an empty folder (cmake -P): it must exit with EXPECT_EXIT, print
# EXPECT_TEXT (stdout and stderr together), and leave the folder empty (no output folder made
# from an option it did not take).
set(scratch ${SCRATCH_DIR})
file(REMOVE_RECURSE ${scratch})
file(MAKE_DIRECTORY ${scratch})
separate_arguments(arguments UNIX_COMMAND "${ARGS}")
execute_process(COMMAND ${EXAMPLE} ${arguments} WORKING_DIRECTORY ${scratch}
                RESULT_VARIABLE result OUTPUT_VARIABLE output ERROR_VARIABLE output)
if(NOT result STREQUAL "${EXPECT_EXIT}")
  message(FATAL_ERROR "${EXAMPLE} ${ARGS}: exit ${result}, expected ${EXPECT_EXIT}\n${output}")
endif()
string(FIND "${output}" "${EXPECT_TEXT}" found)
if(found EQUAL -1)
  message(FATAL_ERROR "${EXAMPLE} ${ARGS}: output lacks '${EXPECT_TEXT}'\n${output}")
endif()
file(GLOB left ${scratch}/*)
if(left)
  message(FATAL_ERROR "${EXAMPLE} ${ARGS}: created ${left}")
endif()
file(REMOVE_RECURSE ${scratch})
