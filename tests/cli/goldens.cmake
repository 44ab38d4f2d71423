# Goldens hold physics, not the clock (engine/cli/regression_test.cpp): --update-goldens
# leaves out wall-time keys unless the golden file lists them under "include"; it refuses to
# write when a check failed unless --force; an old golden's wall-time key is skipped when
# checking; a missing golden file behaves the same with and without --golden.
#   cmake -DEXE=... -DOUT=... -DWORKDIR=... -P goldens.cmake
file(REMOVE_RECURSE ${OUT})
file(MAKE_DIRECTORY ${OUT})
set(script ${OUT}/physics_and_clock.lua)
file(COPY_FILE ${WORKDIR}/tests/cli/goldens/physics_and_clock.lua ${script})

function(run_test result_var)
  execute_process(COMMAND ${EXE} test ${script} --out ${OUT}/run ${ARGN}
                  WORKING_DIRECTORY ${WORKDIR} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  set(${result_var} "${rc}" PARENT_SCOPE)
  set(${result_var}_out "${out}${err}" PARENT_SCOPE)
endfunction()

# 1. Wall-clock keys are not written; physics keys are.
run_test(r --golden ${OUT}/g.json --update-goldens)
if(NOT r EQUAL 0)
  message(FATAL_ERROR "--update-goldens failed:\n${r_out}")
endif()
file(READ ${OUT}/g.json g)
foreach(key peak_force_N lead_s)
  string(JSON v ERROR_VARIABLE e GET "${g}" results ${key} value)
  if(e)
    message(FATAL_ERROR "golden lacks the physics key ${key}:\n${g}")
  endif()
endforeach()
foreach(key rtf wall_time_s monitor.mean_us render_s)
  string(JSON v ERROR_VARIABLE e GET "${g}" results ${key})
  if(NOT e)
    message(FATAL_ERROR "golden holds the wall-clock key ${key}:\n${g}")
  endif()
endforeach()
if(NOT r_out MATCHES "not written, they measure wall time: [^\n]*rtf")
  message(FATAL_ERROR "no note on the left-out keys:\n${r_out}")
endif()

# 2. Listed under "include", a wall-clock key is written.
string(JSON g SET "${g}" include "[\"rtf\"]")
file(WRITE ${OUT}/g.json "${g}")
run_test(r --golden ${OUT}/g.json --update-goldens)
file(READ ${OUT}/g.json g)
string(JSON v ERROR_VARIABLE e GET "${g}" results rtf value)
if(e OR NOT r EQUAL 0)
  message(FATAL_ERROR "an included wall-clock key was not written:\n${r_out}\n${g}")
endif()

# 3. An old golden holding rtf (no "include"): skipped when checking, not a failure.
string(JSON g REMOVE "${g}" include)
string(JSON g SET "${g}" results rtf "{\"value\": 2.4838, \"tolerance\": 1e-6}")
file(WRITE ${OUT}/old.json "${g}")
run_test(r --golden ${OUT}/old.json)
if(NOT r EQUAL 0 OR NOT r_out MATCHES "golden rtf skipped: it measures wall time")
  message(FATAL_ERROR "an old golden's rtf made the test fail:\n${r_out}")
endif()

# 4. A failed check: no goldens written, unless --force.
run_test(r --set fail=true --golden ${OUT}/refused.json --update-goldens)
if(r EQUAL 0 OR EXISTS ${OUT}/refused.json OR NOT r_out MATCHES "goldens not written")
  message(FATAL_ERROR "--update-goldens wrote goldens after a failed check:\n${r_out}")
endif()
run_test(r --set fail=true --golden ${OUT}/forced.json --update-goldens --force)
if(NOT EXISTS ${OUT}/forced.json)
  message(FATAL_ERROR "--force did not write the goldens:\n${r_out}")
endif()

# 5. A missing golden file: the same exit status and note with and without --golden.
run_test(a --golden ${OUT}/missing.json)
run_test(b)  # the default, ${OUT}/goldens/physics_and_clock.json, does not exist
if(NOT a EQUAL b OR NOT a EQUAL 0)
  message(FATAL_ERROR "a missing golden differs with (${a}) and without (${b}) --golden:\n${a_out}\n${b_out}")
endif()
foreach(o a_out b_out)
  if(NOT ${o} MATCHES "note: no golden file [^\n]*\\.json \\(make one with --update-goldens\\)")
    message(FATAL_ERROR "no note on the missing golden:\n${${o}}")
  endif()
endforeach()
message(STATUS "goldens hold physics; failed checks and missing files behave")
