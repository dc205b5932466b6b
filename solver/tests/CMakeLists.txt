# CLI behaviour of reactor3d (exit codes and messages).
add_test(NAME reactor3d_version COMMAND reactor3d --version)
set_tests_properties(reactor3d_version PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION "^reactor3d ${PROJECT_VERSION}")
add_test(NAME reactor3d_info COMMAND reactor3d info)
set_tests_properties(reactor3d_info PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION "openmp_threads")
add_test(NAME reactor3d_bad_subcommand
         COMMAND ${PROJECT_SOURCE_DIR}/scripts/expect_fail.sh "reactor3d: .*not expected: frobnicate"
                 $<TARGET_FILE:reactor3d> frobnicate)
set_tests_properties(reactor3d_bad_subcommand PROPERTIES LABELS unit)

# Library tests mirror solver/src/<module>/<name>.cpp as tests/<module>/test_<name>.cpp.
r3d_add_gtest(NAME test_solver_mesh
    SOURCES mesh/test_tet_mesh.cpp mesh/test_box.cpp mesh/test_gmsh.cpp
    LIBS r3d
    LABEL unit)
r3d_add_gtest(NAME test_solver_physics
    SOURCES physics/test_kinematics.cpp physics/test_eos.cpp physics/test_strength.cpp
            physics/test_table_eos.cpp physics/test_vector_math.cpp
    LIBS r3d
    LABEL unit)
r3d_add_gtest(NAME test_solver_time
    SOURCES time/test_solver.cpp time/test_failure.cpp time/test_particle_faces.cpp
            time/test_mass_scaling.cpp
    LIBS r3d
    LABEL unit)
r3d_add_gtest(NAME test_solver_contact
    SOURCES contact/test_surface.cpp contact/test_penalty.cpp
    LIBS r3d
    LABEL unit)
r3d_add_gtest(NAME test_solver_contact_verification
    SOURCES contact/test_hertz.cpp
    LIBS r3d
    LABEL verification)
r3d_add_gtest(NAME test_solver_verification
    SOURCES verification/test_elastic_waves.cpp verification/test_hel.cpp
            verification/test_locking.cpp verification/test_spall.cpp
    LIBS r3d
    LABEL verification)
r3d_add_gtest(NAME test_solver_full
    SOURCES verification/test_locking_convergence.cpp contact/test_hertz_full.cpp
    LIBS r3d
    LABEL full)
r3d_add_gtest(NAME test_solver_io
    SOURCES io/test_scene.cpp io/test_run.cpp io/test_eos_table.cpp
    LIBS r3d
    LABEL unit)

# reactor3d run: the FOM line after the timer table, and bad scenes -> exit 1 naming the field.
add_test(NAME reactor3d_run_small
         COMMAND reactor3d run ${CMAKE_CURRENT_SOURCE_DIR}/scenes/impact_small.yaml
                 -o ${CMAKE_CURRENT_BINARY_DIR}/out/impact_small --threads 2)
set_tests_properties(reactor3d_run_small PROPERTIES LABELS unit
    PASS_REGULAR_EXPRESSION "total +[0-9.]+\nFOM tets=384 cycles=[0-9]+ threads=2 wall_s=[0-9.]+ ns_per_tet_cycle=[0-9.]+")
function(r3d_bad_scene name regex)
    add_test(NAME reactor3d_run_bad_${name}
             COMMAND ${PROJECT_SOURCE_DIR}/scripts/expect_fail.sh "${regex}"
                     $<TARGET_FILE:reactor3d> run ${CMAKE_CURRENT_SOURCE_DIR}/scenes/bad/${name}.yaml
                     -o ${CMAKE_CURRENT_BINARY_DIR}/out/bad_${name})
    set_tests_properties(reactor3d_run_bad_${name} PROPERTIES LABELS unit)
endfunction()
r3d_bad_scene(unknown_material
    "unknown_material.yaml:[0-9]+:[0-9]+: bodies\\[0\\]\\.material: unknown material 'Alu'; did you mean 'Al'")
