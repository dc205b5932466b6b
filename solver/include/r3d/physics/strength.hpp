#pragma once
// Deviatoric stress: Prandtl-Reuss with the Jaumann objective rate, and von Mises yield by radial
// return. Models: none (fluid), elastic, perfectly_plastic (Y0, G), johnson_cook.
//
// Paper equations implemented here:
//   (7) Prandtl-Reuss   s_dot_J = 2G (D' - D_p),  with the Jaumann rate
//                       s_dot_J = s_dot - W s + s W, so  s_dot = 2G D' + W s - s W  (D' = dev D)
//   (8) von Mises       sqrt(3/2 s:s) <= sigma_y; a trial stress outside is scaled back radially
//                       (radial return), which is the exact closest-point projection for J2.
// The Jaumann rate is used (not Green-Naghdi) because it needs only the spin W of the
// velocity gradient, which the element has already; for the moderate shear strains of impact
// its known oscillation in simple shear at strains > 1 is not reached.
//
// Update over a step dt, per element (s^n -> s^{n+1}), with D and W at the half step:
//   s_trial = Q s^n Q^T + dt 2G D',  Q = (I - dt/2 W)^{-1} (I + dt/2 W)   (Hughes-Winget: the
//             Jaumann co-rotation integrated as an exact rotation, so a rigid spin keeps the
//             invariants of s to round-off; to first order Q s Q^T = s + dt (W s - s W))
//   sigma_eq = sqrt(3/2 s_trial:s_trial); if sigma_eq > sigma_y:
//     find d_eps_p >= 0 with sigma_eq - 3G d_eps_p = sigma_y(eps_p + d_eps_p)   (J2 return)
//     s = s_trial (sigma_y / sigma_eq),  eps_p += d_eps_p,  plastic work = sigma_y d_eps_p.
#include <cstddef>
#include <memory>
#include <string>

namespace r3d::physics {

/// Views of one batch of elements (all arrays of length n, entries i = 0..n-1).
struct DeviatoricBatch {
    std::size_t n = 0;
    const double* D[6]{};                ///< strain rate at n+1/2 (xx,yy,zz,xy,yz,zx), 1/s
    const double* W[3]{};                ///< spin at n+1/2 (xy,yz,zx), 1/s
    double* s[6]{};                      ///< deviatoric stress, Pa: in s^n, out s^{n+1}
    double* eps_p = nullptr;             ///< equivalent plastic strain, -: in/out
    const double* temperature = nullptr; ///< K (read by temperature-dependent models)
    double* plastic_work = nullptr;      ///< out: plastic work this step per unit volume, J/m^3
    /// Per-element memos the model may keep between steps (Strength::memo_arrays() of them, or
    /// nullptr: recompute). A memo is a pure function of the state it is keyed on (e.g. eps_p^n
    /// with the eps_p it was computed for), so results never depend on it: a new or restored
    /// solver starts from NaN keys and gets the same bits.
    double* memo[4]{};
};

class Strength {
public:
    virtual ~Strength() = default;
    virtual std::string name() const = 0;
    /// Shear modulus G, Pa (0 for a fluid); enters c_L^2 = c^2 + 4G/(3 rho).
    virtual double shear_modulus() const = 0;
    /// Advances the deviatoric stress of a batch by dt (s).
    virtual void update(const DeviatoricBatch& b, double dt) const = 0;
    /// Number of DeviatoricBatch::memo arrays the model uses (0..4).
    virtual int memo_arrays() const { return 0; }
};

/// No deviatoric stress (fluid): s stays zero.
class NoStrength final : public Strength {
public:
    std::string name() const override { return "none"; }
    double shear_modulus() const override { return 0.0; }
    void update(const DeviatoricBatch& b, double dt) const override;
};

/// Hypoelastic: equation (7) without the plastic part.
class ElasticStrength final : public Strength {
public:
    explicit ElasticStrength(double G);
    std::string name() const override { return "elastic"; }
    double shear_modulus() const override { return G_; }
    void update(const DeviatoricBatch& b, double dt) const override;

private:
    double G_;
};

/// Elastic-perfectly plastic: sigma_y = Y0.
class PerfectlyPlasticStrength final : public Strength {
public:
    PerfectlyPlasticStrength(double G, double Y0);
    std::string name() const override { return "perfectly_plastic"; }
    double shear_modulus() const override { return G_; }
    void update(const DeviatoricBatch& b, double dt) const override;

private:
    double G_, Y0_;
};

/// Johnson-Cook (Johnson & Cook 1983):
///   sigma_y = (A + B eps_p^n) (1 + C ln(eps_dot/eps_dot0)) (1 - T*^m),
///   T* = (T - Tr)/(Tm - Tr) clipped to [0, 1].
/// eps_dot is either the equivalent deviatoric strain rate sqrt(2/3 D':D') of the step (the
/// total rate, `plastic_rate = false`: smooth, the rate factor is fixed before the return) or
/// the plastic rate d eps_p / dt (`plastic_rate = true`: the viscoplastic form, the rate factor
/// is part of the return's unknown); below eps_dot0 the rate factor is 1.
struct JohnsonCookParams {
    double G = 0.0;            ///< shear modulus, Pa
    double A = 0.0;            ///< Pa
    double B = 0.0;            ///< Pa
    double n = 1.0;            ///< -
    double C = 0.0;            ///< -
    double m = 1.0;            ///< -
    double Tm = 0.0;           ///< melting temperature, K
    double Tr = 293.0;         ///< reference (room) temperature, K
    double eps_dot0 = 1.0;     ///< reference strain rate, 1/s
    bool plastic_rate = false; ///< rate factor from the plastic (true) or total (false) rate
};

class JohnsonCookStrength final : public Strength {
public:
    explicit JohnsonCookStrength(JohnsonCookParams p);
    std::string name() const override { return "johnson_cook"; }
    double shear_modulus() const override { return p_.G; }
    void update(const DeviatoricBatch& b, double dt) const override;
    /// memo[0], memo[1]: eps_p and eps_p^n; memo[2], memo[3]: T and 1 - T*^m (the two pow()
    /// calls that elastic elements would otherwise repeat every step).
    int memo_arrays() const override { return 4; }
    /// The flow stress, Pa.
    double flow_stress(double eps_p, double eps_dot, double T) const;

    const JohnsonCookParams& params() const { return p_; }

private:
    void update_plastic_rate(const DeviatoricBatch& b, double dt) const;
    void update_block(const DeviatoricBatch& b, double dt, std::size_t i0, std::size_t i1) const;
    JohnsonCookParams p_;
};

} // namespace r3d::physics
