# Runs the same script twice into two folders and requires byte-identical logs.
#   cmake -DEXE=... -DSCRIPT=... -DOUT=... -DWORKDIR=... -P same_output.cmake
foreach(run a b)
  file(REMOVE_RECURSE ${OUT}/${run})
  execute_process(COMMAND ${EXE} run ${SCRIPT} --out ${OUT}/${run} --set duration=1.5
                  WORKING_DIRECTORY ${WORKDIR} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "run ${run} failed (${rc})")
  endif()
endforeach()
execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${OUT}/a/log.csv ${OUT}/b/log.csv
                RESULT_VARIABLE same)
if(NOT same EQUAL 0)
  message(FATAL_ERROR "logs differ between two runs with the same seed")
endif()
file(SIZE ${OUT}/a/log.csv size)
message(STATUS "identical logs, ${size} bytes")
