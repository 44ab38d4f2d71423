clampsim_add_test(render_test SOURCES render_test.cpp LIBS clampsim_render)
clampsim_add_test(render_plot_test SOURCES plot_test.cpp LIBS clampsim_render)
clampsim_add_test(render_script_test SOURCES script_test.cpp LIBS clampsim_lua)
