"""The "Readings of the paper" section of docs/reproduction.md: its table, its figure and its closing paragraph.

The numbers come from `cosim.paper_readings`; this module only draws and writes them.
"""
import numpy as np

from .paper_readings import (C_MAX, C_MIN_SWEEP, COLUMNS, FIG13, FIG14, TOL13, TOL14, ideal, linear)

__all__ = ["figure", "section"]

QUICK_MARK = " †"


def figure(path, plt, data, run, freqs, quick):
    """Sweeps against the paper's numbers (bump, random road) and Fig. 9 on the ideal damper; write `path`."""
    sw, cm, c13 = data["sweep"], data["c_min_fit"], data["c13"]
    fig, ax = plt.subplots(1, 3, figsize=(15, 4.4))
    ax[0].semilogx(sw["c"], sw["bump"], "o-", ms=3, label="linear damper, c")
    ax[0].semilogx([max(x, 10.0) for x in C_MIN_SWEEP], sw["npc_bump"], "s-", ms=3,
                   label="NPC on the ideal damper, c_min (0 drawn at 10)")
    for y, tol, text in ((FIG13[0], TOL13, "paper, without"), (FIG13[1], TOL13, "paper, NPC")):
        ax[0].axhspan(y - tol, y + tol, alpha=0.15, color="k")
        ax[0].axhline(y, color="k", ls=":", lw=0.8)
        ax[0].annotate(text, (12, y), fontsize=7, va="bottom")
    ax[0].set_xlabel("c or c_min [N s/m]")
    ax[0].set_ylabel("most negative z2'' on the bump [m/s^2]")
    for road, style in (("C, Eq. 43", "-"), ("B, Eq. 43", "--")):
        ax[1].semilogx(sw["c_r"], sw[road], "o" + style, ms=3, label=f"linear damper, road {road}")
        if "npc_" + road in sw:
            ax[1].semilogx([max(x, 10.0) for x in C_MIN_SWEEP], sw["npc_" + road], "s" + style, ms=3,
                           label=f"NPC, ideal damper, road {road}")
    for y, text in ((FIG14[0], "paper, without"), (FIG14[1], "paper, NPC")):
        ax[1].axhspan(y - TOL14, y + TOL14, alpha=0.15, color="k")
        ax[1].axhline(y, color="k", ls=":", lw=0.8)
        ax[1].annotate(text, (12, y), fontsize=7, va="bottom")
    ax[1].set_xlabel("c or c_min [N s/m]")
    ax[1].set_ylabel("RMS z2'' on the random road [m/s^2]")
    fs = [f for f in freqs if f >= 8.0] if quick else list(freqs)
    if cm is not None:
        curves = [(f"NPC, ideal damper, c_min = {cm:.0f}", ideal(1, cm)),
                  (f"skyhook, ideal damper, c_min = {cm:.0f}", ideal(2, cm))]
        curves += [(f"linear {c13[0]:.0f} N s/m", linear(c13[0]))] if c13 else []
        for label, ctrl in curves:
            ax[2].loglog(fs, [run.gain(f, ctrl=ctrl) for f in fs], "o-", ms=3, label=label)
    ax[2].set_xlabel("frequency [Hz]")
    ax[2].set_ylabel("|z2''| / |q| [1/s^2]")
    for a in ax:
        a.grid(alpha=0.3, which="both")
        a.legend(fontsize=7)
    ax[0].set_title("Fig. 13 readings (band: the paper's sim-test difference)", fontsize=9)
    ax[1].set_title("Fig. 14 readings" + (" (--quick: 1 s of road)" if quick else ""), fontsize=9)
    ax[2].set_title(f"Fig. 9 on the ideal damper (c_max = {C_MAX:g}), 10 mm sine", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _cell(c, quick):
    return c.text + (QUICK_MARK if quick and c.quick else "")


def table(rows, quick):
    head = ["reading", "what it changes"] + [title for _, title in COLUMNS] + ["verdict"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for name, changes, cells, verdict, quick_row in rows:
        mark = QUICK_MARK if quick and (quick_row or any(c.quick and c.ok is not None for c in cells.values())) else ""
        name = name + (QUICK_MARK if quick and quick_row else "")
        lines.append("| " + " | ".join([name, changes] + [_cell(cells[k], quick) for k, _ in COLUMNS]
                                       + [verdict + mark]) + " |")
    return lines


def _by_name(rows, name):
    return next(r for r in rows if r[0] == name)


def section(rows, data, run, quick, figure_name):
    """Markdown of the section: rules, table, notes on the algebraic readings, figure, closing paragraph."""
    ident, c_cr = data["eq37_car"], data["c_cr"]
    intro = (
        "Each row is one reading of the paper's text, tested against every figure it touches; each figure column "
        "gives our number under that reading "
        "(the paper's value is in the header). Every number comes from the FMUs through cosim's master (Gauss-Seidel, "
        "1 ms, the default system), except rows 4 (the roots), 5, 6 and 7, which are algebra on the paper's printed "
        "equations, shown here. A number reproduces a figure when it is within the paper's own difference between "
        f"its simulation and its bench test (Sec. 6.2): {TOL13} m/s^2 for the Fig. 13 peaks, {TOL14} m/s^2 for the "
        "Fig. 14 RMS; Eq. 38 to the printed digits; Fig. 9 when NPC's gain is at least 10 % below skyhook's "
        "between 8 and 15 Hz (the figure shows a clear gap; its values are not printed); Fig. 7 within the paper's "
        "464 N between test and simulation at 3 A. Nothing is tuned: a free value is either fitted to one named "
        "figure, marked (fit) and not counted, and then checked on the others, or swept (the figure below). "
        "Verdict: consistent (every judged figure reproduced), partly (some), ruled out (none, or it contradicts "
        "the paper's stability). Fig. 13 is read as the most negative z2'', as the paper prints negative peaks. "
        f"Random-road rows: {run.rnd_sc.stop_time:g} s of road, RMS over t = {run.rnd_sc.t_metrics_from:g}-"
        f"{run.rnd_sc.stop_time:g} s, seed 1; the road of each row is named in it. "
        "**This is inference from numbers, not the authors' statement.**")
    if quick:
        intro += (f" Marked{QUICK_MARK}: depends on the --quick settings (a short random road, random-road fits "
                  "interpolated in a coarse sweep, a coarser Fig. 9 grid) and is not comparable with the full report.")
    m_lock = np.sqrt(ident["k_t"] / (ident["m_b"] + ident["m_w"]))
    notes = (
        f"Row 4: the monic quarter-car polynomial s^4 + c (1/m_b + 1/m_w) s^3 + ((k_s + k_t)/m_w + k_s/m_b) s^2 "
        f"+ c k_t/(m_b m_w) s + k_s k_t/(m_b m_w) equals Eq. 37 for m_b/m_w = {ident['m_b'] / ident['m_w']:.4f}, "
        f"k_t/m_w = {ident['k_t'] / ident['m_w']:.1f} 1/s^2, k_s/m_b = {ident['k_s'] / ident['m_b']:.3f} 1/s^2, "
        f"c/m_b = {ident['c'] / ident['m_b']:.1f} 1/s; with Table 1's m_b = {ident['m_b']:.0f} kg: m_w = "
        f"{ident['m_w']:.2f} kg (Table 1: 50), k_t = {ident['k_t']:.0f} N/m (1e5), k_s = {ident['k_s']:.0f} N/m "
        f"(15000), c = {ident['c']:.4g} N s/m ({ident['c'] / 16214:.0f} x the HESA's steepest slope). Only m_b comes "
        "from Table 1, and no other value of Table 1 fits with it. The damper is so stiff that it locks the "
        f"suspension: -26270 1/s is the relative motion, c (1/m_b + 1/m_w); the 21.32 rad/s pair is the whole car "
        f"bouncing on its tyre, sqrt(k_t / (m_b + m_w)) = {m_lock:.2f} rad/s (Table 1 would give "
        f"{np.sqrt(1e5 / 450):.2f} rad/s), nearly undamped because the locked suspension cannot dissipate; "
        "-0.0237 1/s = k_s / c is the spring creeping through the damper. "
        "Row 5: Eq. 19's coefficients give F_d in N for vd in m/s; every unit reading makes F_d a thousand times "
        f"(or a million times) harder, not softer, and misses Fig. 7 by orders of magnitude (in mm/s the quadratic "
        "turns negative: the damper would push). Critical damping of the body 2 sqrt(k_s m_b) = "
        f"{c_cr:.0f} N s/m. Row 6: with Eq. 1's sign the damper feeds the body with c vd: every root is mirrored "
        "into the right half plane, against Fig. 8 and Eq. 38. Row 7: cancelling the spring everywhere leaves "
        "the body without restoring force (a double root at 0) and the wheel undamped on its tyre.")
    pos = data["bump_positive_peaks"]
    if pos["npc_ideal_fit"] is not None:
        notes += (f" Fig. 13's positive peaks, not printed by the paper: {pos['npc_ideal_fit']:+.3g} m/s^2 for NPC on "
                  f"the ideal damper at the fitted c_min" + (f", {pos['linear_fit13']:+.3g} m/s^2 for the linear damper "
                                                             "fitted to Fig. 13" if pos["linear_fit13"] else "") +
                  "; a reader who takes the printed values as the largest magnitude should compare these too.")
    return [intro, ""] + table(rows, quick) + [
        "", notes, "", f"![Readings of the paper](figures/{figure_name})", "", closing(rows, data, run, quick)]


def closing(rows, data, run, quick):
    """The closing paragraph: the most consistent readings and what they imply."""
    cm, c13, ident = data["c_min_fit"], data["c13"], data["eq37_car"]
    c_comp, c_ext = data["slopes"]
    score = sorted(rows, key=lambda r: (-sum(c.ok is True for c in r[2].values()),
                                         sum(c.ok is False for c in r[2].values())))
    best, groups = [], set()
    for r in score:  # the best row of each reading (its number, or "Combined")
        group = r[0].split(".")[0].split(":")[0]
        if group not in groups and len(best) < 2:
            groups.add(group)
            best.append(f"'{r[0]}' ({sum(c.ok is True for c in r[2].values())} figures reproduced, "
                        f"{sum(c.ok is False for c in r[2].values())} missed)")
    text = ["**Closing.** Counting the figures each reading reproduces without being fitted to them, the two most "
            "consistent readings are " + " and ".join(best) + "."]
    if cm is not None:
        rb = run.rms("B, Eq. 43", ideal(1, cm))
        rc = run.rms("C, Eq. 43", ideal(1, cm))
        text.append(
            f"The paper's NPC results fit NPC acting on an ideal semi-active damper with a floor c_min = {cm:.0f} "
            f"N s/m: fitted to the Fig. 13 NPC peak alone, the same damper gives an RMS of {rb:.3f} m/s^2 on the "
            f"class B road of the abstract with Eq. 43 as printed (paper 0.543; {rc:.3f} on the text's class C), "
            f"and is {100 * (1 - data['fig9_ratio_ideal']):.0f} % below skyhook between 8 and 15 Hz, as Fig. 9 "
            "shows. The HESA of Eq. 19-20 cannot be that damper: at I = 0 it is already a "
            f"{c_comp:.0f} / {c_ext:.0f} N s/m damper below 0.05 m/s, {c_comp / data['c_cr']:.1f} times the body's "
            "critical damping, and a current only adds force, so NPC on it changes nothing (first row).")
    if c13:
        wb, h0 = run.rms("B, Eq. 43", linear(c13[0])), run.rms("B, Eq. 43", {})
        hard = [c for c in data["fits14"].get("B, Eq. 43", []) if c > c13[0]]
        t = (f"The 'without control' numbers fit no single passive damper: Fig. 13's -5.853 needs a linear "
             f"{c13[0]:.0f} N s/m, which gives {wb:.3f} m/s^2 on that road instead of 1.592.")
        if hard:
            between = c_ext <= hard[0] <= c_comp
            t += (f" There, 1.592 needs a linear {hard[0]:.0f} N s/m" +
                  (f", between the HESA's two low-speed slopes ({c_ext:.0f} and {c_comp:.0f})" if between else "") +
                  f", which peaks at {run.bump(linear(hard[0])):.2f} m/s^2 on the bump; the open-circuit HESA "
                  f"itself gives {h0:.3f} m/s^2 there and {run.bump({}):.2f} m/s^2 on the bump.")
        text.append(t + " The printed 34 % and 66 % gains therefore compare an idealised, soft semi-active damper "
                    "with passive baselines that differ between the two experiments: a soft one on the bump, one "
                    "about as hard as the HESA on the road.")
    text.append(
        "What the paper's model can produce: Fig. 7 (through its one fitted constant), a stable closed loop (Fig. 8, "
        "once the sign of Eq. 1 is corrected), and, only on an idealised damper, Fig. 13's NPC peak (to which c_min "
        "is fitted), Fig. 14's NPC RMS on the class B road and Fig. 9's ranking. What it cannot: any NPC gain with "
        "the HESA it characterises, both 'without control' numbers with one damper, and Eq. 37-38 with Table 1 "
        f"(they describe a car with a {ident['m_w']:.0f} kg wheel on a {ident['k_t'] / 1e3:.0f} kN/m tyre and a "
        "locked suspension). A HESA built to Eq. 19-20 should not be expected to show the paper's gains under NPC"
        + (f"; that needs a least damping near {cm:.0f} N s/m, {c_ext / cm:.0f} times softer than the HESA's open "
           "circuit in extension." if cm else "."))
    return " ".join(text)
