#!/usr/bin/python3
"""Which script and data make each figure of docs/figures, and whether the figure is current.

    /usr/bin/python3 scripts/figure_manifest.py --check          # the ctest figures_are_current
    /usr/bin/python3 scripts/figure_manifest.py --write [GROUP]  # scripts/make_figures.sh, after drawing
    /usr/bin/python3 scripts/figure_manifest.py --list           # every figure: group and inputs

docs/figures/MANIFEST holds, for each figure, the sha256 of each of its inputs (the plotting
scripts, the shared helpers python/racsim/display.py and scripts/_racsim_path.py, the
scenarios or committed CSVs it is drawn from, the driver script) and of its PNG, as they were
when scripts/make_figures.sh last drew it. --check recomputes them: an input that changed
while the figure did not (or a PNG changed without make_figures.sh) fails, naming the figure,
the inputs that changed and the command that regenerates it. A PNG in docs/figures that is not
in the table below fails too (every figure must say how it is made).

The simulator's own code is not an input (a change of it that moves a thesis run is caught by
the thesis tests); the figures drawn from racsim runs list the scenarios they run.
"""
import argparse
import hashlib
import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
FIGURES = "docs/figures"
MANIFEST = os.path.join(FIGURES, "MANIFEST")
HELPERS = ["python/racsim/display.py", "scripts/_racsim_path.py"]
READ = ["python/racsim/_read.py"]  # racsim.read_run / read_sweep
COMPARE = ["scripts/plot_compare.py"] + HELPERS
RUN = ["scripts/plot_run.py"] + READ + HELPERS
SWEEP = ["scripts/plot_sweep.py"] + READ + HELPERS
ANALYSIS = ["scripts/plot_analysis.py"] + HELPERS
THESIS = ["scripts/reproduce_thesis.sh"]
SISO = ["scripts/reproduce_siso.sh"]
MAKE = ["scripts/make_figures.sh"]


def th(*names):
    return ["scenarios/thesis/%s.yaml" % n for n in names]


