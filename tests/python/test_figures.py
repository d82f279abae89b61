"""The figures (issue 21, item 7) and one name per block (item 6), one test per reproducer:
legends on the data, ASCII units ("N*m", "[1]"), no --dpi, --ylim clipping data unsaid, the
slope the bound plot prints against the one the text quotes, reproduce_thesis.sh writing into
docs/figures, a figure whose script changed while it did not, and a block with three names
(adaptive_feedback_1 in the file, adaptive_feedback.0 in ablate, adaptive_feedback_11 in the
plot legend). The plotting scripts are run in this process (their figures caught at savefig),
so that what they draw can be read back: every text, every legend's place."""
import csv
import glob
import hashlib
import importlib.util
import json
import os
import re
import shutil
import subprocess
import sys

import h5py
import matplotlib
import numpy as np
import pytest

matplotlib.use("Agg")
import matplotlib.figure  # noqa: E402

from racsim.display import axis_label, column_label, unit_text  # noqa: E402
from conftest import RACSIM, SOURCE, racsim as cli, scenario  # noqa: E402

SCRIPTS = os.path.join(SOURCE, "scripts")
PLOT_SCRIPTS = ["plot_run.py", "plot_compare.py", "plot_sweep.py", "plot_ablation.py", "plot_analysis.py",
                "six_dof_ablation.py", "thesis_ensembles.py"]


def load_script(name):
    if SCRIPTS not in sys.path:
        sys.path.insert(0, SCRIPTS)
    spec = importlib.util.spec_from_file_location(name[:-3] + "_under_test", os.path.join(SCRIPTS, name))
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def draw(monkeypatch, script, argv):
    """Runs script.main(argv) here; returns the figures it saved (each rendered, for positions)."""
    saved = []
    real = matplotlib.figure.Figure.savefig

    def catch(fig, *a, **kw):
        saved.append(fig)
        return real(fig, *a, **kw)

    monkeypatch.setattr(matplotlib.figure.Figure, "savefig", catch)
    load_script(script).main(argv)
    assert saved, "%s saved no figure" % script
    return saved


def texts(fig):
    """Every text a reader sees: titles, axis labels, tick labels, legend entries, annotations."""
    out = [t.get_text() for t in fig.findobj(matplotlib.text.Text)]
    return [t for t in out if t]


def legend_labels(fig):
    return [t.get_text() for ax in fig.axes if ax.get_legend() for t in ax.get_legend().get_texts()] + \
        [t.get_text() for lg in fig.legends for t in lg.get_texts()]


def assert_legends_off_the_data(fig, what):
    """No legend overlaps the area of any axes (the data live inside the axes)."""
    fig.canvas.draw()
    r = fig.canvas.get_renderer()
    legends = [ax.get_legend() for ax in fig.axes if ax.get_legend()] + list(fig.legends)
    assert legends, what + ": no legend"
    for lg in legends:
        lb = lg.get_window_extent(r)
        for ax in fig.axes:
            if ax.get_label() == "<colorbar>":
                continue
            ab = ax.get_window_extent(r)
            overlap = min(lb.x1, ab.x1) - max(lb.x0, ab.x0) > 1 and min(lb.y1, ab.y1) - max(lb.y0, ab.y0) > 1
            assert not overlap, "%s: the legend %s sits on the axes %s" % (what, legend_text(lg), ax.get_ylabel())


def legend_text(lg):
    return [t.get_text() for t in lg.get_texts()][:3]


ASCII_UNITS = re.compile(r"N\*m|kg\*m|\*s|\^2|\^-1|\[1\]|\[s\]|\[rad\]|\[N")


def assert_display_units(fig, what):
    bad = [t for t in texts(fig) if ASCII_UNITS.search(t)]
    assert not bad, "%s: ASCII units in %s" % (what, bad)


# ---- the units helper ---------------------------------------------------------------------------

@pytest.mark.parametrize("udunits, shown", [
    ("N*m", "N·m"), ("rad/s^2", "rad/s²"), ("s-1", "s⁻¹"), ("s^-1", "s⁻¹"), ("kg*m^2", "kg·m²"),
    ("N*m*s/rad", "N·m·s/rad"), ("N m", "N·m"), ("m2", "m²"), ("us", "µs"), ("1", ""), ("", ""), (None, ""),
    ("rad", "rad"), ("N*m/rad^2", "N·m/rad²")])
def test_unit_text(udunits, shown):
    assert unit_text(udunits) == shown


