"""Figures and report.md of a sweep: `rotorbeam sweep-report DIR` (or `rotorbeam sweep --report`),
which run `python3 -m rotorbeam.report sweep DIR`; from Python, write_report(DIR).

Reads DIR/sweep.json and DIR/results.jsonl (study/sweep.hpp) and writes DIR/figures/*.png and
DIR/report.md:
  - grid axes: a map of each report metric over the first two numeric grid axes (the worst,
    i.e. largest, value over the other axes and draws when there are more), or a curve over a
    single axis;
  - random axes: a histogram of each metric over the range of its values, with the
    requirement bounds (an arrow at the edge when a bound lies far outside) and the fraction
    of cases meeting them; the worst_by metric against each random key (what drives it);
  - the fraction of cases meeting each requirement of [report.requirements] and all of them
    (a failed case or a missing value meets none);
  - the worst cases by [report] worst_by, with the command that reruns one.
"""

import json
import math
import os
import shlex

import matplotlib.pyplot as plt
import numpy as np

LABELS = {
    "final_speed": ("final speed", "rad/s"),
    "final_speed_error_pct": ("final speed error", "%"),
    "rise_time": ("rise time 10-90 %", "s"),
    "overshoot_pct": ("overshoot", "%"),
    "settling_time_2pct": ("settling time 2 %", "s"),
    "peak_torque": ("peak torque", "N m"),
    "max_tip_deflection": ("max |tip deflection|", "m"),
    "max_tip_over_length": ("max |tip deflection| / L", "-"),
    "final_height": ("final height", "m"),
    "final_climb_rate": ("final climb rate", "m/s"),
    "end_time": ("simulated time", "s"),
    "wall_time": ("wall time", "s"),
}


def label(metric):
    name, unit = LABELS.get(metric, (metric, ""))
    return f"{name} [{unit}]" if unit else name


def key_label(sweep, key):
    """A configuration key with its unit (sweep.json's units), as in the README."""
    unit = sweep.get("units", {}).get(key, "")
    return f"{key} [{unit}]" if unit else key


def with_unit(metric, value):
    """`value` with the metric's unit: "1 s", "0.1" (a ratio), "2 %"."""
    unit = LABELS.get(metric, (metric, ""))[1]
    return fmt(value) + ("" if unit in ("", "-") else " " + unit)


def cell(text):
    """Text for a Markdown table cell: a "|" (as in "max |tip deflection|") would end it."""
    return str(text).replace("|", "\\|")


def is_number(value):
    return isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)


def fmt(value):
    if value is None:
        return ""
    if is_number(value):
        return f"{value:.4g}"
    return str(value)


def load(directory):
    with open(os.path.join(directory, "sweep.json"), encoding="utf-8") as f:
        sweep = json.load(f)
    rows = []
    path = os.path.join(directory, "results.jsonl")
    if os.path.exists(path):
        with open(path, encoding="utf-8") as f:
            rows = [json.loads(line) for line in f if line.strip()]
    return sweep, rows


def metric_value(row, metric):
    value = row["metrics"].get(metric)
    return value if row["status"] == "ok" and is_number(value) else None


def meets(row, requirement):
    value = metric_value(row, requirement["metric"])
    if value is None:
        return False
    low, high = requirement.get("min"), requirement.get("max")
    return (low is None or value >= low) and (high is None or value <= high)


def requirements_of(sweep):
    return sweep["spec"]["report"].get("requirements", [])


def bound_text(requirement, name=None):
    """"settling time 2 % <= 1 s": the metric by its name (or `name`) and the bounds with units."""
    metric = requirement["metric"]
    name = name or LABELS.get(metric, (metric, ""))[0]
    low, high = requirement["min"], requirement["max"]
    if low is not None and high is not None:
        return f"{with_unit(metric, low)} <= {name} <= {with_unit(metric, high)}"
    if high is not None:
        return f"{name} <= {with_unit(metric, high)}"
    return f"{name} >= {with_unit(metric, low)}"


