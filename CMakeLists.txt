cmake_minimum_required(VERSION 3.25)
project(clampsim VERSION 0.1.0 LANGUAGES C CXX)

# Release by default: the simulator is only useful fast.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(CLAMPSIM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(CLAMPSIM_WERROR "Treat warnings as errors" OFF)

add_compile_options(-Wall -Wextra -Wpedantic -Wshadow=local -Wnon-virtual-dtor)
if(CLAMPSIM_WERROR)
  add_compile_options(-Werror)
endif()
if(CLAMPSIM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Every dependency the project uses, found once here. The Debian packages that provide them are
# listed in .ci/packages.txt; set-up installs exactly that list.
find_package(PkgConfig REQUIRED)
find_package(Simbody 3.7 REQUIRED CONFIG)
find_package(Eigen3 3.4 REQUIRED CONFIG)
find_package(urdfdom REQUIRED CONFIG)
find_package(fcl 0.7 REQUIRED CONFIG)
find_package(assimp REQUIRED CONFIG)
find_package(orocos_kdl REQUIRED CONFIG)   # independent reference in tests only
find_package(CLI11 REQUIRED CONFIG)
find_package(nlohmann_json 3 REQUIRED CONFIG)
find_package(PNG REQUIRED)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)
# The C++ build of Lua raises errors as C++ exceptions, so a Lua error unwinds C++ frames
# (destructors run) instead of longjmp-ing over them.
pkg_check_modules(LUA REQUIRED IMPORTED_TARGET lua5.4-c++)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(CCD REQUIRED IMPORTED_TARGET ccd)

# urdfdom's config exports plain variables; wrap them in one target.
add_library(clampsim_urdfdom INTERFACE)
target_include_directories(clampsim_urdfdom SYSTEM INTERFACE ${urdfdom_INCLUDE_DIRS})
target_link_libraries(clampsim_urdfdom INTERFACE ${urdfdom_LIBRARIES})

# Simbody's headers trigger warnings we cannot fix; include them as system headers.
# Debian builds Simbody without NDEBUG, and SimTK's StateImpl.h changes class layouts on
# NDEBUG: code that includes Simbody and defines NDEBUG emits inline members with the wrong
# layout, which the shared library then calls (a crash in ListOfDependents at realizeTopology).
# So every translation unit that includes Simbody undefines NDEBUG; EIGEN_NO_DEBUG keeps
# Eigen's asserts out of the optimised build there.
add_library(clampsim_simbody INTERFACE)
target_link_libraries(clampsim_simbody INTERFACE ${Simbody_LIBRARIES})
target_include_directories(clampsim_simbody SYSTEM INTERFACE ${Simbody_INCLUDE_DIR})
target_compile_options(clampsim_simbody INTERFACE -UNDEBUG)
target_compile_definitions(clampsim_simbody INTERFACE $<$<CONFIG:Release,RelWithDebInfo,MinSizeRel>:EIGEN_NO_DEBUG>)

enable_testing()
include(GoogleTest)

add_subdirectory(engine)
add_subdirectory(tests)
