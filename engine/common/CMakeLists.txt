add_library(clampsim_common STATIC data_path.cpp)
target_include_directories(clampsim_common PUBLIC ${PROJECT_SOURCE_DIR}/engine)
target_compile_definitions(clampsim_common PRIVATE CLAMPSIM_DATA_DIR="${PROJECT_SOURCE_DIR}")
add_subdirectory(test)