def test_axis_label_of_a_pure_number():
    assert axis_label("ratio", "1") == "ratio (dimensionless)"
    assert axis_label("ratio", "1", dimensionless="omit") == "ratio"
    assert axis_label("u", "N*m") == "u (N·m)"
    assert column_label("x4+Be1 [N*m*s/rad]") == "x4+Be1 (N·m·s/rad)"
    assert column_label("x1") == "x1"


# ---- every plot script: --dpi; the run and compare plots: units and legends ----------------------

@pytest.mark.parametrize("script", PLOT_SCRIPTS)
def test_every_plot_script_takes_dpi(script):
    p = subprocess.run([sys.executable, os.path.join(SCRIPTS, script), "--help"], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    assert "--dpi" in p.stdout, script + " has no --dpi"


def png_size(path):
    with open(path, "rb") as f:
        head = f.read(24)
    return int.from_bytes(head[16:20], "big"), int.from_bytes(head[20:24], "big")


def test_dpi_sets_the_resolution(run_files, tmp_path):
    sizes = []
    for dpi in (50, 100):
        out = str(tmp_path / ("run%d.png" % dpi))
        subprocess.run([sys.executable, os.path.join(SCRIPTS, "plot_run.py"), run_files["ch4"], "-o", out,
                        "--dpi", str(dpi)], check=True, capture_output=True)
        sizes.append(png_size(out))
    assert abs(sizes[1][0] / sizes[0][0] - 2) < 0.05 and abs(sizes[1][1] / sizes[0][1] - 2) < 0.05, sizes


@pytest.mark.parametrize("kind", ["default", "ch4", "ch6", "puma", "str"])
def test_plot_run_legends_off_the_data_and_units_shown(run_files, tmp_path, monkeypatch, kind):
    fig, = draw(monkeypatch, "plot_run.py", [run_files[kind], "-o", str(tmp_path / "r.png"), "--deg"])
    assert_legends_off_the_data(fig, "plot_run " + kind)
    assert_display_units(fig, "plot_run " + kind)
    assert any("N·m" in t or "(N)" in t for t in texts(fig)), texts(fig)


def test_plot_compare_legend_off_the_data_and_units_shown(run_files, tmp_path, monkeypatch):
    fig, = draw(monkeypatch, "plot_compare.py", [run_files["ch4"] + ":a", run_files["ch4"] + ":b:--",
                                                 "--signal", "input/u", "-o", str(tmp_path / "c.png")])
    assert_legends_off_the_data(fig, "plot_compare")
    assert_display_units(fig, "plot_compare")
    assert "u1 (N·m)" in texts(fig)
    fig, = draw(monkeypatch, "plot_compare.py", [run_files["ch4"], "--signal", "controller/feedforward/x_bar",
                                                 "--norm", "-o", str(tmp_path / "n.png")])
    assert_display_units(fig, "plot_compare --norm")


def test_ylim_that_cuts_a_run_says_so(run_files, tmp_path, monkeypatch, capsys):
    """ch4_searched_xbar cut the σ-mod run below 10 with --ylim 10,30 and said nothing."""
    with h5py.File(run_files["ch4"], "r") as f:
        e = f["error/e"][()]
    hi = 0.5 * np.abs(e[:, 0]).max()  # joint 1's error leaves [-hi, hi]
    fig, = draw(monkeypatch, "plot_compare.py", [run_files["ch4"] + ":cut", "--ylim=%g,%g" % (-hi, hi),
                                                 "-o", str(tmp_path / "y.png")])
    assert any("leaves the axis at" in t for t in legend_labels(fig)), legend_labels(fig)
    assert "leaves --ylim" in capsys.readouterr().err
    fig, = draw(monkeypatch, "plot_compare.py", [run_files["ch4"] + ":kept", "--ylim=-10,10",
                                                 "-o", str(tmp_path / "k.png")])
    assert not any("leaves" in t for t in legend_labels(fig))


# ---- the bound plot's slope: the one its text quotes ---------------------------------------------

def write_bound_csv(path, xs, cs):
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["index", "controller.tasks.feedforward.period", "grid_units", "param", "param_units", "critical",
                    "bounded", "unbounded", "rising", "runs", "failed", "note"])
        for i, (x, c) in enumerate(zip(xs, cs)):
            w.writerow([i, x, "s", "controller.adaptation.P", "", c, 0.99 * c, 1.01 * c, 1, 11, 0, ""])


