#include "parallel/decomposition.hpp"

#include <algorithm>
#include <chrono>
#include <climits>
#include <cmath>
#include <cstring>
#include <type_traits>

#include <fmt/format.h>

namespace perisif::par {
namespace {

/// Contiguous particle ranges [begin, begin + count) of rows [a, b) of a lattice with ny rows
/// per layer whose row 0 is global row `first`: one range per z layer.
template <class Fn>
void for_rows(const Lattice& lat, int first, int a, int b, Fn&& fn) {
    if (a >= b) return;
    const std::size_t nx = std::size_t(lat.nx), layer = nx * std::size_t(lat.ny);
    for (int iz = 0; iz < lat.nz; ++iz)
        fn(std::size_t(iz) * layer + std::size_t(a - first) * nx, std::size_t(b - a) * nx);
}

/// Rows [s.first, s.last) of a per-particle field of the whole lattice (K blocks of N each for
/// the bond states).
template <class T>
std::vector<T> slice(const std::vector<T>& a, const Lattice& whole, const Lattice& local,
                     const Slab& s) {
    if (a.empty()) return {};
    const std::size_t N = whole.size(), Nl = local.size(), K = a.size() / N;
    std::vector<T> out(K * Nl);
    for (std::size_t k = 0; k < K; ++k) {
        std::size_t at = k * Nl;
        for_rows(whole, 0, s.first, s.last, [&](std::size_t begin, std::size_t count) {
            std::copy_n(a.begin() + std::ptrdiff_t(k * N + begin), count,
                        out.begin() + std::ptrdiff_t(at));
            at += count;
        });
    }
    return out;
}

/// The halo exchange of one slab with its two neighbours (lps::evaluate calls it). Per call,
/// one message each way carrying every field named: the own rows a neighbour's halo mirrors.
class SlabHalo final : public HaloExchange {
public:
    SlabHalo(const Comm& c, const std::vector<Slab>& all, std::shared_ptr<double> seconds)
        : comm_(c), seconds_(std::move(seconds)) {
        const int r = c.rank();
        me_ = all[r];
        if (r > 0) down_ = r - 1, down_slab_ = all[r - 1];
        if (r + 1 < c.size()) up_ = r + 1, up_slab_ = all[r + 1];
    }
    void fill(Model& m, std::initializer_list<Field*> fields) const override {
        const auto t0 = std::chrono::steady_clock::now();
        // Up: my top own rows [up.first, y_end) to the rank above, its bottom own rows into my
        // top halo [y_end, last); down: the mirror image.
        pass(m, fields, up_, up_ >= 0 ? up_slab_.first : 0, me_.y_end, down_, me_.first,
             me_.y_begin);
        pass(m, fields, down_, me_.y_begin, down_ >= 0 ? down_slab_.last : 0, up_, me_.y_end,
             me_.last);
        *seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }

private:
    void pass(Model& m, std::initializer_list<Field*> fields, int to, int s0, int s1, int from,
              int r0, int r1) const {
        const Lattice& lat = m.lat;
        send_.clear();
        if (to >= 0)
            for (Field* f : fields)
                for_rows(lat, me_.first, s0, s1, [&](std::size_t b, std::size_t n) {
                    send_.insert(send_.end(), f->begin() + std::ptrdiff_t(b),
                                 f->begin() + std::ptrdiff_t(b + n));
                });
        recv_.assign(from >= 0 ? fields.size() * std::size_t(r1 - r0) * lat.nx * lat.nz : 0, 0.0);
        comm_.exchange(send_, to, recv_, from);
        if (from < 0) return;
        std::size_t at = 0;
        for (Field* f : fields)
            for_rows(lat, me_.first, r0, r1, [&](std::size_t b, std::size_t n) {
                std::copy_n(recv_.begin() + std::ptrdiff_t(at), n, f->begin() + std::ptrdiff_t(b));
                at += n;
            });
    }
    const Comm& comm_;
    std::shared_ptr<double> seconds_;
    Slab me_, down_slab_, up_slab_;
    int down_ = -1, up_ = -1;
    mutable std::vector<double> send_, recv_;
};

/// The per-particle doubles gathered to rank 0 (what the records, the J-integral, the fields
/// and the checkpoints read of the state).
template <class M>
auto gathered_fields(M& m) {
    using F = std::conditional_t<std::is_const_v<M>, const Field, Field>;
    std::vector<F*> f;
    for (auto* v : {&m.u, &m.v, &m.f, &m.b})
        for (auto& c : *v)
            f.push_back(&c);
    f.push_back(&m.theta);
    f.push_back(&m.coef_force);
    if (m.position_aware())
        for (auto& g : m.pa->G)
            f.push_back(&g);
    return f;
}

template <class T>
uint8_t* put(uint8_t* out, const T* p, std::size_t n) {
    std::memcpy(out, p, n * sizeof(T));
    return out + n * sizeof(T);
}

} // namespace

int halo_rows(const Model& whole) {
    return whole.stencil.row_reach();
}

std::vector<Slab> slabs(const Model& whole, const Scene& scene, int ranks) {
    const int ny = whole.lat.ny, h = halo_rows(whole);
    std::vector<Slab> s;
    s.resize(std::size_t(ranks));
    int y = 0;
    for (int r = 0; r < ranks; ++r) {
        const int own = ny / ranks + (r < ny % ranks ? 1 : 0);
        s[r].y_begin = y;
        s[r].y_end = y + own;
        s[r].first = std::max(0, y - h);
        s[r].last = std::min(ny, y + own + h);
        y += own;
        if (ranks > 1 && own < h)
            throw SceneError(scene.file, 0, "discretization.dx",
                             fmt::format("{} ranks cut the lattice's {} rows (y) into slabs of {} "
                                         "rows or fewer, less than the {} rows a bond reaches; use "
                                         "at most {} ranks for this lattice",
                                         ranks, ny, own, h, std::max(1, ny / std::max(1, h))));
    }
    return s;
}

Decomposition::Decomposition(const Model& w, const Scene& scene, const LoadSet& loads,
                             const Damping& damping, const Comm& comm)
    : comm_(comm), slabs_(par::slabs(w, scene, comm.size())) {
    const Slab& s = slab();
    layer_ = std::size_t(w.lat.nx) * w.lat.ny;
    Model& l = local_;
    // The model's constants, then its per-particle fields restricted to the slab's rows (a
    // per-particle field added to Model must be added here and, if the records read it, to
    // gathered_fields).
    l.lat = w.lat;
    l.lat.ny = s.last - s.first;
    l.lat.row_offset = s.first;
    l.stencil = w.stencil;
    l.elastic = w.elastic;
    l.lps = w.lps;
    l.rho = w.rho;
    l.plane_strain = w.plane_strain;
    l.linear_kinematics = w.linear_kinematics;
    l.time = w.time;
    l.step = w.step;
    l.fracture = w.fracture;
    // Bonds broken before this run (a restart) count once, on rank 0.
    l.bonds_broken = comm.root() ? w.bonds_broken : 0;
    auto cut = [&](const auto& a) { return slice(a, w.lat, l.lat, s); };
    l.exists = cut(w.exists);
    for (int c = 0; c < 3; ++c) {
        l.u[c] = cut(w.u[c]);
        l.v[c] = cut(w.v[c]);
        l.f[c] = cut(w.f[c]);
        l.b[c] = cut(w.b[c]);
    }
    for (auto [dst, src] : {std::pair{&l.mvol, &w.mvol}, {&l.theta, &w.theta},
                            {&l.coef_dil, &w.coef_dil}, {&l.coef_dev, &w.coef_dev},
                            {&l.coef_force, &w.coef_force}, {&l.surface_factor, &w.surface_factor},
                            {&l.s0, &w.s0}})
        *dst = cut(*src);
    if (w.pa) {
        l.pa.emplace();
        l.pa->deviatoric = w.pa->deviatoric;
        l.pa->deviatoric_fallbacks = w.pa->deviatoric_fallbacks;
        for (int c = 0; c < 6; ++c) {
            l.pa->A[c] = cut(w.pa->A[c]);
            l.pa->T[c] = cut(w.pa->T[c]);
            l.pa->G[c] = cut(w.pa->G[c]);
        }
        for (int c = 0; c < 3; ++c) {
            l.pa->H[c] = cut(w.pa->H[c]);
            l.pa->R[c] = cut(w.pa->R[c]);
            l.pa->E[c] = cut(w.pa->E[c]);
            l.pa->U[c] = cut(w.pa->U[c]);
        }
    }
    l.bonds0 = cut(w.bonds0);
    l.bond = cut(w.bond);
    if (l.fracture)
        for (std::size_t k = 0; k < l.stencil.offsets.size(); ++k)
            for_rows(l.lat, s.first, s.y_begin, s.y_end, [&](std::size_t b, std::size_t n) {
                bonds_sent_.insert(bonds_sent_.end(), l.bond.begin() + std::ptrdiff_t(k * l.size() + b),
                                   l.bond.begin() + std::ptrdiff_t(k * l.size() + b + n));
            });
    if (comm.distributed()) {
        l.own_y0 = s.y_begin - s.first;
        l.own_y1 = s.y_end - s.first;
        l.halo = std::make_shared<SlabHalo>(comm, slabs_, halo_seconds_);
    }

    // Loads and layers on the own particles only: the halo's velocities and body forces are
    // never read (its u is overwritten before every pass), and the external work and the
    // absorbed energy are then sums over the own particles, added over the ranks.
    const std::size_t nx = std::size_t(w.lat.nx);
    auto local_of = [&](std::size_t p, std::size_t& q) {
        const int iy = int((p / nx) % std::size_t(w.lat.ny));
        if (iy < s.y_begin || iy >= s.y_end) return false;
        const std::size_t iz = p / layer_, ix = p % nx;
        q = ix + nx * (std::size_t(iy - s.first) + std::size_t(l.lat.ny) * iz);
        return true;
    };
    loads_.has_velocity = loads.has_velocity;
    for (int c = 0; c < 3; ++c)
        loads_.constrained[c].assign(l.size(), 0);
    for (const BoundLoad& b : loads.loads) {
        BoundLoad lb;
        lb.load = b.load;
        lb.total_force_per_value = b.total_force_per_value;
        for (std::size_t q = 0; q < b.particles.size(); ++q) {
            std::size_t p;
            if (!local_of(b.particles[q], p)) continue;
            lb.particles.push_back(p);
            if (!b.unit_force.empty()) lb.unit_force.push_back(b.unit_force[q]);
        }
        loads_.loads.push_back(std::move(lb));
    }
    for (std::size_t p = 0; p < w.size(); ++p) {
        std::size_t q;
        if (!local_of(p, q)) continue;
        for (int c = 0; c < 3; ++c)
            loads_.constrained[c][q] = loads.constrained[c][p];
    }
    for (std::size_t k = 0; k < damping.particles.size(); ++k) {
        std::size_t q;
        if (!local_of(damping.particles[k], q)) continue;
        damping_.particles.push_back(q);
        damping_.rate.push_back(damping.rate[k]);
    }
}

std::size_t Decomposition::global_index(std::size_t i) const {
    const Lattice& l = local_.lat;
    const std::size_t nx = std::size_t(l.nx);
    const std::size_t ix = i % nx, iy = (i / nx) % std::size_t(l.ny), iz = i / (nx * l.ny);
    return ix + layer_ * iz + nx * (iy + std::size_t(slab().first));
}

void Decomposition::gather_bonds(Model& w) {
    const Model& l = local_;
    const Slab& s = slab();
    std::vector<uint64_t> events; // whole-lattice bond indices k·N + p
    const std::size_t N = w.lat.size();
    if (l.fracture) {
        const std::size_t Nl = l.size();
        std::size_t at = 0;
        for (std::size_t k = 0; k < l.stencil.offsets.size(); ++k)
            for_rows(l.lat, s.first, s.y_begin, s.y_end, [&](std::size_t b, std::size_t n) {
                const uint8_t* now = l.bond.data() + k * Nl + b;
                uint8_t* sent = bonds_sent_.data() + at;
                for (std::size_t i = 0; i < n; ++i)
                    if (now[i] != sent[i]) {
                        events.push_back(k * N + global_index(b + i));
                        sent[i] = now[i];
                    }
                at += n;
            });
    }
    send_.resize(sizeof(long) + events.size() * sizeof(uint64_t));
    uint8_t* q = send_.data();
    const long broken = l.bonds_broken;
    q = put(q, &broken, 1);
    put(q, events.data(), events.size());
    std::vector<std::size_t> sizes;
    comm_.gather(send_, recv_, &sizes);
    if (!comm_.root()) return;
    // The ranks' blocks in rank order: the count of bonds broken, then that rank's events.
    const uint8_t* p = recv_.data();
    long total = 0;
    for (std::size_t r = 0; r < slabs_.size(); ++r) {
        long b;
        std::memcpy(&b, p, sizeof b);
        p += sizeof b;
        total += b;
        const std::size_t bytes = sizes[r] - sizeof(long);
        for (std::size_t e = 0; e < bytes / sizeof(uint64_t); ++e) {
            uint64_t idx;
            std::memcpy(&idx, p + e * sizeof idx, sizeof idx);
            w.bond[idx] = 0; // a bond only ever breaks
        }
        p += bytes;
    }
    w.bonds_broken = total;
    w.time = l.time;
    w.step = l.step;
}

void Decomposition::gather_rows(Model& w, int y0, int y1) {
    const Model& l = local_;
    const Slab& s = slab();
    // The buffers keep their storage between gathers (a fresh 100 MB buffer a record costs
    // more in page faults than the copy itself).
    const auto fields = gathered_fields(l);
    const int a = std::max(s.y_begin, y0), b = std::min(s.y_end, y1);
    const std::size_t rows = std::size_t(std::max(0, b - a));
    send_.resize(rows * l.lat.nx * l.lat.nz * fields.size() * sizeof(double));
    uint8_t* q = send_.data();
    for (const Field* f : fields)
        for_rows(l.lat, s.first, a, b,
                 [&](std::size_t at, std::size_t n) { q = put(q, f->data() + at, n); });
    comm_.gather(send_, recv_);
    if (!comm_.root()) return;
    const uint8_t* p = recv_.data();
    for (const Slab& r : slabs_) {
        // The whole lattice's rows are global rows: first = 0.
        const int ra = std::max(r.y_begin, y0), rb = std::min(r.y_end, y1);
        for (Field* f : gathered_fields(w))
            for_rows(w.lat, 0, ra, rb, [&](std::size_t at, std::size_t n) {
                std::memcpy(f->data() + at, p, n * sizeof(double));
                p += n * sizeof(double);
            });
    }
}

double Decomposition::sum_own(const Field& f) const {
    const Slab& s = slab();
    double sum = 0;
    for_rows(local_.lat, s.first, s.y_begin, s.y_end, [&](std::size_t b, std::size_t n) {
        for (std::size_t i = b; i < b + n; ++i)
            sum += f[i];
    });
    return comm_.sum(sum);
}

long Decomposition::first_nonfinite() const {
    const Model& l = local_;
    long first = LONG_MAX;
    const Slab& s = slab();
    for_rows(l.lat, s.first, s.y_begin, s.y_end, [&](std::size_t b, std::size_t n) {
        for (std::size_t i = b; i < b + n; ++i)
            if (!std::isfinite(l.v[0][i]) || !std::isfinite(l.v[1][i]) ||
                !std::isfinite(l.v[2][i]))
                first = std::min(first, long(global_index(i)));
    });
    first = comm_.min(first);
    return first == LONG_MAX ? -1 : first;
}

std::size_t Decomposition::halo_bytes_per_step() const {
    // u (3 doubles) before the dilatation pass, the force coefficient (1) after it; more with
    // the position-aware forms.
    const Model& l = local_;
    const std::size_t per =
        4 + (l.position_aware() ? 6 : 0) + (l.position_aware_deviatoric() ? 1 : 0);
    const int r = comm_.rank();
    std::size_t rows = 0;
    if (r > 0) rows += std::size_t(slabs_[r - 1].last - slabs_[r - 1].y_end);
    if (r + 1 < comm_.size()) rows += std::size_t(slabs_[r + 1].y_begin - slabs_[r + 1].first);
    return rows * std::size_t(l.lat.nx) * l.lat.nz * per * sizeof(double);
}

int Decomposition::halo_messages_per_step() const {
    const int r = comm_.rank();
    const int neighbours = (r > 0 ? 1 : 0) + (r + 1 < comm_.size() ? 1 : 0);
    const int calls =
        2 + (local_.position_aware() ? 6 : 0) + (local_.position_aware_deviatoric() ? 1 : 0);
    return neighbours * calls;
}

} // namespace perisif::par
