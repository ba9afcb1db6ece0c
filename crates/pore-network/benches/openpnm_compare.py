"""OpenPNM peer for pore-network (not run by CI): loads a seep-network JSON file, times OpenPNM's
InvasionPercolation (full invasion, trapping applied afterwards) and StokesFlow on it, and
compares with seep's timings and pressures written by the `peer_inputs` example.

    python3 benches/openpnm_compare.py DIR/network.json DIR/seep.json
"""
import json
import sys
import time

import numpy as np
import openpnm as op


def order_of(step):
    """The invaded non-inlet pores sorted by their step (inlet pores have step 0)."""
    step = np.asarray(step, dtype=float)
    invaded = np.flatnonzero(np.isfinite(step) & (step > 0))
    return invaded[np.argsort(step[invaded], kind="stable")]


def compare_orders(pn, water, inlet, outlet, seep):
    """OpenPNM's invasion order against seep's, without trapping (its run) and with it (its
    apply_trapping, which marks trapped pores inf and keeps the others' sequence numbers)."""
    ip = op.algorithms.InvasionPercolation(network=pn, phase=water)
    ip.settings.entry_pressure = "throat.entry_pressure"
    ip.set_inlet_BC(pores=inlet)
    ip.run()
    free = np.array(ip["pore.invasion_sequence"], dtype=float)
    ip.set_outlet_BC(pores=outlet)
    ip.apply_trapping()
    held = np.array(ip["pore.invasion_sequence"], dtype=float)
    for name, theirs, ours in [
        ("without trapping", free, seep["pore_step_without_trapping"]),
        ("with trapping", held, seep["pore_step_with_trapping"]),
    ]:
        ours = np.where(np.asarray(ours) < 0, np.inf, ours)
        a, b = order_of(theirs), order_of(ours)
        same = np.count_nonzero(a[: min(len(a), len(b))] == b[: min(len(a), len(b))])
        water_a, water_b = ~np.isfinite(theirs), ~np.isfinite(ours)
        print(f"invasion order {name}: OpenPNM {len(a)} pores, seep {len(b)}; identical "
              f"positions {same} of {max(len(a), len(b))}; water pores differ at "
              f"{np.count_nonzero(water_a != water_b)}")


def main(network_path, seep_path):
    with open(network_path) as f:
        net = json.load(f)
    with open(seep_path) as f:
        seep = json.load(f)
    x, y = np.array(net["pores"]["x"]), np.array(net["pores"]["y"])
    conns = np.c_[net["throats"]["pore1"], net["throats"]["pore2"]]
    r = np.array(net["throats"]["aperture"])
    length = np.array(net["throats"]["length"])
    gamma, mu = net.get("gamma", 0.07), 1e-3
    inlet, outlet = np.array(net["inlet"]), np.array(net["outlet"])

    pn = op.network.Network(coords=np.c_[x, y, np.zeros_like(x)], conns=conns)
    water = op.phase.Phase(network=pn)
    water["throat.entry_pressure"] = (2.0 * gamma) / r
    water["throat.hydraulic_conductance"] = np.pi * r**4 / (8.0 * mu * length)

    def invasion():
        ip = op.algorithms.InvasionPercolation(network=pn, phase=water)
        ip.settings.entry_pressure = "throat.entry_pressure"
        ip.set_inlet_BC(pores=inlet)
        ip.run()
        ip.set_outlet_BC(pores=outlet)
        ip.apply_trapping()
        return ip

    def stokes():
        sf = op.algorithms.StokesFlow(network=pn, phase=water)
        sf.set_value_BC(pores=inlet, values=1e5)
        sf.set_value_BC(pores=outlet, values=0.0)
        sf.run()
        return sf

    def best_of(f, n=3):
        times = []
        for _ in range(n):
            t0 = time.perf_counter()
            out = f()
            times.append(time.perf_counter() - t0)
        return sorted(times)[len(times) // 2], out

    ip_seconds, _ = best_of(invasion)
    compare_orders(pn, water, inlet, outlet, seep)
    sf_seconds, sf = best_of(stokes)
    p_openpnm = np.asarray(sf["pore.pressure"])
    p_seep = np.array(seep["pressure"])
    rel = np.max(np.abs(p_openpnm - p_seep)) / np.max(np.abs(p_seep))
    print(f"L = {seep['size']}")
    print(f"invasion with trapping: OpenPNM {ip_seconds:.4f} s, seep {seep['ip_seconds']:.4f} s, "
          f"ratio {ip_seconds / seep['ip_seconds']:.1f}x")
    print(f"single-phase flow: OpenPNM {sf_seconds:.4f} s, seep {seep['flow_seconds']:.4f} s, "
          f"ratio {sf_seconds / seep['flow_seconds']:.1f}x; max |dp|/max p = {rel:.2e}")
    if "flow_reused_seconds" in seep:
        reused = seep["flow_reused_seconds"]
        print(f"single-phase flow, seep's kept solver (ordering and symbolic factorisation made "
              f"once): {reused:.4f} s, ratio {sf_seconds / reused:.1f}x")


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
