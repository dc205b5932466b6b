#include "r3d/physics/strength.hpp"

#include "r3d/physics/kinematics.hpp"
#include "r3d/physics/vector_math.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace r3d::physics {
namespace {

/// Equation (7), elastic part, integrated incrementally objectively (Hughes & Winget 1980): the
/// Jaumann co-rotation over the step is the exact orthogonal map s -> Q s Q^T with
/// Q = (I - dt/2 W)^{-1} (I + dt/2 W) = I + 2 (A + A^2) / (1 + |a|^2), A = dt/2 W, a its axial
/// vector (A x = a x x, so A^2 = a a^T - |a|^2 I); then s_trial = Q s Q^T + dt 2G D', kept
/// deviatoric to round-off. Q s Q^T = s + dt (W s - s W) + O(dt^2), the Jaumann rate, but a rigid
/// rotation keeps every invariant of s to round-off. W = [[0, wxy, -wzx], [-wxy, 0, wyz],
/// [wzx, -wyz, 0]]; for W = 0, Q = I exactly (f = 2, a = 0) and Q s Q^T = s to the bit.
///
/// For n elements (the rows of D, W and s from one element on), stored in place, with
/// sigma_eq^2 = 3/2 s:s of each trial in eq2. No branches and no aliasing (`__restrict` on the
/// parameters: GCC ignores it on local copies of the batch's row pointers), so the compiler
/// vectorises it (8 elements per instruction with AVX-512).
[[gnu::noinline]] void jaumann_trial_block(std::size_t n, double G, double dt,
                                           const double* __restrict d0, const double* __restrict d1,
                                           const double* __restrict d2, const double* __restrict d3,
                                           const double* __restrict d4, const double* __restrict d5,
                                           const double* __restrict w0, const double* __restrict w1,
                                           const double* __restrict w2, double* __restrict s0,
                                           double* __restrict s1, double* __restrict s2,
                                           double* __restrict s3, double* __restrict s4,
                                           double* __restrict s5, double* __restrict eq2) {
    const double h = 0.5 * dt, g2 = dt * 2.0 * G;
    for (std::size_t i = 0; i < n; ++i) {
        const double tr3 = (d0[i] + d1[i] + d2[i]) * (1.0 / 3.0);
        const double sxx = s0[i], syy = s1[i], szz = s2[i], sxy = s3[i], syz = s4[i], szx = s5[i];
        const double wxy = h * w0[i], wyz = h * w1[i], wzx = h * w2[i];
        // Q = (1 - f |a|^2) I + f (A + a a^T), a = (-wyz, -wzx, -wxy).
        const double ax = -wyz, ay = -wzx, az = -wxy;
        const double a2 = wxy * wxy + wyz * wyz + wzx * wzx;
        const double f = 2.0 / (1.0 + a2);
        const double dg = 1.0 - f * a2;
        const double q00 = dg + f * (ax * ax), q11 = dg + f * (ay * ay), q22 = dg + f * (az * az);
        const double q01 = f * (wxy + ax * ay), q02 = f * (-wzx + ax * az);
        const double q10 = f * (-wxy + ay * ax), q12 = f * (wyz + ay * az);
        const double q20 = f * (wzx + az * ax), q21 = f * (-wyz + az * ay);
        // QS = Q S (S symmetric: rows (sxx sxy szx), (sxy syy syz), (szx syz szz)).
        const double p00 = q00 * sxx + q01 * sxy + q02 * szx;
        const double p01 = q00 * sxy + q01 * syy + q02 * syz;
        const double p02 = q00 * szx + q01 * syz + q02 * szz;
        const double p10 = q10 * sxx + q11 * sxy + q12 * szx;
        const double p11 = q10 * sxy + q11 * syy + q12 * syz;
        const double p12 = q10 * szx + q11 * syz + q12 * szz;
        const double p20 = q20 * sxx + q21 * sxy + q22 * szx;
        const double p21 = q20 * sxy + q21 * syy + q22 * syz;
        const double p22 = q20 * szx + q21 * syz + q22 * szz;
        // (Q S Q^T)_rc = QS_r . Q_c, plus the elastic increment dt 2G D'.
        double t0 = p00 * q00 + p01 * q01 + p02 * q02 + g2 * (d0[i] - tr3);
        double t1 = p10 * q10 + p11 * q11 + p12 * q12 + g2 * (d1[i] - tr3);
        double t2 = p20 * q20 + p21 * q21 + p22 * q22 + g2 * (d2[i] - tr3);
        const double t3 = p00 * q10 + p01 * q11 + p02 * q12 + g2 * d3[i];
        const double t4 = p10 * q20 + p11 * q21 + p12 * q22 + g2 * d4[i];
        const double t5 = p20 * q00 + p21 * q01 + p22 * q02 + g2 * d5[i];
        const double drift = (t0 + t1 + t2) * (1.0 / 3.0);
        t0 -= drift;
        t1 -= drift;
        t2 -= drift;
        s0[i] = t0, s1[i] = t1, s2[i] = t2, s3[i] = t3, s4[i] = t4, s5[i] = t5;
        eq2[i] = 1.5 * (t0 * t0 + t1 * t1 + t2 * t2 + 2.0 * (t3 * t3 + t4 * t4 + t5 * t5));
    }
}

/// Elements per block of the strength updates (their scratch, e.g. sigma_eq^2, is on the stack).
constexpr std::size_t kJcBlock = 64;

/// jaumann_trial_block on elements [i0, i1) of a batch (at most kJcBlock), sigma_eq^2 in
/// eq2[i - i0].
void trial_stresses(const DeviatoricBatch& b, std::size_t i0, std::size_t i1, double G, double dt,
                    double* eq2) {
    jaumann_trial_block(i1 - i0, G, dt, b.D[0] + i0, b.D[1] + i0, b.D[2] + i0, b.D[3] + i0,
                        b.D[4] + i0, b.D[5] + i0, b.W[0] + i0, b.W[1] + i0, b.W[2] + i0,
                        b.s[0] + i0, b.s[1] + i0, b.s[2] + i0, b.s[3] + i0, b.s[4] + i0,
                        b.s[5] + i0, eq2);
}

} // namespace

