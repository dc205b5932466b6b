#include "axisym.hpp"

#include "r3d/common/yaml.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace r3d::axisym {

namespace {

constexpr double kGauss = 0.57735026918962576; // 1/sqrt(3)
constexpr std::array<double, 4> kXi = {-1.0, 1.0, 1.0, -1.0};
constexpr std::array<double, 4> kEta = {-1.0, -1.0, 1.0, 1.0};

/// Shape functions, their physical derivatives, r and det J at one Gauss point.
struct Point {
    std::array<double, 4> N{}, dNdr{}, dNdz{};
    double r = 0.0, detJ = 0.0;
};

Point gauss_point(const Quad& x, int g) {
    const double xi = kXi[g] * kGauss, eta = kEta[g] * kGauss;
    Point p;
    std::array<double, 4> dxi{}, deta{};
    double r_xi = 0.0, r_eta = 0.0, z_xi = 0.0, z_eta = 0.0;
    for (int a = 0; a < 4; ++a) {
        p.N[a] = 0.25 * (1.0 + kXi[a] * xi) * (1.0 + kEta[a] * eta);
        dxi[a] = 0.25 * kXi[a] * (1.0 + kEta[a] * eta);
        deta[a] = 0.25 * kEta[a] * (1.0 + kXi[a] * xi);
        p.r += p.N[a] * x[a][0];
        r_xi += dxi[a] * x[a][0];
        r_eta += deta[a] * x[a][0];
        z_xi += dxi[a] * x[a][1];
        z_eta += deta[a] * x[a][1];
    }
    p.detJ = r_xi * z_eta - r_eta * z_xi;
    const double inv = 1.0 / p.detJ;
    for (int a = 0; a < 4; ++a) {
        p.dNdr[a] = (z_eta * dxi[a] - z_xi * deta[a]) * inv;
        p.dNdz[a] = (-r_eta * dxi[a] + r_xi * deta[a]) * inv;
    }
    return p;
}

double ddot(const std::array<double, 4>& a, const std::array<double, 4>& b) {
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + 2.0 * a[3] * b[3];
}

double quad_area(const Quad& x) {
    const double d1r = x[2][0] - x[0][0], d1z = x[2][1] - x[0][1];
    const double d2r = x[3][0] - x[1][0], d2z = x[3][1] - x[1][1];
    return 0.5 * (d1r * d2z - d1z * d2r);
}

double max_diagonal(const Quad& x) {
    const double d1 = std::hypot(x[2][0] - x[0][0], x[2][1] - x[0][1]);
    const double d2 = std::hypot(x[3][0] - x[1][0], x[3][1] - x[1][1]);
    return std::max(d1, d2);
}

} // namespace

double volume_per_radian(const Quad& x) {
    // Two triangles (0, 1, 2) and (0, 2, 3): the integral of r over a triangle is its area times
    // the mean of its vertices' r.
    auto tri = [](const std::array<double, 2>& a, const std::array<double, 2>& b,
                  const std::array<double, 2>& c) {
        const double area = 0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1]));
        return area * (a[0] + b[0] + c[0]) / 3.0;
    };
    return tri(x[0], x[1], x[2]) + tri(x[0], x[2], x[3]);
}

namespace {
/// f_a = -integral of B_a^T sigma r dA over the quad's Gauss points (run() passes the points it
/// keeps; internal_forces computes them).
std::array<std::array<double, 2>, 4> forces_at(const std::array<Point, 4>& pts,
                                               const std::array<std::array<double, 4>, 4>& s) {
    std::array<std::array<double, 2>, 4> f{};
    for (int g = 0; g < 4; ++g) {
        const Point& p = pts[g];
        const auto& sg = s[g];
        for (int a = 0; a < 4; ++a) {
            f[a][0] -= p.detJ * (p.r * (p.dNdr[a] * sg[0] + p.dNdz[a] * sg[3]) + p.N[a] * sg[2]);
            f[a][1] -= p.detJ * p.r * (p.dNdr[a] * sg[3] + p.dNdz[a] * sg[1]);
        }
    }
    return f;
}

/// The rate of deformation (rr, zz, tt, rz) and the spin at one Gauss point.
void rates_at(const Point& p, const std::array<std::array<double, 2>, 4>& v,
              std::array<double, 4>& D, double& w) {
    double Lrr = 0.0, Lrz = 0.0, Lzr = 0.0, Lzz = 0.0, vr = 0.0;
    for (int a = 0; a < 4; ++a) {
        Lrr += v[a][0] * p.dNdr[a];
        Lrz += v[a][0] * p.dNdz[a];
        Lzr += v[a][1] * p.dNdr[a];
        Lzz += v[a][1] * p.dNdz[a];
        vr += v[a][0] * p.N[a];
    }
    D = {Lrr, Lzz, vr / p.r, 0.5 * (Lrz + Lzr)};
    w = 0.5 * (Lrz - Lzr);
}
} // namespace

std::array<std::array<double, 2>, 4>
internal_forces(const Quad& x, const std::array<std::array<double, 4>, 4>& s) {
    std::array<Point, 4> pts;
    for (int g = 0; g < 4; ++g)
        pts[g] = gauss_point(x, g);
    return forces_at(pts, s);
}

