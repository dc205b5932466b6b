// Local optimisation: edge removal, 2-3 flips, node smoothing (see optimise.hpp).
#include "r3d/mesher/optimise.hpp"

#include "r3d/common/log.hpp"
#include "r3d/mesher/quality.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numeric>

namespace r3d::mesher {

using geometry::cross;
using geometry::dot;
using geometry::norm;

namespace {

using Tet = std::array<std::int32_t, 4>;
constexpr int kMaxRing = 7;
/// Boundary faces meeting at less than this angle's cosine are "coplanar" (15 degrees).
constexpr double kCoplanarCos = 0.9659;
/// A collapse may not leave an edge longer than this times the mean edge of the removed node.
constexpr double kCollapseStretch = 2.0;

/// An editable tet mesh: tets with free-slot reuse and node -> tets adjacency.
class EditMesh {
public:
    EditMesh(const TetGrid& g) {
        x.resize(g.num_nodes());
        for (std::size_t i = 0; i < g.num_nodes(); ++i)
            x[i] = g.node(i);
        node_tets.resize(g.num_nodes());
        for (std::size_t t = 0; t < g.num_tets(); ++t)
            add({g.tets[4 * t], g.tets[4 * t + 1], g.tets[4 * t + 2], g.tets[4 * t + 3]},
                g.region.empty() ? 1 : g.region[t]);
    }
    double quality(const Tet& t) const {
        return radius_ratio(x[static_cast<std::size_t>(t[0])], x[static_cast<std::size_t>(t[1])],
                            x[static_cast<std::size_t>(t[2])], x[static_cast<std::size_t>(t[3])]);
    }
    std::int32_t add(const Tet& t, std::int32_t reg) {
        std::int32_t id;
        if (!free_.empty()) {
            id = free_.back();
            free_.pop_back();
            tets[static_cast<std::size_t>(id)] = t;
            region[static_cast<std::size_t>(id)] = reg;
            alive[static_cast<std::size_t>(id)] = 1;
            q[static_cast<std::size_t>(id)] = quality(t);
        } else {
            id = static_cast<std::int32_t>(tets.size());
            tets.push_back(t);
            region.push_back(reg);
            alive.push_back(1);
            q.push_back(quality(t));
        }
        for (std::int32_t v : t)
            node_tets[static_cast<std::size_t>(v)].push_back(id);
        ++version;
        return id;
    }
    void remove(std::int32_t id) {
        ++version;
        for (std::int32_t v : tets[static_cast<std::size_t>(id)]) {
            auto& l = node_tets[static_cast<std::size_t>(v)];
            l.erase(std::find(l.begin(), l.end(), id));
        }
        alive[static_cast<std::size_t>(id)] = 0;
        free_.push_back(id);
    }
    /// Tets containing all of the given nodes.
    void tets_with(std::int32_t a, std::int32_t b, std::vector<std::int32_t>& out) const {
        out.clear();
        for (std::int32_t t : node_tets[static_cast<std::size_t>(a)]) {
            const Tet& tt = tets[static_cast<std::size_t>(t)];
            if (std::find(tt.begin(), tt.end(), b) != tt.end())
                out.push_back(t);
        }
    }
    /// Writes the mesh, dropping nodes no tet uses (collapsed ones); `origin` gets the old index
    /// of every written node if any was dropped (else it is left empty).
    void write(TetGrid& g, std::vector<std::int32_t>& origin) const {
        std::vector<std::int32_t> map(x.size(), -1);
        origin.clear();
        for (std::size_t i = 0; i < x.size(); ++i)
            if (!node_tets[i].empty()) {
                map[i] = static_cast<std::int32_t>(origin.size());
                origin.push_back(static_cast<std::int32_t>(i));
            }
        g.tets.clear();
        g.region.clear();
        for (std::size_t t = 0; t < tets.size(); ++t)
            if (alive[t]) {
                for (std::int32_t v : tets[t])
                    g.tets.push_back(map[static_cast<std::size_t>(v)]);
                g.region.push_back(region[t]);
            }
        g.x.resize(origin.size());
        g.y.resize(origin.size());
        g.z.resize(origin.size());
        for (std::size_t i = 0; i < origin.size(); ++i) {
            const Vec3& p = x[static_cast<std::size_t>(origin[i])];
            g.x[i] = p.x;
            g.y[i] = p.y;
            g.z[i] = p.z;
        }
        if (origin.size() == x.size())
            origin.clear();
    }

    std::vector<Vec3> x;
    std::vector<Tet> tets;
    std::vector<std::int32_t> region;
    std::vector<std::uint8_t> alive;
    std::vector<double> q;
    std::vector<std::vector<std::int32_t>> node_tets;
    std::uint64_t version = 0; ///< counts tet additions and removals

private:
    std::vector<std::int32_t> free_;
};

class Optimiser {
public:
    using Face = std::array<std::int32_t, 3>;

    Optimiser(EditMesh& m, const NodeConstraints& c, const OptimiseOptions& o)
        : m_(m), c_(c), mobility_(c.mobility), curve_(c.curve), boundary_flips_(o.boundary_flips),
          grad_below_(o.gradient_below), mean_above_(o.mean_above) {}

    void set_mean_above(double q) { mean_above_ = q; }

