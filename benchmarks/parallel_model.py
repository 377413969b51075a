#!/usr/bin/python3
"""The cost model of a decomposed run (docs/parallel.md), its validation against measured runs
on this machine, and its prediction for the 3D periodic slab at 1e8-1e9 particles.

Per step, each of P ranks (one core each) advances N/P particles at the measured single-core
rate R, fills its halo twice (u: 3 doubles a particle, then the force coefficient: 1) from
both neighbours, h rows of nx * nz particles each way, and joins one 8-byte allreduce (the
stop flag). Every k steps a record sums the energies over the ranks (a pass over the own
particles, t_E = e t_step) and gathers to rank 0 the bonds broken since the last record (8
bytes each) and the rows of the J-integral's window (r_w rows of nx * nz particles, 14 doubles
each), and rank 0 evaluates J alone (t_J, measured; taken as constant, which is optimistic for a
window of more sites). The network: latency alpha, bandwidth beta per link.

  t_step   = N / (P R)
  t_halo   = sum over the two fills of 2 (alpha + h nx nz n_f 8 / beta)
  t_reduce = 2 log2(P) alpha
  t_wait   = w t_step   (the ranks wait for their neighbours: per-step jitter and imbalance;
                         w measured on this machine, 2 ranks: the halo time less its transfer)
  t_record = (r_w nx nz 112 / beta + t_J) / k + e t_step / k
  E(P)     = t_step / (t_step + t_wait + t_halo + t_reduce + t_record)

usage: parallel_model.py [--validate RUN_1RANK RUN_2RANKS]   (run directories of the same scene)
"""
import argparse
import json
import math
import pathlib

# Bytes per particle of a full gather (fields, checkpoints): u, v, f, b (12 doubles), theta and
# the force coefficient (2); a record gathers them for the J window's rows only.
GATHER_BYTES = 14 * 8
HALO_ROWS = 3           # max |dj| of the m = 3 stencil
LAYERS = 7              # the slab's 2m + 1 layers
FIELDS = (3, 1)         # doubles a particle per halo fill


def model(N, P, R, alpha, beta, k, t_j, w, window_rows, energy_pass, layers=LAYERS, h=HALO_ROWS):
    side = math.sqrt(N / layers)  # a square slab: nx = ny
    rows = side / P
    t_step = N / (P * R)
    t_halo = sum(2 * (alpha + h * side * layers * nf * 8 / beta) for nf in FIELDS)
    t_reduce = 2 * math.log2(max(P, 2)) * alpha
    t_record = ((window_rows * side * layers * GATHER_BYTES / beta + t_j) / k
                + energy_pass * t_step / k) if k else 0.0
    t_wait = w * t_step
    total = t_step + t_wait + t_halo + t_reduce + t_record
    return dict(rows=rows, t_step=t_step, t_halo=t_halo, t_reduce=t_reduce, t_record=t_record,
                E_loop=t_step / (t_step + t_wait + t_halo + t_reduce), E=t_step / total,
                feasible=rows >= h, root_bytes=N * (122 + 40 * 8))


def validate(one, two):
    r1 = json.loads((pathlib.Path(one) / "result.json").read_text())
    r2 = json.loads((pathlib.Path(two) / "result.json").read_text())
    p = r2["parallel"]
    steps = r2["steps"]
    print(f"measured: 1 rank {r1['loop_time_s']:.2f} s, {p['ranks']} ranks {r2['loop_time_s']:.2f} s "
          f"({steps} steps): speed-up {r1['loop_time_s'] / r2['loop_time_s']:.2f}")
    print(f"  halo: {p['halo_bytes_per_step_rank0']} bytes, {p['halo_messages_per_step_rank0']} "
          f"messages a step on rank 0; {1e3 * p['halo_s_mean'] / steps:.3f} ms a step (mean over ranks, "
          f"waiting for the neighbour included)")
    if "gather_s_rank0" in p:
        print(f"  gathers {p['gather_s_rank0']:.2f} s, records on rank 0 {p['record_s_rank0']:.2f} s")
    # The transfer alone at shared-memory speed (measured with MPI_Gatherv of 33 MB: 11 GB/s).
    transfer = 2 * sum(1e-6 + p['halo_bytes_per_step_rank0'] / 2 * nf / 4 / 11e9 for nf in FIELDS)
    step = r2["loop_time_s"] / steps
    halo = p["halo_s_mean"] / steps
    print(f"  the model's transfer a step at 11 GB/s and 1 us: {1e3 * transfer:.3f} ms; the rest of "
          f"the halo time, waiting: {(halo - transfer) / step:.3f} of a step (--wait)")
    print(f"  predicted speed-up with it: {2 / (1 + (halo - transfer) / step + transfer / step):.2f}")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--validate", nargs=2)
    ap.add_argument("--rate", type=float, default=5.8e6,
                    help="particle-steps/s of one core (measured: the 3D KW impact slab, m 3)")
    ap.add_argument("--alpha", type=float, default=1.5e-6, help="network latency, s")
    ap.add_argument("--beta", type=float, default=12.5e9, help="link bandwidth, B/s (100 Gb/s)")
    ap.add_argument("--t-j", type=float, default=0.06, help="rank 0's J evaluation, s")
    ap.add_argument("--window-rows", type=float, default=200,
                    help="rows of the J window and its reach (an assumption: 2 x 100 dx)")
    ap.add_argument("--energy-pass", type=float, default=0.5,
                    help="the strain-energy pass of a record, a fraction of a step")
    ap.add_argument("--wait", type=float, default=0.033,
                    help="waiting for the neighbours, a fraction of the step (measured, 2 ranks)")
    a = ap.parse_args()
    if a.validate:
        validate(*a.validate)
        return
    print(f"rate {a.rate:.3g} particle-steps/s a core, alpha {a.alpha * 1e6:g} us, "
          f"beta {a.beta / 1e9:g} GB/s, t_J {a.t_j:g} s, wait {a.wait:g} of a step, window "
          f"{a.window_rows:g} rows, energy pass {a.energy_pass:g} of a step")
    print("| N | P | rows/rank | step ms | halo ms | reduce ms | E loop | E, record every 5 | every 100 | rank 0 GB |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for N in (1e8, 1e9):
        for P in (64, 128, 256, 512, 1024):
            args = (a.t_j, a.wait, a.window_rows, a.energy_pass)
            m5 = model(N, P, a.rate, a.alpha, a.beta, 5, *args)
            m100 = model(N, P, a.rate, a.alpha, a.beta, 100, *args)
            note = "" if m5["feasible"] else " (fewer rows than the halo)"
            print(f"| {N:.0e} | {P} | {m5['rows']:.1f}{note} | {1e3 * m5['t_step']:.2f} | "
                  f"{1e3 * m5['t_halo']:.3f} | {1e3 * m5['t_reduce']:.3f} | {m5['E_loop']:.3f} | "
                  f"{m5['E']:.3f} | {m100['E']:.3f} | {m5['root_bytes'] / 1e9:.0f} |")


if __name__ == "__main__":
    main()