def test_bound_slope_over_the_fit_range(tmp_path, monkeypatch, capsys):
    """bound_P1_vs_ts printed "slope −0.04" (a fit over every point, the limit is not monotonic
    below 6 ms) beside a text that says −2.75 from 6 to 20 ms: --fit-range fits the stated range."""
    xs = [0.002, 0.004, 0.006, 0.01, 0.014, 0.02]
    cs = [15.0, 11.0] + [7.0 * x ** -3.0 * 1e-6 for x in xs[2:]]  # slope -3 exactly from 6 ms on
    path = str(tmp_path / "b.csv")
    write_bound_csv(path, xs, cs)
    fig, = draw(monkeypatch, "plot_sweep.py", ["--bound", path + ":law", "--loglog", "--fit-range", "0.006,0.02",
                                               "-o", str(tmp_path / "b.png")])
    assert "log-log slope -3.000 over 0.006–0.02 s" in capsys.readouterr().out
    assert legend_labels(fig) == ["law (slope −3.00 over 0.006–0.02 s)"]
    assert_legends_off_the_data(fig, "plot_sweep --bound")
    draw(monkeypatch, "plot_sweep.py", ["--bound", path + ":law", "--loglog", "-o", str(tmp_path / "c.png")])
    every = np.polyfit(np.log(xs), np.log(cs), 1)[0]
    assert "log-log slope %.3f (least squares)" % every in capsys.readouterr().out


def test_the_committed_bound_figure_fits_what_the_text_says():
    """docs/bounds.md quotes the slope make_figures.sh's plot computes (the same range)."""
    rows = list(csv.DictReader(open(os.path.join(SOURCE, "docs/bounds/P1_ts_ch4_present_P50.csv"))))
    x = np.array([float(r["controller.tasks.feedforward.period"]) for r in rows])
    c = np.array([float(r["critical"]) for r in rows])
    keep = x >= 0.006
    slope = np.polyfit(np.log(x[keep]), np.log(c[keep]), 1)[0]
    text = open(os.path.join(SOURCE, "docs/bounds.md")).read()
    assert ("**−%.2f**" % abs(slope)) in text, "docs/bounds.md does not quote the plotted slope %.2f" % slope
    make = open(os.path.join(SCRIPTS, "make_figures.sh")).read()
    assert "--fit-range 0.006,0.02 -o $figs/bound_P1_vs_ts.png" in make


# ---- reproduce_thesis.sh and reproduce_siso.sh leave docs/figures alone --------------------------

def tree_digest(folder):
    h = hashlib.sha256()
    for p in sorted(glob.glob(os.path.join(folder, "*.png"))):
        h.update(open(p, "rb").read())
    return h.hexdigest()


def test_reproduce_siso_writes_into_its_output_folder(tmp_path):
    before = tree_digest(os.path.join(SOURCE, "docs/figures"))
    p = subprocess.run([os.path.join(SCRIPTS, "reproduce_siso.sh"), str(tmp_path / "siso")], capture_output=True,
                       text=True, env=dict(os.environ, RACSIM=RACSIM))
    assert p.returncode == 0, p.stderr
    made = sorted(os.path.basename(f) for f in glob.glob(str(tmp_path / "siso" / "figures" / "*.png")))
    assert made == ["ch2_mrac_acceleration.png", "ch2_mrac_auxiliary.png", "ch2_mrac_errors.png", "ch2_str.png",
                    "ch2_str_lambda.png", "ch2_str_poles.png"]
    assert tree_digest(os.path.join(SOURCE, "docs/figures")) == before


def test_reproduce_thesis_draws_into_its_output_folder():
    """It rewrote five committed figures: every figure it draws goes to $figs, which is OUTDIR/figures
    unless --figures says otherwise (a full run takes 10 minutes: the script is read, not run)."""
    text = open(os.path.join(SCRIPTS, "reproduce_thesis.sh")).read()
    assert "figs=${figs:-$runs/figures}" in text
    assert "docs/figures" not in re.sub(r"#.*", "", text), "reproduce_thesis.sh names docs/figures outside comments"
    outputs = re.findall(r"-o\s+(\S+\.png)", text)
    assert outputs and all(o.startswith(("$figs/", '"$figs/')) for o in outputs), outputs


# ---- the manifest: a figure whose script changed while it did not --------------------------------

def copy_figure_tree(dst):
    """The files the manifest check reads: scripts/, python/racsim, scenarios/, docs/ (no build/)."""
    for d in ("scripts", "python/racsim", "scenarios", "docs"):
        shutil.copytree(os.path.join(SOURCE, d), os.path.join(dst, d),
                        ignore=shutil.ignore_patterns("__pycache__", "*.pyc"))


def manifest_check(root):
    return subprocess.run([sys.executable, os.path.join(root, "scripts", "figure_manifest.py"), "--check",
                           "--root", root], capture_output=True, text=True)


