# Experiment-level tests through the clampsim CLI: Lua regression scripts (tests/lua/*.lua,
# each asserting with Lua's assert and failing the run), and checks of the CLI itself.
# Unit tests live next to their modules (engine/<module>/test/).
set(EXE $<TARGET_FILE:clampsim>)
set(TEST_OUT ${PROJECT_BINARY_DIR}/test-out)

file(GLOB regression_scripts CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/lua/*.lua)
foreach(script ${regression_scripts})
  get_filename_component(name ${script} NAME_WE)
  add_test(NAME lua.${name} COMMAND ${EXE} run ${script} --out ${TEST_OUT}/lua/${name}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(lua.${name} PROPERTIES LABELS regression)
endforeach()

# The human examples, short runs; each checks its outcome with clampsim.expect_*.
foreach(example human_hand_wall_press human_workbench human_forearm_press)
  add_test(NAME examples.${example} COMMAND ${EXE} run scripts/${example}.lua
           --out ${TEST_OUT}/examples/${example} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(examples.${example} PROPERTIES LABELS regression)
endforeach()

set(expect ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect.cmake)
add_test(NAME cli.version COMMAND ${CMAKE_COMMAND} "-DCMD=${EXE};--version"
         "-DREGEX=clampsim ${PROJECT_VERSION}" -P ${expect})
add_test(NAME cli.help COMMAND ${CMAKE_COMMAND} "-DCMD=${EXE};--help"
         "-DREGEX=run.*bench.*make-meshes" -P ${expect})
add_test(NAME cli.syntax_error_exits_nonzero
         COMMAND ${CMAKE_COMMAND} "-DCMD=${EXE};run;tests/cli/bad_syntax.lua;--out;${TEST_OUT}/bad"
         -DEXPECT_FAIL=ON "-DREGEX=clampsim: error: tests/cli/bad_syntax.lua:3: unexpected symbol"
         -DWORKDIR=${PROJECT_SOURCE_DIR} -P ${expect})
add_test(NAME cli.missing_script_exits_nonzero
         COMMAND ${CMAKE_COMMAND} "-DCMD=${EXE};run;no_such_script.lua" -DEXPECT_FAIL=ON
         "-DREGEX=script 'no_such_script.lua' not found" -P ${expect})
add_test(NAME cli.unknown_benchmark_exits_nonzero
         COMMAND ${CMAKE_COMMAND} "-DCMD=${EXE};bench;nope" -DEXPECT_FAIL=ON
         "-DREGEX=unknown benchmark 'nope' \\(known: sim(, [a-z]+)*\\)" -P ${expect})
add_test(NAME cli.bench_lists_benchmarks COMMAND ${CMAKE_COMMAND} "-DCMD=${EXE};bench"
         "-DREGEX=sim +real-time factor" -P ${expect})
add_test(NAME cli.default_experiment
         COMMAND ${CMAKE_COMMAND} -DEXE=${EXE} -DOUT=${TEST_OUT}/default
         -DWORKDIR=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/default_experiment.cmake)
add_test(NAME cli.same_seed_same_log
         COMMAND ${CMAKE_COMMAND} -DEXE=${EXE} -DSCRIPT=scripts/panda_hold_and_move.lua
         -DOUT=${TEST_OUT}/determinism -DWORKDIR=${PROJECT_SOURCE_DIR}
         -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/same_output.cmake)
set_tests_properties(cli.default_experiment cli.same_seed_same_log PROPERTIES LABELS regression)
# Snapshots and plots from the CLI (engine/render).
add_test(NAME cli.render_scene
         COMMAND ${CMAKE_COMMAND} "-DCMD=${EXE};render;scripts/hand_wall_press.lua;--out;${TEST_OUT}/render_scene.png;--camera;side;--width;320;--height;240;--overlays;zones,contacts"
         "-DREGEX=wrote .*render_scene.png" -DWORKDIR=${PROJECT_SOURCE_DIR} -P ${expect})
add_test(NAME cli.render_unknown_overlay_exits_nonzero
         COMMAND ${CMAKE_COMMAND} "-DCMD=${EXE};render;scripts/hand_wall_press.lua;--out;${TEST_OUT}/bad_overlay.png;--overlays;obb"
         -DEXPECT_FAIL=ON "-DREGEX=unknown overlay 'obb'" -DWORKDIR=${PROJECT_SOURCE_DIR} -P ${expect})
add_test(NAME cli.plot_csv
         COMMAND ${CMAKE_COMMAND} "-DCMD=${EXE};plot;tests/cli/plot_input.csv;--x;t;--y;f;--hlines;50;--out;${TEST_OUT}/plot_csv.png"
         "-DREGEX=wrote .*plot_csv.png" -DWORKDIR=${PROJECT_SOURCE_DIR} -P ${expect})
add_test(NAME cli.bench_render
         COMMAND ${CMAKE_COMMAND} "-DCMD=${EXE};bench;render" "-DREGEX=render_ms_800x600: [0-9.]+"
         -DWORKDIR=${PROJECT_SOURCE_DIR} -P ${expect})
# OBB-tree inspection (engine/clamp): built, loaded, rebuilt after corruption, a forest in JSON.
add_test(NAME cli.obbtree
         COMMAND ${CMAKE_COMMAND} -DEXE=${EXE} -DOUT=${TEST_OUT}/obbtree -DWORKDIR=${PROJECT_SOURCE_DIR}
         -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/obbtree.cmake)
# Sweeps (engine/batch): failures, resume, shards and merge on a results-only script.
add_test(NAME cli.batch_sweep
         COMMAND ${CMAKE_COMMAND} -DEXE=${EXE} -DOUT=${TEST_OUT}/batch -DWORKDIR=${PROJECT_SOURCE_DIR}
         -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/batch.cmake)
# The thesis suite (engine/cli/suite_command): quick mode on its fast scripts, and a failing one.
add_test(NAME cli.thesis_suite
         COMMAND ${CMAKE_COMMAND} -DEXE=${EXE} -DOUT=${TEST_OUT}/suite -DWORKDIR=${PROJECT_SOURCE_DIR}
         -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/suite.cmake)
# Scripted regression tests (tests/regression/*.lua) through `clampsim test`: Lua expectations
# and golden summary values (tests/regression/goldens/); and one made to fail on purpose.
file(GLOB regression_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/regression/*.lua)
foreach(script ${regression_tests})
  get_filename_component(name ${script} NAME_WE)
  add_test(NAME regression.${name} COMMAND ${EXE} test ${script} --out ${TEST_OUT}/regression/${name}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(regression.${name} PROPERTIES LABELS regression)
endforeach()
add_test(NAME cli.regression_failure_is_readable
         COMMAND ${CMAKE_COMMAND} -DEXE=${EXE} -DOUT=${TEST_OUT}/regression_fails
         -DWORKDIR=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/regression_fails.cmake)
add_test(NAME cli.run_expectation_fails
         COMMAND ${CMAKE_COMMAND} "-DCMD=${EXE};run;tests/cli/expect_fails.lua;--out;${TEST_OUT}/expect_fails"
         -DEXPECT_FAIL=ON "-DREGEX=expectation failed: expect_le x: 2 > bound 1 \\(tests/cli/expect_fails.lua:6\\).*expect_before event a before b: t_a = nan is not before t_b = 1.*expect_ge never recorded: nan < bound 0"
         -DWORKDIR=${PROJECT_SOURCE_DIR} -P ${expect})
# Behaviour fingerprint (tests/behaviour/): the shipped scripts' CSV logs and summaries hashed
# against recorded values, so a refactor proves it changed no physics.
add_test(NAME behaviour.hashes
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/behaviour/hashes.sh ${EXE} ${TEST_OUT}/behaviour
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(behaviour.hashes PROPERTIES LABELS regression TIMEOUT 1500)
# Goldens hold physics: wall-clock keys, failed checks and missing golden files.
add_test(NAME cli.goldens_physics_not_clock
         COMMAND ${CMAKE_COMMAND} -DEXE=${EXE} -DOUT=${TEST_OUT}/goldens -DWORKDIR=${PROJECT_SOURCE_DIR}
         -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/goldens.cmake)
# Messages: valid names listed, the placing line named, only written files named, null for never.
add_test(NAME cli.messages
         COMMAND ${CMAKE_COMMAND} -DEXE=${EXE} -DOUT=${TEST_OUT}/messages -DWORKDIR=${PROJECT_SOURCE_DIR}
         -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/messages.cmake)
# Videos through ffmpeg, checked with ffprobe (frames, size, duration).
add_test(NAME cli.video
         COMMAND ${CMAKE_COMMAND} -DEXE=${EXE} -DOUT=${TEST_OUT}/video -DWORKDIR=${PROJECT_SOURCE_DIR}
         -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/video.cmake)
add_test(NAME cli.plot_ranges_legend_subplots
         COMMAND ${CMAKE_COMMAND} "-DCMD=${EXE};plot;tests/cli/plot_input.csv;--out;${TEST_OUT}/plot_subplots.png;--xrange;0,1;--subplot;y=f|hlines=50=f_max head,100=2 F_qs|yrange=0,;--subplot;y=danger.a|y2=f|weight=0.5"
         "-DREGEX=wrote .*plot_subplots.png" -DWORKDIR=${PROJECT_SOURCE_DIR} -P ${expect})
