#!/usr/bin/python3
"""Fabricate a small, schema-exact `rotorbeam paper` output directory (the paper's study, paper §5).

    /usr/bin/python3 scripts/make_sample_study.py OUT [--end 2] [--no-failures] [--no-variants]

Writes OUT/study.json and OUT/cases/<id>/{timeseries.csv, beam.csv, summary.json} for the
24 cases of the study (12 with --no-variants) (alpha {1, 5} deg x omega_ref {50, 80, 100} rad/s x {fd, am,
fd_integral, am3}), so that rotorbeam.report.paper can be developed and tested without
the C++ side. The numbers are SYNTHETIC: a closed-form speed step, a point-mass climb
with the flat-plate lift of docs/model.md (D15)–(D16), and a quasi-static cantilever tip deflection plus
a decaying first-mode oscillation. They have the right orders of magnitude (hover speeds
from the closed form, thousands of N·m at spin-up, below 1 N·m in steady rotation) but
are not results of the model. Unless --no-failures is given, two cases fail on purpose:
one stops early with a partial series ("deflection-limit"), one writes no files at all
("controller-failed"), to exercise the report's failure paths.
"""

import argparse
import json
import math
import pathlib

import numpy as np

DEGREE = math.pi / 180.0

# docs/model.md §5 (Table 1 of the paper) and the hub defaults.
PARAMETERS = {
    "beam": {"youngs_modulus": 2.1e11, "area_moment": 1.2358e-10, "density": 7860.0, "area": 9.75e-5,
             "length": 1.0, "chord": 0.025, "alpha_deg": 5.0},
    "hub": {"radius": 0.1, "mass": 1.0, "inertia": 0.005},
    "environment": {"gravity": 9.81, "air_density": 1.184},
    "aerodynamics": {"model": "flat-plate"},
    "discretization": {"method": "finite-difference", "nodes": 21, "modes": 1},
    "initial": {"height": 0.0, "climb_rate": 0.0, "angle_deg": 100.0, "angular_velocity": 0.0,
                "tip_deflection": -0.0630 * math.cos(5 * DEGREE)},
    "control": {"mode": "sdre", "omega_ref": 80.0, "inputs": "torque", "q_angle": 100.0, "q_speed": 1000.0,
                "q_deflection": 5.0, "q_deflection_rate": 25000.0, "r_torque": 200.0,
                "beam_weighting": "per-coordinate", "sdc": "secant", "rate_hz": 0.0, "torque_limit": 0.0},
    "time": {"end": 2.0, "step": 0.0, "output_interval": 0.002, "integrator": "rk4"},
    "limits": {"tip_deflection": 1.0},
}

ALPHAS = [1, 5]
OMEGAS = [50, 80, 100]
# suffix -> (method, variant, beam_weighting, modes, damping ratio of the beam's first mode,
#            first natural frequency [rad/s], static over-estimate per unit (alpha/5)(omega/100))
KINDS = {
    "fd": ("finite-difference", "paper", "per-coordinate", 1, 0.10, 20.30, 0.00),
    "am": ("assumed-modes", "paper", "per-coordinate", 1, 0.035, 20.46, 0.06),
    "fd_integral": ("finite-difference", "integral", "integral", 1, 0.04, 20.30, 0.00),
    "am3": ("assumed-modes", "modes3", "integral", 3, 0.038, 20.36, 0.012),
}
FAILURES = {
    "alpha5_omega100_am3": ("deflection-limit", 0.62),
    "alpha1_omega50_fd_integral": ("controller-failed", 0.0),
}


def derived(p):
    b, hub = p["beam"], p["hub"]
    rho_a = b["density"] * b["area"]
    ei = b["youngs_modulus"] * b["area_moment"]
    length, r = b["length"], hub["radius"]
    mass = hub["mass"] + rho_a * length
    inertia = hub["inertia"] + rho_a * ((r + length) ** 3 - r**3) / 3.0
    return rho_a, ei, mass, inertia


def hover_speed(p, alpha_deg):
    """Closed form: ½ ρ_f c C_L θ̇² ∫(r+x)² dx = m g (docs/model.md (D17), U_p = 0)."""
    b, hub, env = p["beam"], p["hub"], p["environment"]
    _, _, mass, _ = derived(p)
    lift_coefficient = 2 * math.pi * alpha_deg * DEGREE
    r, length = hub["radius"], b["length"]
    i2 = ((r + length) ** 3 - r**3) / 3.0
    return math.sqrt(2 * mass * env["gravity"] / (env["air_density"] * b["chord"] * lift_coefficient * i2))