def grid_figures(sweep, rows, metrics, figures):
    """Maps over the first two numeric grid axes, or curves over one; the worst over the rest."""
    axes = [a for a in sweep["spec"]["grid"] if all(is_number(v) for v in a["values"])]
    written = []
    if not axes:
        return written
    others = len(sweep["varied_keys"]) > len(axes[:2])
    for metric in metrics:
        # The requirements on this metric: a cell that misses one is marked.
        bounds = [q for q in requirements_of(sweep) if q["metric"] == metric]
        misses = lambda v: any((q["min"] is not None and v < q["min"]) or (q["max"] is not None and v > q["max"])
                               for q in bounds)
        marked = "; ✗ misses " + ", ".join(bound_text(q) for q in bounds) if bounds else ""
        if len(axes) >= 2:
            ya, xa = axes[0], axes[1]
            ys, xs = sorted(set(ya["values"])), sorted(set(xa["values"]))
            table = np.full((len(ys), len(xs)), np.nan)
            for row in rows:
                value = metric_value(row, metric)
                y, x = row["values"].get(ya["key"]), row["values"].get(xa["key"])
                if value is None or y not in ys or x not in xs:
                    continue
                i, j = ys.index(y), xs.index(x)
                table[i, j] = value if np.isnan(table[i, j]) else max(table[i, j], value)
            fig, ax = plt.subplots(figsize=(6.4, 4.8))
            mesh = ax.pcolormesh(np.arange(len(xs) + 1), np.arange(len(ys) + 1), np.ma.masked_invalid(table),
                                 cmap="viridis", shading="flat")
            fig.colorbar(mesh, ax=ax, label=label(metric))
            ax.set_xticks(np.arange(len(xs)) + 0.5, [fmt(x) for x in xs])
            ax.set_yticks(np.arange(len(ys)) + 0.5, [fmt(y) for y in ys])
            if len(xs) * len(ys) <= 100:
                for i in range(len(ys)):
                    for j in range(len(xs)):
                        missing = np.isnan(table[i, j])
                        bright = not missing and mesh.norm(table[i, j]) > 0.6  # viridis: yellow
                        text = "failed" if missing else fmt(table[i, j]) + (" ✗" if misses(table[i, j]) else "")
                        ax.text(j + 0.5, i + 0.5, text, ha="center",
                                va="center", color="k" if bright else "w", fontsize=8)
            ax.set_xlabel(key_label(sweep, xa["key"]))
            ax.set_ylabel(key_label(sweep, ya["key"]))
            ax.set_title(label(metric) + (" (worst over the other axes)" if others else "") + marked, fontsize=10)
        else:
            xa = axes[0]
            xs = sorted(set(xa["values"]))
            worst = []
            for x in xs:
                values = [metric_value(r, metric) for r in rows if r["values"].get(xa["key"]) == x]
                values = [v for v in values if v is not None]
                worst.append(max(values) if values else np.nan)
            fig, ax = plt.subplots(figsize=(6.4, 4.0))
            ax.plot(xs, worst, "o-")
            for q in bounds:
                for bound in (q["min"], q["max"]):
                    if bound is not None:
                        ax.axhline(bound, color="tab:red", linestyle="--",
                                   label=f"requirement: {'max' if bound == q['max'] else 'min'} {with_unit(metric, bound)}")
            if bounds:
                ax.legend(fontsize=8)
            ax.set_xlabel(key_label(sweep, xa["key"]))
            ax.set_ylabel(label(metric))
            ax.grid(True, alpha=0.3)
            ax.set_title(label(metric) + (" (worst over the other axes)" if others else ""), fontsize=10)
        name = f"map_{metric}.png"
        fig.tight_layout()
        fig.savefig(os.path.join(figures, name), dpi=110)
        plt.close(fig)
        written.append(name)
    return written