    /// The global mean polish (OptimiseOptions::mean_polish_iterations): limited-memory BFGS
    /// ascent of sum_t phi(Q_t) over every movable node at once, phi(Q) = Q - 1000 (floor +
    /// 0.005 - Q)^2 below floor + 0.005, else Q. Constrained nodes move along their entities
    /// (the gradient projected by the numerical Jacobian of `project`, each trial point
    /// projected). A step is taken only if no tet falls below min(the mesh's Q min, floor) and
    /// the sum rises (Armijo); nodes whose trial position the hooks refuse (admissibility, a
    /// curve node passing its neighbour, a boundary face gaining a defect) are held where they
    /// are for the rest of the polish. The mesh's topology does not change. Returns the number
    /// of steps taken.
    int mean_polish(int iterations, double floor) {
        std::vector<std::int32_t> tl;
        for (std::size_t t = 0; t < m_.tets.size(); ++t)
            if (m_.alive[t])
                tl.push_back(static_cast<std::int32_t>(t));
        std::vector<std::int32_t> slot(m_.tets.size(), -1);
        for (std::size_t k = 0; k < tl.size(); ++k)
            slot[static_cast<std::size_t>(tl[k])] = static_cast<std::int32_t>(k);
        std::vector<std::size_t> nodes;
        for (std::size_t i = 0; i < m_.x.size(); ++i)
            if (!m_.node_tets[i].empty() && mobility_[i] != NodeMobility::fixed)
                nodes.push_back(i);
        const std::size_t nt = tl.size(), nv = nodes.size();
        if (nt == 0 || nv == 0 || iterations <= 0)
            return 0;
        constexpr std::size_t kNone = static_cast<std::size_t>(-1);
        std::vector<std::size_t> var(m_.x.size(), kNone); // node -> its index in `nodes`
        for (std::size_t k = 0; k < nv; ++k)
            var[nodes[k]] = k;
        // The hard floor: min(the mesh's Q min, floor), set from the first evaluation (the same
        // arithmetic as every later one).
        double hard = -2;
        const double soft = floor + 0.005;
        const auto phi = [&](double q) {
            const double d = std::max(0.0, soft - q);
            return q - 1000.0 * d * d;
        };
        const auto dphi = [&](double q) { return 1.0 + 2000.0 * std::max(0.0, soft - q); };

        // The mesh's boundary faces and their verdicts now.
        std::vector<BFace> bf;
        std::vector<unsigned> off0;
        if (c_.face_defects) {
            copy_tets(tl);
            collect_boundary_faces(scratch_, nullptr, 0, bf);
            judge(bf);
            off0 = off_;
        }
        // Each node's shortest edge, the length scale of its steps.
        std::vector<double> len(nv, 0.0);
        for (std::size_t k = 0; k < nv; ++k) {
            double l = 1e300;
            for (std::int32_t t : m_.node_tets[nodes[k]])
                for (std::int32_t w : m_.tets[static_cast<std::size_t>(t)])
                    if (static_cast<std::size_t>(w) != nodes[k])
                        l = std::min(l, norm(m_.x[static_cast<std::size_t>(w)] - m_.x[nodes[k]]));
            len[k] = l;
        }
        std::vector<std::uint8_t> held(nv, 0);
        std::vector<std::array<double, 9>> proj(nv);
        const auto tangents = [&]() { // the projection's Jacobian at each constrained node
            for (std::size_t k = 0; k < nv; ++k) {
                auto& J = proj[k];
                J = {1, 0, 0, 0, 1, 0, 0, 0, 1};
                if (held[k] || mobility_[nodes[k]] != NodeMobility::constrained)
                    continue;
                const double e = 1e-5 * len[k];
                for (int a = 0; a < 3 && !held[k]; ++a) {
                    Vec3 p = m_.x[nodes[k]], q = p;
                    (a == 0 ? p.x : a == 1 ? p.y : p.z) += e;
                    (a == 0 ? q.x : a == 1 ? q.y : q.z) -= e;
                    if (!c_.project(nodes[k], p) || !c_.project(nodes[k], q)) {
                        held[k] = 1;
                        break;
                    }
                    const Vec3 col = (p - q) * (0.5 / e);
                    J[static_cast<std::size_t>(a)] = col.x;
                    J[static_cast<std::size_t>(3 + a)] = col.y;
                    J[static_cast<std::size_t>(6 + a)] = col.z;
                }
            }
        };
        // Each node's corners among the tets (tet slot * 4 + corner), for the gradient's gather.
        std::vector<std::size_t> inc_start(nv + 1, 0), inc;
        for (std::size_t k = 0; k < nv; ++k) {
            for (std::int32_t t : m_.node_tets[nodes[k]]) {
                const Tet& tt = m_.tets[static_cast<std::size_t>(t)];
                const auto j = static_cast<std::size_t>(
                    std::find(tt.begin(), tt.end(), static_cast<std::int32_t>(nodes[k])) -
                    tt.begin());
                inc.push_back(4 * static_cast<std::size_t>(slot[static_cast<std::size_t>(t)]) + j);
            }
            inc_start[k + 1] = inc.size();
        }
        std::vector<double> qt(nt);
        std::vector<std::array<Vec3, 4>> gt(nt);
        int evaluations = 0, n_floor = 0, n_half = 0, n_refused = 0;
        std::vector<std::size_t> again;
        // Q and its phi-weighted gradient of the tet in slot k.
        const auto eval_tet = [&](std::size_t k) {
            const Tet& t = m_.tets[static_cast<std::size_t>(tl[k])];
            const auto X = [&](std::size_t j) { return m_.x[static_cast<std::size_t>(t[j])]; };
            qt[k] = radius_ratio_gradient(X(0), X(1), X(2), X(3), gt[k].data());
            const double w = dphi(qt[k]);
            for (Vec3& v : gt[k])
                v *= w;
        };
        // eval_tet on every slot (or on `some`), then phi summed over all tets at the current
        // positions; false if a tet is below `hard`.
        const auto evaluate = [&](const std::vector<std::size_t>* some, double& F) {
            const auto n = static_cast<std::ptrdiff_t>(some ? some->size() : nt);
#pragma omp parallel for schedule(static)
            for (std::ptrdiff_t k = 0; k < n; ++k)
                eval_tet(some ? (*some)[static_cast<std::size_t>(k)] : static_cast<std::size_t>(k));
            evaluations += some == nullptr;
            F = 0; // summed in order: the same result on any number of threads
            bool ok = true;
            for (double q : qt) {
                F += phi(q);
                ok = ok && q >= hard;
            }
            return ok;
        };
        std::vector<double> g(3 * nv), d(3 * nv);
        const auto gradient = [&]() {
            const auto n = static_cast<std::ptrdiff_t>(nv);
#pragma omp parallel for schedule(static)
            for (std::ptrdiff_t kk = 0; kk < n; ++kk) {
                const auto k = static_cast<std::size_t>(kk);
                Vec3 s{};
                if (!held[k])
                    for (std::size_t e = inc_start[k]; e < inc_start[k + 1]; ++e)
                        s += gt[inc[e] / 4][inc[e] % 4];
                const auto& J = proj[k];
                g[3 * k] = J[0] * s.x + J[1] * s.y + J[2] * s.z;
                g[3 * k + 1] = J[3] * s.x + J[4] * s.y + J[5] * s.z;
                g[3 * k + 2] = J[6] * s.x + J[7] * s.y + J[8] * s.z;
            }
        };
        const auto vdot = [](const std::vector<double>& a, const std::vector<double>& b) {
            double s = 0;
            for (std::size_t i = 0; i < a.size(); ++i)
                s += a[i] * b[i];
            return s;
        };
        constexpr std::size_t kMemory = 8;
        std::vector<std::vector<double>> ss, ys;
        std::vector<double> rho;
        std::vector<Vec3> x0(nv);
        double F = 0;
        tangents();
        evaluate(nullptr, F);
        hard = std::min(floor, *std::min_element(qt.begin(), qt.end()));
        gradient();
        int steps = 0, stalls = 0;
        for (int it = 0; it < iterations; ++it) {
            // The direction: the two-loop recursion on the (ascent) gradient.
            d = g;
            std::vector<double> al(ss.size());
            for (std::size_t i = ss.size(); i-- > 0;) {
                al[i] = rho[i] * vdot(ss[i], d);
                for (std::size_t j = 0; j < d.size(); ++j)
                    d[j] -= al[i] * ys[i][j];
            }
            if (!ss.empty()) {
                const double gam = vdot(ss.back(), ys.back()) / vdot(ys.back(), ys.back());
                for (double& v : d)
                    v *= gam;
            } else { // steepest ascent, the largest step 5 % of the node's shortest edge
                double r = 0;
                for (std::size_t k = 0; k < nv; ++k)
                    r = std::max(r, std::sqrt(g[3 * k] * g[3 * k] + g[3 * k + 1] * g[3 * k + 1] +
                                              g[3 * k + 2] * g[3 * k + 2]) /
                                        len[k]);
                if (!(r > 0))
                    break;
                for (double& v : d)
                    v *= 0.05 / r;
            }
            for (std::size_t i = 0; i < ss.size(); ++i) {
                const double b = rho[i] * vdot(ys[i], d);
                for (std::size_t j = 0; j < d.size(); ++j)
                    d[j] += ss[i][j] * (al[i] - b);
            }
            for (std::size_t k = 0; k < nv; ++k)
                if (held[k])
                    d[3 * k] = d[3 * k + 1] = d[3 * k + 2] = 0;
            double slope = vdot(g, d);
            if (!(slope > 0)) {
                if (ss.empty())
                    break;
                ss.clear(), ys.clear(), rho.clear();
                continue;
            }
            for (std::size_t k = 0; k < nv; ++k)
                x0[k] = m_.x[nodes[k]];
            bool taken = false;
            double alpha = 1, F1 = 0;
            for (int trial = 0; trial < 40 && !taken; ++trial) {
                for (std::size_t k = 0; k < nv; ++k) {
                    Vec3 y = x0[k];
                    if (!held[k]) {
                        y += alpha * Vec3{d[3 * k], d[3 * k + 1], d[3 * k + 2]};
                        if (mobility_[nodes[k]] == NodeMobility::constrained &&
                            !c_.project(nodes[k], y)) {
                            held[k] = 1;
                            y = x0[k];
                        }
                    }
                    m_.x[nodes[k]] = y;
                }
                bool above = evaluate(nullptr, F1);
                // Tets the step would take below the floor: their nodes sit this step out (back
                // where they were), and only the tets around them are evaluated again.
                for (int hold = 0; !above && hold < 4; ++hold) {
                    ++n_floor;
                    again.clear();
                    for (std::size_t k = 0; k < nt; ++k)
                        if (qt[k] < hard)
                            for (std::int32_t v : m_.tets[static_cast<std::size_t>(tl[k])]) {
                                const std::size_t j = var[static_cast<std::size_t>(v)];
                                if (j == kNone)
                                    continue;
                                d[3 * j] = d[3 * j + 1] = d[3 * j + 2] = 0;
                                m_.x[nodes[j]] = x0[j];
                                for (std::int32_t t : m_.node_tets[nodes[j]])
                                    again.push_back(static_cast<std::size_t>(
                                        slot[static_cast<std::size_t>(t)]));
                            }
                    std::sort(again.begin(), again.end());
                    again.erase(std::unique(again.begin(), again.end()), again.end());
                    above = evaluate(&again, F1);
                }
                slope = vdot(g, d);
                if (!(slope > 0))
                    break;
                if (!above || !(F1 >= F + 1e-4 * alpha * slope)) {
                    alpha *= 0.5;
                    ++n_half;
                    continue;
                }
                // The hooks' verdicts on the nodes that moved.
                bool refused = false;
                for (std::size_t k = 0; k < nv; ++k) {
                    const std::size_t v = nodes[k];
                    if (held[k] ||
                        (m_.x[v].x == x0[k].x && m_.x[v].y == x0[k].y && m_.x[v].z == x0[k].z))
                        continue;
                    if (!admissible(v, m_.x[v]) || passes_curve_node(v, x0[k], m_.x[v])) {
                        held[k] = 1;
                        refused = true;
                    }
                }
                if (c_.face_defects) {
                    std::vector<BFace> one(1);
                    for (std::size_t f = 0; f < bf.size(); ++f) {
                        bool moved = false;
                        for (std::int32_t v : bf[f].f)
                            moved = moved || mobility_[static_cast<std::size_t>(v)] ==
                                                 NodeMobility::constrained;
                        if (!moved)
                            continue;
                        one[0] = bf[f];
                        judge(one);
                        if ((off_[0] & ~off0[f]) == 0)
                            continue;
                        for (std::int32_t v : bf[f].f)
                            if (var[static_cast<std::size_t>(v)] != kNone)
                                held[var[static_cast<std::size_t>(v)]] = 1;
                        refused = true;
                    }
                }
                if (refused) { // try again without the held nodes
                    ++n_refused;
                    for (std::size_t k = 0; k < nv; ++k)
                        if (held[k])
                            d[3 * k] = d[3 * k + 1] = d[3 * k + 2] = 0;
                    slope = vdot(g, d);
                    if (!(slope > 0))
                        break;
                    continue;
                }
                taken = true;
            }
            if (!taken) {
                for (std::size_t k = 0; k < nv; ++k)
                    m_.x[nodes[k]] = x0[k];
                evaluate(nullptr, F);
                if (ss.empty() || ++stalls > 2)
                    break;
                ss.clear(), ys.clear(), rho.clear();
                continue;
            }
            ++steps;
            stalls = 0;
            const double gain = F1 - F;
            F = F1;
            const std::vector<double> g0 = g;
            if (it % 10 == 9)
                tangents();
            gradient(); // qt and gt are those of the accepted trial
            std::vector<double> s(3 * nv), y(3 * nv);
            for (std::size_t k = 0; k < nv; ++k) {
                const Vec3 dx = m_.x[nodes[k]] - x0[k];
                s[3 * k] = dx.x, s[3 * k + 1] = dx.y, s[3 * k + 2] = dx.z;
            }
            for (std::size_t j = 0; j < y.size(); ++j)
                y[j] = g0[j] - g[j];
            const double sy = vdot(s, y);
            if (sy > 1e-12 * std::sqrt(vdot(s, s) * vdot(y, y))) {
                if (ss.size() == kMemory) {
                    ss.erase(ss.begin()), ys.erase(ys.begin()), rho.erase(rho.begin());
                }
                ss.push_back(std::move(s)), ys.push_back(std::move(y)), rho.push_back(1.0 / sy);
            }
            if (gain < 1e-12 * static_cast<double>(nt))
                break;
        }
        std::size_t nheld = 0;
        for (auto h : held)
            nheld += h;
        log::debug("mean polish: {} steps, {} evaluations ({} floor holds, {} halvings, {} "
                   "refusals), {} nodes held",
                   steps, evaluations, n_floor, n_half, n_refused, nheld);
        for (std::size_t k = 0; k < nt; ++k)
            m_.q[static_cast<std::size_t>(tl[k])] = qt[k];
        ++m_.version; // positions changed: no cached verdict holds
        last_.node = kNoNode;
        return steps;
    }

