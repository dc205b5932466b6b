# r3dmesher: geometry (primitives, CSG, STL, features) and the tetrahedral mesher (dynamic node
# relaxation, CGAL Delaunay, local optimisation, quality report, .msh / HDF5 IO, `mesh` CLI).
# CGAL is confined to src/mesher/delaunay.cpp and src/geometry/predicates.cpp (its headers compile
# slowly).
add_library(r3dmesher
    src/mesh/tet_mesh.cpp
    src/mesh/gmsh.cpp
    src/geometry/shape.cpp
    src/geometry/shape_yaml.cpp
    src/geometry/stl.cpp
    src/geometry/intersect.cpp
    src/geometry/predicates.cpp
    src/geometry/features.cpp
    src/mesher/quality.cpp
    src/mesher/mesh_io.cpp
    src/mesher/delaunay.cpp
    src/mesher/domain.cpp
    src/mesher/nodes.cpp
    src/mesher/optimise.cpp
    src/mesher/mesher.cpp
    src/mesher/scene.cpp
    src/mesher/mesh_cli.cpp
    src/mesher/reactor_model.cpp)
target_include_directories(r3dmesher PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(r3dmesher PUBLIC r3dcommon CLI11::CLI11 PRIVATE r3d_options)
set_source_files_properties(src/mesher/delaunay.cpp src/geometry/predicates.cpp
                            PROPERTIES COMPILE_OPTIONS "-Wno-conversion;-Wno-shadow")
target_link_libraries(r3dmesher PRIVATE CGAL::CGAL)
# The `reactor3d mesh ...` subcommands (registered in apps/reactor3d_main.cpp).
target_link_libraries(reactor3d PRIVATE r3dmesher)

r3d_add_gtest(NAME test_geometry
    SOURCES tests/geometry/test_shape.cpp tests/geometry/test_features.cpp
            tests/geometry/test_stl.cpp
    LIBS r3dmesher LABEL unit)
r3d_add_gtest(NAME test_mesher_unit
    SOURCES tests/mesher/test_quality.cpp tests/mesher/test_mesh_io.cpp
            tests/mesher/test_delaunay.cpp tests/mesher/test_nodes.cpp
            tests/mesher/test_optimise.cpp tests/mesher/test_reactor_model.cpp
    LIBS r3dmesher LABEL unit)
r3d_add_gtest(NAME test_mesher_pipeline
    SOURCES tests/mesher/test_mesher.cpp
    LIBS r3dmesher LABEL unit)

# `reactor3d mesh ...` on the command line: bad input exits 1 with the file, field and value.
set(_md ${CMAKE_CURRENT_SOURCE_DIR}/tests/mesher/data)
set(_xf ${PROJECT_SOURCE_DIR}/scripts/expect_fail.sh)
function(r3d_mesh_cli_fail name regex)
    add_test(NAME reactor3d_mesh_${name}
             COMMAND ${_xf} "${regex}" $<TARGET_FILE:reactor3d> mesh ${_md}/${name}.yaml
                     -o ${CMAKE_CURRENT_BINARY_DIR}/never.msh)
    set_tests_properties(reactor3d_mesh_${name} PROPERTIES LABELS unit)
endfunction()
r3d_mesh_cli_fail(bad_syntax "bad_syntax.yaml:2:.*YAML syntax error")
r3d_mesh_cli_fail(unknown_field
                  "unknown_field.yaml:5:.*cylinder.radus: unknown field 'radus'; did you mean 'radius'")
r3d_mesh_cli_fail(too_coarse
                  "too_coarse.yaml:2:.*mesh.size: mesh size 2 m is larger than half the object's smallest extent \\(1 m\\)")
r3d_mesh_cli_fail(too_few_tets "too_few_tets.yaml:2:.*mesh.target_tets: 10 tets give a mesh size of 0.98[0-9]* m, which is larger than half")
r3d_mesh_cli_fail(overlap
                  "overlap.yaml: bodies 'left' and 'right' overlap: the point \\(0\\.[7-9][0-9]*, [0-9.]+, [0-9.]+\\) m is inside both")
r3d_mesh_cli_fail(empty_csg "empty_csg.yaml: body 'ghost' is empty")
r3d_mesh_cli_fail(curvature_and_grading
                  "curvature_and_grading.yaml:5:.*curvature: cannot be combined with 'grading'")
r3d_mesh_cli_fail(thickness_min
                  "thickness_min.yaml:4:.*mesh.thickness.min: must be below the mesh size 0.1 m, got 0.2")
r3d_mesh_cli_fail(shell_fraction
                  "shell_fraction.yaml:4:.*shell_rings\\[1\\]: expected a whole number, got '10.5'")
r3d_mesh_cli_fail(shell_and_grading
                  "shell_and_grading.yaml:5:.*shell_rings: needs a uniform size: cannot be combined with 'grading'")
r3d_mesh_cli_fail(mean_polish_negative
                  "mean_polish_negative.yaml:4:.*mesh.advanced.mean_polish: must be in \\[0, 10000\\], got -5")
r3d_mesh_cli_fail(lattice_unknown
                  "lattice_unknown.yaml:5:.*mesh.advanced.lattice: must be one of bcc, a15, c15; got 'fcc'")
r3d_mesh_cli_fail(lattice_shift_range
                  "lattice_shift_range.yaml:5:.*mesh.advanced.lattice_shift\\[1\\]: must be in \\[0, 1\\), got 1")
r3d_mesh_cli_fail(lattice_and_grading
                  "lattice_and_grading.yaml:6:.*mesh.advanced.lattice: cannot be combined with 'grading'")
r3d_mesh_cli_fail(open_stl "open.stl: the STL surface is not closed: 4 open edges, 0 non-manifold edges; first: the edge .* is used by 1 triangle")
add_test(NAME reactor3d_mesh_missing_file
         COMMAND ${_xf} "File does not exist: .*nope.yaml" $<TARGET_FILE:reactor3d> mesh
                 ${_md}/nope.yaml -o never.msh)
add_test(NAME reactor3d_mesh_quality_duplicate
         COMMAND ${_xf} "duplicate.msh: tet 2 duplicates an earlier tet"
                 $<TARGET_FILE:reactor3d> mesh quality ${_md}/duplicate.msh)
add_test(NAME reactor3d_mesh_quality_inverted_repaired
         COMMAND $<TARGET_FILE:reactor3d> mesh quality ${_md}/inverted.msh --json)
set_tests_properties(reactor3d_mesh_quality_inverted_repaired PROPERTIES
                     PASS_REGULAR_EXPRESSION "1 inverted tetrahedra .* reoriented.*\"inverted\": 0")
# A whole run: scene -> .msh -> quality report (JSON), then improve of that mesh.
add_test(NAME reactor3d_mesh_small_cylinder
         COMMAND $<TARGET_FILE:reactor3d> mesh ${_md}/small.yaml
                 -o ${CMAKE_CURRENT_BINARY_DIR}/small_cylinder.msh --json)
set_tests_properties(reactor3d_mesh_small_cylinder PROPERTIES LABELS unit
                     PASS_REGULAR_EXPRESSION "\"q_min\": 0\\.[4-9]")
add_test(NAME reactor3d_mesh_improve_small
         COMMAND $<TARGET_FILE:reactor3d> mesh improve ${CMAKE_CURRENT_BINARY_DIR}/small_cylinder.msh
                 -o ${CMAKE_CURRENT_BINARY_DIR}/small_improved.msh --json)
set_tests_properties(reactor3d_mesh_improve_small PROPERTIES LABELS unit
                     DEPENDS reactor3d_mesh_small_cylinder
                     PASS_REGULAR_EXPRESSION "\"inverted\": 0")
# --lift: the boundary nodes back from the chords of gmsh's facets onto the smooth surface through
# its nodes (the committed gmsh 3k cylinder; its re-sampled candidate loses -1.69 % without, under
# 1 % with: measured -0.67 %; the figures are Mesher.ImproveLiftPutsTheNewBoundaryNodesBack...).
add_test(NAME reactor3d_mesh_improve_lift
         COMMAND $<TARGET_FILE:reactor3d> mesh improve ${_md}/gmsh_cylinder_3k.msh
                 -o ${CMAKE_CURRENT_BINARY_DIR}/gmsh_3k_lifted.msh --lift)
set_tests_properties(reactor3d_mesh_improve_lift PROPERTIES LABELS unit
    PASS_REGULAR_EXPRESSION "candidate 'resampled': lifted [0-9]+ boundary nodes onto the smooth surface through the input's; volume -1\\.[0-9]+ % -> -0\\.[0-9]+ % of the input's")
# --mean-polish: the global mean polish after the optimisation lifts the mean of the committed gmsh
# 3k cylinder's improved mesh from 0.895 to 0.903 (measured; Q min 0.7509 -> 0.7504).
add_test(NAME reactor3d_mesh_improve_mean_polish
         COMMAND $<TARGET_FILE:reactor3d> mesh improve ${_md}/gmsh_cylinder_3k.msh
                 -o ${CMAKE_CURRENT_BINARY_DIR}/gmsh_3k_polished.msh --mean-polish 200 --json)
set_tests_properties(reactor3d_mesh_improve_mean_polish PROPERTIES LABELS unit
    PASS_REGULAR_EXPRESSION "\"q_mean\": 0\\.90[0-9]+, \"q_min\": 0\\.7[5-9]")
# The A15 interior lattice in improve's re-triangulated candidates: on the gmsh 3k cylinder the
# mean goes 0.8951 (BCC) -> 0.8970 (the gmsh 50k cylinder: 0.9294 -> 0.9425, mesher README).
add_test(NAME reactor3d_mesh_improve_lattice
         COMMAND $<TARGET_FILE:reactor3d> mesh improve ${_md}/gmsh_cylinder_3k.msh
                 -o ${CMAKE_CURRENT_BINARY_DIR}/gmsh_3k_a15.msh --lattice a15 --json)
set_tests_properties(reactor3d_mesh_improve_lattice PROPERTIES LABELS unit
    PASS_REGULAR_EXPRESSION "\"q_mean\": 0\\.89[6-9][0-9]+, \"q_min\": 0\\.7[4-9]")
add_test(NAME reactor3d_mesh_improve_lattice_unknown
         COMMAND ${_xf} "--lattice: fcc not in \\{bcc,a15,c15\\}" $<TARGET_FILE:reactor3d> mesh
                 improve ${_md}/gmsh_cylinder_3k.msh -o never.msh --lattice fcc)
set_tests_properties(reactor3d_mesh_improve_lattice_unknown PROPERTIES LABELS unit)
# A coarse external mesh whose improved version loses volume: Gmsh's unoptimised rod with about
# two elements across its radius (the stability case's 1.2 mm mesh). The in-place candidate is
# kept and loses 2.41 % of the volume, beyond the 2 % tolerance: a warning says so.
set(radius 0.0025)  # the stability case's own template, filled in by CMake
set(length 0.05)
set(gap 1e-06)
set(size 0.0012)
configure_file(${PROJECT_SOURCE_DIR}/verification/cases/stability/rod.geo.in
               ${CMAKE_CURRENT_BINARY_DIR}/coarse_rod.geo)
unset(radius)
unset(length)
unset(gap)
unset(size)
add_test(NAME reactor3d_mesh_improve_warns_of_volume_loss
         COMMAND sh -c "/usr/bin/gmsh -3 -format msh41 -o coarse_rod.msh coarse_rod.geo > /dev/null && '$<TARGET_FILE:reactor3d>' mesh improve coarse_rod.msh -o coarse_rod_improved.msh"
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(reactor3d_mesh_improve_warns_of_volume_loss PROPERTIES LABELS unit
    PASS_REGULAR_EXPRESSION "the kept 'redistributed' candidate changes the volume by -2\\.0[0-9] % of the input's, beyond the 2 % tolerance, which no candidate met \\(in place: -2\\.4[0-9] %\\)")
# Bad input written here rather than committed: an STL of two overlapping closed boxes (each closed
# and manifold, so only the self-intersection test refuses it) and its scene; .msh files made from
# inverted.msh with a node tag that does not exist, cut short, and with a malformed number.
set(_gd ${CMAKE_CURRENT_BINARY_DIR}/mesher_bad_input)
function(r3d_cube_facets var lo hi) # ASCII STL facets of the cube [lo, hi]^3, outward
    set(text "")
    foreach(f "0 2 1" "1 2 3" "4 5 6" "5 7 6" "0 1 4" "1 5 4" "2 6 3" "3 6 7" "0 4 2" "2 4 6"
              "1 3 5" "3 7 5")
        string(REPLACE " " ";" corners "${f}")
        string(APPEND text "facet normal 0 0 0\n outer loop\n")
        foreach(i IN LISTS corners)
            set(xyz "")
            foreach(bit 1 2 4)
                math(EXPR bit_set "${i} & ${bit}")
                if(bit_set GREATER 0)
                    list(APPEND xyz ${hi})
                else()
                    list(APPEND xyz ${lo})
                endif()
            endforeach()
            string(REPLACE ";" " " xyz "${xyz}")
            string(APPEND text "  vertex ${xyz}\n")
        endforeach()
        string(APPEND text " endloop\nendfacet\n")
    endforeach()
    set(${var} "${text}" PARENT_SCOPE)
endfunction()
r3d_cube_facets(_c1 0 2)
r3d_cube_facets(_c2 1 3)
file(WRITE ${_gd}/two_boxes.stl "solid two_boxes\n${_c1}${_c2}endsolid two_boxes\n")
file(WRITE ${_gd}/two_boxes.yaml
     "mesh: {size: 0.4}\nbodies:\n  - name: boxes\n    shape: {stl: {file: two_boxes.stl}}\n")
add_test(NAME reactor3d_mesh_self_intersecting_stl
         COMMAND ${_xf} "two_boxes.yaml:4:.*stl.file: .*two_boxes.stl: the STL surface intersects itself: 18 pairs of triangles intersect; first: triangles 3 and 17 \\(numbered from 1 in file order\\) meet at \\(1, 1, 2\\)"
                 $<TARGET_FILE:reactor3d> mesh ${_gd}/two_boxes.yaml -o ${_gd}/never.msh)
file(READ ${_md}/inverted.msh _inv)
string(REPLACE "1 4 2 1 1 1 2 4 3" "1 4 2 1 1 1 2 4 9" _missing "${_inv}")
file(WRITE ${_gd}/missing_node.msh "${_missing}")
string(FIND "${_inv}" "$Elements" _cut)
string(SUBSTRING "${_inv}" 0 ${_cut} _short)
file(WRITE ${_gd}/truncated.msh "${_short}$Elements\n2\n1 4 2 1 1 1 2 4 3\n")
string(REPLACE "3 0 1 0" "3 0 one 0" _bad "${_inv}")
file(WRITE ${_gd}/malformed.msh "${_bad}")
string(REPLACE "2 1 0 0" "2 1e20 0 0" _needle "${_inv}")
file(WRITE ${_gd}/needle.msh "${_needle}")
string(REPLACE "4 0 0 1" "4 1 1 0" _flat "${_inv}")
file(WRITE ${_gd}/flat.msh "${_flat}")
# Two well-shaped pairs of tets 3e6 m apart: the reader takes them, improve must not fill the
# 3e6 m box with lattice sites (found by fuzzing: it hung).
file(WRITE ${_gd}/far_apart.msh "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n10\n"
     "1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n5 0 0 -1\n"
     "6 3e6 0 0\n7 3000001 0 0\n8 3e6 1 0\n9 3e6 0 1\n10 3e6 0 -1\n$EndNodes\n"
     "$Elements\n4\n1 4 2 1 1 1 2 3 4\n2 4 2 1 1 1 3 2 5\n"
     "3 4 2 1 1 6 7 8 9\n4 4 2 1 1 6 8 7 10\n$EndElements\n")
add_test(NAME reactor3d_mesh_quality_missing_node
         COMMAND ${_xf} "missing_node.msh:14: a tetrahedron refers to node tag 9, which is not in \\$Nodes"
                 $<TARGET_FILE:reactor3d> mesh quality ${_gd}/missing_node.msh)
add_test(NAME reactor3d_mesh_quality_truncated
         COMMAND ${_xf} "truncated.msh:14: unexpected end of file while reading an element"
                 $<TARGET_FILE:reactor3d> mesh quality ${_gd}/truncated.msh)
add_test(NAME reactor3d_mesh_improve_malformed
         COMMAND ${_xf} "malformed.msh:8: expected three node coordinates"
                 $<TARGET_FILE:reactor3d> mesh improve ${_gd}/malformed.msh -o ${_gd}/never.msh)
# A node 1e20 m away (found by fuzzing: improve hung sampling its edges): refused on reading.
add_test(NAME reactor3d_mesh_improve_needle
         COMMAND ${_xf} "needle.msh: tet 1 is degenerate: volume 1.66667e\\+19 m\\^3 is [0-9.]+e-40 of a regular tetrahedron of its size"
                 $<TARGET_FILE:reactor3d> mesh improve ${_gd}/needle.msh -o ${_gd}/never.msh)
add_test(NAME reactor3d_mesh_quality_flat
         COMMAND ${_xf} "flat.msh: tet 1 is degenerate: volume 0 m\\^3 is 0 of a regular tetrahedron"
                 $<TARGET_FILE:reactor3d> mesh quality ${_gd}/flat.msh)
add_test(NAME reactor3d_mesh_improve_far_apart
         COMMAND $<TARGET_FILE:reactor3d> mesh improve ${_gd}/far_apart.msh -o ${_gd}/far_apart_improved.msh)
set_tests_properties(reactor3d_mesh_improve_far_apart PROPERTIES LABELS unit TIMEOUT 120
    PASS_REGULAR_EXPRESSION "the input fills [0-9.e+-]+ of its bounding box \\(3e\\+06 x 1 x 2 m\\): the lattices of candidates 'lattice' and 'resampled' only near its tetrahedra.*candidate 'resampled': ")
# A rod of r = 0.05 m lying along the diagonal of a 6 m cube fills 3e-4 of its bounding box: the
# lattices of candidates (c) and (d) are built near its tets only (the whole box's lattice would
# cost ~1e6 cells; until 2026-12-16 both candidates were skipped for such an input).
file(WRITE ${_gd}/diagonal_rod.yaml "mesh: {target_tets: 3000, seed: 1}\nbodies:\n"
     "  - {name: rod, region: 1, shape: {cylinder: {a: [0, 0, 0], b: [6, 6, 6], radius: 0.05}}}\n")
add_test(NAME reactor3d_mesh_diagonal_rod
         COMMAND $<TARGET_FILE:reactor3d> mesh ${_gd}/diagonal_rod.yaml -o ${_gd}/diagonal_rod.msh)
set_tests_properties(reactor3d_mesh_diagonal_rod PROPERTIES LABELS unit FIXTURES_SETUP diagonal_rod)
add_test(NAME reactor3d_mesh_improve_diagonal_rod
         COMMAND $<TARGET_FILE:reactor3d> mesh improve ${_gd}/diagonal_rod.msh
                 -o ${_gd}/diagonal_rod_improved.msh)
set_tests_properties(reactor3d_mesh_improve_diagonal_rod PROPERTIES LABELS unit TIMEOUT 120
    FIXTURES_REQUIRED diagonal_rod
    PASS_REGULAR_EXPRESSION "only near its tetrahedra.*candidate 'lattice': [0-9]+ nodes.*candidate 'resampled': [0-9]+ nodes")
set_tests_properties(reactor3d_mesh_self_intersecting_stl reactor3d_mesh_quality_missing_node
                     reactor3d_mesh_quality_truncated reactor3d_mesh_improve_malformed
                     reactor3d_mesh_improve_needle reactor3d_mesh_quality_flat
                     PROPERTIES LABELS unit)
set_tests_properties(reactor3d_mesh_missing_file reactor3d_mesh_quality_duplicate
                     reactor3d_mesh_quality_inverted_repaired PROPERTIES LABELS unit)
r3d_add_gtest(NAME test_mesher_full
    SOURCES tests/mesher/test_mesher_full.cpp
    LIBS r3dmesher LABEL full)
