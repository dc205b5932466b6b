#pragma once
// r3d-axisym: an independent axisymmetric (r, z) explicit Lagrangian solver for Taylor bars, the
// verification matrix's reference of another element family (README.md in this directory).
//
// Four-node quadrilaterals in the meridian plane with selective integration: the deviatoric
// part at 2 x 2 Gauss points, the volume (and so the pressure) per element by mean dilatation
// (the Q1/P0 element of the benchmark's converged reference, Foulk et al. 2021); hypoelastic
// Jaumann update (Hughes-Winget rotation) with a radial return to the Johnson-Cook surface
// (linear hardening is n = 1, C = 0); linear (p = K ln(rho/rho0)) or Steinberg Mie-Grueneisen
// EOS; a bulk viscosity in compression; a rigid frictionless wall z = 0 met kinematically.
// It shares no code with the 3D solver: only the constitutive model's definition is the same.

#include <array>
#include <functional>
#include <string>
#include <vector>

namespace r3d::axisym {

struct Material {
    double rho0 = 0.0;                                ///< kg/m^3
    bool mie_gruneisen = false;                       ///< false: p = K ln(rho/rho0)
    double K = 0.0;                                   ///< Pa (linear)
    double C0 = 0.0, S1 = 0.0, gamma0 = 0.0, b = 0.0; ///< Steinberg form (m/s, -, -, -)
    double G = 0.0;                                   ///< shear modulus, Pa
    double A = 0.0, B = 0.0, n = 1.0;                 ///< Johnson-Cook (Pa, Pa, -)
    double C = 0.0, eps_dot0 = 1.0;                   ///< rate term (-, 1/s)
    double m = 1.0, Tm = 1356.0, Tr = 293.0;          ///< thermal softening (-, K, K)
    double cv = 0.0;                                  ///< J/(kg K); 0: no heating
    double T0 = 293.0;                                ///< K
    double taylor_quinney = 0.9;                      ///< share of the plastic work that heats
    bool hydro = false;                               ///< no strength (plates only): no deviator
};

struct Scene {
    std::string file;                      ///< where it was read from (messages)
    double R0 = 0.0, L0 = 0.0;             ///< m
    double velocity = 0.0;                 ///< m/s towards the wall
    int cells_radial = 0, cells_axial = 0; ///< mesh (axial 0: square cells, L0/R0 * radial)
    double end_time = 0.0;                 ///< s
    double courant = 0.5;
    double q_linear = 0.06, q_quadratic = 1.5; ///< bulk viscosity coefficients
    /// false: the hypoelastic Jaumann update (the 3D solver's); true: the multiplicative
    /// hyperelastic J2 update in logarithmic principal strains (Simo 1992's algorithm).
    bool hyperelastic = false;
    /// true: a plate in uniaxial strain (`plate:`), cells_axial cells along z on the wall.
    bool uniaxial = false;
    Material material;
};

/// Reads a scene file (README.md, "Scene"); bad input throws r3d::yaml::InputError naming the
/// file, the field and the value.
Scene read_scene(const std::string& path);

struct Result {
    int elements = 0, nodes = 0;
    long cycles = 0;
    double time = 0.0;
    double dt_first = 0.0, dt_min = 0.0;
    double length = 0.0;         ///< max z - min z, m
    double face_radius = 0.0;    ///< the largest radius of the nodes that were on the face, m
    double contact_radius = 0.0; ///< the largest radius of the nodes on the wall at the end, m
    double max_radius = 0.0;     ///< the largest radius of any node (Df / 2), m
    double bulge_radius = 0.0;   ///< the outer surface's radius 0.2 L0 above the lowest node, m
    double kinetic0 = 0.0, kinetic = 0.0, internal = 0.0, plastic_work = 0.0; ///< J (2 pi r)
    double wall_work = 0.0; ///< kinetic energy the wall removed from landing nodes, J
    double max_eps_p = 0.0;
    double contact_end = 0.0; ///< the last time the wall held a node, s
    double velocity_z = 0.0;  ///< the bar's mean axial velocity at the end (+: away from the wall)
    int dt_element = -1;      ///< the element that set the last step (i + j nr)
    std::vector<std::array<double, 2>> outer_profile; ///< (z, r) of the outer surface, m
    std::vector<std::array<double, 2>> final_nodes;   ///< final (r, z) of node i + j (nr + 1), m
    std::vector<std::array<double, 2>> node_velocity; ///< final (v_r, v_z) of the nodes, m/s
    /// Plates only, per cell: initial centre z0, final centre z (m), EOS pressure, axial stress
    /// s_zz - p - q (Pa).
    std::vector<std::array<double, 4>> cells;
};

/// Runs the bar to end_time. A blow-up (a non-positive Jacobian at a Gauss point, a non-finite
/// value) throws std::runtime_error naming the element (i, j), its position and the time.
/// `progress`, if set, is called every 10 000 cycles with the cycle, the time and the step.
Result run(const Scene& s, const std::function<void(long, double, double)>& progress = {});

// The pieces, for the tests.

/// One quad's nodal coordinates (r, z), counter-clockwise.
using Quad = std::array<std::array<double, 2>, 4>;
/// The quad's volume per radian, the integral of r over its area (exact).
double volume_per_radian(const Quad& x);
/// The Gauss-point stresses (rr, zz, tt, rz per point; Cauchy, Pa) to nodal internal forces per
/// radian (fr, fz per node): f_a = -integral of B_a^T sigma r dA over the quad.
std::array<std::array<double, 2>, 4> internal_forces(const Quad& x,
                                                     const std::array<std::array<double, 4>, 4>& s);
/// The rate of deformation (rr, zz, tt, rz) and the spin w_rz = (dvr/dz - dvz/dr) / 2 at each
/// Gauss point, for nodal velocities v.
void rates(const Quad& x, const std::array<std::array<double, 2>, 4>& v,
           std::array<std::array<double, 4>, 4>& D, std::array<double, 4>& w);
/// Johnson-Cook flow stress (Pa) at plastic strain ep, equivalent rate rate (1/s) and T (K).
double flow_stress(const Material& m, double ep, double rate, double T);
/// The radial return of the trial deviator s (rr, zz, tt, rz) to the flow surface at the frozen
/// rate and temperature; returns the plastic strain increment (0 if elastic) and scales s.
double radial_return(const Material& m, std::array<double, 4>& s, double ep, double rate, double T);
/// Pressure (Pa) and squared bulk sound speed (m^2/s^2) at density rho and specific energy e.
void eos(const Material& m, double rho, double e, double& p, double& c2);

} // namespace r3d::axisym