void rates(const Quad& x, const std::array<std::array<double, 2>, 4>& v,
           std::array<std::array<double, 4>, 4>& D, std::array<double, 4>& w) {
    for (int g = 0; g < 4; ++g)
        rates_at(gauss_point(x, g), v, D[g], w[g]);
}

namespace {
/// The flow stress and its slope dY/d(ep) at frozen rate and temperature (the slope is +inf at
/// ep = 0 when n < 1).
double flow_stress_slope(const Material& m, double ep, double rate, double T, double& slope) {
    const double rstar = rate / m.eps_dot0;
    const double rate_f = (m.C > 0.0 && rstar > 1.0) ? 1.0 + m.C * std::log(rstar) : 1.0;
    const double Tstar = std::clamp((T - m.Tr) / (m.Tm - m.Tr), 0.0, 1.0);
    const double therm = Tstar > 0.0 ? 1.0 - std::pow(Tstar, m.m) : 1.0;
    double hard = 0.0, dhard = 0.0;
    if (m.n == 1.0) {
        hard = m.A + m.B * ep;
        dhard = m.B;
    } else {
        const double pw = ep > 0.0 ? std::pow(ep, m.n) : 0.0;
        hard = m.A + m.B * pw;
        dhard = ep > 0.0 ? m.B * m.n * pw / ep : std::numeric_limits<double>::infinity();
    }
    slope = dhard * rate_f * therm;
    return hard * rate_f * therm;
}
} // namespace

double flow_stress(const Material& m, double ep, double rate, double T) {
    double slope = 0.0;
    return flow_stress_slope(m, ep, rate, T, slope);
}

double radial_return(const Material& m, std::array<double, 4>& s, double ep, double rate,
                     double T) {
    const double q = std::sqrt(1.5 * ddot(s, s));
    double slope = 0.0;
    const double Y0 = flow_stress_slope(m, ep, rate, T, slope);
    if (q <= Y0)
        return 0.0;
    // g(d) = q - 3 G d - Y(ep + d) falls monotonically from g(0) > 0 to g(q / 3G) <= 0: Newton
    // kept inside the bracket (bisection when it would leave it), to |g| <= 1e-12 q. For
    // linear hardening the first step is the closed form.
    const double G3 = 3.0 * m.G;
    double lo = 0.0, hi = q / G3;
    double d = std::isfinite(slope) ? (q - Y0) / (G3 + slope) : 0.5 * hi;
    for (int it = 0; it < 200; ++it) {
        const double Y = flow_stress_slope(m, ep + d, rate, T, slope);
        const double gd = q - G3 * d - Y;
        if (std::fabs(gd) <= 1e-12 * q)
            break;
        if (gd > 0.0)
            lo = d;
        else
            hi = d;
        double next = std::isfinite(slope) ? d + gd / (G3 + slope) : 0.5 * (lo + hi);
        if (!(next > lo && next < hi))
            next = 0.5 * (lo + hi);
        if (hi - lo <= 1e-15 * hi)
            break;
        d = next;
    }
    const double scale = 1.0 - G3 * d / q;
    for (double& c : s)
        c *= scale;
    return d;
}

void eos(const Material& m, double rho, double e, double& p, double& c2) {
    if (!m.mie_gruneisen) {
        p = m.K * std::log(rho / m.rho0);
        c2 = m.K / rho;
        return;
    }
    // Steinberg's Mie-Grueneisen form with Us = C0 + S1 up: mu = rho/rho0 - 1, E = rho0 e.
    const double mu = rho / m.rho0 - 1.0, E = m.rho0 * e, K0 = m.rho0 * m.C0 * m.C0;
    const double gam = m.gamma0 + m.b * mu;
    double dPdmu = 0.0;
    if (mu > 0.0) {
        const double N = 1.0 + (1.0 - 0.5 * m.gamma0) * mu - 0.5 * m.b * mu * mu;
        const double dN = (1.0 - 0.5 * m.gamma0) - m.b * mu;
        const double Dn = 1.0 - (m.S1 - 1.0) * mu, dDn = -(m.S1 - 1.0);
        p = K0 * mu * N / (Dn * Dn) + gam * E;
        dPdmu = K0 * ((N + mu * dN) / (Dn * Dn) - 2.0 * mu * N * dDn / (Dn * Dn * Dn)) + m.b * E;
    } else {
        p = K0 * mu + gam * E;
        dPdmu = K0 + m.b * E;
    }
    // c^2 = dP/drho at constant e + (P / rho^2) dP/de at constant rho.
    c2 = std::max(dPdmu / m.rho0 + p / (rho * rho) * m.rho0 * gam, 1e-6 * m.C0 * m.C0);
}

