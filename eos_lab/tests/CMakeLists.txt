r3d_add_gtest(NAME test_eoslab
    SOURCES test_cold_curve.cpp test_few_parameter.cpp test_hugoniot.cpp test_material.cpp
            test_mie_gruneisen.cpp test_fit.cpp test_table.cpp
    LIBS eoslab
    LABEL unit)
target_compile_definitions(test_eoslab PRIVATE
    R3D_MATERIALS_DIR="${PROJECT_SOURCE_DIR}/eos_lab/materials")

# CLI: exit codes and messages.
set(EOSLAB $<TARGET_FILE:eos-lab>)
set(EXPECT_FAIL ${PROJECT_SOURCE_DIR}/scripts/expect_fail.sh)
add_test(NAME eos_lab_version COMMAND eos-lab --version)
set_tests_properties(eos_lab_version PROPERTIES PASS_REGULAR_EXPRESSION "^eos-lab ${PROJECT_VERSION}")
add_test(NAME eos_lab_unknown_material
         COMMAND ${EXPECT_FAIL} "unknown material 'Cuu' \\(did you mean 'Cu'\\?\\)" ${EOSLAB} hugoniot Cuu)
add_test(NAME eos_lab_beyond_reach
         COMMAND ${EXPECT_FAIL} "beyond the Hugoniot's reach" ${EOSLAB} hugoniot Cu --up-max 1e6 --points 2)
add_test(NAME eos_lab_hugoniot_columns COMMAND ${EOSLAB} hugoniot Cu --points 3)
set_tests_properties(eos_lab_hugoniot_columns PROPERTIES PASS_REGULAR_EXPRESSION "^V,rho,P,T,E,up,Us\n")
add_test(NAME eos_lab_bad_usage COMMAND ${EXPECT_FAIL} "velocity is required" ${EOSLAB} impact Cu Al6061)
set_tests_properties(eos_lab_version eos_lab_unknown_material eos_lab_beyond_reach
    eos_lab_hugoniot_columns eos_lab_bad_usage PROPERTIES LABELS unit)

# Bad material files: each message names the file, the field and the value.
set(BAD ${CMAKE_CURRENT_SOURCE_DIR}/bad_materials)
foreach(case_regex
        "gamma_low|gamma_low.yaml: gamma_s = beta\\*Ks/\\(rho0\\*cp\\) = 0.5.* must be > 2/3"
        "ks_negative|ks_negative.yaml:[0-9]+:[0-9]+: ambient.Ks.value: must be > 0, got -1.37e\\+11"
        "unit_gpa|unit_gpa.yaml:[0-9]+:[0-9]+: ambient.Ks.unit: unit 'GPa' where 'Pa' is expected"
        "no_source|no_source.yaml:[0-9]+:[0-9]+: ambient.beta: needs a 'source' citation key"
        "nan_value|nan_value.yaml:[0-9]+:[0-9]+: ambient.cp.value: expected a finite number, got '.nan'"
        "missing_rho|missing_rho.yaml:[0-9]+:[0-9]+: ambient: missing required field 'rho0'"
        "typo_key|typo_key.yaml:[0-9]+:[0-9]+: ambient.theta_d: unknown field 'theta_d'; did you mean 'theta_D'\\?"
        "syntax|syntax.yaml:[0-9]+:[0-9]+: YAML syntax error")
    string(REPLACE "|" ";" parts "${case_regex}")
    list(GET parts 0 case)
    list(GET parts 1 regex)
    add_test(NAME eos_lab_bad_material_${case}
             COMMAND ${EXPECT_FAIL} "${regex}" ${EOSLAB} describe ${BAD}/${case}.yaml)
    set_tests_properties(eos_lab_bad_material_${case} PROPERTIES LABELS unit)
endforeach()

# The plot path end to end (needs Debian's python3-matplotlib): a PNG of non-trivial size.
add_test(NAME eos_lab_hugoniot_plot
         COMMAND sh -c "rm -f plot_test.png && '${EOSLAB}' hugoniot Al6061 --points 40 --plot plot_test.png > /dev/null && test $(stat -c %s plot_test.png) -gt 20000")
set_tests_properties(eos_lab_hugoniot_plot PROPERTIES LABELS regression)
# A failing plot (matplotlib refuses the format) exits non-zero with the message and leaves no
# temporary directory behind (TMPDIR is a fresh directory that must end empty).
add_test(NAME eos_lab_hugoniot_plot_failure_cleans_up
         COMMAND sh -c "d=$(mktemp -d) && TMPDIR=$d '${EXPECT_FAIL}' 'plotting failed \\(exit 1\\)' '${EOSLAB}' hugoniot Al6061 --points 10 --plot plot_test.notaformat; rc=$?; left=$(ls -A $d); rm -rf $d; echo \"rc=$rc left=[$left]\"; test $rc -eq 0 && test -z \"$left\"")
set_tests_properties(eos_lab_hugoniot_plot_failure_cleans_up PROPERTIES LABELS regression)

# fit end to end: writes an updated material file that loads and carries the fitted t.
add_test(NAME eos_lab_fit_writes_material
         COMMAND sh -c "'${EOSLAB}' fit Pb --data steinberg --free t -o Pb_fit.yaml > fit.out && grep -q rms_rel_after fit.out && '${EOSLAB}' describe Pb_fit.yaml | grep -q '^t,-0.8'")
set_tests_properties(eos_lab_fit_writes_material PROPERTIES LABELS regression)
