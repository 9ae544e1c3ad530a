"""The figures of the paper study (paper §5, Figures 2-8), the torque and the weighting study,
from the output of `rotorbeam paper` read by rotorbeam.report.paper_study."""

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.lines import Line2D

from .. import plot
from ..plot import AM_COLOUR, DEFLECTION_LIMIT, DPI, FD_COLOUR  # DEFLECTION_LIMIT: the paper's bound on |v|/L
from .paper_study import g

VARIANT_COLOURS = {"paper": "#4c72b0", "integral": "#55a868", "modes3": "#c44e52"}
VARIANT_TEXT = {
    "paper": "paper: FD per-coordinate weights vs AM 1 mode",
    "integral": "integral: FD integral weights vs AM 1 mode",
    "modes3": "modes3: FD integral weights vs AM 3 modes",
}


def finish(fig, path):
    fig.savefig(path, dpi=DPI)
    plt.close(fig)


def style_legend_handles(study, methods=("fd", "am"), reference=True, alpha=None):
    """Legend: line style = speed, colour = method; plus the paper cases of `alpha` with no data."""
    handles = [Line2D([], [], color="black", linestyle=study.speed_style(w), label=f"{g(w)} rad/s")
               for w in study.omegas]
    nodes = study.settings.get("nodes", "?")
    modes = study.settings.get("modes", "?")
    if "fd" in methods:
        handles.append(Line2D([], [], color=FD_COLOUR, linewidth=2.2, label=f"finite differences (N = {nodes})"))
    if "am" in methods:
        handles.append(Line2D([], [], color=AM_COLOUR, linewidth=2.2, label=f"assumed modes (n = {modes})"))
    if reference:
        handles.append(Line2D([], [], color="0.6", linewidth=0.8, label=r"reference $\omega_d$"))
    if alpha is not None:
        for omega in study.omegas:
            for case in paper_pair(study, alpha, omega):
                if case is None or case.ok:
                    continue
                series = case.series()
                where = "no data" if series is None else f"stopped at t = {series['t'][-1]:.3g} s"
                handles.append(Line2D([], [], color="crimson", marker="x", linestyle="none",
                                      label=f"{case.id}: {case.status}, {where}"))
    return handles


def paper_pair(study, alpha, omega):
    return (study.find(alpha, omega, "finite-difference", "paper"),
            study.find(alpha, omega, "assumed-modes", "paper"))


def zoom_window(study):
    """A window [0, t] for the spin-up: ten times the longest rise time, within limits."""
    end = float(study.settings.get("end") or 1.0)
    rise = [c.metric("rise_time") for c in study.cases if c.metric("rise_time")]
    window = 10 * max(rise) if rise else 0.1 * end
    interval = float(study.settings.get("output_interval") or end / 1000)
    return float("%.2g" % min(max(window, 20 * interval), 0.25 * end))


def plot_series(ax, study, alpha, key, transform=None, t_max=None, t_min=None):
    """Lines of timeseries column `key` for the FD and AM paper cases of one alpha."""
    shown = []
    for omega in study.omegas:
        for case, colour in zip(paper_pair(study, alpha, omega), (FD_COLOUR, AM_COLOUR)):
            if case is None:
                continue
            shown.append(case)
            s = case.series()
            if s is None:
                continue
            t, y = s["t"], s[key]
            if transform is not None:
                y = transform(case, y)
            keep = np.ones(len(t), dtype=bool)
            if t_max is not None:
                keep &= t <= t_max
            if t_min is not None:
                keep &= t >= t_min
            t, y = t[keep], y[keep]
            ax.plot(t, y, color=colour, linestyle=study.speed_style(omega), linewidth=1.4,
                    label=case.id + case.label_suffix())
            if not case.ok and len(t):
                ax.plot(t[-1], y[-1], marker="x", color="crimson", markersize=8)
    return shown


def reference_lines(ax, study):
    for omega in study.omegas:
        ax.axhline(omega, color="0.6", linewidth=0.8, zorder=0)


