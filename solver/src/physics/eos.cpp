#include "r3d/physics/eos.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace r3d::physics {

LinearEos::LinearEos(LinearEosParams p) : p_(p) {
    if (!(p_.rho0 > 0.0) || !(p_.K > 0.0))
        throw std::invalid_argument(
            fmt::format("linear EOS: rho0 and K must be > 0, got {} and {}", p_.rho0, p_.K));
}

void LinearEos::evaluate(std::span<const double> rho, std::span<const double> /*e*/,
                         std::span<double> p, std::span<double> c) const {
    const double K = p_.K, inv_rho0 = 1.0 / p_.rho0;
    for (std::size_t i = 0; i < rho.size(); ++i) {
        p[i] = K * std::log(rho[i] * inv_rho0);
        c[i] = std::sqrt(K / rho[i]);
    }
}

bool LinearEos::evaluate_affine(std::span<const double> rho, std::span<const double> /*e*/,
                                std::span<double> p, std::span<double> dpde, std::span<double> c2,
                                std::span<double> dc2de) const {
    const double K = p_.K, inv_rho0 = 1.0 / p_.rho0;
    for (std::size_t i = 0; i < rho.size(); ++i) {
        p[i] = K * std::log(rho[i] * inv_rho0);
        dpde[i] = 0.0;
        c2[i] = K / rho[i];
        dc2de[i] = 0.0;
    }
    return true;
}

void LinearEos::sound_speed_from_c2(std::span<const double> c2, std::span<double> c) const {
    for (std::size_t i = 0; i < c2.size(); ++i)
        c[i] = std::sqrt(c2[i]);
}

namespace {
/// The Steinberg Mie-Grueneisen constants and P(mu, E) with dP/dmu at constant E (E = rho0 e,
/// J/m^3 of initial volume), shared by evaluate and evaluate_affine: two divisions, 1/(1 + mu)
/// and 1/D.
struct SteinbergConstants {
    explicit SteinbergConstants(const MieGruneisenParams& p)
        : rho0(p.rho0), K0(p.rho0 * p.C0 * p.C0), inv_rho0(1.0 / p.rho0), S1m(p.S1 - 1.0), S2(p.S2),
          S3(p.S3), g0(p.gamma0), b(p.b) {}
    double rho0, K0, inv_rho0, S1m, S2, S3, g0, b;
};

inline void steinberg_p(const SteinbergConstants& k, double mu, double E, double& P,
                        double& dPdmu) {
    const double K0 = k.K0, S1m = k.S1m, S2 = k.S2, S3 = k.S3, g0 = k.g0, b = k.b;
    if (mu > 0.0) {
        const double m1 = mu + 1.0, inv_m1 = 1.0 / m1;
        const double N = 1.0 + (1.0 - 0.5 * g0) * mu - 0.5 * b * mu * mu;
        const double dN = (1.0 - 0.5 * g0) - b * mu;
        const double Dn =
            1.0 - S1m * mu - S2 * mu * mu * inv_m1 - S3 * mu * mu * mu * (inv_m1 * inv_m1);
        const double dDn = -S1m - S2 * mu * (mu + 2.0) * (inv_m1 * inv_m1) -
                           S3 * mu * mu * (mu + 3.0) * (inv_m1 * inv_m1 * inv_m1);
        const double inv_D = 1.0 / Dn, inv_D2 = inv_D * inv_D;
        P = K0 * mu * N * inv_D2 + (g0 + b * mu) * E;
        dPdmu = K0 * ((N + mu * dN) * inv_D2 - 2.0 * mu * N * dDn * inv_D2 * inv_D) + b * E;
    } else {
        P = K0 * mu + (g0 + b * mu) * E;
        dPdmu = K0 + b * E;
    }
}
} // namespace