def histograms(sweep, rows, metrics, requirements, figures):
    written = []
    for metric in metrics:
        values = [v for v in (metric_value(r, metric) for r in rows) if v is not None]
        fig, ax = plt.subplots(figsize=(6.4, 4.2))
        ax.ticklabel_format(axis="x", useOffset=False)
        title = [f"{label(metric)}: {len(values)} of {len(rows)} cases with a value"]
        low = high = None
        if values:
            low, high = min(values), max(values)
            span = high - low if high > low else max(abs(high), 1e-12) * 0.05
            low, high = low - 0.1 * span, high + 0.1 * span
            ax.hist(values, bins=min(50, max(5, int(math.sqrt(len(values))))), color="tab:blue",
                    alpha=0.8, range=(min(values), max(values)) if max(values) > min(values) else None)
        for requirement in requirements:
            if requirement["metric"] != metric:
                continue
            share = sum(meets(r, requirement) for r in rows) / max(1, len(rows))
            title.append(f"{100 * share:.1f} % meet the requirement {bound_text(requirement)}")
            for bound in (requirement["min"], requirement["max"]):
                if bound is None:
                    continue
                text = f"requirement: {'max' if bound == requirement['max'] else 'min'} {with_unit(metric, bound)}"
                if low is None or low - 0.5 * (high - low) <= bound <= high + 0.5 * (high - low):
                    # near the values: the line itself (the axis widened to show it)
                    ax.axvline(bound, color="tab:red", linestyle="--", label=text)
                    low, high = (min(low, bound), max(high, bound)) if low is not None else (low, high)
                else:  # far off: an arrow at the edge, so the histogram keeps its scale
                    right = bound > high
                    ax.annotate(f"{text} {'→' if right else '←'}", xy=(1.0 if right else 0.0, 0.93),
                                xycoords="axes fraction", ha="right" if right else "left", va="top",
                                color="tab:red", fontsize=8)
        if low is not None:
            margin = 0.03 * (high - low)
            ax.set_xlim(low - margin, high + margin)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=8, loc="upper left")
        ax.set_xlabel(label(metric))
        ax.set_ylabel("cases")
        ax.set_title("\n".join(title), fontsize=9)
        ax.grid(True, alpha=0.3)
        name = f"hist_{metric}.png"
        fig.tight_layout()
        fig.savefig(os.path.join(figures, name), dpi=110)
        plt.close(fig)
        written.append(name)
    return written


def sensitivity(sweep, rows, metric, figures):
    """The metric against each random key: which uncertain parameter drives it."""
    keys = [axis["key"] for axis in sweep["spec"]["random"]]
    points = [(r, metric_value(r, metric)) for r in rows]
    points = [(r, v) for r, v in points if v is not None]
    if not keys or not points:
        return []
    fig, axes = plt.subplots(1, len(keys), figsize=(3.4 * len(keys), 3.4), sharey=True, squeeze=False)
    for ax, key in zip(axes[0], keys):
        xs = [r["values"].get(key) for r, _ in points]
        ax.plot(xs, [v for _, v in points], ".", markersize=4, alpha=0.7)
        ax.set_xlabel(key_label(sweep, key), fontsize=9)
        ax.ticklabel_format(useOffset=False)
        ax.grid(True, alpha=0.3)
        finite = [(x, v) for x, (_, v) in zip(xs, points) if is_number(x)]
        if len(finite) > 2:
            correlation = np.corrcoef(np.array(finite).T)[0, 1]
            ax.set_title(f"correlation {correlation:+.2f}", fontsize=9)
    axes[0][0].set_ylabel(label(metric))
    fig.suptitle(f"{label(metric)} against each random key ({len(points)} cases)", fontsize=10)
    name = f"scatter_{metric}.png"
    fig.tight_layout()
    fig.savefig(os.path.join(figures, name), dpi=110)
    plt.close(fig)
    return [name]


def case_figure(sweep, rows, metrics, figures):
    """Without grid or random axes (a zip only): each metric against the case index."""
    written = []
    for metric in metrics:
        pairs = [(r["index"], metric_value(r, metric)) for r in rows]
        pairs = [(i, v) for i, v in pairs if v is not None]
        fig, ax = plt.subplots(figsize=(6.4, 4.0))
        if pairs:
            ax.plot(*zip(*pairs), "o-")
        ax.set_xlabel("case index")
        ax.set_ylabel(label(metric))
        ax.grid(True, alpha=0.3)
        name = f"cases_{metric}.png"
        fig.tight_layout()
        fig.savefig(os.path.join(figures, name), dpi=110)
        plt.close(fig)
        written.append(name)
    return written


