#pragma once
// Artificial bulk viscosity, linear + quadratic, on compression only (von Neumann-Richtmyer
// quadratic term plus Landshoff's linear term, in the form LS-DYNA uses):
//   q = rho h (C_quad h tr(D)^2 - C_lin c tr(D))   if tr(D) < 0,   q = 0 otherwise,
// with h the element length (m), c the sound speed (m/s), tr(D) the volumetric strain rate (1/s).
// q (Pa) is added to the pressure in the stress (6) and in the energy equation (3).
// The term it adds to the stable time step (see time/stable_dt):
//   Q = C_lin c + C_quad h |tr(D)|  (compression only),  dt_e = h / (Q + sqrt(Q^2 + c_L^2)).
namespace r3d::physics {

struct ViscosityParams {
    double linear = 0.06;   ///< C_lin, -
    double quadratic = 1.5; ///< C_quad, -
};

// Both compute the compressive value unconditionally and select it (the same bits as a branch): a
// loop over elements then if-converts to vector selects without masked loads of the coefficients.
inline double bulk_viscosity(const ViscosityParams& v, double rho, double h, double c, double trD) {
    const double q = rho * h * (v.quadratic * h * trD * trD - v.linear * c * trD);
    return trD < 0.0 ? q : 0.0;
}

/// The viscosity's contribution Q (m/s) to the time-step denominator.
inline double viscosity_speed(const ViscosityParams& v, double h, double c, double trD) {
    const double Q = v.linear * c - v.quadratic * h * trD;
    return trD < 0.0 ? Q : 0.0;
}

} // namespace r3d::physics