MieGruneisenEos::MieGruneisenEos(MieGruneisenParams p) : p_(p) {
    if (!(p_.rho0 > 0.0) || !(p_.C0 > 0.0))
        throw std::invalid_argument(fmt::format(
            "mie_gruneisen EOS: rho0 and C0 must be > 0, got {} and {}", p_.rho0, p_.C0));
}

void MieGruneisenEos::evaluate(std::span<const double> rho, std::span<const double> e,
                               std::span<double> p, std::span<double> c) const {
    const SteinbergConstants k(p_);
    const double rho0 = k.rho0, inv_rho0 = k.inv_rho0, g0 = k.g0, b = k.b;
    const double c2_floor = 1e-6 * p_.C0 * p_.C0;
    for (std::size_t i = 0; i < rho.size(); ++i) {
        // Three divisions per element (1/rho, 1/(1 + mu), 1/D), the rest by multiplication.
        const double inv_rho = 1.0 / rho[i];
        const double mu = (rho[i] - rho0) * inv_rho0; // exact rho - rho0 (Sterbenz), mu(rho0) = 0
        const double E = rho0 * e[i];                 // J/m^3 of initial volume
        double P = 0.0, dPdmu = 0.0;                  // dP/dmu at constant E
        steinberg_p(k, mu, E, P, dPdmu);
        p[i] = P;
        // c^2 = dP/drho|_e + (P/rho^2) dP/de|_rho, with dmu/drho = 1/rho0, dP/de = rho0 (g0 + b
        // mu).
        const double c2 = dPdmu * inv_rho0 + P * (inv_rho * inv_rho) * rho0 * (g0 + b * mu);
        // Far in tension c^2 can drop below zero; a small positive floor keeps the time step and
        // the viscosity defined (the shear part of c_L is added by the caller).
        c[i] = std::sqrt(std::max(c2, c2_floor));
    }
}

bool MieGruneisenEos::evaluate_affine(std::span<const double> rho, std::span<const double> e,
                                      std::span<double> p, std::span<double> dpde,
                                      std::span<double> c2, std::span<double> dc2de) const {
    // evaluate's arithmetic, with the slopes: P = P_c(mu) + (g0 + b mu) rho0 e, and
    // c^2 = dP/dmu / rho0 + P G / rho^2 with G = dP/de = rho0 (g0 + b mu), dP/dmu affine in e
    // with slope b rho0: dc^2/de = b + G^2 / rho^2.
    const SteinbergConstants k(p_);
    const double rho0 = k.rho0, inv_rho0 = k.inv_rho0, g0 = k.g0, b = k.b;
    // Raw pointers and `omp simd` (the outputs do not overlap the inputs): the loop vectorises,
    // with both branches of steinberg_p computed and selected (the same bits as the branch).
    const double *const rr = rho.data(), *const ee = e.data();
    double *const pp = p.data(), *const gg = dpde.data(), *const cc = c2.data(),
                  *const dd = dc2de.data();
    const std::size_t n = rho.size();
#pragma omp simd
    for (std::size_t i = 0; i < n; ++i) {
        const double inv_rho = 1.0 / rr[i];
        const double mu = (rr[i] - rho0) * inv_rho0; // exact rho - rho0 (Sterbenz), mu(rho0) = 0
        const double E = rho0 * ee[i];
        double P = 0.0, dPdmu = 0.0;
        steinberg_p(k, mu, E, P, dPdmu);
        const double G = rho0 * (g0 + b * mu), ir2 = inv_rho * inv_rho;
        pp[i] = P;
        gg[i] = G;
        cc[i] = dPdmu * inv_rho0 + P * ir2 * G;
        dd[i] = b + G * G * ir2;
    }
    return true;
}

void MieGruneisenEos::sound_speed_from_c2(std::span<const double> c2, std::span<double> c) const {
    const double floor = 1e-6 * p_.C0 * p_.C0;
    for (std::size_t i = 0; i < c2.size(); ++i)
        c[i] = std::sqrt(std::max(c2[i], floor));
}

} // namespace r3d::physics