def figure_speed(study, alpha, path):
    fig = plt.figure(figsize=(11, 8), constrained_layout=True)
    grid = fig.add_gridspec(2, 2)
    top = fig.add_subplot(grid[0, :])
    zoom = fig.add_subplot(grid[1, 0])
    error = fig.add_subplot(grid[1, 1])
    plot_series(top, study, alpha, "thetadot")
    reference_lines(top, study)
    top.set_title(rf"Angular velocity $\dot\theta$ for $\alpha$ = {g(alpha)}° (paper's Figure "
                  f"{2 if alpha == study.alphas[0] else 4})")
    top.set_xlabel("time t [s]")
    top.set_ylabel(r"$\dot\theta$ [rad/s]")
    top.legend(handles=style_legend_handles(study, alpha=alpha), loc="lower right", fontsize=9, ncol=2)
    window = zoom_window(study)
    plot_series(zoom, study, alpha, "thetadot", t_max=window)
    reference_lines(zoom, study)
    zoom.set_title(f"spin-up, first {g(window)} s")
    zoom.set_xlabel("time t [s]")
    zoom.set_ylabel(r"$\dot\theta$ [rad/s]")
    half = 0.5 * float(study.settings.get("end") or 1.0)
    plot_series(error, study, alpha, "thetadot", transform=lambda c, y: y - c.omega, t_min=half)
    error.axhline(0.0, color="0.6", linewidth=0.8)
    error.set_title(r"speed error $\dot\theta - \omega_d$ in the second half of the run")
    error.set_xlabel("time t [s]")
    error.set_ylabel(r"$\dot\theta - \omega_d$ [rad/s]")
    for ax in (top, zoom, error):
        ax.grid(True, alpha=0.3)
    finish(fig, path)


def figure_height(study, alpha, path):
    fig, (ax_h, ax_v) = plt.subplots(1, 2, figsize=(12, 5), constrained_layout=True)
    plot_series(ax_h, study, alpha, "h")
    plot_series(ax_v, study, alpha, "hdot")
    hover = study.hover.get(alpha)
    hover_text = f" (hover speed {hover:.4g} rad/s)" if isinstance(hover, (int, float)) else ""
    fig.suptitle(rf"Height of the hub for $\alpha$ = {g(alpha)}°{hover_text} (paper's Figure "
                 f"{3 if alpha == study.alphas[0] else 5})")
    ax_h.set_ylabel("height h [m]")
    ax_v.set_ylabel(r"climb rate $\dot h$ [m/s]")
    for ax in (ax_h, ax_v):
        ax.axhline(0.0, color="0.6", linewidth=0.8, zorder=0)
        ax.set_xlabel("time t [s]")
        ax.grid(True, alpha=0.3)
    ax_h.legend(handles=style_legend_handles(study, reference=False, alpha=alpha), fontsize=9, loc="best")
    finish(fig, path)


limit_lines = plot.limit_lines  # dotted lines at ±20 % of L where the data come near


def figure_tip(study, alpha, path):
    fig, (ax, ax_d) = plt.subplots(2, 1, figsize=(11, 8), sharex=True, constrained_layout=True,
                                   gridspec_kw={"height_ratios": [3, 2]})
    plot_series(ax, study, alpha, "tip_deflection")
    length = float(study.param("beam", "length", 1.0))
    tips = [c.series()["tip_deflection"] for w in study.omegas for c in paper_pair(study, alpha, w)
            if c is not None and c.series() is not None]
    if tips:
        limit_lines(ax, min(float(np.min(v)) for v in tips), max(float(np.max(v)) for v in tips),
                    DEFLECTION_LIMIT * length)
    ax.axhline(0.0, color="0.6", linewidth=0.8, zorder=0)
    ax.set_title(rf"Tip deflection v(L, t) for $\alpha$ = {g(alpha)}°, FD against assumed modes (paper's Figure "
                 f"{7 if alpha == study.alphas[0] else 8})")
    ax.set_ylabel("tip deflection v(L, t) [m]")
    ax.legend(handles=style_legend_handles(study, reference=False, alpha=alpha), fontsize=9, loc="best", ncol=2)
    for omega in study.omegas:
        fd, am = paper_pair(study, alpha, omega)
        if fd is None or am is None or fd.series() is None or am.series() is None:
            continue
        sf, sa = fd.series(), am.series()
        t_end = min(sf["t"][-1], sa["t"][-1])
        keep = sf["t"] <= t_end
        difference = np.interp(sf["t"][keep], sa["t"], sa["tip_deflection"]) - sf["tip_deflection"][keep]
        ax_d.plot(sf["t"][keep], difference, color="black", linestyle=study.speed_style(omega), linewidth=1.2,
                  label=f"{g(omega)} rad/s")
    ax_d.axhline(0.0, color="0.6", linewidth=0.8, zorder=0)
    ax_d.set_title(r"difference $v_{AM}(L, t) - v_{FD}(L, t)$")
    ax_d.set_ylabel("difference [m]")
    ax_d.set_xlabel("time t [s]")
    ax_d.legend(fontsize=9, loc="best")
    for a in (ax, ax_d):
        a.grid(True, alpha=0.3)
    finish(fig, path)


