# Compile settings shared by every target of the project's own code.

add_library(r3d_options INTERFACE)
target_compile_options(r3d_options INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                       -Wno-sign-conversion)
if(R3D_WERROR)
    target_compile_options(r3d_options INTERFACE -Werror)
endif()
# r3d_native: -march=native for the solver (library `r3d`, `reactor3d`, its tests and benchmarks):
# the build machine's vector width (glibc's 8-lane vector pow for Johnson-Cook, see
# physics/vector_math.hpp) and its fused multiply-add, which the compiler contracts a*b+c into.
# The solver's results then differ from a portable build's at round-off; 1 vs 2 threads and
# restarts stay bitwise identical within a build. The mesher and the EOS workbench stay portable
# (their meshes and tables are the same bits on any x86-64), and -DR3D_NATIVE=OFF gives a portable
# solver. Measured in benchmarks/RESULTS.md (branch `vec9`, and the element geometry vectorised).
add_library(r3d_native INTERFACE)
# -fno-math-errno (any build): the solver never reads errno, and a sqrt that may set it is a branch
# that keeps the compiler from vectorising the element geometry (time/solver.cpp, chunk_geometry).
# -fno-trapping-math (any build): the solver never unmasks floating-point exceptions (no
# feenableexcept) nor reads their flags, so an operation whose result a branch would discard may run
# in a vector lane and be selected away; without it GCC keeps the branch, and the loop scalar (the
# Johnson-Cook returns' starts, physics/strength.cpp). Neither option changes a computed value.
# -fopenmp-simd (any build, also without OpenMP): `#pragma omp simd` on the element pass's loops,
# which asserts that their iterations are independent (time/solver.cpp).
target_compile_options(r3d_native INTERFACE -fno-math-errno -fno-trapping-math -fopenmp-simd)
if(R3D_NATIVE)
    target_compile_options(r3d_native INTERFACE -march=native)
endif()
if(R3D_SANITIZE)
    target_compile_options(r3d_options INTERFACE -fsanitize=address,undefined
                           -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
    target_link_options(r3d_options INTERFACE -fsanitize=address,undefined)
    # GCC documents that its sanitizers can make -Wmaybe-uninitialized report false positives
    # (seen here inside libstdc++'s <regex> and <functional>); the normal build keeps the warning.
    target_compile_options(r3d_options INTERFACE -Wno-maybe-uninitialized)
endif()
if(R3D_OPENMP)
    target_link_libraries(r3d_options INTERFACE OpenMP::OpenMP_CXX)
    target_compile_definitions(r3d_options INTERFACE R3D_HAVE_OPENMP=1)
endif()

include(GoogleTest)

# r3d_add_gtest(NAME name SOURCES a.cpp ... LIBS lib ... LABEL unit|regression|verification|full)
# One executable per test file set; each TEST() becomes its own ctest entry carrying the label.
function(r3d_add_gtest)
    cmake_parse_arguments(T "" "NAME;LABEL" "SOURCES;LIBS" ${ARGN})
    if(NOT T_LABEL)
        set(T_LABEL unit)
    endif()
    add_executable(${T_NAME} ${T_SOURCES})
    target_link_libraries(${T_NAME} PRIVATE ${T_LIBS} r3d_testing GTest::gtest_main r3d_options
                          r3d_native)
    target_compile_definitions(${T_NAME} PRIVATE
        R3D_REFERENCE_DIR="${R3D_REFERENCE_DIR}"
        R3D_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
        R3D_BINARY_DIR="${PROJECT_BINARY_DIR}")
    gtest_discover_tests(${T_NAME}
        PROPERTIES LABELS ${T_LABEL}
        DISCOVERY_TIMEOUT 60
        WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endfunction()