    /// The defects (NodeConstraints::face_defects) of the boundary faces among `tets` (faces
    /// only one of them has) that hold one of `nodes`, at the current positions: the number of
    /// faces with each kind, {off the surface, facing in}; `off_` gets every such face's bits,
    /// in the order of their sorted nodes. Zero without the hook.
    std::array<int, 2> off_faces(const std::vector<Tet>& tets, const std::int32_t* nodes,
                                 std::size_t nn) {
        off_.clear();
        if (!c_.face_defects)
            return {0, 0};
        collect_boundary_faces(tets, nodes, nn, bfaces_);
        return judge(bfaces_);
    }
    /// A boundary face: its nodes and the fourth node of its tet.
    struct BFace {
        Face f;
        std::int32_t apex;
    };
    /// The boundary faces among `tets` that hold one of `nodes` (all of them for nullptr), in the
    /// order of their sorted nodes.
    void collect_boundary_faces(const std::vector<Tet>& tets, const std::int32_t* nodes,
                                std::size_t nn, std::vector<BFace>& out) {
        out.clear();
        faces_.clear();
        for (const Tet& tt : tets)
            for (std::size_t k = 0; k < 4; ++k) {
                Face f{};
                std::size_t n = 0;
                bool held = false;
                for (std::size_t j = 0; j < 4; ++j)
                    if (j != k) {
                        f[n++] = tt[j];
                        held = held || nodes == nullptr ||
                               std::find(nodes, nodes + nn, tt[j]) != nodes + nn;
                    }
                if (!held)
                    continue;
                Face key = f;
                std::sort(key.begin(), key.end());
                faces_.push_back({key, f, tt[k]});
            }
        std::sort(faces_.begin(), faces_.end(),
                  [](const FaceUse& a, const FaceUse& b) { return a.key < b.key; });
        for (std::size_t i = 0; i < faces_.size();) {
            std::size_t j = i + 1;
            while (j < faces_.size() && faces_[j].key == faces_[i].key)
                ++j;
            if (j == i + 1)
                out.push_back({faces_[i].face, faces_[i].apex});
            i = j;
        }
    }
    /// The hook's verdicts on `faces` at the current positions, into off_, and the number of
    /// faces with each defect.
    std::array<int, 2> judge(const std::vector<BFace>& faces) {
        const auto X = [&](std::int32_t v) { return m_.x[static_cast<std::size_t>(v)]; };
        off_.clear();
        std::array<int, 2> bad{0, 0};
        for (const BFace& bf : faces) {
            Face f = bf.f;
            // Outward: away from the tet's fourth node.
            if (dot(cross(X(f[1]) - X(f[0]), X(f[2]) - X(f[0])), X(bf.apex) - X(f[0])) > 0)
                std::swap(f[1], f[2]);
            off_.push_back(c_.face_defects(X(f[0]), X(f[1]), X(f[2])));
            bad[0] += (off_.back() & NodeConstraints::kOffSurface) != 0;
            bad[1] += (off_.back() & NodeConstraints::kFacingIn) != 0;
        }
        return bad;
    }
    /// After a move of nodes (same tets): has a boundary face a defect at the new positions
    /// (`off_` now) that it had not at the old ones (`before`, off_ then)?
    bool pulls_off(const std::vector<unsigned>& before) const {
        for (std::size_t i = 0; i < off_.size(); ++i)
            if ((off_[i] & ~before[i]) != 0)
                return true;
        return false;
    }
    /// No more faces with either defect than before.
    static bool no_more(const std::array<int, 2>& after, const std::array<int, 2>& before) {
        return after[0] <= before[0] && after[1] <= before[1];
    }
    /// The tets with ids `ids`, copied into scratch_.
    void copy_tets(const std::vector<std::int32_t>& ids) {
        scratch_.clear();
        for (std::int32_t t : ids)
            scratch_.push_back(m_.tets[static_cast<std::size_t>(t)]);
    }
    /// off_faces over the tets of node v's ball (its boundary faces kept while the mesh's
    /// topology stays).
    std::array<int, 2> off_faces_ball(std::size_t v) {
        off_.clear();
        if (!c_.face_defects)
            return {0, 0};
        if (ball_faces_.node != v || ball_faces_.version != m_.version) {
            copy_tets(m_.node_tets[v]);
            const auto vi = static_cast<std::int32_t>(v);
            collect_boundary_faces(scratch_, &vi, 1, ball_faces_.faces);
            ball_faces_.node = v;
            ball_faces_.version = m_.version;
        }
        return judge(ball_faces_.faces);
    }

    /// Would curve node vi, moved from x0 to y, pass a node of its curve among its neighbours'
    /// neighbours (NodeConstraints::curve)? Such a node lies ahead of x0 along the move and no
    /// farther from x0 than y is.
    bool passes_curve_node(std::size_t vi, const Vec3& x0, const Vec3& y) const {
        if (curve_.empty() || curve_[vi] < 0)
            return false;
        const Vec3 d = y - x0;
        const double dd = dot(d, d);
        for (std::int32_t t : m_.node_tets[vi])
            for (std::int32_t w : m_.tets[static_cast<std::size_t>(t)])
                for (std::int32_t t2 : m_.node_tets[static_cast<std::size_t>(w)])
                    for (std::int32_t u : m_.tets[static_cast<std::size_t>(t2)]) {
                        const auto ui = static_cast<std::size_t>(u);
                        if (ui == vi || curve_[ui] != curve_[vi])
                            continue;
                        const Vec3 r = m_.x[ui] - x0;
                        const double s = dot(r, d);
                        if (s > 0 && dot(r, r) <= dd)
                            return true;
                    }
        return false;
    }

    /// May node vi go to y? Constrained nodes stay on their entity (the caller projects);
    /// free ones ask the admissibility hook with the region of their ball.
    bool admissible(std::size_t vi, const Vec3& y) const {
        if (!c_.admissible || mobility_[vi] != NodeMobility::free || m_.node_tets[vi].empty())
            return true;
        return c_.admissible(vi, m_.region[static_cast<std::size_t>(m_.node_tets[vi][0])], y);
    }

    /// Splits edge (a, b) at its midpoint (moved onto the entity the split hook chooses) if the
    /// edge's star, each tet cut in two, is lexicographically better.
    bool split_edge(std::int32_t a, std::int32_t b) {
        if (!c_.split)
            return false;
        m_.tets_with(a, b, star_);
        if (star_.empty())
            return false;
        const std::size_t id = m_.x.size();
        Vec3 y = 0.5 * (m_.x[static_cast<std::size_t>(a)] + m_.x[static_cast<std::size_t>(b)]);
        NodeMobility mob = NodeMobility::free;
        if (!c_.split(static_cast<std::size_t>(a), static_cast<std::size_t>(b), id, y, mob))
            return false;
        m_.x.push_back(y);
        const auto v = static_cast<std::int32_t>(id);
        old_q_.clear();
        new_q_.clear();
        std::vector<Tet> made;
        for (std::int32_t t : star_) {
            const Tet& tt = m_.tets[static_cast<std::size_t>(t)];
            old_q_.push_back(m_.q[static_cast<std::size_t>(t)]);
            Tet ta = tt, tb = tt; // replace b by v in one half, a by v in the other
            for (int k = 0; k < 4; ++k) {
                if (tt[static_cast<std::size_t>(k)] == b)
                    ta[static_cast<std::size_t>(k)] = v;
                if (tt[static_cast<std::size_t>(k)] == a)
                    tb[static_cast<std::size_t>(k)] = v;
            }
            for (const Tet& nt : {ta, tb}) {
                new_q_.push_back(m_.quality(nt));
                made.push_back(nt);
            }
        }
        bool ok = true;
        for (double qq : new_q_)
            ok = ok && qq > 0;
        cand_ = new_q_;
        if (ok && mob == NodeMobility::free && c_.admissible)
            ok = c_.admissible(id, m_.region[static_cast<std::size_t>(star_[0])], y);
        ok = ok && lex_better(cand_, old_q_);
        if (ok && c_.face_defects && mob == NodeMobility::constrained) {
            // A boundary edge: its halves' faces against the old ones, no more of them off the
            // surface (the star's hull faces, holding a or b, are in both counts). Not judged by
            // facing: the halves of a face keep its normal but, by a sharp edge, not always
            // its verdict (the gradient there can be the other surface's), and Q min fell
            // from 0.55 to 0.36 on a lens of a sphere and a cylinder with that test.
            copy_tets(star_);
            const std::array<std::int32_t, 3> abv{a, b, v};
            const auto before = off_faces(scratch_, abv.data(), 2);
            ok = off_faces(made, abv.data(), 3)[0] <= before[0];
        }
        if (!ok) {
            m_.x.pop_back();
            return false;
        }
        m_.node_tets.emplace_back();
        mobility_.push_back(mob);
        if (!curve_.empty())
            curve_.push_back(mob == NodeMobility::constrained &&
                                     curve_[static_cast<std::size_t>(a)] ==
                                         curve_[static_cast<std::size_t>(b)]
                                 ? curve_[static_cast<std::size_t>(a)]
                                 : -1);
        std::vector<std::int32_t> regions;
        for (std::int32_t t : star_)
            regions.push_back(m_.region[static_cast<std::size_t>(t)]);
        for (std::int32_t t : std::vector<std::int32_t>(star_))
            m_.remove(t);
        for (std::size_t i = 0; i < made.size(); ++i)
            m_.add(made[i], regions[i / 2]);
        return true;
    }

