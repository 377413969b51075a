#include "integrate/integrate.hpp"

#include <cmath>

#include <Eigen/Eigenvalues>

#include "lps/kernel.hpp"

namespace perisif {
namespace {

double dot(const VecField& a, const VecField& b, int D) {
    double s = 0;
    for (int c = 0; c < D; ++c)
        for (std::size_t i = 0; i < a[c].size(); ++i)
            s += a[c][i] * b[c][i];
    return s;
}

/// out = K v, the stiffness linearised about the undeformed state, matrix-free: −f(ε v)/ε with
/// the largest displacement of ε v near 1e-7 dx (the force is linear in u to O(ε²) there).
/// Bonds as they are; constrained components zeroed. Overwrites m.u, θ and f.
void stiffness_times(Model& m, const LoadSet& loads, const VecField& v, VecField& out) {
    const std::size_t N = m.size();
    const int D = m.dim();
    const double nv = std::sqrt(dot(v, v, D));
    const double eps = nv > 0 ? 1e-7 * m.lat.dx * std::sqrt(double(N)) / nv : 1.0;
    for (int c = 0; c < 3; ++c)
        for (std::size_t i = 0; i < N; ++i)
            m.u[c][i] = eps * v[c][i];
    lps::evaluate(m);
    for (int c = 0; c < 3; ++c) {
        out[c].assign(N, 0.0);
        if (c < D)
            for (std::size_t i = 0; i < N; ++i)
                out[c][i] = -m.f[c][i] / eps;
    }
    loads.zero_constrained(out);
}

} // namespace

StableStep stable_time_step(Model& m, const LoadSet& loads, int max_iterations, double tolerance) {
    // Lanczos on the linearised operator: its largest Ritz value approaches λ_max from below, in
    // far fewer operator applications (each one force evaluation) than plain power iteration.
    const std::size_t N = m.size();
    const int D = m.dim();
    const VecField u_saved = m.u;
    const bool frac = m.fracture;
    m.fracture = false;
    auto dot = [D](const VecField& a, const VecField& b) { return perisif::dot(a, b, D); };
    // A x = K x / ρ.
    auto apply = [&](const VecField& x, VecField& y) {
        stiffness_times(m, loads, x, y);
        for (int c = 0; c < D; ++c)
            for (double& v : y[c])
                v /= m.rho;
    };
    // Start from the lattice checkerboard (close to the highest mode) plus a deterministic
    // perturbation so that every mode is present.
    VecField q, q_prev, w;
    uint64_t seed = 0x9E3779B97F4A7C15ull;
    for (int c = 0; c < 3; ++c)
        q[c].assign(N, 0.0), q_prev[c].assign(N, 0.0);
    for (std::size_t i = 0; i < N; ++i) {
        const int ix = int(i % m.lat.nx), iy = int((i / m.lat.nx) % m.lat.ny),
                  iz = int(i / (std::size_t(m.lat.nx) * m.lat.ny));
        const double sign = ((ix + iy + iz) % 2) ? -1.0 : 1.0;
        for (int c = 0; c < D; ++c) {
            seed = seed * 6364136223846793005ull + 1442695040888963407ull;
            const double r = double(seed >> 11) / double(1ull << 53) - 0.5;
            q[c][i] = m.exists[i] ? sign + 0.1 * r : 0.0;
        }
    }
    loads.zero_constrained(q);
    const double n0 = std::sqrt(dot(q, q));
    for (int c = 0; c < D; ++c)
        for (double& v : q[c])
            v /= n0;
    std::vector<double> alpha, beta;
    StableStep out;
    double prev = 0;
    for (int it = 1; it <= max_iterations; ++it) {
        apply(q, w);
        const double a = dot(w, q);
        alpha.push_back(a);
        const double b_prev = beta.empty() ? 0.0 : beta.back();
        for (int c = 0; c < D; ++c)
            for (std::size_t i = 0; i < N; ++i)
                w[c][i] -= a * q[c][i] + b_prev * q_prev[c][i];
        // Largest eigenvalue of the tridiagonal T_k.
        const int k = int(alpha.size());
        Eigen::MatrixXd T = Eigen::MatrixXd::Zero(k, k);
        for (int i = 0; i < k; ++i) {
            T(i, i) = alpha[i];
            if (i + 1 < k) T(i, i + 1) = T(i + 1, i) = beta[i];
        }
        const double ritz =
            Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(T, Eigen::EigenvaluesOnly)
                .eigenvalues()(k - 1);
        out.iterations = it;
        out.lambda_max = ritz;
        out.rel_change = std::abs(ritz - prev) / std::abs(ritz);
        if (it > 5 && out.rel_change < tolerance) break;
        prev = ritz;
        const double b = std::sqrt(dot(w, w));
        if (b < 1e-14 * std::abs(ritz)) break; // invariant subspace: T_k's spectrum is exact
        beta.push_back(b);
        std::swap(q_prev, q);
        for (int c = 0; c < D; ++c)
            for (std::size_t i = 0; i < N; ++i)
                q[c][i] = w[c][i] / b;
    }
    m.u = u_saved;
    lps::evaluate(m); // restore θ and f of the saved state (no bond breaks: fracture is off)
    m.fracture = frac;
    out.dt_limit = 2.0 / std::sqrt(out.lambda_max);
    return out;
}

// The element-wise loops of a step stay serial below this many particles: a parallel region
// costs a few µs (far more when the cores are shared), the loop about 1 ns per particle.
constexpr std::size_t kSerialBelow = 16384;

Damping absorbing_layers(const Model& m, const Absorbing& a) {
    Damping d;
    if (!a.enabled) return d;
    const Lattice& lat = m.lat;
    const double L = a.thickness;
    const bool graded = a.profile == Absorbing::Profile::Graded;
    // A viscous layer attenuates a wave's amplitude by exp(−∫ c/(2 c_d) dx) each way: the
    // round trip through the band gives R = exp(−∫₀ᴸ c dx / c_d) = exp(−c_max L / (3 c_d)).
    const double c_max = 3 * m.elastic.c_d * std::log(1 / a.reflection) / L;
    const double c_normal = m.elastic.c_d / L, c_tangent = m.elastic.c_s / L;
    const double lo[2] = {lat.origin[0], lat.origin[1]};
    const double hi[2] = {lat.origin[0] + lat.nx * lat.dx, lat.origin[1] + lat.ny * lat.dx};
    for (std::size_t p = 0; p < m.size(); ++p) {
        const auto x = lat.position(p);
        std::array<double, 3> c{0, 0, 0};
        bool inside = false;
        for (const auto& f : a.faces) {
            const int axis = f[1] == 'x' ? 0 : 1;
            const double to_face = f[0] == '-' ? x[axis] - lo[axis] : hi[axis] - x[axis];
            const double depth = L - to_face; // into the band, m (≤ 0: outside it)
            if (depth <= 0) continue;
            inside = true;
            const double q = std::min(depth / L, 1.0);
            for (int k = 0; k < 3; ++k)
                c[k] = std::max(c[k], graded ? c_max * q * q : (k == axis ? c_normal : c_tangent));
        }
        if (inside) {
            d.particles.push_back(p);
            d.rate.push_back(c);
        }
    }
    return d;
}

double Damping::max_rate() const {
    double c = 0;
    for (const auto& r : rate)
        c = std::max({c, r[0], r[1], r[2]});
    return c;
}

Verlet::Verlet(Model& m, const LoadSet& loads, double dt, Damping damping)
    : m_(m), loads_(loads), dt_(dt), damping_(std::move(damping)) {
    for (const auto& c : damping_.rate)
        decay_.push_back({std::exp(-c[0] * 0.5 * dt), std::exp(-c[1] * 0.5 * dt),
                          std::exp(-c[2] * 0.5 * dt)});
    // Only particles with a body force or a prescribed component do external work.
    std::vector<uint8_t> tracked(m.size(), 0);
    for (std::size_t i = 0; i < m.size(); ++i)
        tracked[i] = loads.constrained[0][i] | loads.constrained[1][i] | loads.constrained[2][i];
    for (const auto& bl : loads.loads)
        if (!bl.unit_force.empty())
            for (std::size_t p : bl.particles)
                tracked[p] = 1;
    for (std::size_t i = 0; i < m.size(); ++i)
        if (tracked[i]) tracked_.push_back(i);
    old_.resize(tracked_.size());
}

void Verlet::damp() {
    const std::size_t n = damping_.particles.size();
    if (n == 0) return;
    const int D = m_.dim();
    // Serial: the absorbed energy is then the same sum whatever the thread count (the band is a
    // fraction of the body; a few ns per particle against the kernel's µs). Prescribed
    // components are left alone: their energy change is the constraints' work.
    double removed = 0;
    for (std::size_t q = 0; q < n; ++q) {
        const std::size_t i = damping_.particles[q];
        for (int c = 0; c < D; ++c) {
            if (loads_.constrained[c][i]) continue;
            const double k = decay_[q][c];
            const double v = m_.v[c][i];
            removed += v * v * (1 - k * k);
            m_.v[c][i] = v * k;
        }
    }
    absorbed_ += 0.5 * m_.rho * m_.lat.volume * removed;
}

void Verlet::initialize() {
    loads_.prescribe_velocity(m_, m_.time);
    loads_.body_force(m_, m_.time);
    broken_ = lps::evaluate(m_);
}

bool Verlet::step() {
    Model& m = m_;
    const std::size_t N = m.size();
    const int D = m.dim();
    const double h = 0.5 * dt_, inv_rho = 1.0 / m.rho, V = m.lat.volume;

    for (std::size_t q = 0; q < tracked_.size(); ++q) {
        const std::size_t i = tracked_[q];
        for (int c = 0; c < D; ++c)
            old_[q].u[c] = m.u[c][i], old_[q].v[c] = m.v[c][i], old_[q].f[c] = m.f[c][i],
            old_[q].b[c] = m.b[c][i];
    }

    // The update order of a step (docs/theory.md §4):
    // 1. half kick with a(t), then the absorbing layers' decay over Δt/2; 2. prescribed
    // velocities at t + Δt/2; 3. drift u += Δt v; 4. loads and forces at t + Δt, the layers'
    // second Δt/2 decay; 5. half kick with a(t + Δt); 6. prescribed velocities at t + Δt.
    for (int c = 0; c < D; ++c) {
        double* v = m.v[c].data();
        const double* f = m.f[c].data();
        const double* b = m.b[c].data();
#pragma omp parallel for schedule(static) if (N > kSerialBelow)
        for (std::size_t i = 0; i < N; ++i)
            v[i] += h * (f[i] + b[i]) * inv_rho;
    }
    damp();
    loads_.prescribe_velocity(m, m.time + h);
    for (int c = 0; c < D; ++c) {
        const double* v = m.v[c].data();
        double* u = m.u[c].data();
#pragma omp parallel for schedule(static) if (N > kSerialBelow)
        for (std::size_t i = 0; i < N; ++i)
            u[i] += dt_ * v[i];
    }
    m.time += dt_;
    ++m.step;
    loads_.body_force(m, m.time);
    broken_ = lps::evaluate(m);
    // Damping both before and after the drift keeps the step symmetric (Strang splitting): the
    // absorbed-energy bookkeeping is then second order in Δt, as the rest of the step.
    damp();
    bool finite = true;
    for (int c = 0; c < D; ++c) {
        double* v = m.v[c].data();
        const double* f = m.f[c].data();
        const double* b = m.b[c].data();
        bool ok = true;
#pragma omp parallel for schedule(static) reduction(&& : ok) if (N > kSerialBelow)
        for (std::size_t i = 0; i < N; ++i) {
            v[i] += h * (f[i] + b[i]) * inv_rho;
            ok = ok && std::isfinite(v[i]);
        }
        finite = finite && ok;
    }
    loads_.prescribe_velocity(m, m.time);

    // External work: body forces by the trapezoidal rule, and constraint forces, whose work is
    // the kinetic energy they add minus the work of the internal and body forces on them.
    double w = 0;
    for (std::size_t q = 0; q < tracked_.size(); ++q) {
        const std::size_t i = tracked_[q];
        for (int c = 0; c < D; ++c) {
            const double du = m.u[c][i] - old_[q].u[c];
            w += 0.5 * (old_[q].b[c] + m.b[c][i]) * du;
            if (loads_.constrained[c][i])
                w += 0.5 * m.rho * (m.v[c][i] * m.v[c][i] - old_[q].v[c] * old_[q].v[c]) -
                     0.5 * (old_[q].f[c] + old_[q].b[c] + m.f[c][i] + m.b[c][i]) * du;
        }
    }
    work_ += w * V;
    return finite;
}

Energies Verlet::energies() const {
    return {lps::total_kinetic_energy(m_), lps::total_strain_energy(m_), work_, absorbed_};
}

FireResult fire_minimize(Model& m, const LoadSet& loads, const FireSettings& s) {
    const std::size_t N = m.size();
    const int D = m.dim();
    const double inv_rho = 1.0 / m.rho;
    FireResult r;
    double dt = s.dt, alpha = s.alpha0;
    const double dt_max = s.dt_max_factor * s.dt, dt_min = s.dt_min_factor * s.dt;
    long n_pos = 0;
    for (int c = 0; c < 3; ++c)
        std::fill(m.v[c].begin(), m.v[c].end(), 0.0);
    double load_scale = 0;
    for (int c = 0; c < D; ++c)
        for (double b : m.b[c])
            load_scale = std::max(load_scale, std::abs(b));
    r.bonds_broken += lps::evaluate(m);
    VecField F;
    for (int c = 0; c < 3; ++c)
        F[c].assign(N, 0.0);
    auto total_force = [&]() {
        double fmax = 0;
        for (int c = 0; c < D; ++c)
            for (std::size_t i = 0; i < N; ++i)
                F[c][i] = m.f[c][i] + m.b[c][i];
        loads.zero_constrained(F);
        for (int c = 0; c < D; ++c)
            for (std::size_t i = 0; i < N; ++i)
                fmax = std::max(fmax, std::abs(F[c][i]));
        return fmax;
    };
    double fmax = total_force();
    for (long it = 0; it < s.max_iterations; ++it) {
        r.residual = load_scale > 0 ? fmax / load_scale : fmax;
        if (!std::isfinite(fmax)) {
            r.finite = false;
            break;
        }
        if (r.residual <= s.tolerance) {
            r.converged = true;
            break;
        }
        double P = 0;
        for (int c = 0; c < D; ++c)
            for (std::size_t i = 0; i < N; ++i)
                P += F[c][i] * m.v[c][i];
        if (P > 0) {
            if (++n_pos > s.delay) {
                dt = std::min(dt * s.dt_grow, dt_max);
                alpha *= s.alpha_shrink;
            }
        } else {
            n_pos = 0;
            if (it >= s.delay) { // initial delay: no shrinking during the first steps
                dt = std::max(dt * s.dt_shrink, dt_min);
                alpha = s.alpha0;
            }
            for (int c = 0; c < D; ++c) // half step back, then stop
                for (std::size_t i = 0; i < N; ++i) {
                    m.u[c][i] -= 0.5 * dt * m.v[c][i];
                    m.v[c][i] = 0;
                }
        }
        // Semi-implicit Euler, then FIRE's velocity mixing toward the force direction.
        double vnorm = 0, fnorm = 0;
        for (int c = 0; c < D; ++c)
            for (std::size_t i = 0; i < N; ++i) {
                m.v[c][i] += dt * F[c][i] * inv_rho;
                vnorm += m.v[c][i] * m.v[c][i];
                fnorm += F[c][i] * F[c][i];
            }
        const double mix = fnorm > 0 ? alpha * std::sqrt(vnorm / fnorm) : 0.0;
        for (int c = 0; c < D; ++c)
            for (std::size_t i = 0; i < N; ++i) {
                m.v[c][i] = (1 - alpha) * m.v[c][i] + mix * F[c][i];
                m.u[c][i] += dt * m.v[c][i];
            }
        r.bonds_broken += lps::evaluate(m);
        fmax = total_force();
        r.iterations = it + 1;
    }
    if (!r.converged && r.finite) { // the budget ran out: report the final residual
        r.residual = load_scale > 0 ? fmax / load_scale : fmax;
        r.converged = r.residual <= s.tolerance;
    }
    for (int c = 0; c < 3; ++c)
        std::fill(m.v[c].begin(), m.v[c].end(), 0.0);
    return r;
}

PredictorResult linear_predictor(Model& m, const LoadSet& loads, double tolerance,
                                 int max_iterations) {
    const std::size_t N = m.size();
    const int D = m.dim();
    const bool frac = m.fracture;
    m.fracture = false; // the predictor must not break bonds
    auto dot = [D](const VecField& a, const VecField& b) { return perisif::dot(a, b, D); };
    VecField x = m.u, r, p, Ap;
    auto apply = [&](const VecField& v, VecField& out) { stiffness_times(m, loads, v, out); };
    // r = b − K x
    apply(x, Ap);
    for (int c = 0; c < 3; ++c) {
        r[c].assign(N, 0.0);
        if (c < D)
            for (std::size_t i = 0; i < N; ++i)
                r[c][i] = m.b[c][i] - Ap[c][i];
    }
    loads.zero_constrained(r);
    VecField bvec = m.b;
    loads.zero_constrained(bvec);
    const double bnorm = std::sqrt(dot(bvec, bvec));
    PredictorResult out;
    p = r;
    double rr = dot(r, r);
    for (int it = 0; it < max_iterations && bnorm > 0; ++it) {
        out.relative_residual = std::sqrt(rr) / bnorm;
        if (out.relative_residual <= tolerance) break;
        apply(p, Ap);
        const double pAp = dot(p, Ap);
        if (!(pAp > 0)) break; // a zero-energy direction (rigid motion): stop here
        const double alpha = rr / pAp;
        for (int c = 0; c < D; ++c)
            for (std::size_t i = 0; i < N; ++i)
                x[c][i] += alpha * p[c][i], r[c][i] -= alpha * Ap[c][i];
        const double rr_new = dot(r, r);
        const double beta = rr_new / rr;
        rr = rr_new;
        for (int c = 0; c < D; ++c)
            for (std::size_t i = 0; i < N; ++i)
                p[c][i] = r[c][i] + beta * p[c][i];
        out.iterations = it + 1;
    }
    m.u = x;
    lps::evaluate(m);
    m.fracture = frac;
    return out;
}

FireSettings fire_settings(const Solver& solver, double dt) {
    FireSettings fs;
    fs.dt = dt;
    fs.tolerance = solver.fire_tolerance;
    fs.max_iterations = solver.fire_max_iterations;
    return fs;
}

LoadStepResult solve_load_step(Model& m, const LoadSet& loads, const LoadStep& step,
                               const FireSettings& fs) {
    LoadStepResult r;
    if (step.previous > 0) {
        for (auto& c : m.u)
            for (double& x : c)
                x *= step.factor / step.previous;
    }
    loads.body_force(m, 0.0, step.factor);
    if (step.previous == 0 && step.linear_start)
        r.predictor_iterations = linear_predictor(m, loads, 1e-6).iterations;
    r.fire = fire_minimize(m, loads, fs);
    return r;
}

} // namespace perisif