def simulate(p, alpha_deg, omega_ref, kind, t):
    """Synthetic time series for one case; returns columns and the beam field."""
    method, variant, weighting, modes, zeta, omega1, over = KINDS[kind]
    b, hub, env = p["beam"], p["hub"], p["environment"]
    rho_a, ei, mass, inertia = derived(p)
    alpha = alpha_deg * DEGREE
    length, r, g = b["length"], hub["radius"], env["gravity"]
    rho_f, chord = env["air_density"], b["chord"]
    cl, cd = 2 * math.pi * alpha, 1.28 * math.sin(alpha)

    # Speed: an under-damped step with a jump in acceleration at t = 0 (the SDRE spin-up).
    sigma = {"fd": 180.0, "am": 210.0, "fd_integral": 200.0, "am3": 205.0}[kind]
    wd = 0.55 * sigma
    thetadot = omega_ref * (1 - np.exp(-sigma * t) * np.cos(wd * t))
    thetaddot = np.gradient(thetadot, t)
    i3 = ((r + length) ** 4 - r**4) / 4.0
    drag_torque = 0.5 * rho_f * chord * cd * math.sin(alpha) * thetadot**2 * i3
    torque = inertia * thetaddot + drag_torque
    torque[0] = inertia * omega_ref * sigma + drag_torque[0]
    theta = 100 * DEGREE + np.concatenate([[0.0], np.cumsum(0.5 * (thetadot[1:] + thetadot[:-1]) * np.diff(t))])

    # Vertical motion: point mass with the flat-plate lift, which grows with ḣ² (docs/model.md (D15)).
    i2 = ((r + length) ** 3 - r**3) / 3.0
    h = np.zeros_like(t)
    hdot = np.zeros_like(t)
    hddot = np.zeros_like(t)
    substeps = 20
    for k in range(len(t) - 1):
        dt = (t[k + 1] - t[k]) / substeps
        hk, vk = h[k], hdot[k]
        for s in range(substeps):
            w = np.interp(t[k] + s * dt, t, thetadot)
            lift = 0.5 * rho_f * chord * cl * (w * w * i2 + vk * vk * length)
            a = lift / mass - g
            hk += vk * dt
            vk += a * dt
        h[k + 1], hdot[k + 1] = hk, vk
    hddot = np.gradient(hdot, t)

    # Beam: quasi-static cantilever tip under lift, gravity and hub acceleration, plus the
    # decaying first mode excited by the initial shape and by the spin-up.
    xq = np.linspace(0.0, length, 201)
    green = xq**2 * (3 * length - xq) / (6 * ei)  # tip deflection per unit point load at xq
    green_lift = np.trapz(green * (r + xq) ** 2, xq)
    green_uniform = np.trapz(green, xq)
    fn_coefficient = 0.5 * rho_f * chord * (cl * math.cos(alpha) + cd * math.sin(alpha) ** 2)
    static = (fn_coefficient * thetadot**2 * green_lift
              - rho_a * math.cos(alpha) * (g + hddot) * green_uniform)
    static *= 1 + over * (alpha_deg / 5.0) * (omega_ref / 100.0)
    v0 = -0.0630 * math.cos(alpha)
    kick = 0.25 * math.sin(alpha) * omega_ref * (r + 0.7 * length) / omega1
    decay = np.exp(-zeta * omega1 * t)
    tip = static + (v0 - static[0]) * decay * np.cos(omega1 * t) + kick * decay * np.sin(omega1 * t)
    tip_velocity = np.gradient(tip, t)

    stations = np.linspace(0.0, length, 21)
    shape = (stations**4 - 4 * length * stations**3 + 6 * length**2 * stations**2) / (3 * length**4)
    beam = np.outer(tip, shape)
    force = np.zeros_like(t)
    columns = {"t": t, "h": h, "hdot": hdot, "theta": theta, "thetadot": thetadot, "force": force,
               "torque": torque, "tip_deflection": tip, "tip_velocity": tip_velocity}
    return columns, stations, beam


