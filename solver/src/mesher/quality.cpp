// Radius ratio, dihedral angles, lexicographic comparison, quality report (see quality.hpp).
#include "r3d/mesher/quality.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <map>
#include <numbers>

namespace r3d::mesher {

using geometry::cross;
using geometry::dot;
using geometry::norm;

double signed_volume(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
    return dot(b - a, cross(c - a, d - a)) / 6.0;
}

double radius_ratio(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
    const Vec3 u = b - a, v = c - a, w = d - a;
    const double det = dot(u, cross(v, w)); // 6 V
    if (det == 0.0)
        return 0.0;
    // Circumcentre offset from a: (|u|^2 v x w + |v|^2 w x u + |w|^2 u x v) / (2 det).
    const Vec3 oc = (dot(u, u) * cross(v, w) + dot(v, v) * cross(w, u) + dot(w, w) * cross(u, v)) *
                    (1.0 / (2.0 * det));
    const double R = norm(oc);
    const double area = 0.5 * (norm(cross(u, v)) + norm(cross(v, w)) + norm(cross(w, u)) +
                               norm(cross(c - b, d - b)));
    const double r_in = std::abs(det) / 2.0 / area; // 3V / A
    const double q = 3.0 * r_in / R;
    return det > 0 ? q : -q;
}

double radius_ratio_gradient(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d,
                             Vec3 grad[4]) {
    const Vec3 u = b - a, v = c - a, w = d - a;
    const Vec3 vw = cross(v, w), wu = cross(w, u), uv = cross(u, v);
    const double det = dot(u, vw); // 6 V
    const double uu = dot(u, u), vv = dot(v, v), ww = dot(w, w);
    const Vec3 n = uu * vw + vv * wu + ww * uv;
    const double nn = norm(n);
    // Faces and the gradient of their areas: for a face (p, q, r) with unit normal e,
    // d|face| / dp = (q - r) x e / 2 (and cyclically).
    const Vec3 p[4] = {a, b, c, d};
    static constexpr int kFaces[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};
    Vec3 ds[4]{};
    double s = 0;
    for (const auto& f : kFaces) {
        const Vec3 &p0 = p[f[0]], &p1 = p[f[1]], &p2 = p[f[2]];
        const Vec3 m = cross(p1 - p0, p2 - p0);
        const double mm = norm(m);
        s += 0.5 * mm;
        if (mm == 0.0)
            continue;
        const Vec3 e = m * (1.0 / mm);
        ds[f[0]] += 0.5 * cross(p1 - p2, e);
        ds[f[1]] += 0.5 * cross(p2 - p0, e);
        ds[f[2]] += 0.5 * cross(p0 - p1, e);
    }
    for (int k = 0; k < 4; ++k)
        grad[k] = Vec3{};
    if (det == 0.0 || nn == 0.0 || s == 0.0)
        return 0.0;
    const double q = 3.0 * det * det / (s * nn);
    // d|n| along the edges: with e = n / |n|, d|n|/du = 2 (e . v x w) u + |v|^2 e x w +
    // |w|^2 v x e, and cyclically in (u, v, w).
    const Vec3 e = n * (1.0 / nn);
    const Vec3 dnu = 2.0 * dot(e, vw) * u + vv * cross(e, w) + ww * cross(v, e);
    const Vec3 dnv = 2.0 * dot(e, wu) * v + ww * cross(e, u) + uu * cross(w, e);
    const Vec3 dnw = 2.0 * dot(e, uv) * w + uu * cross(e, v) + vv * cross(u, e);
    const Vec3 dn[4] = {-1.0 * (dnu + dnv + dnw), dnu, dnv, dnw};
    const Vec3 ddet[4] = {-1.0 * (vw + wu + uv), vw, wu, uv};
    const double sign = det > 0 ? 1.0 : -1.0;
    for (int k = 0; k < 4; ++k)
        grad[k] = sign * q * ((2.0 / det) * ddet[k] - (1.0 / s) * ds[k] - (1.0 / nn) * dn[k]);
    return sign * q;
}

void dihedral_range_deg(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, double& lo,
                        double& hi) {
    // Face normals (outward up to a common sign); the dihedral angle at the edge shared by faces
    // i and j is pi - angle(n_i, n_j).
    const Vec3 p[4] = {a, b, c, d};
    Vec3 n[4];
    for (int f = 0; f < 4; ++f) {
        const Vec3& q0 = p[(f + 1) % 4];
        const Vec3& q1 = p[(f + 2) % 4];
        const Vec3& q2 = p[(f + 3) % 4];
        Vec3 nn = geometry::normalized(cross(q1 - q0, q2 - q0));
        if (dot(nn, p[f] - q0) > 0) // point away from the opposite vertex
            nn = -nn;
        n[f] = nn;
    }
    lo = 180.0;
    hi = 0.0;
    for (int i = 0; i < 4; ++i)
        for (int j = i + 1; j < 4; ++j) {
            const double cosang = std::clamp(-dot(n[i], n[j]), -1.0, 1.0);
            const double ang = std::acos(cosang) * 180.0 / std::numbers::pi;
            lo = std::min(lo, ang);
            hi = std::max(hi, ang);
        }
}

double min_dihedral_deg(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
    double lo = 0, hi = 0;
    dihedral_range_deg(a, b, c, d, lo, hi);
    return lo;
}

std::vector<double> tet_qualities(const TetGrid& g) {
    const std::size_t nt = g.num_tets();
    std::vector<double> q(nt);
#pragma omp parallel for
    for (std::size_t t = 0; t < nt; ++t)
        q[t] = radius_ratio(g.corner(t, 0), g.corner(t, 1), g.corner(t, 2), g.corner(t, 3));
    return q;
}

bool lex_better(std::vector<double>& candidate, std::vector<double>& current) {
    std::sort(candidate.begin(), candidate.end());
    std::sort(current.begin(), current.end());
    const std::size_t n = std::min(candidate.size(), current.size());
    for (std::size_t i = 0; i < n; ++i) {
        if (candidate[i] > current[i] + 1e-12)
            return true;
        if (candidate[i] < current[i] - 1e-12)
            return false;
    }
    return false;
}

QualityReport quality_report(const TetGrid& g) {
    QualityReport r;
    r.tets = g.num_tets();
    r.nodes = g.num_nodes();
    r.histogram.assign(20, 0);
    if (r.tets == 0)
        return r;
    std::vector<double> q = tet_qualities(g);
    std::vector<double> vol(r.tets), dmin(r.tets), dmax(r.tets);
#pragma omp parallel for
    for (std::size_t t = 0; t < r.tets; ++t) {
        const Vec3 a = g.corner(t, 0), b = g.corner(t, 1), c = g.corner(t, 2), d = g.corner(t, 3);
        vol[t] = signed_volume(a, b, c, d);
        dihedral_range_deg(a, b, c, d, dmin[t], dmax[t]);
    }
    std::map<int, double> by_region;
    double sum_q = 0, sum_v = 0, sum_v2 = 0;
    r.vol_min = 1e300;
    r.vol_max = -1e300;
    r.min_dihedral_deg = 180;
    for (std::size_t t = 0; t < r.tets; ++t) {
        sum_q += q[t];
        sum_v += vol[t];
        sum_v2 += vol[t] * vol[t];
        r.vol_min = std::min(r.vol_min, vol[t]);
        r.vol_max = std::max(r.vol_max, vol[t]);
        r.inverted += vol[t] < 0;
        r.frac_below_0_3 += q[t] < 0.3;
        r.frac_below_0_5 += q[t] < 0.5;
        r.min_dihedral_deg = std::min(r.min_dihedral_deg, dmin[t]);
        r.max_dihedral_deg = std::max(r.max_dihedral_deg, dmax[t]);
        by_region[g.region.empty() ? 0 : g.region[t]] += vol[t];
        const int bin = std::clamp(static_cast<int>((1.0 - std::max(q[t], 0.0)) * 20.0), 0, 19);
        ++r.histogram[static_cast<std::size_t>(bin)];
    }
    const double n = static_cast<double>(r.tets);
    r.q_mean = sum_q / n;
    r.volume = sum_v;
    const double mean_v = sum_v / n;
    r.vol_cv = std::sqrt(std::max(0.0, sum_v2 / n - mean_v * mean_v)) / std::abs(mean_v);
    r.frac_below_0_3 /= n;
    r.frac_below_0_5 /= n;
    std::sort(q.begin(), q.end());
    r.q_min = q.front();
    auto pct = [&](double p) { return q[static_cast<std::size_t>(p * (n - 1))]; };
    r.q_p01 = pct(0.01);
    r.q_p05 = pct(0.05);
    r.q_median = pct(0.5);
    for (const auto& [k, v] : by_region)
        r.region_volumes.emplace_back(k, v);
    return r;
}

std::string to_json(const QualityReport& r) {
    std::string s = fmt::format(
        "{{\"tets\": {}, \"nodes\": {}, \"q_mean\": {:.6f}, \"q_min\": {:.6f}, \"q_p01\": {:.6f}, "
        "\"q_p05\": {:.6f}, \"q_median\": {:.6f}, \"frac_below_0_3\": {:.6g}, "
        "\"frac_below_0_5\": {:.6g}, \"min_dihedral_deg\": {:.4f}, \"max_dihedral_deg\": {:.4f}, "
        "\"volume\": {:.9g}, \"vol_min\": {:.6g}, \"vol_max\": {:.6g}, \"vol_cv\": {:.6g}, "
        "\"inverted\": {}",
        r.tets, r.nodes, r.q_mean, r.q_min, r.q_p01, r.q_p05, r.q_median, r.frac_below_0_3,
        r.frac_below_0_5, r.min_dihedral_deg, r.max_dihedral_deg, r.volume, r.vol_min, r.vol_max,
        r.vol_cv, r.inverted);
    if (r.exact_volume)
        s += fmt::format(", \"exact_volume\": {:.9g}, \"volume_rel_error\": {:.6g}",
                         *r.exact_volume, (r.volume - *r.exact_volume) / *r.exact_volume);
    s += ", \"region_volumes\": {";
    for (std::size_t i = 0; i < r.region_volumes.size(); ++i)
        s += fmt::format("{}\"{}\": {:.9g}", i ? ", " : "", r.region_volumes[i].first,
                         r.region_volumes[i].second);
    s += "}, \"histogram_best_first\": [";
    for (std::size_t i = 0; i < r.histogram.size(); ++i)
        s += fmt::format("{}{}", i ? ", " : "", r.histogram[i]);
    s += "]}";
    return s;
}

std::string to_text(const QualityReport& r) {
    std::string s;
    s += fmt::format("tets                {}\nnodes               {}\n", r.tets, r.nodes);
    s += fmt::format("Q mean              {:.4f}\nQ min               {:.4f}\n", r.q_mean, r.q_min);
    s +=
        fmt::format("Q p01 / p05 / p50   {:.4f} / {:.4f} / {:.4f}\n", r.q_p01, r.q_p05, r.q_median);
    s += fmt::format("fraction Q < 0.3    {:.3g}\nfraction Q < 0.5    {:.3g}\n", r.frac_below_0_3,
                     r.frac_below_0_5);
    s += fmt::format("dihedral min / max  {:.2f} / {:.2f} deg\n", r.min_dihedral_deg,
                     r.max_dihedral_deg);
    s += fmt::format("volume              {:.8g} m^3\n", r.volume);
    if (r.exact_volume)
        s += fmt::format("exact volume        {:.8g} m^3 (error {:+.3e})\n", *r.exact_volume,
                         (r.volume - *r.exact_volume) / *r.exact_volume);
    s += fmt::format("tet volume min/max  {:.4g} / {:.4g} m^3, std/mean {:.3f}\n", r.vol_min,
                     r.vol_max, r.vol_cv);
    for (const auto& [k, v] : r.region_volumes)
        s += fmt::format("region {:<12} {:.8g} m^3\n", k, v);
    s += "Q histogram (best first):\n";
    for (std::size_t i = 0; i < r.histogram.size(); ++i)
        s += fmt::format("  [{:.2f}, {:.2f}) {}\n", 1.0 - 0.05 * static_cast<double>(i + 1),
                         1.0 - 0.05 * static_cast<double>(i), r.histogram[i]);
    return s;
}

} // namespace r3d::mesher
