# The verification matrix's cases as ctest tests: each runs verification/run_matrix.py on one
# case (quick tier: label `verification`, in CI; full tier: label `full`). The runner exits
# non-zero when a measured quantity misses its tolerance (cases/<case>/tolerances.json).
add_subdirectory(axisym)

set(R3D_PYTHON /usr/bin/python3 CACHE FILEPATH "Python with numpy, h5py, matplotlib (Debian's)")

function(r3d_verification_case case tier label timeout)
    add_test(NAME verification_${case}_${tier}
             COMMAND ${R3D_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/run_matrix.py --${tier} --case ${case}
                     --out ${CMAKE_CURRENT_BINARY_DIR}/${tier}/${case})
    set_tests_properties(verification_${case}_${tier} PROPERTIES LABELS ${label} TIMEOUT ${timeout}
        ENVIRONMENT "R3D_BUILD_DIR=${PROJECT_BINARY_DIR}")
endfunction()

r3d_verification_case(shock_1d quick verification 300)
r3d_verification_case(shock_1d full full 1800)
r3d_verification_case(taylor_cu quick verification 300)
r3d_verification_case(taylor_cu full full 7200)
r3d_verification_case(taylor_j2_227 quick verification 300)
r3d_verification_case(taylor_j2_227 full full 7200)
r3d_verification_case(taylor_wilkins_guinan quick verification 600)
r3d_verification_case(taylor_wilkins_guinan full full 7200)
r3d_verification_case(taylor_gust quick verification 600)
r3d_verification_case(taylor_gust full full 7200)
r3d_verification_case(rod_rebound quick verification 300)
r3d_verification_case(rod_rebound full full 3600)
r3d_verification_case(stability quick verification 600)
r3d_verification_case(stability full full 3600)

# The runner's bad input: clear messages and a non-zero exit.
add_test(NAME verification_runner_unknown_case
         COMMAND ${PROJECT_SOURCE_DIR}/scripts/expect_fail.sh
                 "unknown case 'shock1d'; known cases: rod_rebound, shock_1d, stability, taylor_cu"
                 ${R3D_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/run_matrix.py --case shock1d)
add_test(NAME verification_runner_bad_threads
         COMMAND ${PROJECT_SOURCE_DIR}/scripts/expect_fail.sh "--threads must be >= 1, got 0"
                 ${R3D_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/run_matrix.py --threads 0)
add_test(NAME verification_runner_missing_binaries
         COMMAND ${PROJECT_SOURCE_DIR}/scripts/expect_fail.sh
                 "/nonexistent/bin/reactor3d not found; build it .* or set R3D_BUILD_DIR"
                 ${R3D_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/run_matrix.py --case shock_1d
                 --out ${CMAKE_CURRENT_BINARY_DIR}/missing)
# The rigid-body reference of rod_rebound against its closed form (frictionless) and bounds.
add_test(NAME verification_rod_rebound_rigid_reference
         COMMAND ${R3D_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cases/rod_rebound/test_rigid_rebound.py)
set_tests_properties(verification_rod_rebound_rigid_reference PROPERTIES LABELS unit)
# The report's cost table: runs counted once, per-case sums, the dearest run.
add_test(NAME verification_report_cost_table
         COMMAND ${R3D_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_cost_table.py)
set_tests_properties(verification_report_cost_table PROPERTIES LABELS unit)
# The spectral stability limit (spectral.py) against dense matrices assembled independently.
add_test(NAME verification_spectral_limit
         COMMAND ${R3D_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_spectral.py)
set_tests_properties(verification_spectral_limit PROPERTIES LABELS unit)
# taylor_j2_227's code-to-code records against the axisymmetric series' Richardson value.
add_test(NAME verification_taylor_j2_227_against_axisym
         COMMAND ${R3D_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cases/taylor_j2_227/test_against_axisym.py)
set_tests_properties(verification_taylor_j2_227_against_axisym PROPERTIES LABELS unit)
# taylor_cu's profile comparison against identities (on the profile, moved out, cut short).
add_test(NAME verification_taylor_cu_profile_errors
         COMMAND ${R3D_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cases/taylor_cu/test_profile_errors.py)
set_tests_properties(verification_taylor_cu_profile_errors PROPERTIES LABELS unit)
set_tests_properties(verification_runner_unknown_case verification_runner_bad_threads
                     verification_runner_missing_binaries PROPERTIES LABELS unit)
set_tests_properties(verification_runner_missing_binaries PROPERTIES
                     ENVIRONMENT "R3D_BUILD_DIR=/nonexistent")

# scripts/plot_taylor.py (the demo's Taylor-bar summary) on the quick taylor_cu run's output.
set_tests_properties(verification_taylor_cu_quick PROPERTIES FIXTURES_SETUP taylor_cu_quick_run)
set(_taylor_h5 ${CMAKE_CURRENT_BINARY_DIR}/quick/taylor_cu/runs/taylor_cu/190ms_6k/out/results.h5)
add_test(NAME plot_taylor_script
         COMMAND ${R3D_PYTHON} ${PROJECT_SOURCE_DIR}/scripts/plot_taylor.py ${_taylor_h5}
                 --velocity 190 -o ${CMAKE_CURRENT_BINARY_DIR}/plot_taylor.png)
set_tests_properties(plot_taylor_script PROPERTIES LABELS verification
    FIXTURES_REQUIRED taylor_cu_quick_run
    PASS_REGULAR_EXPRESSION "Lf = 17\\.[0-9]+ mm  \\[16\\.205 mm\\].*plot_taylor: wrote")
add_test(NAME plot_taylor_unknown_speed
         COMMAND ${PROJECT_SOURCE_DIR}/scripts/expect_fail.sh
                 "no Johnson & Cook \\(1983\\) test at 150 m/s .*speeds: 130, 146, 190"
                 ${R3D_PYTHON} ${PROJECT_SOURCE_DIR}/scripts/plot_taylor.py ${_taylor_h5}
                 --velocity 150 -o ${CMAKE_CURRENT_BINARY_DIR}/x.png)
set_tests_properties(plot_taylor_unknown_speed PROPERTIES LABELS verification
    FIXTURES_REQUIRED taylor_cu_quick_run)
# The same measures as the matrix's: the quick 146 m/s bar's profile norms as in the report
# (report/REPORT.md, run 146ms_6k: profile_rms 0.086, profile_max 0.217).
add_test(NAME plot_taylor_profile
         COMMAND ${R3D_PYTHON} ${PROJECT_SOURCE_DIR}/scripts/plot_taylor.py
                 ${CMAKE_CURRENT_BINARY_DIR}/quick/taylor_cu/runs/taylor_cu/146ms_6k/out/results.h5
                 --velocity 146 -o ${CMAKE_CURRENT_BINARY_DIR}/plot_taylor_146.png)
set_tests_properties(plot_taylor_profile PROPERTIES LABELS verification
    FIXTURES_REQUIRED taylor_cu_quick_run
    PASS_REGULAR_EXPRESSION "profile against the digitized one: RMS 0\\.086 R0, max 0\\.217 R0")