r3d_bad_scene(wall_normal_zero "wall_normal_zero.yaml:[0-9]+:[0-9]+: walls\\[0\\]\\.normal: must have non-zero length")
r3d_bad_scene(quoted_number
    "quoted_number.yaml:9:24: bodies\\[0\\]\\.box\\.size\\[1\\]: expected a number, got the quoted text '0\\.01' \\(remove the quotes\\)")
r3d_bad_scene(negative_end_time "negative_end_time.yaml:1:11: end_time: must be > 0, got -1e-05")
r3d_bad_scene(courant_unstable
    "blow-up at t = [0-9.e+-]+ s \\(cycle [0-9]+\\): element [0-9]+ at \\([-0-9.e, ]+\\) m ")
r3d_bad_scene(courant_silent_instability
    "blow-up at t = [0-9.e+-]+ s \\(cycle [0-9]+\\): element [0-9]+ at \\([-0-9.e, ]+\\) m has the largest specific energy, [-0-9.e+]+ J/kg: the leap-frog kinetic energy is negative")
r3d_bad_scene(body_without_mesh
    "body_without_mesh.yaml:5:5: bodies\\[0\\]: needs exactly one of 'box' \\(generated\\), 'mesh' \\(a .msh file\\) or 'geometry'")
r3d_bad_scene(contact_negative_friction
    "contact_negative_friction.yaml:10:36: contact\\.friction: must be >= 0, got -0\\.2")
r3d_bad_scene(contact_unknown_key
    "contact_unknown_key.yaml:12:3: contact\\.fricton: unknown field 'fricton'; did you mean 'friction'")
r3d_bad_scene(particle_friction_negative
    "particle_friction_negative.yaml:8:59: particles\\.friction: must be >= 0, got -0\\.1")
r3d_bad_scene(failure_tuler_butcher_missing_K
    "failure_tuler_butcher_missing_K.yaml:8:22: materials\\.Al\\.failure\\.tuler_butcher: missing required field 'K'")
r3d_bad_scene(failure_spall_file_inline
    "failure_spall_file_inline.yaml:7:22: materials\\.Al\\.failure\\.spall: 'file' needs a material file with failure\\.spall_strength")
r3d_bad_scene(failure_negative_spall
    "failure_negative_spall.yaml:7:22: materials\\.Cu\\.failure\\.spall: must be > 0, got -1\\.5e\\+09")
r3d_bad_scene(inverted_element
    "bodies\\[0\\]\\.mesh: .*inverted.msh: element 1 at \\(0.5, 0.5, 0.5\\) m is inverted")

# SIGINT -> checkpoint + exit 1; --restart continues from it.
add_test(NAME reactor3d_sigint_checkpoint_restart
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/scenes/sigint_restart.sh $<TARGET_FILE:reactor3d>
                 ${CMAKE_CURRENT_SOURCE_DIR}/scenes/sigint_block.yaml
                 ${CMAKE_CURRENT_BINARY_DIR}/out/sigint/run)
set_tests_properties(reactor3d_sigint_checkpoint_restart PROPERTIES LABELS unit TIMEOUT 120)

# The complete scene example of solver/README.md parses and runs (3 cycles).
add_test(NAME reactor3d_readme_example
         COMMAND bash -c "sed -n '/^```yaml$/,/^```$/p' '${PROJECT_SOURCE_DIR}/solver/README.md' | sed '1d;$d' > '${CMAKE_CURRENT_BINARY_DIR}/readme_example.yaml' && '${PROJECT_SOURCE_DIR}/scripts/expect_fail.sh' 'stopped as asked \\(--stop-after\\) at t = .* \\(cycle 3\\)' '$<TARGET_FILE:reactor3d>' run '${CMAKE_CURRENT_BINARY_DIR}/readme_example.yaml' -o '${CMAKE_CURRENT_BINARY_DIR}/out/readme_example' --stop-after 3")
set_tests_properties(reactor3d_readme_example PROPERTIES LABELS unit)