    /// Collapses node b onto its neighbour a (b disappears; the tets of edge (a, b) go, b's other
    /// tets get a instead) if b's ball becomes lexicographically better. Free nodes b may go;
    /// others only where the collapse hook allows it, along a boundary edge, and with every
    /// boundary face they touch turning by less than 15 degrees. Topology is checked by the
    /// boundary faces around a and b: those after the collapse must be those before, with b
    /// replaced by a.
    bool collapse(std::int32_t b, std::int32_t a, bool midpoint) {
        const auto bi = static_cast<std::size_t>(b);
        if (mobility_[bi] == NodeMobility::fixed)
            return false;
        const bool free_b = mobility_[bi] == NodeMobility::free;
        if (!free_b && !(c_.collapse && c_.collapse(bi, static_cast<std::size_t>(a))))
            return false;
        const auto& ball_b = m_.node_tets[bi];
        const auto& ball_a = m_.node_tets[static_cast<std::size_t>(a)];
        if (ball_b.empty())
            return false;
        const std::int32_t reg = m_.region[static_cast<std::size_t>(ball_b[0])];
        const auto ai = static_cast<std::size_t>(a);
        made_.clear();
        keep_a_.clear();
        bool edge = false;
        for (std::int32_t t : ball_b) {
            if (m_.region[static_cast<std::size_t>(t)] != reg)
                return false;
            Tet tt = m_.tets[static_cast<std::size_t>(t)];
            if (std::find(tt.begin(), tt.end(), a) != tt.end()) {
                edge = true;
                continue;
            }
            for (auto& v : tt)
                if (v == b)
                    v = a;
            made_.push_back(tt);
        }
        if (!edge || made_.empty())
            return false;
        for (std::int32_t t : ball_a) {
            const Tet& tt = m_.tets[static_cast<std::size_t>(t)];
            if (std::find(tt.begin(), tt.end(), b) == tt.end())
                keep_a_.push_back(t);
        }
        const auto X = [&](std::int32_t v) { return m_.x[static_cast<std::size_t>(v)]; };
        {
            // No edge may grow beyond kCollapseStretch times the mean edge of b's ball (a curve
            // node merged into its neighbour leaves a chord of twice the spacing).
            double sum = 0, longest = 0;
            int n = 0;
            for (std::int32_t t : ball_b)
                for (std::int32_t v : m_.tets[static_cast<std::size_t>(t)])
                    if (v != b) {
                        sum += norm(X(v) - X(b));
                        ++n;
                        longest = std::max(longest, norm(X(v) - X(a)));
                    }
            if (longest > kCollapseStretch * sum / n)
                return false;
        }
        // The merged node stays at a, or goes to the midpoint of the edge (projected onto a's
        // entity); both balls are judged, since a's other tets move with it.
        std::vector<double> old_all;
        for (std::int32_t t : ball_b)
            old_all.push_back(m_.q[static_cast<std::size_t>(t)]);
        for (std::int32_t t : keep_a_)
            old_all.push_back(m_.q[static_cast<std::size_t>(t)]);
        const Vec3 xa = m_.x[ai];
        bool found = false;
        for (int pos = midpoint ? 1 : 0; pos < (midpoint ? 2 : 1) && !found; ++pos) {
            Vec3 y = xa;
            if (pos == 1) {
                if (mobility_[ai] == NodeMobility::fixed)
                    break;
                y = 0.5 * (xa + m_.x[bi]);
                if (mobility_[ai] == NodeMobility::constrained && !c_.project(ai, y))
                    break;
            }
            m_.x[ai] = y;
            new_q_.clear();
            bool ok = true;
            for (const Tet& tt : made_) {
                const double qq = m_.quality(tt);
                ok = ok && qq > 0;
                new_q_.push_back(qq);
            }
            keep_q_.clear();
            for (std::int32_t t : keep_a_) {
                const double qq = m_.quality(m_.tets[static_cast<std::size_t>(t)]);
                ok = ok && qq > 0;
                keep_q_.push_back(qq);
            }
            if (!ok)
                continue;
            cand_ = new_q_;
            if (pos == 0) {
                // a stays: its other tets do not change.
                old_q_.assign(old_all.begin(),
                              old_all.begin() + static_cast<std::ptrdiff_t>(ball_b.size()));
            } else {
                cand_.insert(cand_.end(), keep_q_.begin(), keep_q_.end());
                old_q_ = old_all;
            }
            found = lex_better(cand_, old_q_) && (pos == 0 || admissible(ai, y));
        }
        if (!found) {
            m_.x[ai] = xa;
            return false;
        }
        bool ok = collapse_topology(a, b, free_b);
        if (ok && c_.face_defects && (!free_b || mobility_[ai] == NodeMobility::constrained)) {
            // The boundary faces around a after the collapse against those around a and b
            // before: no more with either defect.
            scratch_ = made_;
            for (std::int32_t t : keep_a_)
                scratch_.push_back(m_.tets[static_cast<std::size_t>(t)]);
            const auto after = off_faces(scratch_, &a, 1);
            const Vec3 y = m_.x[ai];
            m_.x[ai] = xa;
            union_.assign(ball_a.begin(), ball_a.end());
            union_.insert(union_.end(), ball_b.begin(), ball_b.end());
            std::sort(union_.begin(), union_.end());
            union_.erase(std::unique(union_.begin(), union_.end()), union_.end());
            copy_tets(union_);
            const std::array<std::int32_t, 2> ab{a, b};
            const auto before = off_faces(scratch_, ab.data(), 2);
            m_.x[ai] = y;
            ok = no_more(after, before);
        }
        if (!ok) {
            m_.x[ai] = xa;
            return false;
        }
        for (std::size_t i = 0; i < keep_a_.size(); ++i)
            m_.q[static_cast<std::size_t>(keep_a_[i])] = keep_q_[i];
        for (std::int32_t t : std::vector<std::int32_t>(ball_b))
            m_.remove(t);
        for (const Tet& tt : made_)
            m_.add(tt, reg);
        mobility_[bi] = NodeMobility::fixed;
        ++collapsed_;
        return true;
    }

    /// The topology and boundary tests of collapse(b -> a), with a where it would go.
    bool collapse_topology(std::int32_t a, std::int32_t b, bool free_b) {
        const auto& ball_b = m_.node_tets[static_cast<std::size_t>(b)];
        const auto& ball_a = m_.node_tets[static_cast<std::size_t>(a)];
        // Faces holding a or b before (all their tets are in the two balls) and a after.
        static constexpr int kF[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};
        std::map<Face, std::pair<int, Face>> before, after;
        const auto count = [&](const Tet& tt, std::int32_t u, std::int32_t w, auto& into) {
            for (const auto& f : kF) {
                const Face o{tt[static_cast<std::size_t>(f[0])], tt[static_cast<std::size_t>(f[1])],
                             tt[static_cast<std::size_t>(f[2])]};
                if (std::find(o.begin(), o.end(), u) == o.end() &&
                    std::find(o.begin(), o.end(), w) == o.end())
                    continue;
                Face k = o;
                std::sort(k.begin(), k.end());
                auto& e = into[k];
                ++e.first;
                e.second = o;
            }
        };
        for (std::int32_t t : ball_b)
            count(m_.tets[static_cast<std::size_t>(t)], a, b, before);
        for (std::int32_t t : ball_a) {
            const Tet& tt = m_.tets[static_cast<std::size_t>(t)];
            if (std::find(tt.begin(), tt.end(), b) == tt.end()) {
                count(tt, a, b, before);
                count(tt, a, a, after);
            }
        }
        for (const Tet& tt : made_)
            count(tt, a, a, after);
        std::vector<Face> bo, bn;
        bool boundary_edge = false;
        const auto X = [&](std::int32_t v) { return m_.x[static_cast<std::size_t>(v)]; };
        const auto normal = [&](const Face& f) {
            return geometry::normalized(cross(X(f[1]) - X(f[0]), X(f[2]) - X(f[0])));
        };
        for (const auto& [k, e] : before) {
            if (e.first != 1)
                continue;
            Face o = e.second;
            const bool has_a = std::find(o.begin(), o.end(), a) != o.end();
            const bool has_b = std::find(o.begin(), o.end(), b) != o.end();
            if (has_a && has_b) {
                boundary_edge = true;
                continue; // degenerates
            }
            if (has_b) {
                const Vec3 n0 = normal(o);
                for (auto& v : o)
                    if (v == b)
                        v = a;
                if (dot(n0, normal(o)) < kCoplanarCos)
                    return false;
            }
            std::sort(o.begin(), o.end());
            bo.push_back(o);
        }
        if (!free_b && !boundary_edge)
            return false;
        for (const auto& [k, e] : after) {
            if (e.first > 2)
                return false;
            if (e.first == 1)
                bn.push_back(k);
        }
        std::sort(bo.begin(), bo.end());
        if (bo != bn) // bn is sorted (map order); bo must not repeat either
            return false;
        // Every boundary face through an edge (a, w) holds a, so is in bn: no such edge may end
        // up on more than two (b's boundary fan and a's meeting along an edge both had).
        std::map<std::int32_t, int> edge_faces;
        for (const Face& f : bn)
            for (std::int32_t w : f)
                if (w != a && ++edge_faces[w] > 2)
                    return false;
        return true;
    }
    std::size_t collapsed() const {
        return collapsed_;
    }

    /// The retriangulation of one region's part of the star of edge (a, b).
    struct Plan {
        std::array<std::int32_t, kMaxRing> ring{};
        std::size_t m = 0;
        bool closed = false;
        double best = -2.0; ///< the worst new tet's Q
        std::int32_t region = 0;
        std::vector<std::array<std::size_t, 3>> tris;
    };