def _table():
    t = {}

    def fig(name, group, inputs):
        t[name + ".png"] = (group, sorted(set(inputs)))

    for x0 in ("zero", "true"):
        fig("ch3_single_" + x0, "thesis", THESIS + COMPARE + th("ch3_slotine_single_" + x0,
                                                               "ch3_two_norm_single_%s_unitgain" % x0))
        fig("ch3_single_%s_literal" % x0, "thesis", THESIS + COMPARE + th("ch3_slotine_single_" + x0,
                                                                         "ch3_two_norm_single_" + x0))
        fig("ch3_dual_" + x0, "thesis", THESIS + COMPARE + th("ch3_slotine_dual_" + x0, "ch3_slotine_dual_%s_P5" % x0))
        fig("ch3_dual_present_" + x0, "thesis", THESIS + COMPARE + th("ch3_slotine_dual_%s_P5" % x0,
                                                                     "ch3_two_norm_dual_%s_P5_rhofb" % x0))
    fig("ch4_thesis_gains_xbar", "thesis", THESIS + COMPARE + th("ch4_previous", "ch4_present"))
    fig("ch4_searched_xbar", "thesis", THESIS + COMPARE + th("ch4_previous_P50", "ch4_present_P50", "ch4_improved_abs",
                                                            "ch4_improved_pos"))
    fig("ch4_searched_errors", "thesis", THESIS + COMPARE + th("ch4_present_P50", "ch4_improved_abs"))
    fig("ch5_errors", "thesis", THESIS + COMPARE + th("ch5_pd", "ch5_present"))
    fig("ch5_noise_inputs", "thesis", THESIS + COMPARE + th("ch5_pd_noise", "ch5_present_noise"))
    fig("ch6_thesis_gains", "thesis", THESIS + COMPARE + th("ch6_case_a", "ch6_case_b"))
    fig("ch6_tuned_errors", "thesis", THESIS + COMPARE + th("ch6_case_a_tuned", "ch6_case_b_tuned"))
    for n in ("ch6_case_a_tuned", "ch6_case_b_tuned", "ch6_case_b_long"):
        fig(n, "thesis", THESIS + RUN + th(n))
    fig("ch6_long_xbar", "thesis", THESIS + COMPARE + th("ch6_case_b_long"))
    fig("map_ch6_Kcv_lambda", "thesis", THESIS + SWEEP + th("ch6_case_a_tuned"))
    fig("map_ch6_Kcv_lambda_saturated", "thesis", THESIS + SWEEP + th("ch6_case_a_tuned"))
    fig("thesis_ensembles", "thesis", THESIS + ["scripts/thesis_ensembles.py"] + HELPERS + th(
        "ch4_previous", "ch4_previous_P50", "ch4_present", "ch4_present_P50", "ch4_improved_abs", "ch4_improved_pos",
        "ch5_pd_noise", "ch5_present_noise", "ch6_case_a_tuned_noise", "ch6_case_b_tuned_noise"))
    for d in ("acceleration", "auxiliary"):
        fig("ch2_mrac_" + d, "siso", SISO + RUN + th("ch2_mrac_" + d))
    fig("ch2_mrac_errors", "siso", SISO + COMPARE + th("ch2_mrac_acceleration", "ch2_mrac_auxiliary"))
    fig("ch2_str", "siso", SISO + RUN + th("ch2_str"))
    fig("ch2_str_lambda", "siso", SISO + COMPARE + th("ch2_str"))
    fig("ch2_str_poles", "siso", SISO)  # drawn by the script itself, from the model's numbers
    fig("bound_P1_vs_ts", "bounds", MAKE + SWEEP + ["docs/bounds/P1_ts_ch4_present_P50.csv",
                                                     "docs/bounds/P1_ts_ch4_previous_P50.csv"])
    fig("bound_K1_vs_ts", "bounds", MAKE + SWEEP + ["docs/bounds/K1_ts_pd.csv"])
    fig("map_ch3_P_vs_ff_period", "bounds", MAKE + SWEEP + th("ch3_slotine_dual_zero_P5"))
    S = "docs/analysis/"
    fig("analysis_ch5_pd", "analysis", MAKE + ANALYSIS + [S + "pd_onset.csv", S + "pd_runaway.csv"])
    fig("analysis_ch4_P1_ts", "analysis", MAKE + ANALYSIS + [S + "ch4_P1_ts.csv", S + "ch4_P1_ts_no_events.csv",
                                                             "docs/bounds/P1_ts_ch4_present_P50.csv"])
    fig("analysis_flex_kc", "analysis", MAKE + ANALYSIS + [S + "flex_kc.csv"])
    for n in ("ch4", "six_dof"):
        fig("ablate_" + n, "design", MAKE + ["scripts/plot_ablation.py", "docs/design/ablate_%s.csv" % n] + HELPERS)
    fig("six_dof_ablation", "six_dof", MAKE + ["scripts/six_dof_ablation.py", "docs/six_dof/ablation.csv"] + HELPERS)
    fig("puma560_slotine_li", "six_dof", MAKE + RUN + ["scenarios/serial/puma560_slotine_li.yaml"])
    fig("atlas_1e5_map", "scale", MAKE + SWEEP + th("ch4_present_P50"))
    C = "scenarios/contact/"
    CONTACT = MAKE + ["scripts/plot_contact.py"]
    fig("contact_press_circle_stiffness", "contact", CONTACT + [
        C + "puma560_hybrid_press_circle%s.yaml" % v for v in ("", "_ke1e4", "_ke1e4_estimate", "_ke1e6", "_ke1e6_estimate")])
    fig("contact_press_circle_payload", "contact", CONTACT + [C + "puma560_hybrid_press_circle.yaml",
                                                              C + "puma560_hybrid_press_circle_payload.yaml"])
    fig("contact_two_link_press_line", "contact", CONTACT + [C + "two_link_press_line.yaml"])
    fig("contact_force_Ki_Ke", "contact", MAKE + ["scripts/plot_force_bounds.py", "docs/bounds/force_Ki_Ke_sensor.csv",
                                                  "docs/bounds/force_Kf_Ke_sensor.csv"]
        + HELPERS)
    fig("contact_ablation", "contact", MAKE + ["scripts/ablate_contact.py",
                                               "scenarios/contact/puma560_adaptive_hybrid_press.yaml"] + HELPERS)
    return t


TABLE = _table()


def sha256(path):
    h = hashlib.sha256()
    with open(os.path.join(ROOT, path), "rb") as f:
        for block in iter(lambda: f.read(1 << 16), b""):
            h.update(block)
    return h.hexdigest()


def command(group):
    return "scripts/make_figures.sh " + group


