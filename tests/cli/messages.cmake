# Messages and results a reader can trust: a bad log signal lists the scene's parts; the
# start-overlap error names the sim:bodypart line; "output in" names only files written;
# "never" is JSON null in summary.json.
#   cmake -DEXE=... -DOUT=... -DWORKDIR=... -P messages.cmake
file(REMOVE_RECURSE ${OUT})
file(MAKE_DIRECTORY ${OUT})
set(head "local sim = clampsim.new{ duration = 0.01 }\nsim:robot('robots/panda/panda.urdf')\nsim:environment('environments/wall.lua')\n")

function(run_script name text result_var)
  file(WRITE ${OUT}/${name}.lua "${text}")
  execute_process(COMMAND ${EXE} run ${OUT}/${name}.lua --out ${OUT}/${name}
                  WORKING_DIRECTORY ${WORKDIR} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  set(${result_var} "${rc}" PARENT_SCOPE)
  set(${result_var}_out "${out}${err}" PARENT_SCOPE)
endfunction()

# 1. contact.<part> with a part that is not there: the valid names.
run_script(bad_signal "${head}sim:bodypart('m_hand', { name = 'hand', pose = { xyz = { 0.534, 0, 0.60 } } })\nsim:log{ 't', 'contact.head.force' }\n" r)
if(r EQUAL 0 OR NOT r_out MATCHES "bad_signal.lua:5: sim:log: 'contact.head.force': no body part or environment part named 'head' \\(body parts: hand; environment parts: [a-z_]*wall")
  message(FATAL_ERROR "the bad signal's message lists no names:\n${r_out}")
endif()

# 2. A body part inside the wall: the error points at its sim:bodypart line (line 4).
run_script(overlap "${head}sim:bodypart('m_hand', { name = 'hand', pose = { xyz = { 0.56, 0, 0.60 } } })\n\nsim:run()\n" r)
if(r EQUAL 0 OR NOT r_out MATCHES "overlap.lua:4: body part 'hand' overlaps [^\n]*sim:bodypart here; found when the run started at [^\n]*overlap.lua:6")
  message(FATAL_ERROR "the overlap error does not point at sim:bodypart:\n${r_out}")
endif()

# 3. No log: "output in" names summary.json only; "never" (nil) is null.
run_script(no_log "local sim = clampsim.new{ duration = 0 }\nsim:record('t_flag', nil)\nsim:record('peak', 1)\nsim:run()\n" r)
if(NOT r EQUAL 0 OR NOT r_out MATCHES "output in [^\n]*no_log \\(summary.json\\)\n")
  message(FATAL_ERROR "the output line names files not written:\n${r_out}")
endif()
file(READ ${OUT}/no_log/summary.json summary)
string(JSON type TYPE "${summary}" results t_flag)
if(NOT type STREQUAL "NULL")
  message(FATAL_ERROR "'never' is not null in summary.json (${type}):\n${summary}")
endif()
run_script(nan_record "local sim = clampsim.new{ duration = 0 }\nsim:record('x', 0/0)\n" r)
if(r EQUAL 0 OR NOT r_out MATCHES "sim:record 'x' = nan must be a finite number \\(record nil for \"never\"\\)")
  message(FATAL_ERROR "a NaN record is not an error:\n${r_out}")
endif()
# 4. In a sweep, "never" is an empty cell of results.csv.
file(WRITE ${OUT}/never_sweep/never.lua "local sim = clampsim.new{ duration = 0 }\nlocal k = clampsim.param('k', 1)\nsim:record('t_flag', k == 1 and 0.25 or nil)\nsim:record('k', k)\nsim:run()\n")
file(WRITE ${OUT}/never_sweep/sweep.lua "return { script = 'never.lua', grid = { k = { 1, 2 } } }\n")
execute_process(COMMAND ${EXE} batch ${OUT}/never_sweep/sweep.lua --out ${OUT}/never_sweep/out
                WORKING_DIRECTORY ${WORKDIR} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the sweep failed:\n${out}${err}")
endif()
file(READ ${OUT}/never_sweep/out/results.csv csv)
# Columns ... k, results.k, t_flag ...: run 1 recorded 0.25, run 2 nil (an empty cell).
if(NOT csv MATCHES ",k,results.k,t_flag," OR NOT csv MATCHES "\n0001,ok,[^\n]*,1,1,0.25," OR
   NOT csv MATCHES "\n0002,ok,[^\n]*,2,2,,")
  message(FATAL_ERROR "'never' is not an empty cell of results.csv:\n${csv}")
endif()
message(STATUS "messages list names, point at lines and name only written files")