def metrics(columns, omega_ref, length):
    t, w = columns["t"], columns["thetadot"]
    above10 = np.nonzero(w >= 0.1 * omega_ref)[0]
    above90 = np.nonzero(w >= 0.9 * omega_ref)[0]
    rise = float(t[above90[0]] - t[above10[0]]) if len(above10) and len(above90) else None
    outside = np.nonzero(np.abs(w - omega_ref) > 0.02 * omega_ref)[0]
    if len(outside) == 0:
        settling = 0.0
    elif outside[-1] == len(t) - 1:
        settling = None
    else:
        settling = float(t[outside[-1] + 1])
    max_tip = float(np.max(np.abs(columns["tip_deflection"]))) / length
    return {"final_speed": float(w[-1]),
            "final_speed_error_pct": float(100 * (w[-1] - omega_ref) / omega_ref),
            "rise_time": rise,
            "settling_time_2pct": settling,
            "overshoot_pct": float(max(0.0, 100 * (np.max(w) - omega_ref) / omega_ref)),
            "peak_torque": float(np.max(np.abs(columns["torque"]))),
            "final_height": float(columns["h"][-1]),
            "final_climb_rate": float(columns["hdot"][-1]),
            "climbs": bool(columns["hdot"][-1] > 0),
            "max_tip_over_length": max_tip,
            "exceeds_20pct": bool(max_tip > 0.2)}


