add_library(clampsim_common INTERFACE)
target_include_directories(clampsim_common INTERFACE ${PROJECT_SOURCE_DIR}/engine)
