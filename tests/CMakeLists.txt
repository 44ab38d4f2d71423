# Experiment-level tests: Lua regression scripts and CLI checks, run through the clampsim CLI.
# Unit tests live next to their modules (engine/<module>/test/).
set(CLAMPSIM_EXE $<TARGET_FILE:clampsim>)