    /// Chains the tets `sub` of the star of (a, b) into a ring (closed: interior edge) or a chain
    /// (open: its end faces (a, b, r_0), (a, b, r_m) lie on the boundary or an interface) and
    /// finds by dynamic programming the triangulation of the ring polygon with the best worst
    /// tet. False if the star is not simple, too large, or an open chain's end faces are not
    /// coplanar (a feature edge).
    bool plan_chain(std::int32_t a, std::int32_t b, const std::vector<std::int32_t>& sub,
                    bool allow_empty, Plan& plan) {
        const std::size_t n = sub.size();
        if (n < 1 || n > static_cast<std::size_t>(kMaxRing))
            return false;
        plan.region = m_.region[static_cast<std::size_t>(sub[0])];
        std::array<std::array<std::int32_t, 2>, kMaxRing> pairs{};
        for (std::size_t i = 0; i < n; ++i) {
            int k = 0;
            for (std::int32_t v : m_.tets[static_cast<std::size_t>(sub[i])])
                if (v != a && v != b)
                    pairs[i][static_cast<std::size_t>(k++)] = v;
        }
        std::array<bool, kMaxRing> used{};
        ring_.assign({pairs[0][0], pairs[0][1]});
        used[0] = true;
        std::size_t count = 1;
        for (bool progress = true; count < n && progress;) {
            progress = false;
            for (std::size_t i = 0; i < n && !progress; ++i) {
                if (used[i])
                    continue;
                for (int s = 0; s < 2 && !progress; ++s) {
                    const std::int32_t here = pairs[i][static_cast<std::size_t>(s)];
                    const std::int32_t other = pairs[i][static_cast<std::size_t>(1 - s)];
                    if (here == ring_.back())
                        ring_.push_back(other);
                    else if (here == ring_.front())
                        ring_.insert(ring_.begin(), other);
                    else
                        continue;
                    used[i] = progress = true;
                    ++count;
                }
            }
        }
        if (count < n)
            return false; // not a simple star
        plan.closed = ring_.size() > 2 && ring_.front() == ring_.back();
        if (plan.closed)
            ring_.pop_back();
        const std::size_t m = ring_.size();
        plan.m = m;
        // m = 2 (one tet, a flat sliver on an interface) leaves no tet on this side.
        if (m < (allow_empty && !plan.closed ? 2u : 3u) || m > static_cast<std::size_t>(kMaxRing) ||
            (!plan.closed && !boundary_flips_))
            return false;
        const auto X = [&](std::int32_t v) { return m_.x[static_cast<std::size_t>(v)]; };
        if (!plan.closed) {
            // The two faces at the chain's ends must be nearly coplanar, so that the new faces
            // (r_0, r_m, a), (r_0, r_m, b) stay on the surface (no feature edge).
            const Vec3 n1 = geometry::normalized(cross(X(b) - X(a), X(ring_.front()) - X(a)));
            const Vec3 n2 = geometry::normalized(cross(X(b) - X(a), X(ring_.back()) - X(a)));
            if (std::abs(dot(n1, n2)) < kCoplanarCos)
                return false;
        }
        auto& ring = plan.ring;
        std::copy(ring_.begin(), ring_.end(), ring.begin());
        if (signed_volume(X(a), X(b), X(ring[0]), X(ring[1])) < 0)
            std::reverse(ring.begin(), ring.begin() + static_cast<std::ptrdiff_t>(m));
        // Quality of the two tets over ring triangle (i, j, k): (ri, rj, rk, b), (rj, ri, rk, a).
        auto tri_q = [&](std::size_t i, std::size_t j, std::size_t k) {
            const double qb = radius_ratio(X(ring[i]), X(ring[j]), X(ring[k]), X(b));
            const double qa = radius_ratio(X(ring[j]), X(ring[i]), X(ring[k]), X(a));
            return std::min(qa, qb);
        };
        double best[kMaxRing][kMaxRing];
        int pick[kMaxRing][kMaxRing];
        for (std::size_t i = 0; i + 1 < m; ++i)
            best[i][i + 1] = 2.0;
        for (std::size_t len = 2; len < m; ++len)
            for (std::size_t i = 0; i + len < m; ++i) {
                const std::size_t j = i + len;
                best[i][j] = -2.0;
                pick[i][j] = -1;
                for (std::size_t k = i + 1; k < j; ++k) {
                    const double v = std::min({tri_q(i, k, j), best[i][k], best[k][j]});
                    if (v > best[i][j]) {
                        best[i][j] = v;
                        pick[i][j] = static_cast<int>(k);
                    }
                }
            }
        plan.best = m < 3 ? 2.0 : best[0][m - 1];
        if (plan.best <= 0)
            return false;
        plan.tris.clear();
        std::vector<std::pair<std::size_t, std::size_t>> stack{{0, m - 1}};
        while (!stack.empty()) {
            const auto [i, j] = stack.back();
            stack.pop_back();
            if (j - i < 2)
                continue;
            const auto k = static_cast<std::size_t>(pick[i][j]);
            plan.tris.push_back({i, k, j});
            stack.emplace_back(i, k);
            stack.emplace_back(k, j);
        }
        return true;
    }

    /// Removes edge (a, b) if a retriangulation of its star is better: a closed ring (interior
    /// edge), an open chain (boundary edge), or two open chains of two regions that share their
    /// end nodes (an interface edge: both sides get the same new edge, so the interface stays
    /// conforming and on its surface).
    bool remove_edge(std::int32_t a, std::int32_t b) {
        m_.tets_with(a, b, star_);
        if (star_.size() < 2 || star_.size() > static_cast<std::size_t>(2 * kMaxRing))
            return false;
        const std::int32_t r0 = m_.region[static_cast<std::size_t>(star_[0])];
        sub_[0].clear();
        sub_[1].clear();
        for (std::int32_t t : star_) {
            const std::int32_t r = m_.region[static_cast<std::size_t>(t)];
            if (r == r0) {
                sub_[0].push_back(t);
            } else if (sub_[1].empty() || r == m_.region[static_cast<std::size_t>(sub_[1][0])]) {
                sub_[1].push_back(t);
            } else {
                return false; // three regions meet at this edge
            }
        }
        const int parts = sub_[1].empty() ? 1 : 2;
        double new_min = 2.0;
        for (int p = 0; p < parts; ++p) {
            if (!plan_chain(a, b, sub_[p], parts == 2, plans_[p]))
                return false;
            new_min = std::min(new_min, plans_[p].best);
        }
        if (parts == 2) {
            // Both chains open, with the same two end nodes.
            const Plan &p0 = plans_[0], &p1 = plans_[1];
            if (p0.closed || p1.closed)
                return false;
            const std::int32_t e0 = p0.ring[0], e1 = p0.ring[p0.m - 1];
            const std::int32_t f0 = p1.ring[0], f1 = p1.ring[p1.m - 1];
            if (!((e0 == f0 && e1 == f1) || (e0 == f1 && e1 == f0)))
                return false;
        }
        double old_min = 2.0;
        for (std::int32_t t : star_)
            old_min = std::min(old_min, m_.q[static_cast<std::size_t>(t)]);
        if (new_min <= old_min + 1e-12)
            return false;
        if (c_.face_defects && parts == 1 && !plans_[0].closed) {
            // A boundary edge: the new boundary faces (r_0, r_m, a), (r_0, r_m, b) against the
            // old (a, b, r_0), (a, b, r_m), no more with either defect (the star's hull faces
            // are in both counts).
            const std::array<std::int32_t, 2> ab{a, b};
            copy_tets(star_);
            const auto before = off_faces(scratch_, ab.data(), 2);
            scratch_.clear();
            const Plan& pl = plans_[0];
            for (const auto& t : pl.tris) {
                scratch_.push_back({pl.ring[t[0]], pl.ring[t[1]], pl.ring[t[2]], b});
                scratch_.push_back({pl.ring[t[1]], pl.ring[t[0]], pl.ring[t[2]], a});
            }
            if (!no_more(off_faces(scratch_, ab.data(), 2), before))
                return false;
        }
        for (std::int32_t t : std::vector<std::int32_t>(star_))
            m_.remove(t);
        for (int p = 0; p < parts; ++p) {
            const Plan& pl = plans_[p];
            for (const auto& t : pl.tris) {
                m_.add({pl.ring[t[0]], pl.ring[t[1]], pl.ring[t[2]], b}, pl.region);
                m_.add({pl.ring[t[1]], pl.ring[t[0]], pl.ring[t[2]], a}, pl.region);
            }
        }
        return true;
    }

    /// 2-3 flip of the face of tet t opposite its corner `skip`, if the result is better.
    bool flip23(std::int32_t t, int skip) {
        const Tet tt = m_.tets[static_cast<std::size_t>(t)];
        const std::int32_t d = tt[static_cast<std::size_t>(skip)];
        std::array<std::int32_t, 3> f{};
        for (int k = 0, o = 0; k < 4; ++k)
            if (k != skip)
                f[static_cast<std::size_t>(o++)] = tt[static_cast<std::size_t>(k)];
        const auto X = [&](std::int32_t v) { return m_.x[static_cast<std::size_t>(v)]; };
        if (signed_volume(X(f[0]), X(f[1]), X(f[2]), X(d)) < 0)
            std::swap(f[1], f[2]);
        // The other tet on this face.
        m_.tets_with(f[0], f[1], star_);
        std::int32_t u = -1, e = -1;
        for (std::int32_t s : star_) {
            if (s == t)
                continue;
            const Tet& st = m_.tets[static_cast<std::size_t>(s)];
            if (std::find(st.begin(), st.end(), f[2]) == st.end())
                continue;
            u = s;
            for (std::int32_t v : st)
                if (v != f[0] && v != f[1] && v != f[2])
                    e = v;
        }
        if (u < 0 ||
            m_.region[static_cast<std::size_t>(u)] != m_.region[static_cast<std::size_t>(t)])
            return false;
        const Tet n0{f[0], f[1], e, d}, n1{f[1], f[2], e, d}, n2{f[2], f[0], e, d};
        const double q0 = m_.quality(n0), q1 = m_.quality(n1), q2 = m_.quality(n2);
        const double new_min = std::min({q0, q1, q2});
        const double old_min =
            std::min(m_.q[static_cast<std::size_t>(t)], m_.q[static_cast<std::size_t>(u)]);
        if (new_min <= 0 || new_min <= old_min + 1e-12)
            return false;
        const std::int32_t reg = m_.region[static_cast<std::size_t>(t)];
        m_.remove(t);
        m_.remove(u);
        m_.add(n0, reg);
        m_.add(n1, reg);
        m_.add(n2, reg);
        return true;
    }

