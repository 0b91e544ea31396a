#!/usr/bin/env python3
"""Strong and weak scaling of phase across MPI ranks, from a cost model (docs/scaling.md).

The model prices one step of a scene split into slabs along x, as phase's distributed scene
(phase::mpi, DistributedScene) runs it, from costs measured on one machine:

  compute    (particles per rank) x (cost of f per particle) x (f evaluations per step)
  ghosts     per f evaluation, each rank packs, sends, receives and unpacks the ghosts it
             shares with its (up to two) neighbours: one message each way per neighbour
  reduce     per step, the reductions every rank must agree on (an adaptive error norm): an
             MPI_Allreduce of one double each, 2 ceil(log2 P) alpha (recursive doubling)
  migrate    per step, one MPI_Alltoallv of the particles that changed slab: (P - 1) alpha
  serial     per step, what rank 0 does alone: for cloth, the strain limit (a Gauss-Seidel
             sweep over every link) on the gathered state, which is gathered to rank 0 and
             scattered back (the whole state through rank 0's link, twice)

A message of b bytes costs alpha + b / beta. Usage:

  scaling_model.py [--alpha S] [--beta BYTES_PER_S] [--markdown] [--json FILE]

The per-particle costs are the ones docs/scaling.md states with where they were measured; the
defaults of alpha and beta are a 10 Gb/s Ethernet network (TCP), the stated assumption.
"""
import argparse
import json
import math

STATE_BYTES = 48  # a particle's position and velocity, 6 doubles


class Case:
    def __init__(self, label, kind, per_particle_f, evaluations, reductions, migrates,
                 serial_per_particle):
        self.label = label
        self.kind = kind  # "cloth" (a square grid), "chain" (a string) or "smoke" (no springs)
        self.per_particle_f = per_particle_f  # s per particle per evaluation of f
        self.evaluations = evaluations  # f per step
        self.reductions = reductions  # MPI_Allreduce per step
        self.migrates = migrates  # an Alltoallv per step
        self.serial_per_particle = serial_per_particle  # s per particle per step on rank 0 alone


def ghosts_per_side(case, particles):
    if case.kind == "cloth":
        # A square cloth of side n cut across one axis: its springs reach two columns (flex
        # springs), so a cut has 2n ghosts on each side.
        return 2 * math.sqrt(particles)
    if case.kind == "chain":
        return 1.0  # a string of masses: one spring crosses each cut
    return 0.0  # smoke: no forces between particles


def step_seconds(case, particles, ranks, alpha, beta, per_ghost):
    compute = particles / ranks * case.per_particle_f * case.evaluations
    serial = particles * case.serial_per_particle
    if ranks == 1:
        return compute + serial, 0.0
    neighbours = 2
    g = ghosts_per_side(case, particles)
    exchange = neighbours * (alpha + g * STATE_BYTES / beta + g * per_ghost) if g > 0 else 0.0
    communication = case.evaluations * exchange
    communication += case.reductions * 2 * math.ceil(math.log2(ranks)) * alpha
    if case.migrates:
        communication += (ranks - 1) * alpha
    if case.serial_per_particle > 0:
        # Gather to rank 0 and scatter back: the whole state through rank 0's link, twice.
        communication += 2 * ((ranks - 1) * alpha + particles * STATE_BYTES / beta)
    return compute + serial, communication


def rows(case, particles_of, ranks_list, alpha, beta, per_ghost):
    out = []
    base = None
    for ranks in ranks_list:
        n = particles_of(ranks)
        work, comm = step_seconds(case, n, ranks, alpha, beta, per_ghost)
        total = work + comm
        if base is None:
            base = total / n  # one rank's seconds per particle-step
        speedup = base * n / total  # one rank's time for this step's work, over the time here
        out.append(dict(ranks=ranks, particles=n, work_ms=work * 1e3, comm_ms=comm * 1e3,
                        step_ms=total * 1e3, speedup=speedup, efficiency=speedup / ranks))
    return out


def print_rows(title, table, markdown):
    print(title + "\n")
    if markdown:
        print("| ranks | particles | compute (+ serial) ms | communication ms | step ms | "
              "speed-up | efficiency |")
        print("|---:|---:|---:|---:|---:|---:|---:|")
        for r in table:
            print(f"| {r['ranks']} | {r['particles']:,.0f} | {r['work_ms']:.3f} | "
                  f"{r['comm_ms']:.3f} | {r['step_ms']:.3f} | {r['speedup']:.1f} | "
                  f"{r['efficiency']:.0%} |")
    else:
        for r in table:
            print(r)
    print()


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--alpha", type=float, default=25e-6,
                    help="seconds per message (default 25e-6: TCP over 10 Gb/s Ethernet)")
    ap.add_argument("--beta", type=float, default=1.25e9,
                    help="bytes per second of a link (default 1.25e9: 10 Gb/s)")
    ap.add_argument("--cloth-f", type=float, default=180e-9,
                    help="s per cloth particle per f (its springs, about 6 per particle)")
    ap.add_argument("--smoke-f", type=float, default=340e-9, help="s per smoke particle per f")
    ap.add_argument("--chain-f", type=float, default=15e-9, help="s per chain particle per f")
    ap.add_argument("--limit", type=float, default=20e-9,
                    help="s per cloth particle per step of the strain limit (rank 0 alone)")
    ap.add_argument("--ghost", type=float, default=10e-9, help="s to pack and unpack a ghost")
    ap.add_argument("--markdown", action="store_true")
    ap.add_argument("--json", help="also write every table to this file")
    a = ap.parse_args()
    ranks = [1, 2, 4, 8, 16, 32, 64]
    cases = [
        (Case("cloth 256x256, rk4 at a fixed step, strain limit on", "cloth", a.cloth_f, 4, 0,
              False, a.limit), 256 * 256),
        (Case("cloth 256x256, rk4 at a fixed step, strain limit off", "cloth", a.cloth_f, 4, 0,
              False, 0.0), 256 * 256),
        (Case("smoke 10^6, rk4 at a fixed step (particles migrate every step)", "smoke",
              a.smoke_f, 4, 0, True, 0.0), 1e6),
        (Case("chain 10^6, dopri5 adaptive (one error norm per step)", "chain", a.chain_f, 6, 1,
              False, 0.0), 1e6),
    ]
    everything = {}
    for case, size in cases:
        strong = rows(case, lambda r: size, ranks, a.alpha, a.beta, a.ghost)
        weak = rows(case, lambda r: size * r, ranks, a.alpha, a.beta, a.ghost)
        print_rows(f"Strong scaling: {case.label}", strong, a.markdown)
        print_rows(f"Weak scaling: {case.label}, {size:,.0f} particles per rank", weak,
                   a.markdown)
        everything[case.label] = dict(strong=strong, weak=weak)
    if a.json:
        with open(a.json, "w") as f:
            json.dump(dict(alpha=a.alpha, beta=a.beta, tables=everything), f, indent=1)


if __name__ == "__main__":
    main()