def write_case(directory, columns, stations, beam):
    directory.mkdir(parents=True, exist_ok=True)
    names = ["t", "h", "hdot", "theta", "thetadot", "force", "torque", "tip_deflection", "tip_velocity"]
    table = np.column_stack([columns[n] for n in names])
    np.savetxt(directory / "timeseries.csv", table, delimiter=",", header=",".join(names), comments="",
               fmt="%.10g")
    header = "t," + ",".join("%.10g" % x for x in stations)
    np.savetxt(directory / "beam.csv", np.column_stack([columns["t"], beam]), delimiter=",", header=header,
               comments="", fmt="%.10g")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out", type=pathlib.Path)
    parser.add_argument("--end", type=float, default=2.0, help="simulated time [s]")
    parser.add_argument("--output-interval", type=float, default=0.002, help="[s]")
    parser.add_argument("--no-failures", action="store_true", help="every case finishes with status ok")
    parser.add_argument("--no-variants", action="store_true",
                        help="only the twelve paper cases (as `rotorbeam paper --no-variants`)")
    args = parser.parse_args()

    out = args.out
    (out / "cases").mkdir(parents=True, exist_ok=True)
    base = json.loads(json.dumps(PARAMETERS))
    base["time"]["end"] = args.end
    base["time"]["output_interval"] = args.output_interval
    t = np.round(np.arange(0.0, args.end + 0.5 * args.output_interval, args.output_interval), 12)
    length = base["beam"]["length"]
    failures = {} if args.no_failures else FAILURES
    rng = np.random.default_rng(7)

    cases, series = [], {}
    for alpha in ALPHAS:
        for omega in OMEGAS:
            for kind, (method, variant, weighting, modes, *_rest) in KINDS.items():
                if args.no_variants and variant != "paper":
                    continue
                case_id = f"alpha{alpha}_omega{omega}_{kind}"
                parameters = json.loads(json.dumps(base))
                parameters["beam"]["alpha_deg"] = float(alpha)
                parameters["control"]["omega_ref"] = float(omega)
                parameters["control"]["beam_weighting"] = weighting
                parameters["discretization"]["method"] = method
                parameters["discretization"]["modes"] = modes
                parameters["initial"]["tip_deflection"] = -0.0630 * math.cos(alpha * DEGREE)
                status, message = "ok", ""
                columns, stations, beam = simulate(parameters, alpha, omega, kind, t)
                wall = float((0.4 if method == "finite-difference" else 0.05) * args.end * rng.uniform(0.8, 1.2))
                directory = out / "cases" / case_id
                case_metrics = None
                if case_id in failures:
                    status, stop = failures[case_id]
                    if stop > 0:
                        keep = t <= stop * args.end
                        columns = {k: v[keep] for k, v in columns.items()}
                        beam = beam[keep]
                        message = (f"tip deflection exceeds the limit of {length:g} m (beam length) at "
                                   f"t = {columns['t'][-1]:.4g} s")
                    else:
                        message = ("no stabilising solution of the Riccati equation at t = 0 "
                                   "(synthetic failure for testing)")
                        columns = None
                if columns is not None:
                    write_case(directory, columns, stations, beam)
                    case_metrics = metrics(columns, omega, length)
                    series[case_id] = columns
                    final_state = {k: float(columns[k][-1]) for k in
                                   ["h", "hdot", "theta", "thetadot", "tip_deflection", "tip_velocity",
                                    "force", "torque"]}
                    summary = {
                        "status": status, "message": message, "parameters": parameters, "warnings": [],
                        "derived": {"EI": derived(parameters)[1], "rho_A": derived(parameters)[0],
                                    "beam_mass": derived(parameters)[0] * length,
                                    "total_mass": derived(parameters)[2],
                                    "hover_angular_velocity": hover_speed(parameters, alpha)},
                        "wall_time": wall,
                        "final_state": final_state,
                        "max_tip_deflection": case_metrics["max_tip_over_length"] * length,
                        "max_tip_deflection_over_length": case_metrics["max_tip_over_length"],
                        "controller": {"name": "sdre", "riccati_solves": len(t), "worst_relative_residual": 3e-12},
                    }
                    (directory / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
                else:
                    wall = 0.01
                    case_metrics = {k: None for k in ["final_speed", "final_speed_error_pct", "rise_time",
                                                      "settling_time_2pct", "overshoot_pct", "peak_torque",
                                                      "final_height", "final_climb_rate", "climbs",
                                                      "max_tip_over_length", "exceeds_20pct"]}
                cases.append({"id": case_id, "alpha_deg": alpha, "omega_ref": omega, "method": method,
                              "variant": variant, "nodes": 21, "modes": modes, "beam_weighting": weighting,
                              "dir": f"cases/{case_id}", "status": status, "message": message,
                              "wall_time": wall, "metrics": case_metrics})

    comparisons = []
    pairs = {"paper": ("fd", "am"), "integral": ("fd_integral", "am"), "modes3": ("fd_integral", "am3")}
    for alpha in ALPHAS:
        for omega in OMEGAS:
            for variant, (fd_kind, am_kind) in pairs.items():
                fd_id, am_id = f"alpha{alpha}_omega{omega}_{fd_kind}", f"alpha{alpha}_omega{omega}_{am_kind}"
                entry = {"alpha_deg": alpha, "omega_ref": omega, "variant": variant, "fd": fd_id, "am": am_id,
                         "tip_rms_diff_rel": None, "tip_max_diff_rel": None, "final_height_diff": None,
                         "am_max_tip_over_fd_max_tip": None}
                ok = {c["id"]: c["status"] == "ok" for c in cases}
                if fd_id not in ok or am_id not in ok:
                    continue
                if ok[fd_id] and ok[am_id]:
                    fd, am = series[fd_id], series[am_id]
                    am_tip = np.interp(fd["t"], am["t"], am["tip_deflection"])
                    fd_max = np.max(np.abs(fd["tip_deflection"]))
                    diff = am_tip - fd["tip_deflection"]
                    entry.update({"tip_rms_diff_rel": float(np.sqrt(np.mean(diff**2)) / fd_max),
                                  "tip_max_diff_rel": float(np.max(np.abs(diff)) / fd_max),
                                  "final_height_diff": float(am["h"][-1] - fd["h"][-1]),
                                  "am_max_tip_over_fd_max_tip":
                                      float(np.max(np.abs(am["tip_deflection"])) / fd_max)})
                comparisons.append(entry)

    study = {
        "settings": {"end": args.end, "nodes": 21, "modes": 1, "jobs": 2, "output_interval": args.output_interval,
                     "why": ("SYNTHETIC sample data from scripts/make_sample_study.py, not model results: "
                             f"{args.end:g} s covers the spin-up and several periods of the first beam mode."),
                     "parameters": base},
        "hover_angular_velocity": {str(a): hover_speed(base, a) for a in ALPHAS},
        "cases": cases,
        "comparisons": comparisons,
        "wall_time": {"total": 0.6 * sum(c["wall_time"] for c in cases),
                      "sequential_estimate": sum(c["wall_time"] for c in cases)},
    }
    (out / "study.json").write_text(json.dumps(study, indent=2) + "\n")
    print(f"make_sample_study: wrote {len(cases)} synthetic cases to {out}")


if __name__ == "__main__":
    main()