    /// Moves node v to a better position of its ball, if one of the candidates is better.
    bool smooth(std::int32_t v) {
        const auto vi = static_cast<std::size_t>(v);
        if (mobility_[vi] == NodeMobility::fixed)
            return false;
        const auto& ball = m_.node_tets[vi];
        if (ball.empty())
            return false;
        old_q_.clear();
        for (std::int32_t t : ball)
            old_q_.push_back(m_.q[static_cast<std::size_t>(t)]);
        const Vec3 x0 = m_.x[vi];
        // Candidate targets: mean ideal apex and mean neighbour.
        Vec3 ideal{}, lap{};
        double nl = 0;
        for (std::int32_t t : ball) {
            const Tet& tt = m_.tets[static_cast<std::size_t>(t)];
            int pos = 0;
            while (tt[static_cast<std::size_t>(pos)] != v)
                ++pos;
            // Face opposite v, ordered so that replacing v keeps the tet's orientation.
            Tet rep = tt;
            const Vec3 p[4] = {
                m_.x[static_cast<std::size_t>(rep[0])], m_.x[static_cast<std::size_t>(rep[1])],
                m_.x[static_cast<std::size_t>(rep[2])], m_.x[static_cast<std::size_t>(rep[3])]};
            Vec3 f[3];
            for (int k = 0, o = 0; k < 4; ++k)
                if (k != pos)
                    f[o++] = p[k];
            const Vec3 c = (f[0] + f[1] + f[2]) * (1.0 / 3.0);
            Vec3 nrm = geometry::normalized(cross(f[1] - f[0], f[2] - f[0]));
            if (dot(nrm, x0 - c) < 0)
                nrm = -nrm;
            const double l = (norm(f[1] - f[0]) + norm(f[2] - f[1]) + norm(f[0] - f[2])) / 3.0;
            ideal += c + nrm * (std::sqrt(2.0 / 3.0) * l);
            for (int k = 0; k < 3; ++k)
                lap += f[k];
            nl += 3;
        }
        ideal *= 1.0 / static_cast<double>(ball.size());
        lap *= 1.0 / nl;
        bool moved = false;
        for (const Vec3& target : {ideal, lap}) {
            for (double lam : {1.0, 0.5, 0.25})
                if ((moved = try_move(vi, x0 + lam * (target - x0))))
                    break;
            if (moved)
                break;
        }
        // Then gradient ascent on the ball's worst tet (see worst_gradient_step).
        double l = 0;
        for (std::int32_t t : ball)
            for (std::int32_t w : m_.tets[static_cast<std::size_t>(t)])
                l += norm(m_.x[static_cast<std::size_t>(w)] - m_.x[vi]);
        l /= 3.0 * static_cast<double>(ball.size());
        for (int it = 0; it < 4; ++it)
            if (worst_gradient_step(vi, l))
                moved = true;
            else
                break;
        return moved;
    }

    /// Gradient ascent on the ball's worst tet alone (after Freitag & Ollivier-Gooch 1997):
    /// three trial steps of 0.1, 0.03 and 0.01 l; true if the node moved.
    bool worst_gradient_step(std::size_t vi, double l) {
        const auto& ball = m_.node_tets[vi];
        std::size_t worst = 0;
        for (std::size_t i = 1; i < ball.size(); ++i)
            if (m_.q[static_cast<std::size_t>(ball[i])] <
                m_.q[static_cast<std::size_t>(ball[worst])])
                worst = i;
        if (m_.q[static_cast<std::size_t>(ball[worst])] >= grad_below_)
            return false;
        const Vec3 xc = m_.x[vi];
        Vec3 grad = q_gradient(m_.tets[static_cast<std::size_t>(ball[worst])], vi, 1e-5 * l);
        double gn = norm(grad);
        if (!(gn > 0))
            return false;
        if (mobility_[vi] == NodeMobility::constrained) {
            // Ascend along the surface (or curve): the direction of the projected step, so a
            // gradient mostly normal to the surface does not vanish in the projection.
            Vec3 y = xc + grad * (0.1 * l / gn);
            if (!c_.project(vi, y))
                return false;
            grad = y - xc;
            gn = norm(grad);
            if (!(gn > 1e-3 * l))
                return false;
        }
        for (double step : {0.1, 0.03, 0.01})
            if (try_move(vi, xc + grad * (step * l / gn)))
                return true;
        return false;
    }

    /// Quality gradient of tet t with respect to the position of its node vi (central
    /// differences of step eps).
    Vec3 q_gradient(const Tet& t, std::size_t vi, double eps) {
        const Vec3 xc = m_.x[vi];
        Vec3 grad;
        for (int k = 0; k < 3; ++k) {
            Vec3 e{};
            (k == 0 ? e.x : k == 1 ? e.y : e.z) = eps;
            m_.x[vi] = xc + e;
            const double qp = m_.quality(t);
            m_.x[vi] = xc - e;
            const double qm = m_.quality(t);
            (k == 0 ? grad.x : k == 1 ? grad.y : grad.z) = (qp - qm) / (2 * eps);
        }
        m_.x[vi] = xc;
        return grad;
    }

    /// Max-min ascent of all movable nodes of tet t at once (one step; true if they moved): the
    /// node-by-node ascent stops where raising one tet of a ball needs a neighbour to move too
    /// (optimisation-based smoothing after Freitag & Ollivier-Gooch 1997, on several nodes).
    /// The direction is the smallest vector in the convex hull of the quality gradients (over
    /// all the nodes' coordinates, tangential for constrained nodes) of the nearly worst tets of
    /// the union of the nodes' balls: it raises all of them at once and vanishes at a local
    /// max-min. The step is the one at which the linear model lets another tet become the worst,
    /// halved until the union is lexicographically better.
    bool joint_step(std::int32_t t) {
        const Tet tt = m_.tets[static_cast<std::size_t>(t)];
        std::array<std::size_t, 4> nodes{};
        std::size_t nn = 0;
        for (std::int32_t v : tt)
            if (mobility_[static_cast<std::size_t>(v)] != NodeMobility::fixed)
                nodes[nn++] = static_cast<std::size_t>(v);
        if (nn < 2)
            return false;
        union_.clear();
        for (std::size_t k = 0; k < nn; ++k)
            union_.insert(union_.end(), m_.node_tets[nodes[k]].begin(),
                          m_.node_tets[nodes[k]].end());
        std::sort(union_.begin(), union_.end());
        union_.erase(std::unique(union_.begin(), union_.end()), union_.end());
        double qmin = 2, l = 0;
        for (std::int32_t u : union_)
            qmin = std::min(qmin, m_.q[static_cast<std::size_t>(u)]);
        if (qmin >= grad_below_)
            return false;
        for (std::size_t k = 1; k < nn; ++k)
            l += norm(m_.x[nodes[k]] - m_.x[nodes[0]]);
        l /= static_cast<double>(nn - 1);
        using G = std::array<Vec3, 4>;
        std::vector<G> grads(union_.size());
        const double eps = 1e-6 * l;
        for (std::size_t i = 0; i < union_.size(); ++i) {
            const Tet& ut = m_.tets[static_cast<std::size_t>(union_[i])];
            for (std::size_t k = 0; k < nn; ++k) {
                grads[i][k] = Vec3{};
                if (std::find(ut.begin(), ut.end(), static_cast<std::int32_t>(nodes[k])) ==
                    ut.end())
                    continue;
                Vec3 g = q_gradient(ut, nodes[k], eps);
                const double gn = norm(g);
                if (mobility_[nodes[k]] == NodeMobility::constrained && gn > 0) {
                    const double s = 1e-4 * l;
                    Vec3 y = m_.x[nodes[k]] + g * (s / gn);
                    if (!c_.project(nodes[k], y))
                        return false;
                    g = (y - m_.x[nodes[k]]) * (gn / s);
                }
                grads[i][k] = g;
            }
        }
        const auto gdot = [nn](const G& a, const G& b) {
            double r = 0;
            for (std::size_t k = 0; k < nn; ++k)
                r += dot(a[k], b[k]);
            return r;
        };
        constexpr double kActive = 0.01;
        std::vector<std::size_t> act;
        for (std::size_t i = 0; i < union_.size(); ++i)
            if (m_.q[static_cast<std::size_t>(union_[i])] <= qmin + kActive)
                act.push_back(i);
        G d = grads[act[0]];
        for (int it = 0; it < 100 && act.size() > 1; ++it) {
            std::size_t j = act[0];
            for (std::size_t i : act)
                if (gdot(d, grads[i]) < gdot(d, grads[j]))
                    j = i;
            G e;
            for (std::size_t k = 0; k < nn; ++k)
                e[k] = d[k] - grads[j][k];
            const double ee = gdot(e, e), ddv = gdot(d, d);
            if (ddv - gdot(d, grads[j]) <= 1e-12 * ddv || !(ee > 0))
                break;
            const double lam = std::clamp(gdot(d, e) / ee, 0.0, 1.0);
            for (std::size_t k = 0; k < nn; ++k)
                d[k] = d[k] - lam * e[k];
        }
        const double dd = gdot(d, d);
        if (!(dd > 0) || std::sqrt(dd) * l < 1e-4)
            return false;
        double alpha = 0.2 * l / std::sqrt(dd);
        for (std::size_t i = 0; i < union_.size(); ++i) {
            const double qi = m_.q[static_cast<std::size_t>(union_[i])];
            const double gd = gdot(grads[i], d);
            if (qi > qmin + kActive && gd < dd)
                alpha = std::min(alpha, (qi - qmin) / (dd - gd));
        }
        std::array<Vec3, 4> x0{};
        for (std::size_t k = 0; k < nn; ++k)
            x0[k] = m_.x[nodes[k]];
        old_q_.clear();
        for (std::int32_t u : union_)
            old_q_.push_back(m_.q[static_cast<std::size_t>(u)]);
        for (int h = 0; h < 8; ++h, alpha *= 0.5) {
            bool ok = true;
            for (std::size_t k = 0; k < nn && ok; ++k) {
                Vec3 y = x0[k] + alpha * d[k];
                if (mobility_[nodes[k]] == NodeMobility::constrained)
                    ok = c_.project(nodes[k], y);
                m_.x[nodes[k]] = y;
            }
            new_q_.clear();
            for (std::int32_t u : union_) {
                const double qq = m_.quality(m_.tets[static_cast<std::size_t>(u)]);
                ok = ok && qq > 0;
                new_q_.push_back(qq);
            }
            cand_ = new_q_;
            std::vector<double> cur = old_q_;
            bool better = ok && lex_better(cand_, cur);
            for (std::size_t k = 0; k < nn && better; ++k)
                better = admissible(nodes[k], m_.x[nodes[k]]) &&
                         !passes_curve_node(nodes[k], x0[k], m_.x[nodes[k]]);
            if (better && c_.face_defects) {
                std::array<std::int32_t, 4> held{};
                std::size_t nh = 0;
                for (std::size_t k = 0; k < nn; ++k)
                    if (mobility_[nodes[k]] == NodeMobility::constrained)
                        held[nh++] = static_cast<std::int32_t>(nodes[k]);
                if (nh > 0) {
                    copy_tets(union_);
                    std::array<Vec3, 4> y{};
                    for (std::size_t k = 0; k < nn; ++k) {
                        y[k] = m_.x[nodes[k]];
                        m_.x[nodes[k]] = x0[k];
                    }
                    off_faces(scratch_, held.data(), nh);
                    off_before_ = off_;
                    for (std::size_t k = 0; k < nn; ++k)
                        m_.x[nodes[k]] = y[k];
                    off_faces(scratch_, held.data(), nh);
                    better = !pulls_off(off_before_);
                }
            }
            if (better) {
                for (std::size_t i = 0; i < union_.size(); ++i)
                    m_.q[static_cast<std::size_t>(union_[i])] = new_q_[i];
                last_.node = kNoNode; // the cached verdicts may hold these nodes
                return true;
            }
            for (std::size_t k = 0; k < nn; ++k)
                m_.x[nodes[k]] = x0[k];
        }
        return false;
    }

