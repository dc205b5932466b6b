# r3d-axisym: the axisymmetric Q1/P0 Taylor-bar reference solver (README.md). Independent of the
# 3D solver: it links only the YAML input layer.
add_library(r3daxisym axisym.cpp)
target_include_directories(r3daxisym PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(r3daxisym PUBLIC r3dcommon PRIVATE r3d_options)
if(R3D_OPENMP)
    target_link_libraries(r3daxisym PRIVATE OpenMP::OpenMP_CXX)
endif()

add_executable(r3d-axisym main.cpp)
target_link_libraries(r3d-axisym PRIVATE r3daxisym r3dcommon CLI11::CLI11 r3d_options)
if(R3D_OPENMP)
    target_link_libraries(r3d-axisym PRIVATE OpenMP::OpenMP_CXX)
endif()
set_target_properties(r3d-axisym PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

r3d_add_gtest(NAME test_axisym SOURCES test_axisym.cpp LIBS r3daxisym)

# Bad input: the message names the file, the field and the value; exit non-zero, no crash.
set(_ax ${CMAKE_CURRENT_BINARY_DIR})
file(WRITE ${_ax}/bad_density.yaml
     "bar: {R0: 0.0032, L0: 0.0324, velocity: 227, cells_radial: 4}\nend_time: 8.0e-5\n"
     "material:\n  rho0: -8930\n  eos: {type: linear, K: 1.3e11}\n  strength: {G: 4.3e10, A: 4.0e8}\n")
file(WRITE ${_ax}/bad_field.yaml
     "bar: {R0: 0.0032, L0: 0.0324, velocity: 227, cells_radial: 4}\nend_time: 8.0e-5\n"
     "viscosty: {linear: 0}\n"
     "material:\n  rho0: 8930\n  eos: {type: linear, K: 1.3e11}\n  strength: {G: 4.3e10, A: 4.0e8}\n")
add_test(NAME axisym_negative_density
         COMMAND ${PROJECT_SOURCE_DIR}/scripts/expect_fail.sh
                 "bad_density.yaml:4:9: material.rho0: must be > 0, got -8930"
                 $<TARGET_FILE:r3d-axisym> ${_ax}/bad_density.yaml)
add_test(NAME axisym_unknown_field
         COMMAND ${PROJECT_SOURCE_DIR}/scripts/expect_fail.sh
                 "bad_field.yaml:3:1: viscosty: unknown field 'viscosty'; did you mean 'viscosity'\\?"
                 $<TARGET_FILE:r3d-axisym> ${_ax}/bad_field.yaml)
file(WRITE ${_ax}/blow_up.yaml
     "bar: {R0: 0.0032, L0: 0.0324, velocity: 3000, cells_radial: 4}\nend_time: 8.0e-5\n"
     "material:\n  rho0: 8930\n  eos: {type: linear, K: 1.3e11}\n  strength: {G: 4.3e10, A: 4.0e8}\n")
# 3000 m/s on a coarse mesh: a cell inverts in ~2 us; the message names it, where and when.
add_test(NAME axisym_blow_up_is_reported
         COMMAND ${PROJECT_SOURCE_DIR}/scripts/expect_fail.sh
                 "blow_up.yaml: element \\([0-9]+, [0-9]+\\) inverted at Gauss point [0-3] \\(det J = .*\\) at r = .* m, z = .* m, t = .* s"
                 $<TARGET_FILE:r3d-axisym> ${_ax}/blow_up.yaml --threads 1)
add_test(NAME axisym_missing_file
         COMMAND ${PROJECT_SOURCE_DIR}/scripts/expect_fail.sh
                 "/nonexistent/scene.yaml: cannot open file"
                 $<TARGET_FILE:r3d-axisym> /nonexistent/scene.yaml)
set_tests_properties(axisym_negative_density axisym_unknown_field axisym_missing_file
                     axisym_blow_up_is_reported
                     PROPERTIES LABELS unit)

# The examples run and report (the J2 bar at 4 cells: its rim radius is 7.2-7.4 mm).
add_test(NAME axisym_example_j2_bar
         COMMAND $<TARGET_FILE:r3d-axisym> ${CMAKE_CURRENT_SOURCE_DIR}/examples/j2_bar.yaml --threads 1)
set_tests_properties(axisym_example_j2_bar PROPERTIES LABELS unit
                     PASS_REGULAR_EXPRESSION "\"face_radius_m\": 0\\.007[234]")
add_test(NAME axisym_example_cu_plate
         COMMAND $<TARGET_FILE:r3d-axisym> ${CMAKE_CURRENT_SOURCE_DIR}/examples/cu_plate.yaml --threads 1)
set_tests_properties(axisym_example_cu_plate PROPERTIES LABELS unit
                     PASS_REGULAR_EXPRESSION "\"cycles\": [0-9]+")
