#!/usr/bin/python3
"""What a physical variant of the model changes in the paper study: two `rotorbeam paper` runs,
the same cases and controller, compared case by case.

    /usr/bin/python3 scripts/compare_studies.py PAPER_DIR OTHER_DIR [CAMPBELL_DIR]

PAPER_DIR is `rotorbeam paper --out PAPER_DIR` (the paper's model: flat plate, no stiffening);
OTHER_DIR is `rotorbeam paper --model stiffened --out OTHER_DIR` (the same with centrifugal
stiffening, docs/model.md §11; also `--stiffening`) or `rotorbeam paper --model physical --out
OTHER_DIR` (stiffening and blade elements with BEMT inflow, §13). Both with their report
(report.md, report_numbers.json by `python3 -m rotorbeam.report paper`). CAMPBELL_DIR, if given, holds
`rotorbeam campbell CONFIG --compare-stiffening --out CAMPBELL_DIR` of the paper's beam at
alpha = 5 deg (campbell.csv, campbell_compare.csv, campbell.json).

Writes OTHER_DIR/stiffening.md (stiffened) or OTHER_DIR/physical.md (physical), and
OTHER_DIR/comparison_numbers.json with every number it prints: per case the final speed error
and the largest speed error over the last half of the run, the final height and climb rate
(and the steady climb rate at omega_d where the study has it), the peak tip deflection and its
ratio; the hover speeds; the paper's four conclusions as judged by each study's report and
whether they change. Figures in OTHER_DIR/figures/: compare_climb_alpha<A>.png (height and
climb rate against time, both models) and, with CAMPBELL_DIR, campbell_alpha5.png. Numbers are
printed with %.4g from the studies' JSON files and time series, unchanged.
"""

import csv
import json
import math
import pathlib
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

# The package's pure-Python modules of this checkout (no compiled extension needed).
sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "python"))
from rotorbeam.report import paper_study  # noqa: E402  (one CSV reader for the report and this)

TITLES = {"stiffened": "Centrifugal stiffening in the paper study",
          "physical": "The physical model in the paper study"}
OUTPUT = {"stiffened": "stiffening.md", "physical": "physical.md"}
DESCRIPTION = {
    "stiffened": "`beam.centrifugal_stiffening = true`",
    "physical": "centrifugal stiffening and blade elements with BEMT inflow and Prandtl's tip loss",
}
CONCLUSIONS = ("i", "ii", "iii", "iv")
SPEED_COLOURS = ("#4c72b0", "#dd8452", "#55a868", "#c44e52")


def load(path):
    with open(path, encoding="utf-8") as handle:
        return json.load(handle)


def cases_by_id(study):
    return {c["id"]: c for c in study.get("cases", [])}


def f4(value):
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return "n/a"
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, str):
        return value
    return "%.4g" % value


def model_of(study):
    """paper / stiffened / physical: settings.model, or (older studies) what the parameters say."""
    settings = study.get("settings", {})
    if settings.get("model"):
        return settings["model"]
    parameters = settings.get("parameters", {})
    if (parameters.get("aerodynamics") or {}).get("model") == "blade-element":
        return "physical"
    stiffened = settings.get("centrifugal_stiffening", (parameters.get("beam") or {}).get("centrifugal_stiffening"))
    return "stiffened" if stiffened else "paper"


def read_series(directory, case):
    """t, thetadot, h, hdot of a case's timeseries.csv, or None."""
    table = paper_study.read_csv(directory / case.get("dir", "cases/" + case["id"]) / "timeseries.csv")
    if table is None:
        return None
    header, data = table
    return {name: data[:, i] for i, name in enumerate(header)}


def speed_error_last_half(series, omega_ref):
    """(max |θ̇ − ω_d|/ω_d over t ≥ t_end/2 [%], max over the third quarter, max over the last
    quarter [%]): the second half's worst error, and whether it shrinks within that half."""
    t = series["t"]
    error = np.abs(series["thetadot"] - omega_ref) / omega_ref * 100.0
    end = t[-1]
    half, three_quarters = t >= 0.5 * end, t >= 0.75 * end
    third = half & ~three_quarters
    if not np.any(third) or not np.any(three_quarters):
        return None, None, None
    return float(error[half].max()), float(error[third].max()), float(error[three_quarters].max())