void NoStrength::update(const DeviatoricBatch& b, double /*dt*/) const {
    for (std::size_t i = 0; i < b.n; ++i) {
        for (int k = 0; k < 6; ++k)
            b.s[k][i] = 0.0;
        b.plastic_work[i] = 0.0;
    }
}

ElasticStrength::ElasticStrength(double G) : G_(G) {
    if (!(G_ > 0.0))
        throw std::invalid_argument(fmt::format("elastic strength: G must be > 0, got {}", G_));
}

void ElasticStrength::update(const DeviatoricBatch& b, double dt) const {
    double eq2[kJcBlock];
    for (std::size_t i0 = 0; i0 < b.n; i0 += kJcBlock)
        trial_stresses(b, i0, std::min(b.n, i0 + kJcBlock), G_, dt, eq2);
    for (std::size_t i = 0; i < b.n; ++i)
        b.plastic_work[i] = 0.0;
}

PerfectlyPlasticStrength::PerfectlyPlasticStrength(double G, double Y0) : G_(G), Y0_(Y0) {
    if (!(G_ > 0.0) || !(Y0_ >= 0.0))
        throw std::invalid_argument(fmt::format(
            "perfectly_plastic strength: need G > 0 and Y0 >= 0, got {} and {}", G_, Y0_));
}

void PerfectlyPlasticStrength::update(const DeviatoricBatch& b, double dt) const {
    double eq2[kJcBlock];
    for (std::size_t i0 = 0; i0 < b.n; i0 += kJcBlock) {
        const std::size_t i1 = std::min(b.n, i0 + kJcBlock);
        trial_stresses(b, i0, i1, G_, dt, eq2);
        for (std::size_t i = i0; i < i1; ++i) {
            const double eq = std::sqrt(eq2[i - i0]);
            double wp = 0.0;
            if (eq > Y0_) { // equation (8) violated: radial return
                const double scale = Y0_ / eq;
                for (int k = 0; k < 6; ++k)
                    b.s[k][i] *= scale;
                const double deps = (eq - Y0_) / (3.0 * G_);
                b.eps_p[i] += deps;
                wp = Y0_ * deps;
            }
            b.plastic_work[i] = wp;
        }
    }
}