namespace {
/// The multiplicative (hyperelastic) J2 update at one Gauss point (Simo 1992's algorithm in
/// principal logarithmic strains): the step's deformation gradient f = dx_{n+1}/dx_n from the
/// nodal positions at t (`go`, the Gauss point at t) and t + dt, b_e trial = f b_e f^T, its
/// principal stretches, the Kirchhoff deviator 2G dev(ln V_e) returned to the flow surface, b_e
/// rebuilt, and the Cauchy deviator tau_dev / J into s (J = V / V0 of the element: the volume
/// and the pressure stay the element's, as in the hypoelastic update). Adds the step's
/// deviatoric work (the mean of the old and new deviators on the rate Dd) to dev_work and
/// returns the plastic strain increment.
double hyperelastic_update(const Material& m, const Point& go, const std::array<int, 4>& c,
                           const std::vector<double>& r, const std::vector<double>& z,
                           const std::vector<double>& rn, const std::vector<double>& zn,
                           std::array<double, 4>& b, std::array<double, 4>& s, double ep,
                           double rate, double T, double J, double& dev_work, double dt,
                           const std::array<double, 4>& Dd, double weight) {
    double urr = 0.0, urz = 0.0, uzr = 0.0, uzz = 0.0, ur = 0.0;
    for (int a = 0; a < 4; ++a) {
        const double dr = rn[c[a]] - r[c[a]], dz = zn[c[a]] - z[c[a]];
        urr += dr * go.dNdr[a];
        urz += dr * go.dNdz[a];
        uzr += dz * go.dNdr[a];
        uzz += dz * go.dNdz[a];
        ur += dr * go.N[a];
    }
    const double f11 = 1.0 + urr, f12 = urz, f21 = uzr, f22 = 1.0 + uzz, ftt = 1.0 + ur / go.r;
    const double t11 = f11 * b[0] + f12 * b[3], t12 = f11 * b[3] + f12 * b[1];
    const double t21 = f21 * b[0] + f22 * b[3], t22 = f21 * b[3] + f22 * b[1];
    const double Brr = t11 * f11 + t12 * f12, Brz = t11 * f21 + t12 * f22;
    const double Bzz = t21 * f21 + t22 * f22, Btt = ftt * ftt * b[2];
    const double mean = 0.5 * (Brr + Bzz), half = 0.5 * (Brr - Bzz);
    const double d = std::sqrt(half * half + Brz * Brz);
    const double l1 = mean + d, l2 = mean - d;
    const double phi = 0.5 * std::atan2(2.0 * Brz, Brr - Bzz);
    const double cp = std::cos(phi), sp = std::sin(phi);
    const std::array<double, 3> eps = {0.5 * std::log(l1), 0.5 * std::log(l2), 0.5 * std::log(Btt)};
    const double ev3 = (eps[0] + eps[1] + eps[2]) / 3.0;
    std::array<double, 4> tau = {2.0 * m.G * (eps[0] - ev3), 2.0 * m.G * (eps[1] - ev3),
                                 2.0 * m.G * (eps[2] - ev3), 0.0};
    const double dep = radial_return(m, tau, ep, rate, T);
    const std::array<double, 3> lam = {std::exp(2.0 * (tau[0] / (2.0 * m.G) + ev3)),
                                       std::exp(2.0 * (tau[1] / (2.0 * m.G) + ev3)),
                                       std::exp(2.0 * (tau[2] / (2.0 * m.G) + ev3))};
    b = {cp * cp * lam[0] + sp * sp * lam[1], sp * sp * lam[0] + cp * cp * lam[1], lam[2],
         cp * sp * (lam[0] - lam[1])};
    const std::array<double, 4> snew = {(cp * cp * tau[0] + sp * sp * tau[1]) / J,
                                        (sp * sp * tau[0] + cp * cp * tau[1]) / J, tau[2] / J,
                                        cp * sp * (tau[0] - tau[1]) / J};
    std::array<double, 4> savg;
    for (int k = 0; k < 4; ++k)
        savg[k] = 0.5 * (s[k] + snew[k]);
    dev_work += ddot(savg, Dd) * dt * weight;
    s = snew;
    return dep;
}

/// The `strength:` block (Johnson-Cook; linear hardening is n = 1, C = 0) into m.
void read_strength(const r3d::yaml::Node& st, Material& m) {
    using r3d::yaml::Range;
    st.expect_keys({"G", "A", "B", "n", "C", "eps_dot0", "m", "Tm", "Tr"});
    m.G = st.number("G", Range::positive());
    m.A = st.number("A", Range::positive());
    m.B = st.number_or("B", 0.0, Range::non_negative());
    m.n = st.number_or("n", 1.0, Range::positive());
    m.C = st.number_or("C", 0.0, Range::non_negative());
    m.eps_dot0 = st.number_or("eps_dot0", 1.0, Range::positive());
    m.m = st.number_or("m", 1.0, Range::positive());
    m.Tr = st.number_or("Tr", 293.0, Range::positive());
    m.Tm = st.number_or("Tm", 1356.0, Range::greater_than(m.Tr));
}
} // namespace

