#include <cstdio>
#include <cmath>
#include <fmt/format.h>
#include "analytical/analytical.hpp"
#include "jintegral/jintegral.hpp"
#include "lps/kernel.hpp"
using namespace perisif;
namespace pa = perisif::analytical;

std::string scene_text(int n, double dx, const std::string& sc, const std::string& mode) {
    const double L = n * dx;
    return fmt::format(R"(
[scene]
name = "w"
[discretization]
dimension = 2
dx = {dx}
m = 3
[geometry]
size = [{L}, {L}]
[[geometry.notch]]
name = "crack"
start = [0.0, {h}]
end = [{h}, {h}]
mode = "{mode}"
[material]
E = 190e9
nu = 0.3
rho = 8000
surface_correction = "{sc}"
[solver]
steps = 1
)", fmt::arg("dx", dx), fmt::arg("L", L), fmt::arg("h", L / 2), fmt::arg("sc", sc), fmt::arg("mode", mode));
}

int main(int argc, char** argv) {
    const int n = argc > 1 ? atoi(argv[1]) : 120;
    const std::string sc = argc > 2 ? argv[2] : "none";
    const std::string mode = argc > 3 ? argv[3] : "cut_only";
    const double T = argc > 4 ? atof(argv[4]) : 0.0;
    const double dx = 1e-3;
    Scene s = parse_scene(scene_text(n, dx, sc, mode), "explore");
    const pa::ElasticPlane el{190e9, 0.3, true};
    const double Ep = pa::effective_modulus(el);
    const double E = 190e9, nu = 0.3;
    const double tip = n * dx / 2 + (mode == "cut_only" ? 0 : 0);
    for (auto KK : {std::array<double,2>{1e6, 0}, {0, 1e6}, {1e6, 0.5e6}, {0.5e6, 1e6}}) {
        Model m = build_model(s);
        pa::StaticCrack crack{el, {KK[0], KK[1]}, {{tip, n * dx / 2}, 0.0}};
        for (std::size_t p = 0; p < m.size(); ++p) {
            auto x = m.lat.position(p);
            auto t = pa::williams_field(crack, {x[0], x[1]});
            m.u[0][p] = t.u.x + T * (1 - nu * nu) / E * (x[0] - tip);
            m.u[1][p] = t.u.y - T * nu * (1 + nu) / E * (x[1] - tip);
        }
        lps::evaluate(m);
        jint::CrackFrame fr{{tip, n * dx / 2}, 0, 0};
        const double Jex = (KK[0]*KK[0]+KK[1]*KK[1])/Ep, J2ex = -2*KK[0]*KK[1]/Ep;
        for (int skin : {0, 1, 2}) {
            auto F = jint::compute_fields(m, {bool(skin == 1)});
            if (skin == 2) {
                const double mu = m.elastic.mu, lam = m.elastic.lambda;
                for (std::size_t p = 0; p < m.size(); ++p) {
                    auto x = m.lat.position(p);
                    auto t = pa::williams_field(crack, {x[0], x[1]});
                    double g[4] = {t.grad_u.xx + T * (1 - nu * nu) / E, t.grad_u.xy, t.grad_u.yx, t.grad_u.yy - T * nu * (1 + nu) / E};
                    F.grad_u[0][p] = g[0]; F.grad_u[1][p] = g[1]; F.grad_u[2][p] = g[2]; F.grad_u[3][p] = g[3];
                    const double ex = g[0], ey = g[3], exy = 0.5 * (g[1] + g[2]);
                    F.stress[0][p] = lam * (ex + ey) + 2 * mu * ex; F.stress[1][p] = lam * (ex + ey) + 2 * mu * ey; F.stress[3][p] = 2 * mu * exy;
                    F.W[p] = 0.5 * (F.stress[0][p] * ex + F.stress[1][p] * ey + 2 * F.stress[3][p] * exy + lam * (ex+ey) * 0);
                    // plane strain W: 0.5 sigma:eps (eps_zz = 0)
                }
            }
            for (int rule : {0, 1, 2, 3, 4}) {
                std::string line = fmt::format("K=({:.1f},{:.1f}) skin={} rule={} ", KK[0]/1e6, KK[1]/1e6, skin, rule);
                for (double side : {15 * dx, 30 * dx, 60 * dx}) {
                    jint::ContourOptions co; co.inertia = false; co.face_rule = rule;
                    auto r = jint::evaluate_contour(m, F, fr, side, co);
                    line += fmt::format("| {:2.0f}: J1 {:+.4f} J2 {:+.4f} KI {:+.4f} KII {:+.4f} ", side/dx/3, r.J1/Jex - 1, (r.J2 - J2ex)/Jex,
                        (r.K_I - KK[0])/std::hypot(KK[0],KK[1]), (r.K_II - KK[1])/std::hypot(KK[0],KK[1]));
                }
                fmt::print("{}\n", line);
            }
        }
    }
}