JohnsonCookStrength::JohnsonCookStrength(JohnsonCookParams p) : p_(p) {
    if (!(p_.G > 0.0) || !(p_.A >= 0.0) || !(p_.B >= 0.0) || !(p_.n > 0.0) || !(p_.m > 0.0) ||
        !(p_.Tm > p_.Tr) || !(p_.eps_dot0 > 0.0))
        throw std::invalid_argument(
            "johnson_cook strength: need G > 0, A >= 0, B >= 0, n > 0, m > 0, Tm > Tr, "
            "eps_dot0 > 0");
}

double JohnsonCookStrength::flow_stress(double eps_p, double eps_dot, double T) const {
    // The branches skip pow() in the common cases eps_p = 0 and T <= Tr (most elements of an
    // impact, most of the time); pow was a third of the cycle's cost without them.
    const double hard = eps_p > 0.0 ? p_.A + p_.B * std::pow(eps_p, p_.n) : p_.A;
    const double ratio = eps_dot / p_.eps_dot0;
    const double rate = ratio > 1.0 ? 1.0 + p_.C * std::log(ratio) : 1.0;
    const double Ts = std::clamp((T - p_.Tr) / (p_.Tm - p_.Tr), 0.0, 1.0);
    const double thermal = Ts > 0.0 ? 1.0 - std::pow(Ts, p_.m) : 1.0;
    return hard * rate * thermal;
}

void JohnsonCookStrength::update(const DeviatoricBatch& b, double dt) const {
    if (p_.plastic_rate) {
        update_plastic_rate(b, dt);
        return;
    }
    // Blocks of kJcBlock elements in three passes, so that the pow() calls of a block go through
    // pow_batch (vector lanes, ~4 ns a value with AVX-512 against ~15 ns for scalar pow): (1)
    // trial stresses and the memo look-ups, then the missing eps_p^n and T*^m in two batches;
    // (2) the yield tests and the returns' starts, then the first pow of every return in one
    // batch; (3) the returns' Newton iterations in lockstep rounds, one batch of pow per round
    // (the same lanes: every eps_p^n is the same function of eps_p, so the memo stays
    // reproducible).
    for (std::size_t i0 = 0; i0 < b.n; i0 += kJcBlock)
        update_block(b, dt, i0, std::min(b.n, i0 + kJcBlock));
}