Scene read_scene(const std::string& path) {
    using r3d::yaml::Range;
    const auto root = r3d::yaml::Node::load_file(path);
    root.expect_keys(
        {"bar", "plate", "end_time", "courant", "viscosity", "kinematics", "material"});
    Scene s;
    s.file = path;
    if (root.has("plate") == root.has("bar"))
        root.fail("give exactly one of 'bar' (axisymmetric) and 'plate' (uniaxial strain)");
    if (root.has("plate")) {
        const auto plate = root["plate"];
        plate.expect_keys({"L0", "velocity", "cells"});
        s.uniaxial = true;
        s.L0 = plate.number("L0", Range::positive());
        s.velocity = plate.number("velocity", Range::positive());
        s.cells_axial = static_cast<int>(plate.integer("cells", Range::closed(1, 10000000)));
    } else {
        const auto bar = root["bar"];
        bar.expect_keys({"R0", "L0", "velocity", "cells_radial", "cells_axial"});
        s.R0 = bar.number("R0", Range::positive());
        s.L0 = bar.number("L0", Range::positive());
        s.velocity = bar.number("velocity", Range::positive());
        s.cells_radial = static_cast<int>(bar.integer("cells_radial", Range::closed(1, 4096)));
        s.cells_axial = static_cast<int>(bar.integer_or("cells_axial", 0, Range::closed(0, 65536)));
        if (s.cells_axial == 0)
            s.cells_axial =
                std::max(1, static_cast<int>(std::lround(s.L0 / s.R0 * s.cells_radial)));
    }
    s.end_time = root.number("end_time", Range::positive());
    s.hyperelastic = root.choice_or("kinematics", "hypoelastic", {"hypoelastic", "hyperelastic"}) ==
                     "hyperelastic";
    s.courant = root.number_or("courant", 0.5, {0.0, 1.0, true, false});
    if (auto v = root.optional("viscosity")) {
        v->expect_keys({"linear", "quadratic"});
        s.q_linear = v->number_or("linear", s.q_linear, Range::non_negative());
        s.q_quadratic = v->number_or("quadratic", s.q_quadratic, Range::non_negative());
    }
    const auto mat = root["material"];
    mat.expect_keys({"rho0", "eos", "strength", "cv", "T0", "taylor_quinney"});
    Material& m = s.material;
    m.rho0 = mat.number("rho0", Range::positive());
    const auto e = mat["eos"];
    const std::string type = e.choice("type", {"linear", "mie_gruneisen"});
    if (type == "linear") {
        e.expect_keys({"type", "K"});
        m.K = e.number("K", Range::positive());
    } else {
        e.expect_keys({"type", "C0", "S1", "gamma0", "b"});
        m.mie_gruneisen = true;
        m.C0 = e.number("C0", Range::positive());
        m.S1 = e.number("S1", Range::non_negative());
        m.gamma0 = e.number("gamma0", Range::non_negative());
        m.b = e.number_or("b", 0.0, Range::non_negative());
    }
    if (!mat.has("strength")) {
        if (!s.uniaxial)
            mat.fail("missing required field 'strength' (only a plate may be strength-free)");
        m.hydro = true; // no deviatoric stress
    } else {
        read_strength(mat["strength"], m);
    }
    m.cv = mat.number_or("cv", 0.0, Range::non_negative());
    m.T0 = mat.number_or("T0", m.Tr, Range::positive());
    m.taylor_quinney = mat.number_or("taylor_quinney", 0.9, Range::closed(0.0, 1.0));
    return s;
}

