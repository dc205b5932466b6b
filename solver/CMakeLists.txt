# r3d: the 3D Lagrangian solver library, and the thin `reactor3d` CLI.
add_library(r3d
    src/mesh/box.cpp
    src/physics/eos.cpp
    src/physics/strength.cpp
    src/physics/vector_math.cpp
    src/physics/table_eos.cpp
    src/contact/surface.cpp
    src/contact/penalty.cpp
    src/physics/failure.cpp
    src/contact/particle_contact.cpp
    src/time/particles.cpp
    src/time/model.cpp
    src/time/solver.cpp
    src/io/scene.cpp
    src/io/output.cpp
    src/io/checkpoint.cpp
    src/io/eos_table.cpp
    src/io/run.cpp)
target_include_directories(r3d PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# TetMesh and the Gmsh parser live in r3dmesher (mesher.cmake), which both share.
target_link_libraries(r3d PUBLIC r3dcommon r3dmesher eoslab Eigen3::Eigen PRIVATE r3d_options r3d_native)

add_executable(reactor3d apps/reactor3d_main.cpp)
target_link_libraries(reactor3d PRIVATE r3d r3dcommon CLI11::CLI11 r3d_options r3d_native)
set_target_properties(reactor3d PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

add_subdirectory(tests)
include(mesher.cmake)