def figure_beam(study, path):
    """The whole FD beam over time: colour map of v(x, t) and snapshots v(x)."""
    alpha, omega = study.alphas[-1], study.omegas[-1]
    case = study.find(alpha, omega, "finite-difference", "paper")
    candidates = [case] + [c for c in study.cases if c.is_fd and c.variant == "paper"][::-1]
    chosen = next((c for c in candidates if c is not None and c.beam() is not None), None)
    fig, (ax_map, ax_snap) = plt.subplots(1, 2, figsize=(13, 5.2), constrained_layout=True,
                                          gridspec_kw={"width_ratios": [3, 2]})
    if chosen is None:
        ax_map.text(0.5, 0.5, "no finite-difference beam data", ha="center", transform=ax_map.transAxes)
        finish(fig, path)
        return None
    t, x, v = chosen.beam()
    length = float(study.param("beam", "length", x[-1] if len(x) else 1.0))
    title = rf"FD beam v(x, t), $\alpha$ = {g(chosen.alpha)}°, $\omega_d$ = {g(chosen.omega)} rad/s"
    title += chosen.label_suffix() + " (paper's Figure 6)"
    if chosen is not case:
        title += f"\nshown instead of {case.id if case else 'the largest α and ω_d'}, which has no beam data"
    plot.draw_beam(fig, ax_map, ax_snap, t, x, v, length, title)
    finish(fig, path)
    return chosen


def spin_up_end(study, alpha):
    """First time after which |T| stays below 5 % of the largest peak, over the paper cases of one α."""
    end_time = 0.0
    for omega in study.omegas:
        for case in paper_pair(study, alpha, omega):
            s = case.series() if case is not None else None
            if s is None or not len(s["torque"]):
                continue
            magnitude = np.abs(s["torque"])
            above = np.nonzero(magnitude > 0.05 * magnitude.max())[0]
            first_drop = np.nonzero(magnitude[above[0]:] < 0.05 * magnitude.max())[0] if len(above) else []
            if len(first_drop):
                end_time = max(end_time, float(s["t"][above[0] + first_drop[0]]))
    return end_time


def figure_torque(study, path):
    """Per α: |T| on a log scale over the whole run, and T on a linear scale after the spin-up."""
    rows = len(study.alphas)
    fig, axes = plt.subplots(rows, 2, figsize=(13, 4.4 * rows), constrained_layout=True, squeeze=False)
    for row, alpha in enumerate(study.alphas):
        ax_log, ax_after = axes[row]
        plot_series(ax_log, study, alpha, "torque", transform=lambda c, y: np.abs(y))
        ax_log.set_yscale("log")
        low, high = ax_log.get_ylim()
        ax_log.set_ylim(max(low, 1e-3), high)  # zero crossings would pull the axis down to 1e-5 and below
        ax_log.set_ylabel("|T| [N·m] (log scale)")
        ax_log.set_title(rf"$\alpha$ = {g(alpha)}°: magnitude of the hub torque, whole run")
        after = spin_up_end(study, alpha)
        plot_series(ax_after, study, alpha, "torque", t_min=after)
        ax_after.axhline(0.0, color="0.6", linewidth=0.8, zorder=0)
        ax_after.set_ylabel("hub torque T [N·m]")
        ax_after.set_title(rf"$\alpha$ = {g(alpha)}°: after the spin-up (t > {after:.3g} s, |T| below 5 % of the peak)")
        for ax in (ax_log, ax_after):
            ax.set_xlabel("time t [s]")
            ax.grid(True, alpha=0.3)
    for row, alpha in enumerate(study.alphas):
        handles = style_legend_handles(study, reference=False, alpha=alpha)
        if row == 0 or len(handles) > len(study.omegas) + 2:
            axes[row][0].legend(handles=handles, fontsize=8, loc="upper right", framealpha=0.9)
    limit = study.param("control", "torque_limit", 0) or 0
    fig.suptitle("Applied hub torque, paper variant" + (f" (limit {g(limit)} N·m)" if limit else " (no torque limit)"))
    finish(fig, path)