def test_manifest_names_the_stale_figure_and_its_command(tmp_path):
    root = str(tmp_path / "tree")
    copy_figure_tree(root)
    p = manifest_check(root)
    assert p.returncode == 0, "the committed figures are not current:\n" + p.stderr
    # A plotting script touched, the figures not redrawn: every figure it draws is named stale.
    with open(os.path.join(root, "scripts", "plot_ablation.py"), "a") as f:
        f.write("\n# touched\n")
    p = manifest_check(root)
    assert p.returncode == 1
    assert "docs/figures/ablate_ch4.png is stale: scripts/plot_ablation.py changed" in p.stderr, p.stderr
    assert "regenerate it with scripts/make_figures.sh design" in p.stderr
    assert "ablate_six_dof.png is stale" in p.stderr and "ch3_single_zero.png" not in p.stderr
    # Its data touched: the same.
    shutil.copy(os.path.join(SOURCE, "scripts", "plot_ablation.py"), os.path.join(root, "scripts", "plot_ablation.py"))
    assert manifest_check(root).returncode == 0
    with open(os.path.join(root, "docs", "bounds", "K1_ts_pd.csv"), "a") as f:
        f.write("\n")
    p = manifest_check(root)
    assert p.returncode == 1 and "bound_K1_vs_ts.png is stale: docs/bounds/K1_ts_pd.csv changed" in p.stderr
    # A PNG replaced by hand, or one the table does not know.
    shutil.copy(os.path.join(SOURCE, "docs", "bounds", "K1_ts_pd.csv"), os.path.join(root, "docs", "bounds"))
    shutil.copy(os.path.join(root, "docs/figures/ch2_str.png"), os.path.join(root, "docs/figures/ch2_str_poles.png"))
    shutil.copy(os.path.join(root, "docs/figures/ch2_str.png"), os.path.join(root, "docs/figures/extra.png"))
    p = manifest_check(root)
    assert "ch2_str_poles.png changed without scripts/make_figures.sh" in p.stderr
    assert "extra.png: not in scripts/figure_manifest.py's table" in p.stderr


# ---- one name per block: the run file, ablate's CSV and --json, the plots ------------------------

def test_block_names_agree_across_the_file_ablate_and_the_plots(tmp_path, monkeypatch):
    s = scenario("thesis/ch4_present_P50.yaml")
    sets = ["--set", "duration=1", "--set", "expect={}"]
    run = str(tmp_path / "run.h5")
    cli("run", s, *sets, "-q", "-o", run)
    with h5py.File(run, "r") as f:
        in_file = {k for k in f["input"].keys() if k.startswith("adaptive_feedback")}
    assert in_file == {"adaptive_feedback_1"}
    table = str(tmp_path / "ablate.csv")
    j = json.loads(cli("ablate", s, *sets, "--repeats", "1", "-j", "2", "--json", "-o", table))
    in_json = {b["name"] for b in j["blocks"] if b["name"].startswith("adaptive_feedback")}
    assert in_json == in_file
    assert "-adaptive_feedback_1" in [v["variant"] for v in j["single"]]
    rows = list(csv.DictReader(open(table)))
    assert "-adaptive_feedback_1" in [r["variant"] for r in rows]
    assert all(r["removed"].split(";") for r in rows)
    in_csv = {b for r in rows for b in r["removed"].split(";") if b.startswith("adaptive_feedback")}
    assert in_csv == in_file
    # The run plot's legend names the block as the file does, the joint apart.
    fig, = draw(monkeypatch, "plot_run.py", [run, "-o", str(tmp_path / "run.png")])
    labels = legend_labels(fig)
    assert "joint 1: adaptive_feedback_1" in labels and "joint 2: adaptive_feedback_1" in labels, labels
    assert not any("adaptive_feedback_11" in t or "adaptive_feedback.0" in t for t in labels)
    # The ablation plot's variants are the CSV's.
    fig, = draw(monkeypatch, "plot_ablation.py", [table, "-o", str(tmp_path / "a.png")])
    ticks = [t.get_text() for t in fig.axes[0].get_yticklabels()]
    assert "-adaptive_feedback_1" in ticks, ticks
    assert_legends_off_the_data(fig, "plot_ablation")
    # The timing never prints a number below its resolution: NaN (empty) unless resolved.
    for r in rows:
        if r["table"] != "full" and r["run_s_per_step"]:
            assert (r["saved_resolved"] == "1") == (r["saved_s_per_step_median"] != ""), r
            if r["saved_resolved"] == "1":
                assert abs(float(r["saved_s_per_step_median"])) > float(r["resolution_s_per_step"])
    for v in j["single"]:
        t = v["timing"]
        if t is None:  # a variant that diverged is not timed
            assert v["status"] == "diverged", v
            continue
        assert t["resolved"] == (t["saved_per_step"]["median"] is not None)
