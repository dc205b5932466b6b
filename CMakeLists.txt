cmake_minimum_required(VERSION 3.25)
project(Reactor3D VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "3D Lagrangian impact, deformation and fracture of solids, with an EOS workbench")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(R3D_OPENMP "Build with OpenMP threading" ON)
option(R3D_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(R3D_WERROR "Treat warnings in the project's own code as errors" ON)
option(R3D_BENCHMARKS "Build the Google Benchmark kernels" ON)
option(R3D_NATIVE "Compile the project's own code for the build machine's CPU (-march=native)" ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(R3DDependencies)
include(R3DTargets)

enable_testing()

# The published reference data: a verbatim copy of ../shared/reference in data/reference (see
# data/README.md), so that a clean clone builds and tests on its own.
set(R3D_REFERENCE_DIR "${CMAKE_CURRENT_SOURCE_DIR}/data/reference" CACHE PATH
    "Published reference data (never edited)")

add_subdirectory(common)
add_subdirectory(eos_lab)
add_subdirectory(solver)
add_subdirectory(verification)
if(R3D_BENCHMARKS)
    add_subdirectory(benchmarks)
endif()

# The copy of the published data is checked to be verbatim.
add_test(NAME reference_copy_is_verbatim COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/scripts/check_reference.sh)
set_tests_properties(reference_copy_is_verbatim PROPERTIES LABELS unit)

# Style is enforced by a tool: clang-format in dry-run mode over the project's own sources.
find_program(CLANG_FORMAT_EXE NAMES clang-format-14 clang-format)
if(CLANG_FORMAT_EXE)
    add_test(NAME format_check
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/scripts/check_format.sh ${CLANG_FORMAT_EXE})
    set_tests_properties(format_check PROPERTIES LABELS unit
                         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
endif()