def read_manifest():
    """{figure: {"png": sha, path: sha, ...}} from docs/figures/MANIFEST (empty if none)."""
    out, cur = {}, None
    path = os.path.join(ROOT, MANIFEST)
    if not os.path.exists(path):
        return out
    with open(path) as f:
        for n, line in enumerate(f, 1):
            line = line.rstrip("\n")
            if not line or line.startswith("#"):
                continue
            if not line.startswith(" "):
                cur = line.rstrip(":")
                out[cur] = {}
                continue
            parts = line.split()
            if cur is None or len(parts) != 2:
                sys.exit("%s:%d: expected '  SHA256 PATH' under a figure's name" % (MANIFEST, n))
            out[cur][parts[1]] = parts[0]
    return out


def entry(name):
    group, inputs = TABLE[name]
    return {p: sha256(p) for p in inputs}, sha256(os.path.join(FIGURES, name))


def write(groups):
    old = read_manifest()
    lines = ["# docs/figures/MANIFEST: written by scripts/figure_manifest.py --write (scripts/make_figures.sh).",
             "# Per figure: the sha256 of its PNG, then of each input it was drawn from. Checked by the",
             "# ctest figures_are_current; regenerate a figure with the command scripts/figure_manifest.py",
             "# --list gives (scripts/make_figures.sh GROUP).", ""]
    for name in sorted(TABLE):
        group, _ = TABLE[name]
        if groups and group not in groups:
            if name not in old:
                continue  # not drawn yet: --check says so
            kept = old[name]  # not redrawn now: as recorded
        else:
            inputs, png = entry(name)
            kept = dict(inputs, **{FIGURES + "/" + name: png})
        lines.append(name + ":")
        lines += ["  %s %s" % (sha, path) for path, sha in sorted(kept.items())]
    with open(os.path.join(ROOT, MANIFEST) + ".tmp", "w") as f:
        f.write("\n".join(lines) + "\n")
    os.replace(os.path.join(ROOT, MANIFEST) + ".tmp", os.path.join(ROOT, MANIFEST))
    print("wrote", MANIFEST)


def check():
    recorded = read_manifest()
    problems = []
    on_disk = sorted(f for f in os.listdir(os.path.join(ROOT, FIGURES)) if f.endswith(".png"))
    for f in on_disk:
        if f not in TABLE:
            problems.append("%s/%s: not in scripts/figure_manifest.py's table: say how it is made" % (FIGURES, f))
    for name in sorted(TABLE):
        group, inputs = TABLE[name]
        png_path = FIGURES + "/" + name
        if not os.path.exists(os.path.join(ROOT, png_path)):
            problems.append("%s: missing; make it with %s" % (png_path, command(group)))
            continue
        rec = recorded.get(name)
        if rec is None:
            problems.append("%s: not in %s; regenerate it with %s" % (png_path, MANIFEST, command(group)))
            continue
        changed = [p for p in inputs if rec.get(p) != sha256(p)]
        if changed:
            problems.append("%s is stale: %s changed since it was drawn; regenerate it with %s"
                            % (png_path, ", ".join(changed), command(group)))
        elif rec.get(png_path) != sha256(png_path):
            problems.append("%s changed without scripts/make_figures.sh (the manifest records another PNG); "
                            "regenerate it with %s" % (png_path, command(group)))
    for p in problems:
        print("figure_manifest: " + p, file=sys.stderr)
    if not problems:
        print("figure_manifest: %d figures current" % len(TABLE))
    return 1 if problems else 0


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    g = ap.add_mutually_exclusive_group(required=True)
    g.add_argument("--check", action="store_true")
    g.add_argument("--write", nargs="*", metavar="GROUP", help="record the figures of these groups (default: all)")
    g.add_argument("--list", action="store_true")
    ap.add_argument("--root", help="the source tree (default: the one this script is in)")
    a = ap.parse_args()
    if a.root:
        global ROOT
        ROOT = os.path.abspath(a.root)
    if a.check:
        return check()
    if a.list:
        for name in sorted(TABLE):
            group, inputs = TABLE[name]
            print("%s  (%s)\n    %s" % (name, command(group), "\n    ".join(inputs)))
        return 0
    unknown = [x for x in a.write if x not in {g for g, _ in TABLE.values()}]
    if unknown:
        sys.exit("figure_manifest: unknown group %s" % ", ".join(unknown))
    write(set(a.write))
    return 0


if __name__ == "__main__":
    sys.exit(main())
