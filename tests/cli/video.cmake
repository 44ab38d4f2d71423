# Videos (engine/lua/bind_render.cpp) through ffmpeg, headless: `clampsim render --video` of the
# 3 s hand-clamping run gives 90 frames at 30 fps, 3 s long, of the asked size; sim:video in
# a script follows fps and speed.
#   cmake -DEXE=... -DOUT=... -DWORKDIR=... -P video.cmake
file(REMOVE_RECURSE ${OUT})
file(MAKE_DIRECTORY ${OUT})
find_program(FFPROBE ffprobe REQUIRED)

function(probe file prefix)
  execute_process(COMMAND ${FFPROBE} -v error -count_frames -select_streams v:0
                  -show_entries stream=nb_read_frames,width,height,avg_frame_rate
                  -show_entries format=duration -of default=noprint_wrappers=1 ${file}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "ffprobe cannot read ${file}:\n${err}")
  endif()
  foreach(key nb_read_frames width height avg_frame_rate duration)
    string(REGEX MATCH "${key}=([^\n]*)" m "${out}")
    set(${prefix}_${key} "${CMAKE_MATCH_1}" PARENT_SCOPE)
  endforeach()
endfunction()

# 1. The CLI on the 3 s clamping run.
execute_process(COMMAND ${EXE} render scripts/hand_wall_press.lua --video ${OUT}/run.mp4
                --width 160 --height 120 --overlays contacts
                WORKING_DIRECTORY ${WORKDIR} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT out MATCHES "wrote [^\n]*run.mp4")
  message(FATAL_ERROR "render --video failed (${rc}):\n${out}${err}")
endif()
probe(${OUT}/run.mp4 v)
if(NOT v_nb_read_frames EQUAL 90 OR NOT v_width EQUAL 160 OR NOT v_height EQUAL 120 OR
   NOT v_avg_frame_rate STREQUAL "30/1" OR v_duration LESS 2.99 OR v_duration GREATER 3.01)
  message(FATAL_ERROR "run.mp4: ${v_nb_read_frames} frames, ${v_width}x${v_height}, "
                      "${v_avg_frame_rate} fps, ${v_duration} s; expected 90, 160x120, 30/1, 3 s")
endif()

# 2. sim:video in a script: 1 s at speed 2 and 10 fps is 5 frames, 0.5 s of video.
file(WRITE ${OUT}/scene.lua "
local sim = clampsim.new{ duration = 1 }
sim:robot('robots/panda/panda.urdf')
sim:video{ file = 'fast.mp4', fps = 10, speed = 2, width = 96, height = 64 }
sim:run()
local r = sim:rendered()
assert(#r == 1 and r[1].frames == 5, 'expected one video of 5 frames')
")
execute_process(COMMAND ${EXE} run ${OUT}/scene.lua --out ${OUT}/scene
                WORKING_DIRECTORY ${WORKDIR} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "sim:video failed:\n${out}${err}")
endif()
probe(${OUT}/scene/fast.mp4 f)
if(NOT f_nb_read_frames EQUAL 5 OR NOT f_width EQUAL 96 OR NOT f_height EQUAL 64 OR
   f_duration LESS 0.49 OR f_duration GREATER 0.51)
  message(FATAL_ERROR "fast.mp4: ${f_nb_read_frames} frames, ${f_width}x${f_height}, ${f_duration} s")
endif()
# The summary says how long drawing took, outside the run's own wall time.
file(READ ${OUT}/scene/summary.json summary)
string(JSON render_s GET "${summary}" render_s)
if(NOT render_s GREATER 0)
  message(FATAL_ERROR "summary.json has no render_s:\n${summary}")
endif()
message(STATUS "videos: frames, size and duration as asked")