    /// Moves node vi to y (projected if constrained) if its ball becomes lexicographically
    /// better and stays positive; otherwise leaves it.
    bool try_move(std::size_t vi, Vec3 y) {
        if (mobility_[vi] == NodeMobility::constrained && !c_.project(vi, y))
            return false;
        const auto& ball = m_.node_tets[vi];
        old_q_.clear();
        for (std::int32_t t : ball)
            old_q_.push_back(m_.q[static_cast<std::size_t>(t)]);
        const Vec3 x0 = m_.x[vi];
        m_.x[vi] = y;
        new_q_.clear();
        bool ok = true;
        for (std::int32_t t : ball) {
            const double qq = m_.quality(m_.tets[static_cast<std::size_t>(t)]);
            ok = ok && qq > 0;
            new_q_.push_back(qq);
        }
        cand_ = new_q_;
        bool better = ok && lex_better(cand_, old_q_); // both sorted now
        if (ok && !better && mean_above_ < 1.0 && cand_.front() >= mean_above_ &&
            old_q_.front() >= mean_above_) {
            // A ball whose worst tet stays above `mean_above` cannot set the mesh's worst
            // elements; there a higher mean counts as better.
            double sn = 0, so = 0;
            for (std::size_t i = 0; i < cand_.size(); ++i) {
                sn += cand_[i];
                so += old_q_[i];
            }
            better = sn > so + 1e-12;
        }
        if (better && (!admissible(vi, y) || passes_curve_node(vi, x0, y)))
            better = false;
        if (better && c_.face_defects && mobility_[vi] == NodeMobility::constrained) {
            // No boundary face of the ball may leave the surface (across a feature, or folded).
            // The verdicts at x0 are those of this node's last accepted move when nothing has
            // changed since (smoothing and its ascent steps move one node several times).
            if (last_.node == vi && last_.version == m_.version && last_.x.x == x0.x &&
                last_.x.y == x0.y && last_.x.z == x0.z) {
                off_before_ = last_.off;
            } else {
                m_.x[vi] = x0;
                off_faces_ball(vi);
                off_before_ = off_;
                m_.x[vi] = y;
            }
            off_faces_ball(vi);
            better = !pulls_off(off_before_);
            if (better)
                last_ = {vi, m_.version, y, off_};
        } else if (better) {
            last_.node = kNoNode; // another node moved: the cached verdicts may hold it
        }
        if (better) {
            for (std::size_t i = 0; i < ball.size(); ++i)
                m_.q[static_cast<std::size_t>(ball[i])] = new_q_[i];
            return true;
        }
        m_.x[vi] = x0;
        return false;
    }

private:
    EditMesh& m_;
    const NodeConstraints& c_;
    std::vector<NodeMobility> mobility_; ///< c_.mobility, plus the nodes edge splits add
    std::vector<std::int32_t> curve_;    ///< c_.curve, likewise
    bool boundary_flips_;
    double grad_below_;
    double mean_above_;
    std::vector<std::int32_t> star_, ring_;
    std::vector<std::int32_t> sub_[2];
    Plan plans_[2];
    std::vector<double> old_q_, new_q_, cand_;
    std::vector<Tet> made_;
    struct FaceUse {
        Face key, face;
        std::int32_t apex;
    };
    std::vector<FaceUse> faces_;
    std::vector<unsigned> off_, off_before_;
    static constexpr std::size_t kNoNode = static_cast<std::size_t>(-1);
    std::vector<BFace> bfaces_;
    struct BallFaces {
        std::size_t node = kNoNode;
        std::uint64_t version = 0;
        std::vector<BFace> faces;
    } ball_faces_; ///< the boundary faces of one node's ball
    struct Verdicts {
        std::size_t node = kNoNode;
        std::uint64_t version = 0;
        Vec3 x;
        std::vector<unsigned> off;
    } last_; ///< the face verdicts of the last accepted move of a constrained node
    std::vector<Tet> scratch_;
    std::vector<std::int32_t> keep_a_;
    std::vector<double> keep_q_;
    std::vector<std::int32_t> union_;
    std::size_t collapsed_ = 0;
};

void q_stats(const EditMesh& m, double& qmin, double& qmean) {
    qmin = 2;
    double s = 0;
    std::size_t n = 0;
    for (std::size_t t = 0; t < m.tets.size(); ++t)
        if (m.alive[t]) {
            qmin = std::min(qmin, m.q[t]);
            s += m.q[t];
            ++n;
        }
    qmean = n ? s / static_cast<double>(n) : 0;
}

} // namespace

OptimiseStats optimise(TetGrid& g, const NodeConstraints& c, const OptimiseOptions& opt) {
    OptimiseStats st;
    EditMesh m(g);
    Optimiser o(m, c, opt);
    q_stats(m, st.q_min_before, st.q_mean_before);
    static constexpr int kEdges[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
    // Smooths the nodes of the tets below smooth_below once; returns the number moved.
    const auto smooth_pass = [&]() {
        std::vector<std::int32_t> nodes;
        for (std::size_t t = 0; t < m.tets.size(); ++t)
            if (m.alive[t] && m.q[t] < opt.smooth_below)
                nodes.insert(nodes.end(), m.tets[t].begin(), m.tets[t].end());
        std::sort(nodes.begin(), nodes.end());
        nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
        std::size_t moved = 0;
        for (std::int32_t v : nodes)
            moved += o.smooth(v);
        st.smoothed += moved;
        return moved;
    };
    for (st.passes = 0; st.passes < opt.passes; ++st.passes) {
        std::size_t changes = 0;
        if (opt.flips) {
            std::vector<std::pair<double, std::int32_t>> bad;
            for (std::size_t t = 0; t < m.tets.size(); ++t)
                if (m.alive[t] && m.q[t] < opt.flip_below)
                    bad.emplace_back(m.q[t], static_cast<std::int32_t>(t));
            std::sort(bad.begin(), bad.end());
            for (const auto& [qq, t] : bad) {
                // The slot may have died (or been reused) since the list was made.
                if (!m.alive[static_cast<std::size_t>(t)] || m.q[static_cast<std::size_t>(t)] != qq)
                    continue;
                const Tet tt = m.tets[static_cast<std::size_t>(t)];
                // The tet's 6 edges ordered by sign x length (+1: shortest first, -1: longest).
                const auto edges_by_length = [&](double sign) {
                    std::array<std::pair<double, int>, 6> order{};
                    for (int e = 0; e < 6; ++e)
                        order[static_cast<std::size_t>(e)] = {
                            sign * norm(m.x[static_cast<std::size_t>(
                                            tt[static_cast<std::size_t>(kEdges[e][0])])] -
                                        m.x[static_cast<std::size_t>(
                                            tt[static_cast<std::size_t>(kEdges[e][1])])]),
                            e};
                    std::sort(order.begin(), order.end());
                    return order;
                };
                bool done = false;
                for (const auto& e : kEdges) {
                    if (o.remove_edge(tt[static_cast<std::size_t>(e[0])],
                                      tt[static_cast<std::size_t>(e[1])])) {
                        ++st.edge_removals;
                        done = true;
                        break;
                    }
                }
                for (int f = 0; f < 4 && !done; ++f)
                    if (o.flip23(t, f)) {
                        ++st.flips23;
                        done = true;
                    }
                if (!done && opt.collapse && qq < opt.collapse_below) {
                    // Shortest edges first, each in both directions.
                    const auto order = edges_by_length(1.0);
                    for (int r = 0; r < 12 && !done; ++r) {
                        const int e = order[static_cast<std::size_t>(r % 6)].second;
                        const std::int32_t u = tt[static_cast<std::size_t>(kEdges[e][0])],
                                           w = tt[static_cast<std::size_t>(kEdges[e][1])];
                        if (r >= 6 && !opt.collapse_midpoint)
                            break;
                        done = o.collapse(u, w, r >= 6) || o.collapse(w, u, r >= 6);
                    }
                    st.collapses += done;
                }
                if (!done && qq < opt.gradient_below) {
                    for (int it = 0;
                         it < 8 && m.alive[static_cast<std::size_t>(t)] && o.joint_step(t); ++it)
                        done = true;
                    st.joint_moves += done;
                }
                if (!done && qq < opt.split_below) {
                    // Longest edges first.
                    const auto order = edges_by_length(-1.0);
                    for (int r = 0; r < 2 && !done; ++r) {
                        const int e = order[static_cast<std::size_t>(r)].second;
                        if (o.split_edge(tt[static_cast<std::size_t>(kEdges[e][0])],
                                         tt[static_cast<std::size_t>(kEdges[e][1])])) {
                            ++st.splits;
                            done = true;
                        }
                    }
                }
                changes += done;
            }
        }
        if (opt.smoothing)
            changes += smooth_pass();
        if (changes == 0)
            break;
    }
    if (opt.smoothing && opt.polish_mean_above < opt.mean_above) {
        // Polish: smoothing alone with the mean rule opened further. A move never takes a
        // ball's worst tet below min(its worst before, polish_mean_above), so the mesh's worst
        // tets stay as the passes above left them.
        o.set_mean_above(opt.polish_mean_above);
        for (int p = 0; p < opt.polish_passes && smooth_pass() > 0; ++p)
            ++st.polish_passes;
    }
    if (opt.mean_polish_iterations > 0)
        st.mean_polish_steps = o.mean_polish(opt.mean_polish_iterations, opt.mean_polish_floor);
    q_stats(m, st.q_min_after, st.q_mean_after);
    m.write(g, st.node_origin);
    log::debug(
        "optimise: {} passes, {} edge removals, {} 2-3 flips, {} splits, {} collapses, {} "
        "smoothings, {} joint, {} polish passes, {} mean polish steps; Q min {:.4f} -> {:.4f}, "
        "mean {:.4f} -> {:.4f}",
        st.passes, st.edge_removals, st.flips23, st.splits, st.collapses, st.smoothed,
        st.joint_moves, st.polish_passes, st.mean_polish_steps, st.q_min_before, st.q_min_after,
        st.q_mean_before, st.q_mean_after);
    return st;
}

int mean_polish(TetGrid& g, const NodeConstraints& c, int iterations, double floor) {
    EditMesh m(g);
    Optimiser o(m, c, OptimiseOptions{});
    const int steps = o.mean_polish(iterations, floor);
    std::vector<std::int32_t> origin;
    m.write(g, origin);
    return steps;
}

std::vector<std::int32_t> boundary_faces(const TetGrid& g) {
    // Faces keyed by their sorted nodes; a face seen once is on the boundary.
    std::map<std::array<std::int32_t, 3>, std::pair<int, std::array<std::int32_t, 3>>> faces;
    static constexpr int kFace[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};
    for (std::size_t t = 0; t < g.num_tets(); ++t)
        for (const auto& f : kFace) {
            std::array<std::int32_t, 3> o{g.tets[4 * t + static_cast<std::size_t>(f[0])],
                                          g.tets[4 * t + static_cast<std::size_t>(f[1])],
                                          g.tets[4 * t + static_cast<std::size_t>(f[2])]};
            auto k = o;
            std::sort(k.begin(), k.end());
            auto& e = faces[k];
            ++e.first;
            e.second = o;
        }
    std::vector<std::int32_t> out;
    for (const auto& [k, e] : faces)
        if (e.first == 1)
            out.insert(out.end(), e.second.begin(), e.second.end());
    return out;
}

std::vector<std::vector<std::int32_t>>
feature_edge_neighbours(const TetGrid& g, const std::vector<std::int32_t>& bf) {
    constexpr double kFeatureCos = 0.9063; // 25 degrees
    std::map<std::pair<std::int32_t, std::int32_t>, std::vector<Vec3>> edge_normals;
    for (std::size_t f = 0; f < bf.size(); f += 3) {
        const Vec3 a = g.node(static_cast<std::size_t>(bf[f])),
                   b = g.node(static_cast<std::size_t>(bf[f + 1])),
                   cc = g.node(static_cast<std::size_t>(bf[f + 2]));
        const Vec3 nrm = geometry::normalized(cross(b - a, cc - a));
        for (int k = 0; k < 3; ++k) {
            std::int32_t u = bf[f + static_cast<std::size_t>(k)],
                         w = bf[f + static_cast<std::size_t>((k + 1) % 3)];
            if (u > w)
                std::swap(u, w);
            edge_normals[{u, w}].push_back(nrm);
        }
    }
    std::vector<std::vector<std::int32_t>> fnb(g.num_nodes());
    for (const auto& [e, ns] : edge_normals)
        if (ns.size() == 2 && dot(ns[0], ns[1]) < kFeatureCos) {
            fnb[static_cast<std::size_t>(e.first)].push_back(e.second);
            fnb[static_cast<std::size_t>(e.second)].push_back(e.first);
        }
    return fnb;
}

NodeConstraints boundary_constraints(const TetGrid& g, std::function<bool(Vec3&)> surface) {
    NodeConstraints c;
    c.mobility.assign(g.num_nodes(), NodeMobility::free);
    const auto bf = boundary_faces(g);
    // Per boundary node: its boundary faces' normals (first one, area-weighted sum); coplanar ->
    // slides in the plane; all within kSmoothCos of their mean -> slides on `surface`.
    std::vector<Vec3> n0(g.num_nodes()), nsum(g.num_nodes());
    std::vector<std::uint8_t> seen(g.num_nodes(), 0), planar(g.num_nodes(), 1);
    std::vector<Vec3> face_normal(bf.size() / 3); // unit normals of the boundary faces
    for (std::size_t f = 0; f < bf.size(); f += 3) {
        const Vec3 a = g.node(static_cast<std::size_t>(bf[f])),
                   b = g.node(static_cast<std::size_t>(bf[f + 1])),
                   cc = g.node(static_cast<std::size_t>(bf[f + 2]));
        const Vec3 nrm = geometry::normalized(cross(b - a, cc - a));
        face_normal[f / 3] = nrm;
        for (int k = 0; k < 3; ++k) {
            const auto v = static_cast<std::size_t>(bf[f + static_cast<std::size_t>(k)]);
            nsum[v] += cross(b - a, cc - a);
            if (!seen[v]) {
                seen[v] = 1;
                n0[v] = nrm;
            } else if (dot(n0[v], nrm) < 1.0 - 1e-10) {
                planar[v] = 0;
            }
        }
    }
    std::vector<std::uint8_t> smooth(g.num_nodes(), 0);
    if (surface) {
        constexpr double kSmoothCos = 0.9063; // 25 degrees
        for (std::size_t v = 0; v < g.num_nodes(); ++v)
            if (seen[v] && !planar[v])
                smooth[v] = 1;
        for (std::size_t f = 0; f < bf.size(); f += 3) {
            const Vec3 nrm = face_normal[f / 3];
            for (int k = 0; k < 3; ++k) {
                const auto v = static_cast<std::size_t>(bf[f + static_cast<std::size_t>(k)]);
                if (dot(nrm, geometry::normalized(nsum[v])) < kSmoothCos)
                    smooth[v] = 0;
            }
        }
    }
    // Feature edges: boundary edges whose two faces meet at more than 25 degrees. A node on
    // exactly two of them (a rim) slides along that polyline: its segments and its two
    // neighbours' (as they are now; nodes move less than an edge).
    using Seg = std::array<Vec3, 2>;
    std::vector<std::vector<Seg>> segs(g.num_nodes());
    if (surface) {
        const auto fnb = feature_edge_neighbours(g, bf);
        // Smooth-surface nodes may merge into a boundary neighbour, rim nodes into one of
        // their two rim neighbours (the optimiser checks the boundary edge and the faces).
        c.collapse = [smooth, fnb](std::size_t b, std::size_t a) {
            if (smooth[b])
                return true;
            return fnb[b].size() == 2 && std::find(fnb[b].begin(), fnb[b].end(),
                                                   static_cast<std::int32_t>(a)) != fnb[b].end();
        };
        for (std::size_t v = 0; v < g.num_nodes(); ++v) {
            if (fnb[v].size() != 2 || planar[v] || smooth[v])
                continue;
            for (std::int32_t u : fnb[v]) {
                segs[v].push_back({g.node(v), g.node(static_cast<std::size_t>(u))});
                for (std::int32_t w : fnb[static_cast<std::size_t>(u)])
                    if (static_cast<std::size_t>(w) != v)
                        segs[v].push_back({g.node(static_cast<std::size_t>(u)),
                                           g.node(static_cast<std::size_t>(w))});
            }
        }
    }
    std::vector<Vec3> origin(g.num_nodes());
    for (std::size_t v = 0; v < g.num_nodes(); ++v)
        if (seen[v]) {
            c.mobility[v] = planar[v] || smooth[v] || !segs[v].empty() ? NodeMobility::constrained
                                                                       : NodeMobility::fixed;
            origin[v] = g.node(v);
        }
    c.project = [n0, origin, smooth, surface, segs](std::size_t i, Vec3& x) {
        if (i < smooth.size() && smooth[i])
            return surface(x);
        if (i < segs.size() && !segs[i].empty()) {
            // Nearest point of the feature polyline.
            Vec3 best = x;
            double bd = -1;
            for (const Seg& sg : segs[i]) {
                const Vec3 e = sg[1] - sg[0];
                const double t = std::clamp(dot(x - sg[0], e) / dot(e, e), 0.0, 1.0);
                const Vec3 p = sg[0] + t * e;
                if (bd < 0 || norm2(p - x) < bd) {
                    bd = norm2(p - x);
                    best = p;
                }
            }
            x = best;
            return true;
        }
        x -= dot(x - origin[i], n0[i]) * n0[i];
        return true;
    };
    return c;
}

} // namespace r3d::mesher