namespace {
/// The plate in uniaxial strain (README.md, "Plate"): a column of cells along z on the rigid
/// wall z = 0, free at z = L0, moving at -velocity; the axial stress s_zz - p - q, with s from
/// the same update and return as the bar's (the lateral deviators -s_zz / 2).
Result run_uniaxial(const Scene& sc, const std::function<void(long, double, double)>& progress) {
    const Material& m = sc.material;
    const int n = sc.cells_axial, nn = n + 1;
    std::vector<double> z(nn), v(nn, -sc.velocity), mass(nn, 0.0);
    for (int j = 0; j < nn; ++j)
        z[j] = sc.L0 * j / n;
    const double m_cell = m.rho0 * sc.L0 / n;
    std::vector<double> len(n, sc.L0 / n), p(n, 0.0), q(n, 0.0), e(n, 0.0), c2(n), ep(n, 0.0),
        T(n, m.T0);
    std::vector<std::array<double, 4>> s(n, {0.0, 0.0, 0.0, 0.0}); // (lateral, axial, lateral, 0)
    for (int j = 0; j < n; ++j) {
        mass[j] += 0.5 * m_cell;
        mass[j + 1] += 0.5 * m_cell;
        double p0 = 0.0;
        eos(m, m.rho0, 0.0, p0, c2[j]);
    }
    Result res;
    res.elements = n;
    res.nodes = nn;
    v[0] = 0.0; // the node on the wall (the mirror plane of a symmetric impact) stays
    for (int j = 0; j < nn; ++j)
        res.kinetic0 += 0.5 * mass[j] * sc.velocity * sc.velocity;
    double t = 0.0, dt_prev = 0.0;
    res.dt_min = std::numeric_limits<double>::infinity();
    std::vector<double> f(nn);
    const double G = m.hydro ? 0.0 : m.G;
    while (t < sc.end_time * (1.0 - 1e-12)) {
        double dt = std::numeric_limits<double>::infinity();
        for (int j = 0; j < n; ++j) {
            const double rho = m_cell / len[j];
            const double cL = std::sqrt(c2[j] + 4.0 / 3.0 * G / rho);
            const double a = q[j] > 0.0 ? q[j] / (rho * cL) : 0.0;
            const double dtj = sc.courant * len[j] / (std::sqrt(cL * cL + a * a) + a);
            if (dtj < dt) {
                dt = dtj;
                res.dt_element = j;
            }
        }
        if (res.cycles == 0)
            res.dt_first = dt;
        res.dt_min = std::min(res.dt_min, dt);
        dt = std::min(dt, sc.end_time - t);
        for (int j = 0; j < nn; ++j) {
            const double above = j < n ? s[j][1] - p[j] - q[j] : 0.0;
            const double below = j > 0 ? s[j - 1][1] - p[j - 1] - q[j - 1] : 0.0;
            f[j] = above - below;
        }
        const double dtv = res.cycles == 0 ? 0.5 * dt : 0.5 * (dt_prev + dt);
        for (int j = 1; j < nn; ++j)
            v[j] += dtv * f[j] / mass[j];
        for (int j = 0; j < nn; ++j)
            z[j] += dt * v[j];
        for (int j = 0; j < n; ++j) {
            const double ln = z[j + 1] - z[j];
            if (!(ln > 0.0) || !std::isfinite(ln))
                throw std::runtime_error(fmt::format(
                    "{}: cell {} inverted (length {:.3e} m) at z = {:.4e} m, t = {:.4e} s", sc.file,
                    j, ln, z[j], t + dt));
            const double dV = ln - len[j], lh = 0.5 * (ln + len[j]);
            const double Dz = (v[j + 1] - v[j]) / lh, rho_n = m_cell / ln;
            double dev_work = 0.0;
            if (G > 0.0) {
                const std::array<double, 4> Dd = {-Dz / 3.0, 2.0 * Dz / 3.0, -Dz / 3.0, 0.0};
                std::array<double, 4> st = s[j];
                for (int k = 0; k < 4; ++k)
                    st[k] += 2.0 * G * Dd[k] * dt;
                const double rate = std::sqrt(2.0 / 3.0 * ddot(Dd, Dd));
                const double dep = radial_return(m, st, ep[j], rate, T[j]);
                if (dep > 0.0) {
                    const double Y = std::sqrt(1.5 * ddot(st, st));
                    res.plastic_work += Y * dep * lh;
                    if (m.cv > 0.0)
                        T[j] += m.taylor_quinney * Y * dep / (rho_n * m.cv);
                    ep[j] += dep;
                    res.max_eps_p = std::max(res.max_eps_p, ep[j]);
                }
                for (int k = 0; k < 4; ++k)
                    dev_work += 0.5 * (s[j][k] + st[k]) * Dd[k] * (k == 3 ? 2.0 : 1.0);
                dev_work *= dt * lh;
                s[j] = st;
            }
            const double qn =
                Dz < 0.0 ? rho_n * ln *
                               (sc.q_quadratic * ln * Dz * Dz - sc.q_linear * std::sqrt(c2[j]) * Dz)
                         : 0.0;
            double pn = 0.0, c2n = 0.0;
            eos(m, rho_n, e[j] + (dev_work - (p[j] + 0.5 * (q[j] + qn)) * dV) / m_cell, pn, c2n);
            e[j] += (dev_work - (0.5 * (p[j] + pn + q[j] + qn)) * dV) / m_cell;
            eos(m, rho_n, e[j], pn, c2n);
            if (!std::isfinite(pn))
                throw std::runtime_error(fmt::format(
                    "{}: cell {} pressure {} (non-finite) at z = {:.4e} m, t = {:.4e} s", sc.file,
                    j, pn, z[j], t + dt));
            len[j] = ln;
            p[j] = pn;
            q[j] = qn;
            c2[j] = c2n;
        }
        t += dt;
        dt_prev = dt;
        ++res.cycles;
        if (progress && res.cycles % 10000 == 0)
            progress(res.cycles, t, dt);
    }
    res.time = t;
    for (int j = 0; j < nn; ++j)
        res.kinetic += 0.5 * mass[j] * v[j] * v[j];
    for (int j = 0; j < n; ++j)
        res.internal += m_cell * e[j];
    res.length = z[n] - z[0];
    res.velocity_z = 0.0;
    for (int j = 0; j < nn; ++j)
        res.velocity_z += mass[j] * v[j] / (m.rho0 * sc.L0);
    res.final_nodes.resize(nn);
    res.node_velocity.resize(nn);
    for (int j = 0; j < nn; ++j) {
        res.final_nodes[j] = {0.0, z[j]};
        res.node_velocity[j] = {0.0, v[j]};
    }
    res.cells.resize(n);
    for (int j = 0; j < n; ++j)
        res.cells[j] = {sc.L0 * (j + 0.5) / n, 0.5 * (z[j] + z[j + 1]), p[j],
                        s[j][1] - p[j] - q[j]};
    return res;
}
} // namespace