void JohnsonCookStrength::update_block(const DeviatoricBatch& b, double dt, std::size_t i0,
                                       std::size_t i1) const {
    const double G = p_.G;
    double* const memo_ep = b.memo[0]; // eps_p the memo was computed for, and eps_p^n
    double* const memo_pw = b.memo[1];
    double* const memo_T = b.memo[2]; // T the memo was computed for, and 1 - T*^m
    double* const memo_th = b.memo[3];
    const bool memo = memo_ep && memo_pw && memo_T && memo_th;
    // With C >= 0 the rate factor is >= 1, so thermal x hardening bounds the flow stress from
    // below (rounding is monotone): a trial stress under it is elastic without the rate log.
    const bool rate_ge_1 = p_.C >= 0.0;
    // (1 + x)^n = sum_j binom(n, j) x^j: the Taylor model of the hardening about eps_p^n that
    // refines the return's start without pow (below).
    // bn[j] = binom(n, j), dbn[j] = (j + 1) bn[j + 1]: P(x) and P'(x), evaluated by Estrin's scheme
    // (depth 4 instead of Horner's 9 dependent multiply-adds).
    constexpr int kTerms = 10;
    double bn[kTerms], dbn[kTerms - 1];
    bn[0] = 1.0;
    for (int j = 1; j < kTerms; ++j)
        bn[j] = bn[j - 1] * (p_.n - (j - 1)) / j;
    for (int j = 0; j + 1 < kTerms; ++j)
        dbn[j] = (j + 1) * bn[j + 1];
    // |1 - n| / 2 of Newton's error bound below, with 1.05^(n-1) for n > 1 (H grows with e there).
    const double newton_c2 =
        0.5 * std::fabs(1.0 - p_.n) * (p_.n > 1.0 ? std::pow(1.05, p_.n - 1.0) : 1.0);
    // Reciprocals of the constants, so that the loop multiplies (a division is ~13 cycles of
    // latency and blocks the divider for ~5; the element cycle had ~20 of them).
    const double inv_3G = 1.0 / (3.0 * G), inv_dT = 1.0 / (p_.Tm - p_.Tr);
    const double inv_rate2 = 2.0 / 3.0 / (p_.eps_dot0 * p_.eps_dot0);

    // Pass 1: trial stresses (stored; a return scales them in pass 3), sigma_eq^2, and eps_p^n and
    // 1 - T*^m from the memos, the misses queued for pow_batch. The memos skip pow() for elastic
    // elements (eps_p and T unchanged since the last step), the branches for eps_p = 0, T <= Tr.
    double eq2[kJcBlock], pw0[kJcBlock], thermal[kJcBlock];
    double qa_x[kJcBlock] = {}, qa_y[kJcBlock], qb_x[kJcBlock] = {},
           qb_y[kJcBlock]; // {}: GCC's -Wmaybe-uninitialized
    std::size_t qa_i[kJcBlock], qb_i[kJcBlock], na = 0, nb = 0;
    // sigma_eq^2 of the trials: the root only for a return.
    trial_stresses(b, i0, i1, G, dt, eq2);
    for (std::size_t i = i0; i < i1; ++i) {
        const std::size_t j = i - i0;
        const double ep = b.eps_p[i];
        pw0[j] = 0.0;
        if (ep > 0.0) {
            if (memo && memo_ep[i] == ep) {
                pw0[j] = memo_pw[i];
            } else {
                qa_i[na] = j;
                qa_x[na++] = ep;
            }
        }
        const double T = b.temperature[i];
        thermal[j] = 1.0;
        if (memo && memo_T[i] == T) {
            thermal[j] = memo_th[i];
        } else {
            const double Ts = std::clamp((T - p_.Tr) * inv_dT, 0.0, 1.0);
            if (Ts > 0.0) {
                qb_i[nb] = j;
                qb_x[nb++] = Ts;
            } else if (memo) {
                memo_T[i] = T;
                memo_th[i] = 1.0;
            }
        }
    }
    if (na > 0)
        pow_batch(qa_x, p_.n, qa_y, na);
    if (nb > 0)
        pow_batch(qb_x, p_.m, qb_y, nb);
    for (std::size_t q = 0; q < na; ++q) {
        const std::size_t j = qa_i[q];
        pw0[j] = qa_y[q];
        if (memo) {
            memo_ep[i0 + j] = qa_x[q];
            memo_pw[i0 + j] = qa_y[q];
        }
    }
    for (std::size_t q = 0; q < nb; ++q) {
        const std::size_t j = qb_i[q];
        thermal[j] = 1.0 - qb_y[q];
        if (memo) {
            memo_T[i0 + j] = b.temperature[i0 + j];
            memo_th[i0 + j] = thermal[j];
        }
    }

    // Pass 2: the yield tests; each return's start d, refined on the Taylor model, queued with
    // e = eps_p + d for the first pow of its Newton iteration. In four loops and a batch, so that
    // the arithmetic runs in vector lanes: (a) the rate ratio of every element; (b) the rate-free
    // test, its candidates compacted, then one batch of logs of their ratios; (c) the rate test,
    // the returns compacted; (d) every return's start, branch-free (selects instead of branches: a
    // lane's Newton iteration on the Taylor model stops changing d where the scalar loop broke
    // off). Compaction writes every index and advances the count only for a kept one (no branch).
    double r_eq[kJcBlock], r_k[kJcBlock], r_d[kJcBlock], r_e[kJcBlock] = {}, r_pw[kJcBlock];
    double r_ep[kJcBlock], r_y0[kJcBlock], r_pw0[kJcBlock];
    std::size_t r_i[kJcBlock], nr = 0;
    // sigma_y = k (A + B eps_p^n), k = rate factor x thermal factor, fixed over the step; the rate
    // factor from (eps_dot / eps_dot0)^2 = 2/3 D':D' / eps_dot0^2, ln of the ratio as half the ln
    // of its square (no root); ratios <= 1 (and NaN) get the factor 1, their log of 1 unused.
    double r2[kJcBlock];
    const std::size_t nblock = i1 - i0;
    const double* const D0 = b.D[0] + i0;
    const double* const D1 = b.D[1] + i0;
    const double* const D2 = b.D[2] + i0;
    const double* const D3 = b.D[3] + i0;
    const double* const D4 = b.D[4] + i0;
    const double* const D5 = b.D[5] + i0;
    for (std::size_t j = 0; j < nblock; ++j) {
        const double tr3 = (D0[j] + D1[j] + D2[j]) * (1.0 / 3.0);
        const double dd[6] = {D0[j] - tr3, D1[j] - tr3, D2[j] - tr3, D3[j], D4[j], D5[j]};
        const double ratio2 = ddot6(dd, dd) * inv_rate2;
        r2[j] = ratio2 > 1.0 ? ratio2 : 1.0;
    }
    double c_r2[kJcBlock] = {}, c_lg[kJcBlock];
    std::size_t c_i[kJcBlock], nc = 0;
    for (std::size_t i = i0; i < i1; ++i) {
        const std::size_t j = i - i0;
        b.plastic_work[i] = 0.0;
        const double y_low = thermal[j] * (p_.A + p_.B * pw0[j]);
        c_i[nc] = i;
        c_r2[nc] = r2[j];
        nc += !(rate_ge_1 && eq2[j] <= y_low * y_low); // else elastic: the trial stress stands
    }
    if (nc > 0)
        log_batch(c_r2, c_lg, nc);
    for (std::size_t q = 0; q < nc; ++q) {
        const std::size_t i = c_i[q], j = i - i0;
        const double rate = c_r2[q] > 1.0 ? 1.0 + 0.5 * p_.C * c_lg[q] : 1.0;
        const double k = rate * thermal[j];
        const double y0 = k * (p_.A + p_.B * pw0[j]);
        const double eq = std::sqrt(eq2[j]);
        r_i[nr] = i;
        r_eq[nr] = eq;
        r_k[nr] = k;
        r_y0[nr] = y0;
        r_ep[nr] = b.eps_p[i];
        r_pw0[nr] = pw0[j];
        nr += eq > y0;
    }
    for (std::size_t r = 0; r < nr; ++r) {
        // Solve f(d) = eq - 3G d - k (A + B (ep + d)^n) = 0 on [0, eq/(3G)]: f is decreasing,
        // f(0) > 0 >= f(eq/3G). Newton with the analytic slope f' = -3G - k B n (ep +
        // d)^(n-1) (one pow per iteration, pass 3), started from the linearised return and kept
        // inside the bracket by bisection (the slope is unbounded at ep + d = 0 for n < 1).
        // -1 / f'(0) = 1 / (3G + H0) as ep / (3G ep + k B n ep^n): it does not wait for 1/ep.
        const double eq = r_eq[r], k = r_k[r], ep = r_ep[r], y0 = r_y0[r];
        // (Vectorised with if-conversion: every operation runs in every lane, and selects keep
        // what the branches kept; -fno-trapping-math lets GCC do that, cmake/R3DTargets.cmake.)
        const bool hardened = ep > 0.0;
        const double kBn_pw0 = k * p_.B * p_.n * r_pw0[r];
        const double inv_ep = hardened ? 1.0 / ep : 0.0;
        const double inv_s0 = hardened ? ep / (3.0 * G * ep + kBn_pw0) : inv_3G;
        const double H0 = kBn_pw0 * inv_ep;
        const double hi = eq * inv_3G;
        const double d1 = (eq - y0) * inv_s0;
        // Second order: f ~ f0 - (3G + H0) d + f''(0) d^2 / 2 with f''(0) = H0 (1 - n) / ep has
        // the root d = d1 (1 + t + 2 t^2 + ...), t = f''(0) d1 / (2 (3G + H0)). For the small
        // returns of a relaxing element (t ~ 1e-7) it is exact to ~t^2, so the first Newton step
        // confirms it.
        const double t = H0 * (1.0 - p_.n) * inv_ep * d1 * (0.5 * inv_s0);
        double d = hardened & (std::fabs(t) < 0.05) ? d1 * (1.0 + t + 2.0 * t * t) : d1;
        // For an increment d <= ep / 20 the root is first refined on the Taylor model
        // (ep + d)^n = ep^n sum_j binom(n, j) (d/ep)^j (10 terms: truncation below 1e-15 of the
        // hardening) by Newton without pow, so that the pow of pass 3 confirms it in one step
        // (the start's O(t (d/ep)) error alone needed a second step: 2.4 pows per plastic return
        // on benchmarks/scenes/fom_block.yaml). Pass 3's pow-based iteration decides the root.
        // Newton's error after a step s is |f''(xi) / (2 f')| s^2, and for this f |f''/f'| =
        // |1 - n| / e H / (3G + H) with H = k B n e^(n-1) <= H0 (e >= ep, H falls with e for
        // n < 1; for n > 1 the Taylor branch still has e <= 1.05 ep): once c2 s^2 <= 1e-14 d the
        // iterate meets the old stop (a further step below 1e-14 d), so that further step is not
        // taken. (As c2 s^2 <= 1e-14 d (3G + H0), c2 = |1 - n| H0 / (2 ep), no division.)
        const bool taylor = hardened & (d <= 0.05 * ep);
        const double kB = k * p_.B * r_pw0[r];
        const double c2 = newton_c2 * inv_ep * H0, tol2 = 1e-14 * (3.0 * G + H0);
        bool iterating = taylor;
#pragma GCC unroll 4
        for (int it = 0; it < 4; ++it) {
            const double x = d * inv_ep;
            const double x2 = x * x, x4 = x2 * x2, x8 = x4 * x4;
            const double P = ((bn[0] + bn[1] * x) + x2 * (bn[2] + bn[3] * x)) +
                             x4 * ((bn[4] + bn[5] * x) + x2 * (bn[6] + bn[7] * x)) +
                             x8 * (bn[8] + bn[9] * x);
            const double dP = ((dbn[0] + dbn[1] * x) + x2 * (dbn[2] + dbn[3] * x)) +
                              x4 * ((dbn[4] + dbn[5] * x) + x2 * (dbn[6] + dbn[7] * x)) +
                              x8 * dbn[8];
            const double fm = eq - 3.0 * G * d - k * p_.A - kB * P;
            const double step = fm / (3.0 * G + kB * dP * inv_ep);
            const double next = d + step;
            d = iterating ? next : d;
            iterating =
                iterating & (std::fabs(step) > 1e-14 * next) & (c2 * step * step > tol2 * next);
        }
        // Keep the bracket (cannot happen for d << ep).
        r_d[r] = taylor & !((d > 0.0) & (d < hi)) ? d1 : d;
        r_e[r] = ep + r_d[r];
    }
    // The first pow of every return (e = ep + d > 0 unless ep = d = 0, whose pow is not used).
    if (nr > 0)
        pow_batch(r_e, p_.n, r_pw, nr);

    // Pass 3: the returns. Newton converges quadratically: a step below 1e-12 d is the error of d
    // itself, and d is kept (its pow is the new eps_p^n memo). A step below the round-off of f
    // itself, a few ulp of eq, over the slope (tol_f = 1e-15 eq/3G: a stress error of 1e-15 eq)
    // is noise, not an error of d: for the small returns of a relaxing element (d ~ 1e-8) the
    // 1e-12 d test alone asked for a second pow in 99.99 % of the returns of
    // benchmarks/scenes/fom_block.yaml, whose step only moved d within round-off.
    // The iterations run in lockstep rounds over the block's returns, so that each round's pow
    // of the returns still iterating is one batch (a lone value costs a whole vector call); each
    // return goes through the steps of its own loop. (The vector bodies and the scalar remainders
    // of these loops round differently, so an element's last bits depend on its place among the
    // block's returns, within the stop below: test_strength.cpp's JohnsonCookBatch... test. The
    // blocks are fixed by the mesh's chunks, so runs stay reproducible on any thread count.)
    // A round is one branch-free loop over the returns still iterating, which sit at the front of
    // the r_ arrays (vector lanes), then a scalar one that finishes the converged returns and
    // moves the others up.
    double r_lo[kJcBlock], r_hi[kJcBlock], r_next[kJcBlock];
    bool r_done[kJcBlock];
    for (std::size_t r = 0; r < nr; ++r) {
        r_lo[r] = 0.0;
        r_hi[r] = r_eq[r] * inv_3G;
    }
    auto finish = [&](std::size_t r, double d, double e_last, double pw_last) {
        const std::size_t i = r_i[r];
        const double eq = r_eq[r], ep = r_ep[r];
        const double y = eq - 3.0 * G * d; // = sigma_y(ep + d) at the root
        const double scale = eq > 0.0 ? y / eq : 0.0;
        for (int c = 0; c < 6; ++c)
            b.s[c][i] *= scale;
        const double ep_new = ep + d;
        b.eps_p[i] = ep_new;
        if (memo && ep_new == e_last) { // the loop's last pow was at the new eps_p
            memo_ep[i] = ep_new;
            memo_pw[i] = pw_last;
        }
        b.plastic_work[i] = y * d;
    };
    constexpr int kMaxIterations = 60;
    const double kBn = p_.B * p_.n;
    std::size_t nact = nr;
    for (int it = 0; it < kMaxIterations && nact > 0; ++it) {
        for (std::size_t r = 0; r < nact; ++r) {
            const double eq = r_eq[r], k = r_k[r], d = r_d[r];
            const double e = r_e[r]; // eps_p + d
            const double pw = e > 0.0 ? r_pw[r] : 0.0;
            const double f = eq - 3.0 * G * d - k * (p_.A + p_.B * pw);
            const double lo = f > 0.0 ? d : r_lo[r];
            const double hi = f > 0.0 ? r_hi[r] : d;
            // The Newton step -f/f' = f e / se with se = -f' e = 3G e + k B n pw, and its test
            // |f/f'| <= tol as |f| e <= tol se (e > 0); at e = 0 the slope is 3G.
            const double tol = 1e-12 * d + 1e-15 * (eq * inv_3G);
            const double se = 3.0 * G * e + k * kBn * pw;
            const bool sloped = e > 0.0;
            const double next_s = d + f * e / se, next_0 = d + f * inv_3G;
            const double next = sloped ? next_s : next_0;
            const bool small = (sloped & (std::fabs(f) * e <= tol * se)) |
                               (!sloped & (std::fabs(next_0 - d) <= tol));
            const bool done = (f == 0.0) | (hi - lo <= 1e-14 * hi) | small;
            const double kept = (next > lo) & (next < hi) ? next : 0.5 * (lo + hi);
            r_lo[r] = lo;
            r_hi[r] = hi;
            r_next[r] = done ? d : kept;
            r_done[r] = done;
            r_pw[r] = pw;
        }
        std::size_t still = 0;
        for (std::size_t r = 0; r < nact; ++r) {
            if (r_done[r] || it + 1 == kMaxIterations) {
                finish(r, r_next[r], r_e[r], r_pw[r]);
                continue;
            }
            r_i[still] = r_i[r];
            r_eq[still] = r_eq[r];
            r_k[still] = r_k[r];
            r_ep[still] = r_ep[r];
            r_lo[still] = r_lo[r];
            r_hi[still] = r_hi[r];
            r_d[still] = r_next[r];
            r_e[still] = r_ep[r] + r_next[r];
            ++still;
        }
        nact = still;
        if (nact > 0)
            pow_batch(r_e, p_.n, r_pw, nact);
    }
}