def read_campbell(path):
    with open(path, newline="", encoding="utf-8") as handle:
        rows = list(csv.DictReader(handle))
    speeds = [float(r["speed_rad_s"]) for r in rows]
    modes = sorted({int(k.split("_")[1]) for k in rows[0] if k.startswith("omega_")})
    omegas = {k: [float(r[f"omega_{k}_rad_s"]) if r[f"omega_{k}_rad_s"] not in ("", "nan") else
                  float("nan") for r in rows] for k in modes}
    return speeds, omegas


def campbell_figure(campbell_dir, path, marked_speeds):
    summary = load(campbell_dir / "campbell.json")
    stiffened_here = bool(summary["configuration"]["beam"]["centrifugal_stiffening"])
    speeds, omegas = read_campbell(campbell_dir / "campbell.csv")
    fig, ax = plt.subplots(figsize=(7.0, 4.8))
    hz = 1.0 / (2.0 * 3.141592653589793)
    rpm = 60.0 * hz
    style = {True: "-", False: "--"}
    curves = [(stiffened_here, speeds, omegas)]
    if (campbell_dir / "campbell_compare.csv").is_file():
        other_speeds, other_omegas = read_campbell(campbell_dir / "campbell_compare.csv")
        curves.append((not stiffened_here, other_speeds, other_omegas))
    for stiffened, s, om in curves:
        for k, values in om.items():
            ax.plot([v * rpm for v in s], [w * hz for w in values], style[stiffened], color=f"C{k - 1}",
                    label=f"mode {k}, {'with' if stiffened else 'without'} stiffening")
    top = max(speeds)
    for n in range(1, 7):
        ax.plot([0, top * rpm], [0, n * top * hz], ":", color="0.5", linewidth=0.8)
        ax.annotate(f"{n}P", (top * rpm, n * top * hz), fontsize=8, color="0.4")
    for speed in marked_speeds:
        ax.axvline(speed * rpm, color="k", linewidth=0.8, alpha=0.6)
        ax.annotate(f"{speed:g} rad/s", (speed * rpm, ax.get_ylim()[1] * 0.95), rotation=90,
                    fontsize=8, ha="right", va="top")
    ax.set_xlabel("rotor speed [rpm]")
    ax.set_ylabel("frequency [Hz]")
    ax.set_title("Campbell diagram, paper's beam at alpha = 5 deg")
    ax.set_ylim(0, max(w * hz for _, _, om in curves for v in om.values() for w in v if w == w) * 1.05)
    ax.legend(fontsize=7, loc="upper left")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return summary


def climb_figure(directory_a, study_a, directory_b, study_b, alpha, label_b, path):
    """Height and climb rate against time at one alpha: rows h, ḣ; columns FD, AM; colour = omega_d,
    dashed = the paper's model, solid = the other."""
    fig, axes = plt.subplots(2, 2, figsize=(12, 8), sharex=True, constrained_layout=True)
    omegas = sorted({float(c["omega_ref"]) for c in study_a["cases"] if float(c["alpha_deg"]) == alpha})
    for column, method in enumerate(("finite-difference", "assumed-modes")):
        for directory, study, style, label in ((directory_a, study_a, "--", "paper"),
                                               (directory_b, study_b, "-", label_b)):
            for case in study["cases"]:
                if float(case["alpha_deg"]) != alpha or case.get("method") != method \
                        or case.get("variant", "paper") != "paper":
                    continue
                series = read_series(directory, case)
                if series is None:
                    continue
                omega = float(case["omega_ref"])
                colour = SPEED_COLOURS[omegas.index(omega) % len(SPEED_COLOURS)] if omega in omegas else "0.5"
                for row, key in enumerate(("h", "hdot")):
                    axes[row][column].plot(series["t"], series[key], style, color=colour, linewidth=1.3,
                                           label=f"{omega:g} rad/s, {label}")
        axes[0][column].set_title(f"{'finite differences' if column == 0 else 'assumed modes'}, "
                                  f"alpha = {alpha:g} deg")
        axes[0][column].set_ylabel("height h [m]")
        axes[1][column].set_ylabel("climb rate dh/dt [m/s]")
        axes[1][column].set_xlabel("time t [s]")
        for row in range(2):
            axes[row][column].axhline(0.0, color="0.6", linewidth=0.8, zorder=0)
            axes[row][column].grid(True, alpha=0.3)
    axes[0][0].legend(fontsize=8, loc="best")
    fig.suptitle(f"Climb, the paper's model (dashed) against the {label_b} model (solid)")
    fig.savefig(path, dpi=120)
    plt.close(fig)