def write_report(directory):
    """DIR/figures/*.png and DIR/report.md from DIR/sweep.json and DIR/results.jsonl."""
    sweep, rows = load(directory)
    spec = sweep["spec"]
    settings = spec["report"]
    metrics = settings["metrics"]
    requirements = requirements_of(sweep)
    figures = os.path.join(directory, "figures")
    os.makedirs(figures, exist_ok=True)
    written = grid_figures(sweep, rows, metrics, figures)
    if spec["random"]:
        written += histograms(sweep, rows, metrics, requirements, figures)
        written += sensitivity(sweep, rows, settings["worst_by"], figures)
    if not written:
        written = case_figure(sweep, rows, metrics, figures)

    keys = sweep["varied_keys"]
    total = len(sweep["cases"])
    statuses = {}
    for row in rows:
        statuses[row["status"]] = statuses.get(row["status"], 0) + 1
    rerun = f"rotorbeam sweep {shlex.quote(sweep['spec_path'])} --out {shlex.quote(directory)} --only"
    lines = [f"# Sweep {os.path.basename(sweep['spec_path'])}", ""]
    lines.append(f"{len(rows)} of {total} cases have results"
                 + (" (the sweep is incomplete: rerun it to finish)" if len(rows) < total else "") + "; by status: "
                 + ", ".join(f"{s} {n}" for s, n in sorted(statuses.items())) + ".")
    lines.append("")
    lines.append("Varied: " + ", ".join(f"`{k}`" for k in keys) + ". Case files: `cases/<id>/`; every row: "
                 "`results.csv`, `results.jsonl`.")
    lines.append("")
    if requirements:
        lines += ["## Requirements", "", "| requirement | metric | cases meeting it | fraction |", "|---|---|---|---|"]
        for requirement in requirements:
            count = sum(meets(r, requirement) for r in rows)
            lines.append(f"| {cell(bound_text(requirement))} | `{requirement['metric']}` | {count} of {len(rows)} | "
                         f"{100 * count / max(1, len(rows)):.1f} % |")
        count = sum(all(meets(r, q) for q in requirements) for r in rows)
        lines.append(f"| all of them | | {count} of {len(rows)} | {100 * count / max(1, len(rows)):.1f} % |")
        lines += ["", "A failed case, or one without the value (e.g. never settled), meets none.", ""]
    lines += ["## Figures", ""]
    lines += [f"![{name}](figures/{name})" for name in written]
    lines.append("")

    worst_by = settings["worst_by"]
    ranked = sorted((r for r in rows if metric_value(r, worst_by) is not None),
                    key=lambda r: metric_value(r, worst_by), reverse=True)[: settings["worst_count"]]
    lines += [f"## Worst cases by {label(worst_by)}, largest first", ""]
    if ranked:
        lines += [f"Rerun one with all its files (undecimated time series in `cases/<id>/`), e.g. the "
                  f"worst: `{rerun} {ranked[0]['id']}`; then `rotorbeam plot {shlex.quote(directory)}/cases/"
                  f"{ranked[0]['id']}` or any tool on its `timeseries.csv`.", ""]
    header = ["id", label(worst_by)] + [key_label(sweep, k) for k in keys] + [label(m) for m in metrics if m != worst_by]
    lines += ["| " + " | ".join(cell(h) for h in header) + " |", "|" + "---|" * len(header)]
    for row in ranked:
        cells = [f"`{row['id']}`", fmt(metric_value(row, worst_by))]
        cells += [fmt(row["values"].get(k)) for k in keys]
        cells += [fmt(metric_value(row, m)) for m in metrics if m != worst_by]
        lines.append("| " + " | ".join(cells) + " |")
    failed = [r for r in rows if r["status"] != "ok"]
    if failed:
        lines += ["", f"## Failed cases ({len(failed)})", "", "| id | status | message |", "|---|---|---|"]
        for row in failed[:50]:
            message = row["message"].replace("|", "\\|")
            lines.append(f"| `{row['id']}` | {row['status']} | {message} |")
        if len(failed) > 50:
            lines.append(f"| ... | | {len(failed) - 50} more in results.csv |")
    lines.append("")
    with open(os.path.join(directory, "report.md"), "w", encoding="utf-8") as f:
        f.write("\n".join(lines))