void JohnsonCookStrength::update_plastic_rate(const DeviatoricBatch& b, double dt) const {
    // The viscoplastic form: the rate in the rate factor is the plastic one, d/dt with d the
    // step's increment of eps_p, so the return solves
    //   f(d) = eq - 3G d - theta (A + B (ep + d)^n) R(d / dt) = 0,
    //   R(x) = 1 + C ln(x / eps_dot0) for x > eps_dot0, else 1.
    // f(0) = eq - theta (A + B ep^n) (the quasi-static yield test) and f(eq/3G) <= 0; f is
    // decreasing (both terms of theta h R grow with d), so the bracketed Newton of update()
    // applies with f' = -3G - theta (h'(e) R + h(e) C / d [x > eps_dot0]).
    const double G = p_.G;
    const double d_ref = p_.eps_dot0 * dt; // below this increment R = 1
    double eq2[kJcBlock];
    for (std::size_t i = 0; i < b.n; ++i) {
        if (i % kJcBlock == 0) // the trial stresses of the next block, in place
            trial_stresses(b, i, std::min(b.n, i + kJcBlock), G, dt, eq2);
        double s[6] = {b.s[0][i], b.s[1][i], b.s[2][i], b.s[3][i], b.s[4][i], b.s[5][i]};
        const double T = b.temperature[i];
        const double ep = b.eps_p[i];
        const double eq = std::sqrt(eq2[i % kJcBlock]);
        double wp = 0.0;
        const double Ts = std::clamp((T - p_.Tr) / (p_.Tm - p_.Tr), 0.0, 1.0);
        const double theta = Ts > 0.0 ? 1.0 - std::pow(Ts, p_.m) : 1.0;
        const double pw0 = ep > 0.0 ? std::pow(ep, p_.n) : 0.0;
        const double y_static = theta * (p_.A + p_.B * pw0);
        if (eq > y_static) {
            const double H0 = ep > 0.0 ? theta * p_.B * p_.n * pw0 / ep : 0.0;
            double lo = 0.0, hi = eq / (3.0 * G), d = (eq - y_static) / (3.0 * G + H0);
            for (int it = 0; it < 80; ++it) {
                const double e = ep + d;
                const double pw = e > 0.0 ? std::pow(e, p_.n) : 0.0;
                const double h = p_.A + p_.B * pw;
                const bool rated = d > d_ref;
                const double R = rated ? 1.0 + p_.C * std::log(d / d_ref) : 1.0;
                const double f = eq - 3.0 * G * d - theta * h * R;
                if (f > 0.0)
                    lo = d;
                else
                    hi = d;
                if (f == 0.0 || hi - lo <= 1e-14 * hi)
                    break;
                const double dh = e > 0.0 ? p_.B * p_.n * pw / e : 0.0;
                const double fp = -3.0 * G - theta * (dh * R + (rated ? h * p_.C / d : 0.0));
                double next = d - f / fp;
                if (!(next > lo && next < hi))
                    next = 0.5 * (lo + hi);
                const bool done = std::fabs(next - d) <= 1e-15 * d;
                d = next;
                if (done)
                    break;
            }
            const double y = eq - 3.0 * G * d; // = sigma_y(ep + d, d/dt) at the root
            const double scale = eq > 0.0 ? y / eq : 0.0;
            for (double& sk : s)
                sk *= scale;
            b.eps_p[i] = ep + d;
            wp = y * d;
        }
        for (int k = 0; k < 6; ++k)
            b.s[k][i] = s[k];
        b.plastic_work[i] = wp;
    }
}

} // namespace r3d::physics