Result run(const Scene& sc, const std::function<void(long, double, double)>& progress) {
    if (sc.uniaxial)
        return run_uniaxial(sc, progress);
    const Material& m = sc.material;
    const int nr = sc.cells_radial, nz = sc.cells_axial;
    const int nnr = nr + 1, nnz = nz + 1;
    const int nn = nnr * nnz, ne = nr * nz;
    auto node = [nnr](int i, int j) { return j * nnr + i; };

    std::vector<double> r(nn), z(nn), vr(nn, 0.0), vz(nn, -sc.velocity), mass(nn, 0.0);
    for (int j = 0; j < nnz; ++j)
        for (int i = 0; i < nnr; ++i) {
            r[node(i, j)] = sc.R0 * i / nr;
            z[node(i, j)] = sc.L0 * j / nz;
        }
    std::vector<std::array<int, 4>> conn(ne);
    for (int j = 0; j < nz; ++j)
        for (int i = 0; i < nr; ++i)
            conn[j * nr + i] = {node(i, j), node(i + 1, j), node(i + 1, j + 1), node(i, j + 1)};

    auto quad = [&](int e, const std::vector<double>& rr, const std::vector<double>& zz) {
        Quad x;
        for (int a = 0; a < 4; ++a)
            x[a] = {rr[conn[e][a]], zz[conn[e][a]]};
        return x;
    };

    // Element and Gauss-point state.
    std::vector<double> V(ne), me(ne), p(ne, 0.0), q(ne, 0.0), e_int(ne, 0.0), c2(ne, 0.0);
    std::vector<std::array<std::array<double, 4>, 4>> s(ne); // deviator per Gauss point
    std::vector<std::array<double, 4>> ep(ne), T(ne);
    // The elastic left Cauchy-Green tensor (rr, zz, tt, rz) per Gauss point (hyperelastic only).
    std::vector<std::array<std::array<double, 4>, 4>> be(sc.hyperelastic ? ne : 0);
    for (auto& b : be)
        for (auto& bg : b)
            bg = {1.0, 1.0, 1.0, 0.0};
    for (int e = 0; e < ne; ++e) {
        const Quad x = quad(e, r, z);
        V[e] = volume_per_radian(x);
        me[e] = m.rho0 * V[e];
        for (int g = 0; g < 4; ++g) {
            const Point gp = gauss_point(x, g);
            for (int a = 0; a < 4; ++a)
                mass[conn[e][a]] += m.rho0 * gp.N[a] * gp.r * gp.detJ;
            s[e][g] = {0.0, 0.0, 0.0, 0.0};
            ep[e][g] = 0.0;
            T[e][g] = m.T0;
        }
        double pe = 0.0;
        eos(m, m.rho0, 0.0, pe, c2[e]);
        p[e] = pe;
    }

    Result res;
    res.elements = ne;
    res.dt_element = -1;
    res.nodes = nn;
    constexpr double two_pi = 2.0 * 3.14159265358979323846;
    for (int a = 0; a < nn; ++a)
        res.kinetic0 += 0.5 * mass[a] * (vr[a] * vr[a] + vz[a] * vz[a]);

    auto time_step = [&]() {
        double dt = std::numeric_limits<double>::infinity();
        for (int e = 0; e < ne; ++e) {
            const Quad x = quad(e, r, z);
            const double ell = quad_area(x) / max_diagonal(x);
            const double rho = me[e] / V[e];
            const double cL = std::sqrt(c2[e] + 4.0 / 3.0 * m.G / rho);
            // q = rho ell (c_q ell |theta| + c_l cL) |theta| acts as a damping; the step keeps
            // the damped oscillator's limit.
            const double a = q[e] > 0.0 ? q[e] / (rho * cL) : 0.0;
            const double dte = sc.courant * ell / (std::sqrt(cL * cL + a * a) + a);
            if (dte < dt) {
                dt = dte;
                res.dt_element = e;
            }
        }
        return dt;
    };

    // Each node's elements and its corner index in them, for gathering the forces.
    std::vector<std::vector<std::pair<int, int>>> incident(nn);
    for (int e = 0; e < ne; ++e)
        for (int a = 0; a < 4; ++a)
            incident[conn[e][a]].push_back({e, a});
    // The Gauss points of the current configuration, kept from the stress update of the step
    // before (where they are checked for inversion).
    std::vector<std::array<Point, 4>> gpts(ne);
    for (int e = 0; e < ne; ++e) {
        const Quad x = quad(e, r, z);
        for (int g = 0; g < 4; ++g)
            gpts[e][g] = gauss_point(x, g);
    }
    std::vector<std::array<std::array<double, 2>, 4>> fe(ne);
    std::vector<double> rh(nn), zh(nn), rn(nn), zn(nn);
    std::vector<double> plastic(ne, 0.0), eps_max(ne, 0.0);
    std::vector<int> bad(ne, 0);
    std::vector<double> bad_det(ne, 0.0);
    double t = 0.0, dt_prev = 0.0;
    res.dt_min = std::numeric_limits<double>::infinity();
    const double beta = m.taylor_quinney;
    while (t < sc.end_time * (1.0 - 1e-12)) {
        double dt = time_step();
        if (!(dt > 0.0) || !std::isfinite(dt))
            throw std::runtime_error(fmt::format("{}: time step {} at t = {} s", sc.file, dt, t));
        if (res.cycles == 0)
            res.dt_first = dt;
        res.dt_min = std::min(res.dt_min, dt);
        dt = std::min(dt, sc.end_time - t);

        // Nodal forces from the stresses at t (f_a = -integral of B_a^T sigma r dA).
#pragma omp parallel for schedule(static)
        for (int e = 0; e < ne; ++e) {
            const double pq = p[e] + q[e];
            std::array<std::array<double, 4>, 4> sigma;
            for (int g = 0; g < 4; ++g) {
                const auto& sg = s[e][g];
                sigma[g] = {sg[0] - pq, sg[1] - pq, sg[2] - pq, sg[3]};
            }
            fe[e] = forces_at(gpts[e], sigma);
        }
        // Velocities at t + dt/2, the axis and the wall.
        const double dtv = res.cycles == 0 ? 0.5 * dt : 0.5 * (dt_prev + dt);
        double wall = 0.0;
        int held = 0;
#pragma omp parallel for schedule(static) reduction(+ : wall) reduction(max : held)
        for (int a = 0; a < nn; ++a) {
            double fr = 0.0, fz = 0.0;
            for (const auto& [e, k] : incident[a]) {
                fr += fe[e][k][0];
                fz += fe[e][k][1];
            }
            const double vz_old = vz[a];
            vr[a] += dtv * fr / mass[a];
            vz[a] += dtv * fz / mass[a];
            if (a % nnr == 0)
                vr[a] = 0.0;
            if (z[a] + dt * vz[a] < 0.0) {
                // The wall's impulse m (land - vz) does the work impulse x the mean of the
                // velocities before and after the step: a node resting on it (both 0) does none,
                // a node landing at speed u gives up m u^2 / 2.
                const double land = -z[a] / dt;
                wall -= mass[a] * (land - vz[a]) * 0.5 * (vz_old + land);
                vz[a] = land;
                held = 1;
            }
            rh[a] = r[a] + 0.5 * dt * vr[a];
            zh[a] = z[a] + 0.5 * dt * vz[a];
            rn[a] = r[a] + dt * vr[a];
            zn[a] = z[a] + dt * vz[a];
        }
        res.wall_work += wall;
        if (held)
            res.contact_end = t + dt;
            // Stresses at t + dt: rates at the mid configuration, volumes at the new one.
#pragma omp parallel for schedule(static)
        for (int e = 0; e < ne; ++e) {
            const Quad xh = quad(e, rh, zh), xn = quad(e, rn, zn);
            std::array<Point, 4> gh;
            const std::array<Point, 4> gold = gpts[e]; // at t, for the step's deformation gradient
            for (int g = 0; g < 4; ++g) {
                gh[g] = gauss_point(xh, g);
                gpts[e][g] = gauss_point(xn, g);
                if (!(gpts[e][g].detJ > 0.0) || !std::isfinite(gpts[e][g].detJ)) {
                    bad[e] = g + 1;
                    bad_det[e] = gpts[e][g].detJ;
                }
            }
            if (bad[e])
                continue;
            const double Vn = volume_per_radian(xn);
            const double rho_n = me[e] / Vn;
            double dev_work = 0.0;
            std::array<std::array<double, 2>, 4> ve;
            for (int a = 0; a < 4; ++a)
                ve[a] = {vr[conn[e][a]], vz[conn[e][a]]};
            for (int g = 0; g < 4; ++g) {
                const Point& gp = gh[g];
                std::array<double, 4> D;
                double w = 0.0;
                rates_at(gp, ve, D, w);
                const double tr3 = (D[0] + D[1] + D[2]) / 3.0;
                const std::array<double, 4> Dd = {D[0] - tr3, D[1] - tr3, D[2] - tr3, D[3]};
                // Hughes-Winget rotation in the meridian plane: (I - W dt/2)^-1 (I + W dt/2).
                const double hw = 0.5 * w * dt, den = 1.0 / (1.0 + hw * hw);
                const double c = (1.0 - hw * hw) * den, sn = 2.0 * hw * den;
                auto& sg = s[e][g];
                const double rate = std::sqrt(2.0 / 3.0 * ddot(Dd, Dd));
                if (sc.hyperelastic) {
                    const double dep = hyperelastic_update(
                        m, gold[g], conn[e], r, z, rn, zn, be[e][g], sg, ep[e][g], rate, T[e][g],
                        Vn * m.rho0 / me[e], dev_work, dt, Dd, gp.r * gp.detJ);
                    if (dep > 0.0) {
                        // Kirchhoff flow stress x dep per reference volume: the heating per
                        // mass is the same as the hypoelastic update's Y dep / rho.
                        const double Yk = flow_stress(m, ep[e][g] + dep, rate, T[e][g]);
                        const double J = Vn * m.rho0 / me[e];
                        plastic[e] += Yk * dep * gp.r * gp.detJ / J;
                        if (m.cv > 0.0)
                            T[e][g] += beta * Yk * dep / (m.rho0 * m.cv);
                        ep[e][g] += dep;
                        eps_max[e] = std::max(eps_max[e], ep[e][g]);
                    }
                    continue;
                }
                const double a11 = sg[0], a22 = sg[1], a12 = sg[3];
                const std::array<double, 4> sr = {c * c * a11 + 2.0 * c * sn * a12 + sn * sn * a22,
                                                  sn * sn * a11 - 2.0 * c * sn * a12 + c * c * a22,
                                                  sg[2],
                                                  (c * c - sn * sn) * a12 + c * sn * (a22 - a11)};
                std::array<double, 4> st = sr;
                for (int k = 0; k < 4; ++k)
                    st[k] += 2.0 * m.G * Dd[k] * dt;
                const double dep = radial_return(m, st, ep[e][g], rate, T[e][g]);
                if (dep > 0.0) {
                    const double Y = std::sqrt(1.5 * ddot(st, st));
                    plastic[e] += Y * dep * gp.r * gp.detJ;
                    if (m.cv > 0.0)
                        T[e][g] += beta * Y * dep / (rho_n * m.cv);
                    ep[e][g] += dep;
                    eps_max[e] = std::max(eps_max[e], ep[e][g]);
                }
                std::array<double, 4> savg;
                for (int k = 0; k < 4; ++k)
                    savg[k] = 0.5 * (sr[k] + st[k]);
                dev_work += ddot(savg, Dd) * dt * gp.r * gp.detJ;
                sg = st;
            }
            // Bulk viscosity from the mean dilatation rate.
            const double theta = (Vn - V[e]) / (dt * volume_per_radian(xh));
            const double ell = std::sqrt(quad_area(xn));
            const double cL_old = std::sqrt(c2[e] + 4.0 / 3.0 * m.G * V[e] / me[e]);
            const double qn =
                theta < 0.0
                    ? rho_n * ell *
                          (sc.q_quadratic * ell * theta * theta - sc.q_linear * cL_old * theta)
                    : 0.0;
            // The pressure's work at the mean of the old and new pressures (a predictor with
            // the old one, then one corrector): a pressure taken at either end alone books
            // |dp dV| / 2 per step, the same sign in compression and expansion.
            const double dV = Vn - V[e];
            double pn = 0.0, c2n = 0.0;
            eos(m, rho_n, e_int[e] + (dev_work - (p[e] + qn) * dV) / me[e], pn, c2n);
            e_int[e] += (dev_work - (0.5 * (p[e] + pn) + qn) * dV) / me[e];
            V[e] = Vn;
            q[e] = qn;
            eos(m, rho_n, e_int[e], pn, c2n);
            if (!std::isfinite(pn) || !std::isfinite(e_int[e])) {
                bad[e] = 5;
                bad_det[e] = pn;
            }
            p[e] = pn;
            c2[e] = c2n;
        }
        for (int e = 0; e < ne; ++e) {
            if (!bad[e])
                continue;
            const Quad xn = quad(e, rn, zn);
            const double rc = 0.25 * (xn[0][0] + xn[1][0] + xn[2][0] + xn[3][0]);
            const double zc = 0.25 * (xn[0][1] + xn[1][1] + xn[2][1] + xn[3][1]);
            if (bad[e] == 5)
                throw std::runtime_error(fmt::format(
                    "{}: element ({}, {}) pressure {} (non-finite) at r = {:.4e} m, z = {:.4e} m, "
                    "t = {:.4e} s",
                    sc.file, e % nr, e / nr, bad_det[e], rc, zc, t + dt));
            throw std::runtime_error(fmt::format(
                "{}: element ({}, {}) inverted at Gauss point {} (det J = {:.3e}) at r = {:.4e} m, "
                "z = {:.4e} m, t = {:.4e} s",
                sc.file, e % nr, e / nr, bad[e] - 1, bad_det[e], rc, zc, t + dt));
        }
        r.swap(rn);
        z.swap(zn);
        t += dt;
        dt_prev = dt;
        ++res.cycles;
        if (progress && res.cycles % 10000 == 0)
            progress(res.cycles, t, dt);
    }
    for (int e = 0; e < ne; ++e) {
        res.plastic_work += plastic[e];
        res.max_eps_p = std::max(res.max_eps_p, eps_max[e]);
    }

    res.time = t;
    double mtot = 0.0, pz = 0.0;
    for (int a = 0; a < nn; ++a) {
        res.kinetic += 0.5 * mass[a] * (vr[a] * vr[a] + vz[a] * vz[a]);
        mtot += mass[a];
        pz += mass[a] * vz[a];
    }
    res.velocity_z = pz / mtot;
    for (int e = 0; e < ne; ++e)
        res.internal += me[e] * e_int[e];
    res.kinetic0 *= two_pi;
    res.kinetic *= two_pi;
    res.internal *= two_pi;
    res.plastic_work *= two_pi;
    res.wall_work *= two_pi;

    const auto [zmin, zmax] = std::minmax_element(z.begin(), z.end());
    res.length = *zmax - *zmin;
    res.max_radius = *std::max_element(r.begin(), r.end());
    for (int i = 0; i < nnr; ++i)
        res.face_radius = std::max(res.face_radius, r[node(i, 0)]);
    for (int a = 0; a < nn; ++a)
        if (z[a] <= 1e-9 * sc.L0)
            res.contact_radius = std::max(res.contact_radius, r[a]);
    for (int j = 0; j < nnz; ++j)
        res.outer_profile.push_back({z[node(nr, j)], r[node(nr, j)]});
    res.final_nodes.resize(nn);
    res.node_velocity.resize(nn);
    for (int a = 0; a < nn; ++a) {
        res.final_nodes[a] = {r[a], z[a]};
        res.node_velocity[a] = {vr[a], vz[a]};
    }
    // The bulge: the outer surface's largest radius where it crosses 0.2 L0 above the lowest node.
    const double zb = *zmin + 0.2 * sc.L0;
    for (int j = 0; j + 1 < nnz; ++j) {
        const auto& a = res.outer_profile[j];
        const auto& b = res.outer_profile[j + 1];
        if ((a[0] - zb) * (b[0] - zb) <= 0.0 && a[0] != b[0]) {
            const double f = (zb - a[0]) / (b[0] - a[0]);
            res.bulge_radius = std::max(res.bulge_radius, a[1] + f * (b[1] - a[1]));
        }
    }
    return res;
}

} // namespace r3d::axisym
