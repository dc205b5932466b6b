#include "r3d/time/particles.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#ifdef R3D_HAVE_OPENMP
#include <omp.h>
#endif

namespace r3d::time {
namespace {

constexpr std::int64_t kBlock = 1024;          ///< particles per block of the force pass
constexpr std::int64_t kMinParallelBlocks = 8; ///< below: serial
/// The face search runs in parallel slabs from this many particles and triangles (below, a
/// parallel region costs more than the search).
constexpr std::int64_t kMinParallelFaceParticles = 4096;
constexpr std::size_t kMinParallelFaceTriangles = 1024;

int search_threads() {
#ifdef R3D_HAVE_OPENMP
    return omp_get_max_threads();
#else
    return 1;
#endif
}
constexpr std::int64_t kBias = std::int64_t{1} << 20; ///< cell index offset (21 bits per axis)

std::int64_t pack(std::int64_t i, std::int64_t j, std::int64_t k) {
    return ((i + kBias) << 42) | ((j + kBias) << 21) | (k + kBias);
}

/// Cell index along axis k (0: i, 1: j, 2: k) of a packed key.
std::int64_t unpack(std::int64_t key, int k) {
    return ((key >> (42 - 21 * k)) & ((std::int64_t{1} << 21) - 1)) - kBias;
}

std::uint64_t hash_key(std::int64_t key) {
    auto h = static_cast<std::uint64_t>(key);
    h ^= h >> 33;
    h *= 0xff51afd7ed558ccdULL;
    h ^= h >> 33;
    h *= 0xc4ceb9fe1a85ec53ULL;
    h ^= h >> 33;
    return h;
}

} // namespace

template <class F>
void ParticleSystem::each_in_cell(std::int64_t i, std::int64_t j, std::int64_t k, F&& f) const {
    if (i >= blo_[0] && i < blo_[0] + bn_[0] && j >= blo_[1] && j < blo_[1] + bn_[1] &&
        k >= blo_[2] && k < blo_[2] + bn_[2]) {
        const auto c = (k - blo_[2]) + bn_[2] * ((j - blo_[1]) + bn_[1] * (i - blo_[0]));
        for (auto q = bulk_start_[c]; q < bulk_start_[c + 1]; ++q)
            f(q);
        return;
    }
    if (bucket_.empty())
        return;
    const auto key = pack(i, j, k);
    const auto bk = hash_key(key) & mask_;
    for (auto q = bucket_[bk]; q < bucket_[bk + 1]; ++q)
        if (skey_[q] == key)
            f(q);
}

template <class F>
void ParticleSystem::each_hashed_neighbour(double x, double y, double z, double inv, F&& f) const {
    const auto ci = static_cast<std::int64_t>(std::floor(x * inv));
    const auto cj = static_cast<std::int64_t>(std::floor(y * inv));
    const auto ck = static_cast<std::int64_t>(std::floor(z * inv));
    for (std::int64_t di = -1; di <= 1; ++di)
        for (std::int64_t dj = -1; dj <= 1; ++dj)
            for (std::int64_t dk = -1; dk <= 1; ++dk)
                each_in_cell(ci + di, cj + dj, ck + dk, [&](std::int32_t q) { f(sorted_[q]); });
}

void ParticleSystem::reserve(std::size_t n) {
    auto& s = s_;
    for (auto* v :
         {&s.x, &s.y, &s.z, &s.vx, &s.vy, &s.vz, &s.mass, &s.radius, &s.face_radius, &s.energy})
        v->reserve(n);
    s.material.reserve(n);
    s.origin.reserve(n);
    key_.reserve(n);
    sorted_.reserve(n);
    skey_.reserve(n);
    face_w_.reserve(6 * n);
    face_hit_.reserve(n);
    fx_.reserve(n);
    fy_.reserve(n);
    fz_.reserve(n);
    std::size_t nb = 1;
    while (nb < 2 * n)
        nb <<= 1;
    bucket_.reserve(nb + 1);
    block_work_.reserve(n / kBlock + 1);
    cell_start_.reserve(4 * n + 66);
    cell_of_.reserve(n);
    sp_.reserve(4 * n);
    face_fx_.reserve(n);
    face_fy_.reserve(n);
    face_fz_.reserve(n);
    block_contacts_.reserve(n / kBlock + 1);
}

void ParticleSystem::add(double x, double y, double z, double vx, double vy, double vz, double mass,
                         double radius, double energy, std::int32_t material, std::int64_t origin) {
    auto& s = s_;
    s.x.push_back(x);
    s.y.push_back(y);
    s.z.push_back(z);
    s.vx.push_back(vx);
    s.vy.push_back(vy);
    s.vz.push_back(vz);
    s.mass.push_back(mass);
    s.radius.push_back(radius);
    s.face_radius.push_back(radius);
    s.energy.push_back(energy);
    s.material.push_back(material);
    s.origin.push_back(origin);
    m_min_ = s.size() == 1 ? mass : std::min(m_min_, mass);
    r_max_ = std::max(r_max_, radius);
    grid_current_ = false;
}

void ParticleSystem::rebuilt() {
    grid_current_ = false;
    lists_valid_ = false;
    m_min_ = 0.0;
    r_max_ = 0.0;
    for (std::size_t i = 0; i < s_.size(); ++i) {
        m_min_ = i == 0 ? s_.mass[i] : std::min(m_min_, s_.mass[i]);
        r_max_ = std::max(r_max_, s_.radius[i]);
    }
}

double ParticleSystem::stable_dt(const contact::DemParams& p) const {
    if (!(p.stiffness > 0.0) || s_.size() == 0)
        return std::numeric_limits<double>::infinity();
    return 0.2 * std::sqrt(m_min_ / p.stiffness);
}

void ParticleSystem::build_grid() {
    const auto n = static_cast<std::int64_t>(s_.size());
    cell_ = grid_cell();
    {
        double lo[3] = {s_.x[0], s_.y[0], s_.z[0]}, hi[3] = {s_.x[0], s_.y[0], s_.z[0]};
        for (std::int64_t i = 1; i < n; ++i) {
            lo[0] = std::min(lo[0], s_.x[i]), hi[0] = std::max(hi[0], s_.x[i]);
            lo[1] = std::min(lo[1], s_.y[i]), hi[1] = std::max(hi[1], s_.y[i]);
            lo[2] = std::min(lo[2], s_.z[i]), hi[2] = std::max(hi[2], s_.z[i]);
        }
        const double ext[3] = {(hi[0] - lo[0]) / cell_, (hi[1] - lo[1]) / cell_,
                               (hi[2] - lo[2]) / cell_};
        const double limit = 4.0 * static_cast<double>(n) + 64.0;
        dense_ = std::isfinite(ext[0] + ext[1] + ext[2]) &&
                 (ext[0] + 1.0) * (ext[1] + 1.0) * (ext[2] + 1.0) <= limit;
        if (dense_) {
            nx_ = static_cast<std::int64_t>(ext[0]) + 1;
            ny_ = static_cast<std::int64_t>(ext[1]) + 1;
            nz_ = static_cast<std::int64_t>(ext[2]) + 1;
            for (int k = 0; k < 3; ++k)
                lo_[k] = lo[k];
            const auto ncell = nx_ * ny_ * nz_;
            cell_start_.assign(ncell + 1, 0);
            cell_of_.resize(n);
            sorted_.resize(n);
            const double inv = 1.0 / cell_;
            for (std::int64_t i = 0; i < n; ++i) {
                const auto ci =
                    std::min(nx_ - 1, static_cast<std::int64_t>((s_.x[i] - lo[0]) * inv));
                const auto cj =
                    std::min(ny_ - 1, static_cast<std::int64_t>((s_.y[i] - lo[1]) * inv));
                const auto ck =
                    std::min(nz_ - 1, static_cast<std::int64_t>((s_.z[i] - lo[2]) * inv));
                cell_of_[i] = static_cast<std::int32_t>(ci + nx_ * (cj + ny_ * ck));
                ++cell_start_[cell_of_[i] + 1];
            }
            for (std::int64_t c = 0; c < ncell; ++c)
                cell_start_[c + 1] += cell_start_[c];
            for (std::int64_t i = 0; i < n; ++i)
                sorted_[cell_start_[cell_of_[i]]++] = static_cast<std::int32_t>(i);
            for (std::int64_t c = ncell; c > 0; --c)
                cell_start_[c] = cell_start_[c - 1];
            cell_start_[0] = 0;
            sp_.resize(4 * n);
            for (std::int64_t q = 0; q < n; ++q) {
                const auto i = sorted_[q];
                double* P = sp_.data() + 4 * q;
                P[0] = s_.x[i], P[1] = s_.y[i], P[2] = s_.z[i], P[3] = s_.radius[i];
            }
            grid_n_ = n;
            grid_current_ = true;
            return;
        }
    }
    // Sparse: cells of the same size on a global origin (cell (i, j, k) = floor(x / cell)).
    // The cells of the bulk, a box from the 0.5 % to the 99.5 % quantile of the particles' cells
    // on each axis (grown by one cell), are a dense array in z-fastest order; the cells of the
    // particles outside it (a few flown far away) are hashed into 2^k >= 2 n_out buckets. Either
    // way a cell's particles are in index order, so a search that visits the cells in a fixed
    // order sees the particles in the same order whatever the split.
    key_.resize(n);
    sorted_.resize(n);
    cell_of_.resize(n);
    const double inv = 1.0 / cell_;
    for (std::int64_t i = 0; i < n; ++i) {
        const auto ci = static_cast<std::int64_t>(std::floor(s_.x[i] * inv));
        const auto cj = static_cast<std::int64_t>(std::floor(s_.y[i] * inv));
        const auto ck = static_cast<std::int64_t>(std::floor(s_.z[i] * inv));
        key_[i] = pack(ci, cj, ck);
    }
    for (int k = 0; k < 3; ++k)
        blo_[k] = 0, bn_[k] = 0;
    {
        const auto lo_rank = static_cast<std::ptrdiff_t>(n / 200), hi_rank = n - 1 - lo_rank;
        std::int64_t lo[3], hi[3];
        for (int k = 0; k < 3; ++k) {
            quant_.resize(n);
            for (std::int64_t i = 0; i < n; ++i)
                quant_[i] = unpack(key_[i], k);
            std::nth_element(quant_.begin(), quant_.begin() + lo_rank, quant_.end());
            lo[k] = quant_[lo_rank] - 1;
            std::nth_element(quant_.begin() + lo_rank, quant_.begin() + hi_rank, quant_.end());
            hi[k] = quant_[hi_rank] + 1;
        }
        const double cells = static_cast<double>(hi[0] - lo[0] + 1) *
                             static_cast<double>(hi[1] - lo[1] + 1) *
                             static_cast<double>(hi[2] - lo[2] + 1);
        if (cells <= 4.0 * static_cast<double>(n) + 64.0)
            for (int k = 0; k < 3; ++k)
                blo_[k] = lo[k], bn_[k] = hi[k] - lo[k] + 1;
    }
    const std::int64_t nbulk_cells = bn_[0] * bn_[1] * bn_[2];
    bulk_start_.assign(nbulk_cells + 1, 0);
    std::int64_t n_out = 0;
    for (std::int64_t i = 0; i < n; ++i) {
        const std::int64_t c3[3] = {unpack(key_[i], 0) - blo_[0], unpack(key_[i], 1) - blo_[1],
                                    unpack(key_[i], 2) - blo_[2]};
        if (c3[0] >= 0 && c3[0] < bn_[0] && c3[1] >= 0 && c3[1] < bn_[1] && c3[2] >= 0 &&
            c3[2] < bn_[2]) {
            cell_of_[i] = static_cast<std::int32_t>(c3[2] + bn_[2] * (c3[1] + bn_[1] * c3[0]));
            ++bulk_start_[cell_of_[i] + 1];
        } else {
            cell_of_[i] = -1;
            ++n_out;
        }
    }
    for (std::int64_t c = 0; c < nbulk_cells; ++c)
        bulk_start_[c + 1] += bulk_start_[c];
    const std::int64_t n_in = n - n_out;
    std::uint64_t nb = 1;
    while (nb < 2 * static_cast<std::uint64_t>(n_out))
        nb <<= 1;
    mask_ = nb - 1;
    if (n_out > 0)
        bucket_.assign(nb + 1, 0);
    else
        bucket_.clear();
    for (std::int64_t i = 0; i < n; ++i)
        if (cell_of_[i] < 0)
            ++bucket_[(hash_key(key_[i]) & mask_) + 1];
    if (n_out > 0) {
        bucket_[0] = static_cast<std::int32_t>(n_in); // the outliers follow the bulk
        for (std::uint64_t b = 0; b < nb; ++b)
            bucket_[b + 1] += bucket_[b];
    }
    // Stable fills (cursors: bulk_start_[c], bucket_[b]), particles in index order.
    for (std::int64_t i = 0; i < n; ++i) {
        if (cell_of_[i] >= 0)
            sorted_[bulk_start_[cell_of_[i]]++] = static_cast<std::int32_t>(i);
        else
            sorted_[bucket_[hash_key(key_[i]) & mask_]++] = static_cast<std::int32_t>(i);
    }
    // Each cursor now holds the end of its cell / bucket = the start of the next: shift back.
    for (std::int64_t c = nbulk_cells; c > 0; --c)
        bulk_start_[c] = bulk_start_[c - 1];
    bulk_start_[0] = 0;
    if (n_out > 0) {
        for (std::uint64_t b = nb; b > 0; --b)
            bucket_[b] = bucket_[b - 1];
        bucket_[0] = static_cast<std::int32_t>(n_in);
    }
    grid_n_ = n;
    grid_current_ = true;
    // The keys and data gathered in grid order (as the dense grid's), so that a cell's scan
    // reads contiguous memory instead of one random access per array and candidate.
    skey_.resize(n);
    sp_.resize(4 * n);
    for (std::int64_t q = 0; q < n; ++q) {
        const auto i = sorted_[q];
        skey_[q] = key_[i];
        double* P = sp_.data() + 4 * q;
        P[0] = s_.x[i], P[1] = s_.y[i], P[2] = s_.z[i], P[3] = s_.radius[i];
    }
}

void ParticleSystem::ensure_grid() {
    if (!grid_current_ || !(cell_ >= grid_cell())) // stale, or cells too small for the lists
        build_grid();
}

template <class F>
void ParticleSystem::each_grid_candidate(std::int64_t i, F&& f) const {
    if (dense_) {
        const std::int64_t c = cell_of_[i];
        const std::int64_t ci = c % nx_, cj = (c / nx_) % ny_, ck = c / (nx_ * ny_);
        const std::int64_t i_lo = std::max<std::int64_t>(ci - 1, 0),
                           i_hi = std::min(ci + 1, nx_ - 1);
        for (std::int64_t k = std::max<std::int64_t>(ck - 1, 0); k <= std::min(ck + 1, nz_ - 1);
             ++k)
            for (std::int64_t j = std::max<std::int64_t>(cj - 1, 0); j <= std::min(cj + 1, ny_ - 1);
                 ++j) {
                const std::int64_t row = nx_ * (j + ny_ * k);
                for (auto q = cell_start_[row + i_lo]; q < cell_start_[row + i_hi + 1]; ++q)
                    f(q);
            }
        return;
    }
    // Sparse grid: three cells along z inside the bulk are one contiguous range.
    const std::int64_t ci = unpack(key_[i], 0), cj = unpack(key_[i], 1), ck = unpack(key_[i], 2);
    const bool z_in = ck - 1 >= blo_[2] && ck + 1 < blo_[2] + bn_[2];
    for (std::int64_t di = -1; di <= 1; ++di)
        for (std::int64_t dj = -1; dj <= 1; ++dj) {
            const auto bi = ci + di - blo_[0], bj = cj + dj - blo_[1];
            if (z_in && bi >= 0 && bi < bn_[0] && bj >= 0 && bj < bn_[1]) {
                const auto c = (ck - 1 - blo_[2]) + bn_[2] * (bj + bn_[1] * bi);
                for (auto q = bulk_start_[c]; q < bulk_start_[c + 3]; ++q)
                    f(q);
            } else {
                for (std::int64_t dk = -1; dk <= 1; ++dk)
                    each_in_cell(ci + di, cj + dj, ck + dk, f);
            }
        }
}

void ParticleSystem::gather_near(std::int64_t i, double reach,
                                 std::vector<std::int32_t>& out) const {
    out.clear();
    const double xi = s_.x[i], yi = s_.y[i], zi = s_.z[i], ri = s_.radius[i] + reach;
    each_grid_candidate(i, [&](std::int32_t q) {
        const double* P = sp_.data() + 4 * static_cast<std::int64_t>(q);
        const double dx = P[0] - xi, dy = P[1] - yi, dz = P[2] - zi, rc = ri + P[3];
        if (dx * dx + dy * dy + dz * dz < rc * rc && sorted_[q] != i)
            out.push_back(sorted_[q]);
    });
    std::sort(out.begin(), out.end());
}

void ParticleSystem::build_lists(double dt) {
    const auto n = static_cast<std::int64_t>(s_.size());
    const auto& s = s_;
    double v2 = 0.0; // the fastest listed particle sets the skin
    for (std::int64_t i = 0; i < n; ++i)
        if (!fast_[i])
            v2 = std::fmax(v2, s.vx[i] * s.vx[i] + s.vy[i] * s.vy[i] + s.vz[i] * s.vz[i]);
    skin_ = std::clamp(kSkinSteps * std::sqrt(v2) * dt, 0.1 * r_max_, r_max_);
    list_rmax_ = r_max_;
    lists_valid_ = true;
    ensure_grid();
    xr_.assign(s.x.begin(), s.x.end());
    yr_.assign(s.y.begin(), s.y.end());
    zr_.assign(s.z.begin(), s.z.end());
    kind_.resize(n);
    for (std::int64_t i = 0; i < n; ++i)
        kind_[i] = fast_[i] ? kUnlisted : kBuilt;
    ins_slot_.assign(n, -1);
    ins_nb_.clear();
    ins_.clear();
    const std::int64_t nblocks = (n + kBlock - 1) / kBlock;
    lists_.resize(static_cast<std::size_t>(nblocks));
    [[maybe_unused]] const bool par = nblocks >= kMinParallelBlocks;
#ifdef R3D_HAVE_OPENMP
#pragma omp parallel for schedule(static) if (par)
#endif
    for (std::int64_t b = 0; b < nblocks; ++b) {
        auto& L = lists_[static_cast<std::size_t>(b)];
        L.start.assign(1, 0);
        L.nb.clear();
        std::vector<std::int32_t> mine;
        for (std::int64_t i = b * kBlock; i < std::min(n, (b + 1) * kBlock); ++i) {
            if (kind_[i] == kBuilt) {
                gather_near(i, skin_, mine);
                for (const auto j : mine)
                    if (kind_[j] == kBuilt)
                        L.nb.push_back(j);
            }
            L.start.push_back(static_cast<std::int32_t>(L.nb.size()));
        }
    }
    n_built_ = n;
    max_move_ = 0.0;
    ++list_builds_;
}

void ParticleSystem::insert_slow_unlisted() {
    const auto n = static_cast<std::int64_t>(s_.size());
    const auto& s = s_;
    bool any = false;
    for (std::int64_t k = 0; k < n && !any; ++k)
        any = kind_[k] == kUnlisted && !fast_[k];
    if (!any)
        return;
    // The grid of the current positions (cells >= 2 r_max + 2 skin) holds every pair within
    // r_k + r_j + 1.5 skin. A listed particle moves at most skin/2 from its build (or insertion)
    // position until the next build, and k as well, so a pair left out cannot touch before it.
    ensure_grid();
    std::vector<std::int32_t> mine;
    for (std::int64_t k = 0; k < n; ++k) {
        if (kind_[k] != kUnlisted || fast_[k])
            continue;
        gather_near(k, 1.5 * skin_, mine);
        std::erase_if(mine, [&](std::int32_t j) { return kind_[j] == kUnlisted; });
        for (const std::int32_t j : mine)
            if (kind_[j] == kInserted) { // an inserted partner lists k too (sorted, once)
                auto& l = ins_nb_[static_cast<std::size_t>(ins_slot_[j])];
                const auto it = std::lower_bound(l.begin(), l.end(), static_cast<std::int32_t>(k));
                if (it == l.end() || *it != k)
                    l.insert(it, static_cast<std::int32_t>(k));
            }
        kind_[k] = kInserted;
        ++list_insertions_;
        if (ins_slot_[k] < 0) {
            ins_slot_[k] = static_cast<std::int32_t>(ins_nb_.size());
            ins_nb_.emplace_back();
            ins_.push_back(static_cast<std::int32_t>(k));
        }
        ins_nb_[static_cast<std::size_t>(ins_slot_[k])] = mine;
        xr_[k] = s.x[k];
        yr_[k] = s.y[k];
        zr_[k] = s.z[k];
    }
    std::sort(ins_.begin(), ins_.end());
}

void ParticleSystem::update_lists(double dt) {
    const auto n = static_cast<std::int64_t>(s_.size());
    // Fast particles (faster than v_cut_, set at each build; a few ejected at km/s would make
    // the skin and the rebuilds follow them) are in no list: their pairs are searched every
    // step. A listed particle that turns fast leaves the lists; when it is slow again it is
    // inserted anew. Which particles are fast changes the cost only, never the bits.
    const auto old = static_cast<std::int64_t>(kind_.size());
    const bool rebuild = !lists_valid_ || max_move_ > 0.5 * skin_ || r_max_ > list_rmax_ ||
                         static_cast<std::int64_t>(ins_.size()) + (n - old) >
                             std::max<std::int64_t>(1024, n_built_ / 4);
    if (rebuild) { // the fast speed for the lists about to be built
        auto& v2 = speed2_;
        v2.resize(static_cast<std::size_t>(n));
        for (std::int64_t i = 0; i < n; ++i)
            v2[i] = s_.vx[i] * s_.vx[i] + s_.vy[i] * s_.vy[i] + s_.vz[i] * s_.vz[i];
        const auto k = static_cast<std::int64_t>(kListedShare * static_cast<double>(n));
        double q = 0.0;
        if (n > 0) {
            std::nth_element(v2.begin(), v2.begin() + std::min(k, n - 1), v2.end());
            q = std::sqrt(v2[static_cast<std::size_t>(std::min(k, n - 1))]);
        }
        v_cut_ = std::clamp(q, kFastMove * r_max_ / dt, kFastMoveMax * r_max_ / dt);
    }
    fast_.resize(n);
    const double lim = std::max(v_cut_, kFastMove * r_max_ / dt);
    fast_list_.clear();
    for (std::int64_t i = 0; i < n; ++i) {
        fast_[i] = s_.vx[i] * s_.vx[i] + s_.vy[i] * s_.vy[i] + s_.vz[i] * s_.vz[i] > lim * lim;
        if (fast_[i])
            fast_list_.push_back(static_cast<std::int32_t>(i));
    }
    fast_steps_ += static_cast<std::int64_t>(fast_list_.size());
    if (rebuild) {
        build_lists(dt);
        return;
    }
    kind_.resize(n, kUnlisted);
    ins_slot_.resize(n, -1);
    xr_.resize(n);
    yr_.resize(n);
    zr_.resize(n);
    for (const auto i : fast_list_)
        if (kind_[i] != kUnlisted) {
            kind_[i] = kUnlisted;
            if (ins_slot_[i] >= 0)
                ins_nb_[static_cast<std::size_t>(ins_slot_[i])].clear();
        }
    insert_slow_unlisted();
}

double ParticleSystem::step(double dt, double dt_avg, double t_next,
                            const std::vector<contact::RigidWall>& walls,
                            const contact::DemParams& p) {
    const auto n = static_cast<std::int64_t>(s_.size());
    contacts_ = 0;
    if (n == 0)
        return 0.0;
    auto& s = s_;
    const bool dem = p.stiffness > 0.0;
    if (dem)
        update_lists(dt);
    fx_.assign(n, 0.0);
    fy_.assign(n, 0.0);
    fz_.assign(n, 0.0);
    const std::int64_t nblocks = (n + kBlock - 1) / kBlock;
    block_work_.assign(nblocks, 0.0);
    block_contacts_.assign(nblocks, 0);
    const double zeta = p.damping_ratio();
    wall_offset_.resize(walls.size()); // n . p(t^n) of each wall plane (no allocation after the
    for (std::size_t wi = 0; wi < walls.size(); ++wi) { // first step: the wall list is fixed)
        const auto& w = walls[wi];
        double off = 0.0;
        for (int k = 0; k < 3; ++k)
            off += w.normal[k] * (w.point[k] + w.velocity[k] * (t_next - dt));
        wall_offset_[wi] = off;
    }
    [[maybe_unused]] const bool go_parallel = nblocks >= kMinParallelBlocks;
    // The pair force of i with j (x^n, v^{n-1/2}): true if they touch.
    const auto pair_force = [&](std::int64_t i, std::int64_t j, double f[3]) {
        const double d[3] = {s.x[j] - s.x[i], s.y[j] - s.y[i], s.z[j] - s.z[i]};
        const double rs = s.radius[i] + s.radius[j];
        if (!(d[0] * d[0] + d[1] * d[1] + d[2] * d[2] < rs * rs))
            return false; // (dem_force's own test, first)
        const double vr[3] = {s.vx[j] - s.vx[i], s.vy[j] - s.vy[i], s.vz[j] - s.vz[i]};
        const double mi = s.mass[i], mj = s.mass[j];
        return contact::dem_force(d, vr, rs, mi * mj / (mi + mj), zeta, p, dt, f);
    };
    if (dem) {
        // Every particle sums its pair forces in increasing partner index, whichever list (or
        // search) found the pair: which lists hold a pair depends on when they were built, the
        // order does not. Pairs that a particle's own list lacks (an inserted or a fast
        // partner's) come as extras (target, partner, force), merged into the sum in order.
        extras_.clear();
        std::int64_t extra_contacts = 0;
        for (const auto k : ins_) { // inserted k: its built partners get their share
            if (kind_[k] != kInserted)
                continue;
            for (const auto j : ins_nb_[static_cast<std::size_t>(ins_slot_[k])]) {
                double f[3];
                if (kind_[j] == kBuilt && pair_force(k, j, f)) {
                    extras_.push_back({j, k, {-f[0], -f[1], -f[2]}}); // F_jk = -F_kj bitwise
                    ++extra_contacts;
                }
            }
        }
        if (!fast_list_.empty()) {
            ensure_grid();
            for (const std::int32_t k : fast_list_) { // fast k: its own sum, the others' shares
                hit_.clear();
                each_grid_candidate(k, [&](std::int32_t q) {
                    const std::int32_t j = sorted_[q];
                    double f[3];
                    if (j != k && pair_force(k, j, f))
                        hit_.push_back({k, j, {f[0], f[1], f[2]}});
                });
                std::sort(hit_.begin(), hit_.end(),
                          [](const Extra& a, const Extra& b) { return a.partner < b.partner; });
                double F[3] = {0.0, 0.0, 0.0};
                for (const auto& h : hit_) {
                    F[0] += h.f[0];
                    F[1] += h.f[1];
                    F[2] += h.f[2];
                    if (!fast_[h.partner]) {
                        extras_.push_back({h.partner, k, {-h.f[0], -h.f[1], -h.f[2]}});
                        ++extra_contacts;
                    } else {
                        extra_contacts += h.partner > k;
                    }
                }
                fx_[k] = F[0];
                fy_[k] = F[1];
                fz_[k] = F[2];
            }
        }
        std::sort(extras_.begin(), extras_.end(), [](const Extra& a, const Extra& b) {
            return a.target != b.target ? a.target < b.target : a.partner < b.partner;
        });
        ex_first_.assign(n, -1);
        for (std::size_t q = extras_.size(); q-- > 0;)
            ex_first_[extras_[q].target] = static_cast<std::int32_t>(q);
#ifdef R3D_HAVE_OPENMP
#pragma omp parallel for schedule(static) if (go_parallel)
#endif
        for (std::int64_t b = 0; b < nblocks; ++b) {
            std::int64_t nc = 0;
            for (std::int64_t i = b * kBlock; i < std::min(n, (b + 1) * kBlock); ++i) {
                if (fast_[i])
                    continue; // summed above
                const std::uint8_t kind = kind_[i];
                const std::int32_t* l = nullptr;
                std::int64_t ln = 0;
                if (kind == kBuilt) {
                    const auto& L = lists_[static_cast<std::size_t>(i / kBlock)];
                    const auto a0 = L.start[static_cast<std::size_t>(i % kBlock)];
                    l = L.nb.data() + a0;
                    ln = L.start[static_cast<std::size_t>(i % kBlock) + 1] - a0;
                } else if (kind == kInserted) {
                    const auto& v = ins_nb_[static_cast<std::size_t>(ins_slot_[i])];
                    l = v.data();
                    ln = static_cast<std::int64_t>(v.size());
                }
                // A built particle's list counts its built partners; an inserted one's its
                // built and inserted ones.
                std::int64_t e = ex_first_[i];
                const auto ee = static_cast<std::int64_t>(extras_.size());
                double F[3] = {0.0, 0.0, 0.0};
                for (std::int64_t q = 0; q < ln || (e >= 0 && e < ee && extras_[e].target == i);) {
                    const bool take_extra = e >= 0 && e < ee && extras_[e].target == i &&
                                            (q >= ln || extras_[e].partner < l[q]);
                    if (take_extra) {
                        F[0] += extras_[e].f[0];
                        F[1] += extras_[e].f[1];
                        F[2] += extras_[e].f[2];
                        ++e;
                        continue;
                    }
                    const std::int64_t j = l[q++];
                    if (kind == kBuilt ? kind_[j] != kBuilt : kind_[j] == kUnlisted)
                        continue;
                    double f[3];
                    if (pair_force(i, j, f)) {
                        F[0] += f[0];
                        F[1] += f[1];
                        F[2] += f[2];
                        // Each pair once: an inserted particle's built partners are counted
                        // with the extras.
                        nc += j > i && kind_[j] == kind;
                    }
                }
                fx_[i] = F[0];
                fy_[i] = F[1];
                fz_[i] = F[2];
            }
            block_contacts_[b] = nc;
        }
        block_contacts_[0] += extra_contacts;
    }
#ifdef R3D_HAVE_OPENMP
#pragma omp parallel for schedule(static) if (go_parallel)
#endif
    for (std::int64_t b = 0; b < nblocks; ++b) {
        const std::int64_t i0 = b * kBlock, i1 = std::min(n, i0 + kBlock);
        double work = 0.0;
        std::int64_t nc = 0;
        for (std::int64_t i = i0; i < i1; ++i) {
            double F[3] = {fx_[i], fy_[i], fz_[i]};
            const double xi = s.x[i], yi = s.y[i], zi = s.z[i];
            const double vxi = s.vx[i], vyi = s.vy[i], vzi = s.vz[i];
            const double mi = s.mass[i], ri = s.radius[i];
            if (face_forces_) {
                F[0] += face_fx_[i];
                F[1] += face_fy_[i];
                F[2] += face_fz_[i];
            }
            const double sc = dt_avg / mi;
            double vx = vxi + sc * F[0], vy = vyi + sc * F[1], vz = vzi + sc * F[2];
            for (std::size_t wi = 0; wi < walls.size(); ++wi) {
                const auto& w = walls[wi];
                const auto& nrm = w.normal;
                if (dem) {
                    // Spring-dashpot against the wall plane (infinite mass: m* = m).
                    const double gap = nrm[0] * xi + nrm[1] * yi + nrm[2] * zi - wall_offset_[wi];
                    if (gap < ri && gap > 0.0) {
                        // Sphere on a plane of infinite mass: the pair law with m* = m.
                        const double rx = vxi - w.velocity[0], ry = vyi - w.velocity[1],
                                     rz = vzi - w.velocity[2];
                        const double vn = rx * nrm[0] + ry * nrm[1] + rz * nrm[2];
                        const double kw = p.pair_stiffness(mi, dt);
                        const double c = 2.0 * zeta * std::sqrt(kw * mi);
                        const double fn = kw * (ri - gap) - c * vn;
                        { // not clipped at 0, as dem_force
                            double f[3] = {fn * nrm[0], fn * nrm[1], fn * nrm[2]};
                            const double tx = rx - vn * nrm[0], ty = ry - vn * nrm[1],
                                         tz = rz - vn * nrm[2];
                            const double vt = std::sqrt(tx * tx + ty * ty + tz * tz);
                            if (w.friction > 0.0 && vt > 0.0) {
                                const double ft =
                                    std::fmin(w.friction * std::fmax(fn, 0.0), mi * vt / dt) / vt;
                                f[0] -= ft * tx;
                                f[1] -= ft * ty;
                                f[2] -= ft * tz;
                            }
                            vx += sc * f[0];
                            vy += sc * f[1];
                            vz += sc * f[2];
                            ++nc;
                        }
                    } else if (!(gap > 0.0)) {
                        // Centre behind the wall (should not happen at a stable dt): put the
                        // sphere back on the wall kinematically.
                        contact::apply_wall(w, t_next, dt, xi - ri * nrm[0], yi - ri * nrm[1],
                                            zi - ri * nrm[2], vx, vy, vz);
                        ++nc;
                    }
                } else if (contact::apply_wall(w, t_next, dt, xi - ri * nrm[0], yi - ri * nrm[1],
                                               zi - ri * nrm[2], vx, vy, vz)) {
                    ++nc;
                }
            }
            const double dx = vx - vxi, dy = vy - vyi, dz = vz - vzi;
            const double wi = 0.5 * mi * (dx * (vxi + vx) + dy * (vyi + vy) + dz * (vzi + vz));
            work += wi;
            fx_[i] = vx;
            fy_[i] = vy;
            fz_[i] = vz;
        }
        block_work_[b] = work;
        block_contacts_[b] += nc;
    }
    // Commit after all forces were gathered from the old state (element-wise: any split gives
    // the same bits).
    grid_current_ = false;
    double move2 = 0.0; // the largest squared move since the lists' build (or insertion)
    const bool track = dem && lists_valid_;
#ifdef R3D_HAVE_OPENMP
#pragma omp parallel for schedule(static) if (go_parallel) reduction(max : move2)
#endif
    for (std::int64_t i = 0; i < n; ++i) {
        s.vx[i] = fx_[i];
        s.vy[i] = fy_[i];
        s.vz[i] = fz_[i];
        s.x[i] += dt * fx_[i];
        s.y[i] += dt * fy_[i];
        s.z[i] += dt * fz_[i];
        if (track && kind_[i] != kUnlisted) {
            const double dx = s.x[i] - xr_[i], dy = s.y[i] - yr_[i], dz = s.z[i] - zr_[i];
            move2 = std::fmax(move2, dx * dx + dy * dy + dz * dz);
        }
    }
    max_move_ = std::sqrt(move2);
    face_forces_ = false;
    double work = 0.0;
    for (std::int64_t b = 0; b < nblocks; ++b) {
        work += block_work_[b];
        contacts_ += block_contacts_[b];
    }
    return work;
}

void ParticleSystem::nearest_triangles(std::span<const contact::SurfaceTriangle> tris,
                                       std::span<const double> X, std::span<const double> Y,
                                       std::span<const double> Z, std::int64_t begin,
                                       std::int64_t end) {
    const auto n = static_cast<std::int64_t>(s_.size());
    const double inv = 1.0 / cell_;
    // Several triangles share the closest point at an edge or a vertex; summing them all would
    // multiply the stiffness: each particle keeps the nearest one (ties: the lowest index). So
    // the result for particle i is the least (d2, triangle index) over the triangles within its
    // radius: it does not depend on which candidates besides those are visited, nor on how the
    // search is split, as long as each particle sees its candidates in ascending index order
    // (the strict < below keeps the lowest index of equal d2).
    best_tri_.assign(n, -1);
    best_d2_.assign(n, std::numeric_limits<double>::infinity());
    // visit(ti, q, tb): triangle ti against the particle at grid position q; tb = the triangle's
    // box {lo[3], hi[3]} grown by a round-off margin. A particle farther than its radius from
    // that box cannot be within its radius of the triangle: skipped before the closest point
    // (the margin and the factor 1 + 1e-12 are far above the round-off of the closest point and
    // the distances, so no pair that the test below would accept is skipped).
    auto visit = [&](std::int64_t ti, std::int32_t q, const double* tb) {
        const std::int64_t i = sorted_[q];
        if (i < begin || i >= end)
            return;
        const double* Pq = sp_.data() + 4 * static_cast<std::int64_t>(q);
        const double x[3] = {Pq[0], Pq[1], Pq[2]};
        const double r2 = Pq[3] * Pq[3];
        double e2 = 0.0;
        for (int k = 0; k < 3; ++k) {
            const double e = std::max({tb[k] - x[k], 0.0, x[k] - tb[3 + k]});
            e2 += e * e;
        }
        if (e2 >= r2 * (1.0 + 1e-12))
            return;
        const auto& t = tris[ti];
        const double P0[3] = {X[t.a], Y[t.a], Z[t.a]}, P1[3] = {X[t.b], Y[t.b], Z[t.b]},
                     P2[3] = {X[t.c], Y[t.c], Z[t.c]};
        const double d2 = contact::distance2_to_triangle(x, P0, P1, P2);
        if (d2 < best_d2_[i] && d2 < r2) {
            best_d2_[i] = d2;
            best_tri_[i] = ti;
        }
    };
    // Box of triangle t grown by r_max (the reach of any particle).
    auto box = [&](const contact::SurfaceTriangle& t, double lo[3], double hi[3]) {
        const std::int32_t id[3] = {t.a, t.b, t.c};
        for (int k = 0; k < 3; ++k) {
            const auto& c = k == 0 ? X : k == 1 ? Y : Z;
            lo[k] = std::min({c[id[0]], c[id[1]], c[id[2]]}) - r_max_;
            hi[k] = std::max({c[id[0]], c[id[1]], c[id[2]]}) + r_max_;
        }
    };
    // The triangle's own box, grown by the round-off margin of visit().
    auto tight = [&](const contact::SurfaceTriangle& t, double tb[6]) {
        const std::int32_t id[3] = {t.a, t.b, t.c};
        for (int k = 0; k < 3; ++k) {
            const auto& c = k == 0 ? X : k == 1 ? Y : Z;
            const double lo = std::min({c[id[0]], c[id[1]], c[id[2]]});
            const double hi = std::max({c[id[0]], c[id[1]], c[id[2]]});
            const double m = 1e-12 * (std::fabs(lo) + std::fabs(hi) + r_max_);
            tb[k] = lo - m;
            tb[3 + k] = hi + m;
        }
    };
    const auto nt = static_cast<std::int64_t>(tris.size());
    if (dense_) {
        // The cells that hold a searched particle (a conversion's search limits a few).
        std::int64_t sel_lo[3] = {nx_, ny_, nz_}, sel_hi[3] = {-1, -1, -1};
        for (auto i = std::max<std::int64_t>(begin, 0); i < std::min(end, n); ++i) {
            const std::int64_t c = cell_of_[i];
            const std::int64_t ijk[3] = {c % nx_, (c / nx_) % ny_, c / (nx_ * ny_)};
            for (int k = 0; k < 3; ++k) {
                sel_lo[k] = std::min(sel_lo[k], ijk[k]);
                sel_hi[k] = std::max(sel_hi[k], ijk[k]);
            }
        }
        if (sel_hi[0] < 0)
            return;
        // Pass A (parallel over triangles): each triangle's range of cells, clipped to the
        // searched cells (empty: a[0] > b[0]).
        tri_box_.resize(6 * static_cast<std::size_t>(nt));
        tri_tight_.resize(6 * static_cast<std::size_t>(nt));
        const bool go_parallel = n >= kMinParallelFaceParticles &&
                                 tris.size() >= kMinParallelFaceTriangles && search_threads() > 1;
#ifdef R3D_HAVE_OPENMP
#pragma omp parallel for schedule(static) if (go_parallel)
#endif
        for (std::int64_t ti = 0; ti < nt; ++ti) {
            double lo[3], hi[3];
            box(tris[ti], lo, hi);
            tight(tris[ti], tri_tight_.data() + 6 * ti);
            std::int32_t* B = tri_box_.data() + 6 * ti;
            for (int k = 0; k < 3; ++k) {
                const auto a = static_cast<std::int64_t>(std::floor((lo[k] - lo_[k]) * inv));
                const auto b = static_cast<std::int64_t>(std::floor((hi[k] - lo_[k]) * inv));
                B[k] = static_cast<std::int32_t>(std::clamp(a, sel_lo[k] - 1, sel_hi[k] + 1));
                B[3 + k] = static_cast<std::int32_t>(std::clamp(b, sel_lo[k] - 1, sel_hi[k] + 1));
                B[k] = std::max(B[k], static_cast<std::int32_t>(sel_lo[k]));
                B[3 + k] = std::min(B[3 + k], static_cast<std::int32_t>(sel_hi[k]));
            }
        }
        // Pass B: slabs of z-planes with about equal numbers of particles, one per thread. A
        // particle lies in one cell, so only its slab visits it, and in triangle order: the
        // same bits for any number of threads.
        const std::int64_t ns = go_parallel ? std::min<std::int64_t>(search_threads(), nz_) : 1;
        slab_k_.assign(static_cast<std::size_t>(ns + 1), 0);
        slab_k_[static_cast<std::size_t>(ns)] = nz_;
        const std::int64_t plane = nx_ * ny_;
        for (std::int64_t q = 1, k = 0; q < ns; ++q) {
            const std::int64_t target = n * q / ns;
            while (k < nz_ && cell_start_[plane * k] < target)
                ++k;
            slab_k_[static_cast<std::size_t>(q)] = k;
        }
#ifdef R3D_HAVE_OPENMP
#pragma omp parallel for schedule(static, 1) if (ns > 1)
#endif
        for (std::int64_t q = 0; q < ns; ++q) {
            const auto k_lo = static_cast<std::int32_t>(slab_k_[static_cast<std::size_t>(q)]);
            const auto k_hi = static_cast<std::int32_t>(slab_k_[static_cast<std::size_t>(q) + 1]);
            for (std::int64_t ti = 0; ti < nt; ++ti) {
                const std::int32_t* B = tri_box_.data() + 6 * ti;
                const std::int32_t k0 = std::max(B[2], k_lo), k1 = std::min(B[5], k_hi - 1);
                if (B[0] > B[3] || B[1] > B[4] || k0 > k1)
                    continue;
                for (auto k = k0; k <= k1; ++k)
                    for (auto j = B[1]; j <= B[4]; ++j) {
                        const auto row = nx_ * (j + ny_ * k);
                        for (auto c = cell_start_[row + B[0]]; c < cell_start_[row + B[3] + 1]; ++c)
                            visit(ti, c, tri_tight_.data() + 6 * ti);
                    }
            }
        }
        return;
    }
    // Hashed grid (a sparse cloud: a few particles flown far): every cell the box covers, clipped
    // to the cells of the searched particles; slabs of z cells with about equal numbers of
    // searched particles, one per thread (as above: a particle is visited by one slab only).
    std::int64_t sel_lo[3] = {std::numeric_limits<std::int64_t>::max(),
                              std::numeric_limits<std::int64_t>::max(),
                              std::numeric_limits<std::int64_t>::max()},
                 sel_hi[3] = {std::numeric_limits<std::int64_t>::min(),
                              std::numeric_limits<std::int64_t>::min(),
                              std::numeric_limits<std::int64_t>::min()};
    const auto b0 = std::max<std::int64_t>(begin, 0), e0 = std::min(end, n);
    for (auto i = b0; i < e0; ++i)
        for (int k = 0; k < 3; ++k) {
            sel_lo[k] = std::min(sel_lo[k], unpack(key_[i], k));
            sel_hi[k] = std::max(sel_hi[k], unpack(key_[i], k));
        }
    if (e0 <= b0)
        return;
    const bool go_parallel = e0 - b0 >= kMinParallelFaceParticles &&
                             tris.size() >= kMinParallelFaceTriangles && search_threads() > 1;
    const std::int64_t ns = go_parallel ? search_threads() : 1;
    slab_k_.assign(static_cast<std::size_t>(ns + 1), sel_lo[2]);
    slab_k_[static_cast<std::size_t>(ns)] = sel_hi[2] + 1;
    if (ns > 1) {
        auto& ks = quant_; // scratch
        ks.resize(static_cast<std::size_t>(e0 - b0));
        for (auto i = b0; i < e0; ++i)
            ks[static_cast<std::size_t>(i - b0)] = unpack(key_[i], 2);
        for (std::int64_t q = 1; q < ns; ++q) {
            const auto m =
                static_cast<std::ptrdiff_t>(static_cast<std::int64_t>(ks.size()) * q / ns);
            std::nth_element(ks.begin(), ks.begin() + m, ks.end());
            slab_k_[static_cast<std::size_t>(q)] =
                std::max(ks[static_cast<std::size_t>(m)], slab_k_[static_cast<std::size_t>(q - 1)]);
        }
    }
#ifdef R3D_HAVE_OPENMP
#pragma omp parallel for schedule(static, 1) if (ns > 1)
#endif
    for (std::int64_t sq = 0; sq < ns; ++sq) {
        const auto k_lo = std::max(slab_k_[static_cast<std::size_t>(sq)], sel_lo[2]);
        const auto k_hi = std::min(slab_k_[static_cast<std::size_t>(sq) + 1] - 1, sel_hi[2]);
        for (std::int64_t ti = 0; ti < nt; ++ti) {
            double lo[3], hi[3], tb[6];
            box(tris[ti], lo, hi);
            tight(tris[ti], tb);
            const auto a0 = std::max(static_cast<std::int64_t>(std::floor(lo[0] * inv)), sel_lo[0]),
                       a1 = std::max(static_cast<std::int64_t>(std::floor(lo[1] * inv)), sel_lo[1]),
                       a2 = std::max(static_cast<std::int64_t>(std::floor(lo[2] * inv)), k_lo),
                       c0 = std::min(static_cast<std::int64_t>(std::floor(hi[0] * inv)), sel_hi[0]),
                       c1 = std::min(static_cast<std::int64_t>(std::floor(hi[1] * inv)), sel_hi[1]),
                       c2 = std::min(static_cast<std::int64_t>(std::floor(hi[2] * inv)), k_hi);
            for (auto i = a0; i <= c0; ++i)
                for (auto j = a1; j <= c1; ++j)
                    for (auto k = a2; k <= c2; ++k)
                        each_in_cell(i, j, k, [&](std::int32_t q) { visit(ti, q, tb); });
        }
    }
}

std::int64_t ParticleSystem::face_contact(std::span<const contact::SurfaceTriangle> tris,
                                          contact::SurfaceNodes N, const contact::DemParams& p,
                                          double dt) {
    const auto n = static_cast<std::int64_t>(s_.size());
    face_forces_ = false;
    if (n == 0 || tris.empty() || !(p.stiffness > 0.0))
        return 0;
    ensure_grid();
    face_fx_.resize(n);
    face_fy_.resize(n);
    face_fz_.resize(n);
    face_w_.resize(6 * static_cast<std::size_t>(n));
    face_hit_.resize(n);
    face_forces_ = true;
    // Pass 1: the nearest triangle of each particle. Pass 2 (parallel, per particle): contact
    // with that one, at the particle's face radius. Pass 3 (serial, particle order): the
    // reactions on the triangles' nodes, so each node sums them in the same order as before.
    nearest_triangles(tris, N.x, N.y, N.z, 0, n);
    const double zeta = p.damping_ratio();
    [[maybe_unused]] const bool go_parallel = n >= kMinParallelFaceParticles;
#ifdef R3D_HAVE_OPENMP
#pragma omp parallel for schedule(static) if (go_parallel)
#endif
    for (std::int64_t i = 0; i < n; ++i) {
        face_fx_[i] = face_fy_[i] = face_fz_[i] = 0.0;
        face_hit_[i] = 0;
        double& rf = s_.face_radius[i];
        if (best_tri_[i] < 0) {
            rf = s_.radius[i]; // no face within the full radius: out of contact, fully regrown
            continue;
        }
        // Out of contact at the current gap: the face radius grows back to the gap (at most the
        // radius), so a contact always starts at zero overlap.
        const double gap = std::sqrt(best_d2_[i]);
        if (gap >= rf) {
            rf = std::min(s_.radius[i], gap);
            continue;
        }
        const double x[3] = {s_.x[i], s_.y[i], s_.z[i]}, v[3] = {s_.vx[i], s_.vy[i], s_.vz[i]};
        double F[3], w[3];
        if (contact::particle_triangle_force(x, v, rf, s_.mass[i], tris[best_tri_[i]], N, p, zeta,
                                             dt, F, w)) {
            // 0 + F as particle_triangle_contact's sum (a -0 component becomes +0).
            face_fx_[i] = 0.0 + F[0];
            face_fy_[i] = 0.0 + F[1];
            face_fz_[i] = 0.0 + F[2];
            double* W = face_w_.data() + 6 * i;
            W[0] = w[0], W[1] = w[1], W[2] = w[2];
            W[3] = F[0], W[4] = F[1], W[5] = F[2];
            face_hit_[i] = 1;
        }
    }
    std::int64_t contacts = 0;
    for (std::int64_t i = 0; i < n; ++i) {
        if (!face_hit_[i])
            continue;
        ++contacts;
        const auto& t = tris[best_tri_[i]];
        const std::int32_t id[3] = {t.a, t.b, t.c};
        const double* W = face_w_.data() + 6 * i; // weights, then the force F on the particle
        for (int a = 0; a < 3; ++a) {
            N.fx[id[a]] -= W[a] * W[3];
            N.fy[id[a]] -= W[a] * W[4];
            N.fz[id[a]] -= W[a] * W[5];
        }
    }
    return contacts;
}

void ParticleSystem::limit_face_radius(std::span<const contact::SurfaceTriangle> tris,
                                       std::span<const double> x, std::span<const double> y,
                                       std::span<const double> z, std::size_t begin,
                                       std::size_t end) {
    if (s_.size() == 0 || tris.empty() || begin >= end)
        return;
    ensure_grid();
    // Only the particles that are limited are searched (a conversion limits the new particles
    // against the whole surface and the older ones against the few faces it exposed).
    nearest_triangles(tris, x, y, z, static_cast<std::int64_t>(begin),
                      static_cast<std::int64_t>(std::min(end, s_.size())));
    for (std::size_t i = begin; i < std::min(end, s_.size()); ++i)
        if (best_tri_[i] >= 0)
            s_.face_radius[i] = std::min(s_.face_radius[i], std::sqrt(best_d2_[i]));
}

double ParticleSystem::clearance(double x, double y, double z) const {
    double best = std::numeric_limits<double>::infinity();
    if (grid_n_ == 0 || !(cell_ > 0.0))
        return best;
    const double inv = 1.0 / cell_;
    if (dense_) {
        const auto fi = static_cast<std::int64_t>(std::floor((x - lo_[0]) * inv));
        const auto fj = static_cast<std::int64_t>(std::floor((y - lo_[1]) * inv));
        const auto fk = static_cast<std::int64_t>(std::floor((z - lo_[2]) * inv));
        for (auto k = std::max<std::int64_t>(fk - 1, 0); k <= std::min(fk + 1, nz_ - 1); ++k)
            for (auto j = std::max<std::int64_t>(fj - 1, 0); j <= std::min(fj + 1, ny_ - 1); ++j)
                for (auto i = std::max<std::int64_t>(fi - 1, 0); i <= std::min(fi + 1, nx_ - 1);
                     ++i) {
                    const auto c = i + nx_ * (j + ny_ * k);
                    for (auto q = cell_start_[c]; q < cell_start_[c + 1]; ++q) {
                        const auto p = sorted_[q];
                        const double d = std::sqrt((s_.x[p] - x) * (s_.x[p] - x) +
                                                   (s_.y[p] - y) * (s_.y[p] - y) +
                                                   (s_.z[p] - z) * (s_.z[p] - z));
                        best = std::min(best, d - s_.radius[p]);
                    }
                }
        return best;
    }
    each_hashed_neighbour(x, y, z, inv, [&](std::int32_t j) {
        const double d = std::sqrt((s_.x[j] - x) * (s_.x[j] - x) + (s_.y[j] - y) * (s_.y[j] - y) +
                                   (s_.z[j] - z) * (s_.z[j] - z));
        best = std::min(best, d - s_.radius[j]);
    });
    return best;
}

double ParticleSystem::kinetic() const {
    double k = 0.0;
    for (std::size_t i = 0; i < s_.size(); ++i)
        k += 0.5 * s_.mass[i] * (s_.vx[i] * s_.vx[i] + s_.vy[i] * s_.vy[i] + s_.vz[i] * s_.vz[i]);
    return k;
}

double ParticleSystem::internal() const {
    double e = 0.0;
    for (std::size_t i = 0; i < s_.size(); ++i)
        e += s_.mass[i] * s_.energy[i];
    return e;
}

double ParticleSystem::total_mass() const {
    double m = 0.0;
    for (double v : s_.mass)
        m += v;
    return m;
}

void ParticleSystem::momentum(double p[3]) const {
    p[0] = p[1] = p[2] = 0.0;
    for (std::size_t i = 0; i < s_.size(); ++i) {
        p[0] += s_.mass[i] * s_.vx[i];
        p[1] += s_.mass[i] * s_.vy[i];
        p[2] += s_.mass[i] * s_.vz[i];
    }
}

} // namespace r3d::time
