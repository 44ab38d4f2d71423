clampsim_add_test(common_test SOURCES common_test.cpp LIBS clampsim_common)
