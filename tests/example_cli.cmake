# Runs an example with ARGS in an empty folder (cmake -P): it must exit with EXPECT_EXIT, print
# EXPECT_TEXT (stdout and stderr together; several texts joined by " && ", each required), and
# leave the folder empty (no output folder made from an option it did not take) unless
# KEEP_OUTPUT is set (a run that writes its results).
set(scratch ${SCRATCH_DIR})
file(REMOVE_RECURSE ${scratch})
file(MAKE_DIRECTORY ${scratch})
separate_arguments(arguments UNIX_COMMAND "${ARGS}")
execute_process(COMMAND ${EXAMPLE} ${arguments} WORKING_DIRECTORY ${scratch}
                RESULT_VARIABLE result OUTPUT_VARIABLE output ERROR_VARIABLE output)
if(NOT result STREQUAL "${EXPECT_EXIT}")
  message(FATAL_ERROR "${EXAMPLE} ${ARGS}: exit ${result}, expected ${EXPECT_EXIT}\n${output}")
endif()
# EXPECT_TEXT may hold several texts, each required, joined by " && ".
string(REPLACE " && " ";" expected "${EXPECT_TEXT}")
foreach(text IN LISTS expected)
  string(FIND "${output}" "${text}" found)
  if(found EQUAL -1)
    message(FATAL_ERROR "${EXAMPLE} ${ARGS}: output lacks '${text}'\n${output}")
  endif()
endforeach()
file(GLOB left ${scratch}/*)
if(left AND NOT KEEP_OUTPUT)
  message(FATAL_ERROR "${EXAMPLE} ${ARGS}: created ${left}")
endif()
file(REMOVE_RECURSE ${scratch})
