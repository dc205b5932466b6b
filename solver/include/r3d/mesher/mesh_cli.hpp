#pragma once
// The `reactor3d mesh ...` subcommands, registered by one call from the app:
//
//   reactor3d mesh SCENE.yaml -o mesh.msh      # also .h5 (+ .xdmf beside it) or .xdmf
//   reactor3d mesh SCENE.yaml -o mesh.h5 --json   # prints the quality report as JSON
//   reactor3d mesh quality MESH [--json] [--scene SCENE.yaml]   # report; the scene adds the
//                                                               # exact or estimated volume
//   reactor3d mesh improve IN.msh -o OUT.msh   # optimise a mesh from another generator
//   reactor3d mesh reactor-geometry -o r.geom.yaml [--rows 3 --drums 12 --clearance 0 ...]
//                                              # the parametric reactor (reactor_model.hpp)
//
// Usage in main():  r3d::mesher::MeshCli mesh(app);  ...  if (mesh.selected()) return mesh.run();
#include "r3d/mesher/reactor_model.hpp"

#include <CLI/CLI.hpp>

#include <string>

namespace r3d::mesher {

class MeshCli {
public:
    explicit MeshCli(CLI::App& app);
    bool selected() const;
    /// Runs the selected subcommand; exceptions carry the file/field/value message.
    int run();

private:
    CLI::App* mesh_ = nullptr;
    CLI::App* quality_ = nullptr;
    CLI::App* improve_ = nullptr;
    CLI::App* reactor_ = nullptr;
    ReactorParams reactor_params_;
    std::string scene_, out_, in_, quality_scene_;
    bool json_ = false, no_opt_ = false, no_redistribute_ = false, lift_ = false;
    int passes_ = 8;
    int relax_steps_ = 300;
    int mean_polish_ = 0;
    std::string lattice_ = "bcc";
};

} // namespace r3d::mesher