def figure_weighting(study, path):
    present = {c["variant"] for c in study.comparisons}
    variants = [v for v in ("paper", "integral", "modes3") if v in present] or ["paper"]
    fig, axes = plt.subplots(1, len(study.alphas), figsize=(6.5 * len(study.alphas), 5.2), sharey=True,
                             constrained_layout=True, squeeze=False)
    values = [c.get("tip_rms_diff_rel") for c in study.comparisons if c.get("tip_rms_diff_rel")]
    use_log = bool(values) and max(values) / max(min(values), 1e-300) > 30
    width = 0.8 / len(variants)
    for ax, alpha in zip(axes[0], study.alphas):
        positions = np.arange(len(study.omegas))
        for k, variant in enumerate(variants):
            heights, missing = [], []
            for i, omega in enumerate(study.omegas):
                c = study.comparison(alpha, omega, variant)
                value = c.get("tip_rms_diff_rel") if c else None
                heights.append(value if value is not None else 0.0)
                if value is None:
                    missing.append(i)
            offset = positions + (k - (len(variants) - 1) / 2) * width
            bars = ax.bar(offset, heights, width, color=VARIANT_COLOURS.get(variant, "0.5"),
                          label=VARIANT_TEXT.get(variant, variant))
            for i, (bar, value) in enumerate(zip(bars, heights)):
                text = "n/a" if i in missing else f"{value:.3g}"
                y = bar.get_height() if i not in missing else (min(values) if use_log and values else 0.0)
                ax.text(bar.get_x() + bar.get_width() / 2, y, text, ha="center", va="bottom", fontsize=8)
        ax.set_xticks(positions)
        ax.set_xticklabels([f"{g(w)} rad/s" for w in study.omegas])
        ax.set_xlabel(r"reference speed $\omega_d$")
        ax.set_title(rf"$\alpha$ = {g(alpha)}°")
        ax.grid(True, axis="y", alpha=0.3)
        if use_log:
            ax.set_yscale("log")
    axes[0][0].set_ylabel("RMS of $v_{AM}(L,t) - v_{FD}(L,t)$ / max $|v_{FD}(L)|$ [-]")
    # Head room above the bars for the legend.
    if use_log:
        axes[0][0].set_ylim(min(values) / 3, max(values) * 10)
    else:
        axes[0][0].set_ylim(0, 1.45 * max(values or [1.0]))
    for ax in axes[0]:
        ax.legend(fontsize=8, loc="upper right")
    title = ("Where the FD-assumed-modes difference comes from: controller weights (paper vs integral) "
             "and modal truncation (integral vs modes3)")
    if variants == ["paper"]:
        title = "FD-assumed-modes tip difference (the weighting and 3-mode variants were not run)"
    fig.suptitle(title + (" (log scale)" if use_log else ""), fontsize=10)
    finish(fig, path)

def make_figures(study, figures):
    figures.mkdir(parents=True, exist_ok=True)
    names = {"speed": [], "height": [], "tip": []}
    numbering = [(2, 3, 7), (4, 5, 8)]
    for index, alpha in enumerate(study.alphas):
        speed_n, height_n, tip_n = numbering[index] if index < len(numbering) else ("", "", "")
        prefix = lambda n: f"fig{n}_" if n != "" else "fig_"  # noqa: E731
        speed = f"{prefix(speed_n)}speed_alpha{g(alpha)}.png"
        height = f"{prefix(height_n)}height_alpha{g(alpha)}.png"
        tip = f"{prefix(tip_n)}tip_alpha{g(alpha)}.png"
        figure_speed(study, alpha, figures / speed)
        figure_height(study, alpha, figures / height)
        figure_tip(study, alpha, figures / tip)
        names["speed"].append(speed)
        names["height"].append(height)
        names["tip"].append(tip)
    figure_beam(study, figures / "fig6_beam_fd.png")
    figure_torque(study, figures / "fig_torque.png")
    figure_weighting(study, figures / "fig_weighting.png")
    return names