def conclusion_texts(report_path):
    """The paper report's text of each conclusion (the lines "i. *claim* — **verdict**: why")."""
    texts = {}
    try:
        lines = report_path.read_text(encoding="utf-8").splitlines()
    except OSError:
        return texts
    for line in lines:
        match = re.match(r"^(i|ii|iii|iv)\. \*.*?\* — \*\*(\w+)\*\*: (.*)$", line)
        if match:
            texts[match.group(1)] = match.group(3)
    return texts


def value_at(series, key, time):
    """series[key] at the output row nearest to `time`."""
    return float(series[key][int(np.argmin(np.abs(series["t"] - time)))])


def main(argv):
    if len(argv) not in (3, 4):
        print(__doc__, file=sys.stderr)
        return 2
    paper_dir, other_dir = pathlib.Path(argv[1]), pathlib.Path(argv[2])
    try:
        paper, other = load(paper_dir / "study.json"), load(other_dir / "study.json")
    except (OSError, ValueError) as error:
        print(f"compare_studies: {error}", file=sys.stderr)
        return 2
    kind_a, kind = model_of(paper), model_of(other)
    if kind_a != "paper" or kind not in TITLES:
        print(f"compare_studies: the first study must be the paper's model and the second the stiffened or the "
              f"physical one (got {kind_a!r} and {kind!r})", file=sys.stderr)
        return 2
    numbers = paper_study.Numbers(f4)  # every number printed (comparison_numbers.json)
    put = numbers.put
    a, b = cases_by_id(paper), cases_by_id(other)
    shared = [case_id for case_id in a if case_id in b]
    lines = [f"# {TITLES[kind]}", "",
             f"The paper's model: `{paper_dir}`; the {kind} model: `{other_dir}` (same cases, same controller, "
             f"{DESCRIPTION[kind]}; its settings: "
             + ", ".join(f"`{x}`" for x in other.get("settings", {}).get("model_settings", [])) + "). "
             f"{put(len(shared), 'counts', 'cases')} cases in both; simulated time "
             f"{put(paper['settings'].get('end'), 'settings', 'paper', 'end')} s and "
             f"{put(other['settings'].get('end'), 'settings', kind, 'end')} s.", ""]

    # Hover speeds.
    lines += ["## Hover speed", "",
              "The rotation speed whose thrust carries the weight with the hub at rest vertically (bisection on "
              "the trim, study.json's hover_angular_velocity):", "",
              f"| α [deg] | paper [rad/s] | {kind} [rad/s] |", "|---|---|---|"]
    hover_a, hover_b = paper.get("hover_angular_velocity") or {}, other.get("hover_angular_velocity") or {}
    for alpha in sorted(set(hover_a) | set(hover_b), key=float):
        lines.append(f"| {alpha} | {put(hover_a.get(alpha), 'hover', 'paper', alpha)} | "
                     f"{put(hover_b.get(alpha), 'hover', kind, alpha)} |")

    # Per case: speed error, climb, deflection.
    speed_rows, climb_rows, tip_rows = [], [], []
    criterion = {"paper": 0, kind: 0}
    gaps = []
    for case_id in shared:
        row_speed, row_climb = [case_id], [case_id]
        entries = (("paper", paper_dir, a[case_id]), (kind, other_dir, b[case_id]))
        for name, directory, case in entries:
            m = case.get("metrics") or {}
            series = read_series(directory, case)
            worst = third = last = None
            half_change = None
            if series is not None and len(series["t"]) > 4:
                worst, third, last = speed_error_last_half(series, float(case["omega_ref"]))
                end = float(series["t"][-1])
                half_change = float(series["hdot"][-1]) - value_at(series, "hdot", 0.5 * end)
            final = m.get("final_speed_error_pct")
            meets = (case.get("status") == "ok" and final is not None and abs(final) < 0.2
                     and third is not None and last < third)
            criterion[name] += 1 if meets else 0
            put(meets, "cases", case_id, name, "meets_0p2pct_criterion")
            row_speed += [put(final, "cases", case_id, name, "final_speed_error_pct"),
                          put(worst, "cases", case_id, name, "max_speed_error_last_half_pct")]
            row_climb += [put(m.get("final_height"), "cases", case_id, name, "final_height"),
                          put(m.get("final_climb_rate"), "cases", case_id, name, "final_climb_rate"),
                          put(half_change, "cases", case_id, name, "climb_rate_change_last_half")]
            if name == kind:
                steady = m.get("steady_climb_rate")
                row_climb.append(put(steady, "cases", case_id, name, "steady_climb_rate"))
                if isinstance(steady, (int, float)) and isinstance(m.get("final_climb_rate"), (int, float)):
                    gaps.append((abs(m["final_climb_rate"] - steady), case_id))
        speed_rows.append(row_speed + ["yes" if numbers.values["cases"][case_id][n]["meets_0p2pct_criterion"]
                                       else "no" for n in ("paper", kind)])
        climb_rows.append(row_climb)
        x = (a[case_id].get("metrics") or {}).get("max_tip_over_length")
        y = (b[case_id].get("metrics") or {}).get("max_tip_over_length")
        ratio = y / x if isinstance(x, (int, float)) and isinstance(y, (int, float)) and x else None
        tip_rows.append([case_id, put(x, "cases", case_id, "paper", "max_tip_over_length"),
                         put(y, "cases", case_id, kind, "max_tip_over_length"),
                         put(ratio, "cases", case_id, "tip_ratio"),
                         a[case_id].get("status", "?"), b[case_id].get("status", "?")])

    lines += ["", "## Speed error", "",
              "Final speed error (θ̇_end − ω_d)/ω_d and the largest |θ̇ − ω_d|/ω_d over the last half of the run, "
              "from each case's timeseries.csv. *Criterion*: the SDRE issue's, the error ends below 0.2 % and "
              "shrinks within the last half (its largest value over the last quarter is below that over the third "
              "quarter).", "",
              f"| case | final error paper [%] | max error last half paper [%] | final error {kind} [%] | "
              f"max error last half {kind} [%] | criterion paper | criterion {kind} |",
              "|---|---|---|---|---|---|---|"]
    lines += ["| " + " | ".join(r) + " |" for r in speed_rows]
    lines += ["", f"The criterion holds in {put(criterion['paper'], 'counts', 'criterion', 'paper')} cases with the "
              f"paper's model and in {put(criterion[kind], 'counts', 'criterion', kind)} with the {kind} one.", ""]

    lines += ["## Climb", "",
              "Final height and climb rate, the change of the climb rate over the last half "
              "(ḣ(T) − ḣ(T/2): a climb that still accelerates has a large one) and, for the "
              f"{kind} model, the steady climb rate at ω_d (study.json's steady_climb_rate, as `rotorbeam hover`; "
              "n/a where the thrust never equals the weight).", "",
              f"| case | h paper [m] | ḣ paper [m/s] | Δḣ last half paper [m/s] | h {kind} [m] | ḣ {kind} [m/s] | "
              f"Δḣ last half {kind} [m/s] | steady ḣ {kind} [m/s] |",
              "|---|---|---|---|---|---|---|---|"]
    lines += ["| " + " | ".join(r) + " |" for r in climb_rows]
    if gaps:
        worst_gap = max(gaps)
        lines += ["", f"At the end of the runs the {kind} model's climb rate is within "
                  f"{put(worst_gap[0], 'derived', 'max_gap_to_steady_climb')} m/s of the steady climb rate "
                  f"(largest gap: `{worst_gap[1]}`)."]
    figures = other_dir / "figures"
    figures.mkdir(parents=True, exist_ok=True)
    alphas = sorted({float(c["alpha_deg"]) for c in paper.get("cases", [])})
    lines.append("")
    for alpha in alphas:
        name = f"compare_climb_alpha{alpha:g}.png"
        climb_figure(paper_dir, paper, other_dir, other, alpha, kind, figures / name)
        lines += [f"![Climb, alpha = {alpha:g} deg](figures/{name})", ""]

    lines += ["## Maximum tip deflection", "",
              f"| case | max abs v(L)/L paper | {kind} | ratio {kind}/paper | status paper | status {kind} |",
              "|---|---|---|---|---|---|"]
    lines += ["| " + " | ".join(r) + " |" for r in tip_rows]

    lines += ["", "## The paper's four conclusions", ""]
    numbers_a, numbers_b = paper_dir / "report_numbers.json", other_dir / "report_numbers.json"
    if numbers_a.is_file() and numbers_b.is_file():
        ca = load(numbers_a).get("conclusions", {})
        cb = load(numbers_b).get("conclusions", {})
        lines += [f"| conclusion | paper's model | {kind} model | changes |", "|---|---|---|---|"]
        changed = []
        for key in CONCLUSIONS:
            va, vb = ca.get(key), cb.get(key)
            if va != vb:
                changed.append(key)
            put(va, "conclusions", key, "paper")
            put(vb, "conclusions", key, kind)
            lines.append(f"| {key} | {va} | {vb} | {'yes' if va != vb else 'no'} |")
        numbers.values.setdefault("conclusions", {})["changed"] = changed
        numbers.printed.setdefault("conclusions", {})["changed"] = changed
        lines += ["", "Each verdict is the paper report's own (rotorbeam.report.paper), judged on each study's "
                  "numbers. " + (f"Conclusions that change: {', '.join(changed)}." if changed
                                 else "No conclusion changes its verdict.")]
        texts_a, texts_b = conclusion_texts(paper_dir / "report.md"), conclusion_texts(other_dir / "report.md")
        for key in CONCLUSIONS:
            if key in texts_a or key in texts_b:
                lines += ["", f"**{key}.** Paper's model: {texts_a.get(key, '(not found)')}", "",
                          f"{kind.capitalize()} model: {texts_b.get(key, '(not found)')}"]
    else:
        lines.append("(report_numbers.json missing in one of the studies: run `python3 -m rotorbeam.report paper DIR` on both)")
    if len(argv) == 4:
        summary = campbell_figure(pathlib.Path(argv[3]), figures / "campbell_alpha5.png", (50.0, 80.0, 100.0))
        lines += ["", "## Campbell diagram at alpha = 5 deg", "",
                  "![Campbell](figures/campbell_alpha5.png)", "",
                  "Crossings (rad/s) of the stiffened modes with the per-revolution lines:", "",
                  "| mode | harmonic | speed [rad/s] | speed [rpm] |", "|---|---|---|---|"]
        for c in summary.get("crossings", []):
            lines.append(f"| {c['mode']} | {c['harmonic']}P | {f4(c['speed_rad_s'])} | {f4(c['speed_rpm'])} |")
    text = "\n".join(lines) + "\n"
    target = other_dir / OUTPUT[kind]
    write_atomically(target, text)
    write_atomically(other_dir / "comparison_numbers.json",
                     json.dumps(clean_json({"model": kind, "values": numbers.values, "printed": numbers.printed}),
                                indent=2, allow_nan=False) + "\n")
    print(f"compare_studies: wrote {target} and {other_dir / 'comparison_numbers.json'}")
    return 0


def clean_json(value):
    """NaN and infinities are not JSON: null."""
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {k: clean_json(v) for k, v in value.items()}
    if isinstance(value, list):
        return [clean_json(v) for v in value]
    return value


def write_atomically(target, text):
    temporary = target.with_name(target.name + ".tmp")
    temporary.write_text(text, encoding="utf-8")
    temporary.replace(target)


if __name__ == "__main__":
    sys.exit(main(sys.argv))
