"""The report: every file, non-blank figures, summary.json equal to the library's numbers, and the
HTML page loading in a headless browser with all its images."""
import json
import os
import shutil
import subprocess
import sys

import pytest

from nolds_sc import choose_embedding, lyap_kantz, lyap_rosenstein, read_series
from nolds_sc.cli import main
from tests.conftest import DATA

LORENZ = os.path.join(DATA, "lorenz.csv")
FIGURES = {"series.png", "delay.png", "dimension.png", "rosenstein.png", "kantz.png", "wolf.png",
           "lyapunov_spectrum.png", "power_spectrum.png", "section.png", "phase3d.png",
           "surrogates.png", "correlation_dimension.png", "chaos01.png", "recurrence.png"}


@pytest.fixture(scope="module")
def report_dir(tmp_path_factory):
    out = tmp_path_factory.mktemp("report") / "rep"
    assert main(["report", LORENZ, "--column", "x", "-o", str(out), "--quiet",
                 "--surrogates", "19"]) == 0
    return out


@pytest.mark.slow  # the whole report of 8,000 Lorenz samples (the fixture, 18 s)
def test_every_file_is_there(report_dir):
    assert set(os.listdir(report_dir)) == FIGURES | {"summary.json", "index.html"}


@pytest.mark.slow  # the whole report of 8,000 Lorenz samples (the fixture, 18 s)
def test_figures_are_not_blank(report_dir):
    import matplotlib.image as mpimg

    for name in FIGURES:
        img = mpimg.imread(report_dir / name)
        assert img.shape[0] > 200 and img.shape[1] > 200, name
        assert img[..., :3].std() > 0.05, f"{name} looks blank"


@pytest.mark.slow  # the whole report of 8,000 Lorenz samples (the fixture, 18 s)
def test_summary_matches_the_library(report_dir):
    s = json.loads((report_dir / "summary.json").read_text())
    ts = read_series(LORENZ, column="x")
    emb = choose_embedding(ts.data)
    assert (s["embedding"]["tau"], s["embedding"]["dim"], s["embedding"]["theiler"]) == (emb.tau, emb.dim, emb.theiler)
    kw = dict(dim=emb.dim, tau=emb.tau, theiler=emb.theiler, dt=ts.dt)
    assert s["exponents"]["rosenstein"]["exponent"] == lyap_rosenstein(ts.data, **kw).exponent
    assert s["exponents"]["kantz"]["exponent"] == lyap_kantz(ts.data, **kw).exponent
    assert s["surrogates"]["reject"] and s["surrogates"]["n"] == 19
    from nolds_sc.report import FIGURE_CAPTIONS

    assert sorted(s["figures"]) == sorted(FIGURES) and s["figures"][0] == "rosenstein.png"
    assert s["figures"] == [f for f in FIGURE_CAPTIONS if f in FIGURES]
    # the verdict is the default `nolds-sc lyap` answer: Lorenz x, 0.9056 (Sprott 2003) inside
    r = s["exponents"]["rosenstein"]
    assert s["verdict"].startswith(f"Largest Lyapunov exponent {r['exponent']:.4g} nats")
    assert r["ci95"][0] <= 0.9056 <= r["ci95"][1] and "positive" in s["verdict"]
    from nolds_sc.zero_one import chaos01
    from nolds_sc.corrdim import correlation_dimension
    from nolds_sc.report import RQA_MAX_SAMPLES
    from nolds_sc.recurrence import rqa

    cd = correlation_dimension(ts.data, tau=emb.tau, theiler=emb.theiler, dt=ts.dt)
    assert s["correlation_dimension"]["dimension"] == cd.dimension
    # Lorenz: 2.05 +- 0.01 (Grassberger & Procaccia 1983); the estimate's own interval holds it
    assert cd.ci95[0] <= 2.05 <= cd.ci95[1]
    assert s["chaos01"]["K"] == chaos01(ts.data, subsample="auto").K > 0.9
    r = rqa(ts.data[:RQA_MAX_SAMPLES], rate=0.01, dim=emb.dim, tau=emb.tau, theiler=emb.theiler)
    assert (s["rqa"]["RR"], s["rqa"]["DET"], s["rqa"]["Lmax"]) == (r.RR, r.DET, r.Lmax)


def _browser():
    for name in ("chromium", "chromium-browser", "google-chrome"):
        path = shutil.which(name)
        if path:
            return path
    return None


@pytest.mark.slow  # the whole report of 8,000 Lorenz samples (the fixture, 18 s)
@pytest.mark.skipif(_browser() is None, reason="no headless browser: install Debian's chromium "
                    "(apt-get install chromium) to run this test; .ci/run does")
def test_html_loads_in_a_headless_browser_with_all_images(report_dir, tmp_path):
    cmd = [_browser(), "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
           "--no-first-run", "--disable-background-networking", "--disable-component-update",
           "--disable-sync", f"--user-data-dir={tmp_path / 'profile'}", "--enable-logging=stderr",
           "--virtual-time-budget=10000", "--dump-dom", (report_dir / "index.html").as_uri()]
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert f'data-images-loaded="{len(FIGURES)}"' in proc.stdout
    assert "Uncaught" not in proc.stderr
    assert "Largest Lyapunov exponent" in proc.stdout


def test_report_bad_input(tmp_path, capsys):
    p = tmp_path / "e.csv"
    p.write_text("")
    assert main(["report", str(p), "-o", str(tmp_path / "out")]) == 2
    assert not (tmp_path / "out").exists()
    assert "empty" in capsys.readouterr().err


@pytest.mark.parametrize("kind", ["phase3d", "phase2d", "series", "spectrum", "section"])
def test_plot_command(tmp_path, kind):
    out = tmp_path / f"{kind}.png"
    assert main(["plot", LORENZ, "--column", "x", "--kind", kind, "-o", str(out)]) == 0
    assert out.read_bytes()[:4] == b"\x89PNG"


@pytest.mark.slow  # the whole report of 8,000 Lorenz samples (the fixture, 18 s)
def test_report_opens_with_the_verdict_and_the_main_figure_and_captions_say_what_they_show(report_dir):
    # issue #18: the figures came in alphabetical order with their file names as captions (the
    # main exponent figure 7th) and the page had no verdict
    from nolds_sc.report import FIGURE_CAPTIONS

    html = (report_dir / "index.html").read_text()
    s = json.loads((report_dir / "summary.json").read_text())
    first_h2 = html.index("<h2>")
    assert html.index(s["verdict"].split(" (")[0]) < first_h2
    assert html.index('src="rosenstein.png"') < first_h2
    for f in FIGURES:
        assert f"<figcaption>{FIGURE_CAPTIONS[f].split(';')[0]}" in html.replace("&#x27;", "'"), f


@pytest.mark.slow  # a whole report in a fresh Python process (8 s)
def test_the_library_leaves_the_callers_matplotlib_backend_alone(tmp_path):
    # issue #17: build_report and sim's plot_sweep switched a notebook's backend to Agg
    code = f"""
import matplotlib
matplotlib.use("svg")
from nolds_sc import datasets
from nolds_sc.io import TimeSeries
from nolds_sc.report import build_report
from sim.sweep import plot_sweep
x = datasets.lorenz(8000, random_state=0)[:, 0]
ts = TimeSeries(data=x, columns=("x",), dt=0.01, dt_source="given", time_column=None, t0=0.0,
                path="lorenz")
files, _ = build_report(ts, surrogates=0)
plot_sweep([dict(status="ok", omega0_rad_s=25.0, gt_exponent_nats_s=1.0, gt_converged=True)],
           {str(tmp_path / "sweep.png")!r})
print(matplotlib.get_backend(), len(files))
"""
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         env={k: v for k, v in os.environ.items() if k != "MPLBACKEND"})
    assert out.returncode == 0, out.stderr[-2000:]
    backend, n_files = out.stdout.split()
    assert backend == "svg" and int(n_files) > 5
    assert (tmp_path / "sweep.png").read_bytes()[:4] == b"\x89PNG"


def test_a_record_too_short_for_some_estimators_still_gets_its_report(tmp_path):
    # 3000 Lorenz samples: long enough for Rosenstein's and Kantz's curves at the automatic
    # embedding (their verdict: too few e-folding times for a number), too short for Wolf's and
    # the spectrum's minimum lengths; those two say why instead of failing the whole report
    from nolds_sc import datasets

    xyz = datasets.lorenz(3000, random_state=0)
    src = tmp_path / "short.csv"
    src.write_text("t,x\n" + "".join(f"{0.01 * i:.2f},{float(v)!r}\n" for i, v in enumerate(xyz[:, 0])))
    out = tmp_path / "rep"
    assert main(["report", str(src), "--column", "x", "-o", str(out), "--quiet",
                 "--surrogates", "19"]) == 0
    s = json.loads((out / "summary.json").read_text())
    assert "error" not in s["exponents"]["rosenstein"] and "error" not in s["exponents"]["kantz"]
    for entry in (s["exponents"]["wolf"], s["spectrum"]):
        assert "needs at least" in entry["error"]
    assert s["exponents"]["wolf"]["exponent"] is None
    files = set(os.listdir(out))
    assert "rosenstein.png" in files and not {"wolf.png", "lyapunov_spectrum.png"} & files
    assert "not computed" in (out / "index.html").read_text()


def test_summary_reports_each_exponent_as_the_cli_does():
    """summary.json's exponents are those `nolds-sc lyap` (default and --method) and
    `nolds-sc lyapspec` would report from the same estimates (`consensus.checked`): on the
    Hénon map every method's number stands; with Kantz's interval moved where it excludes
    Rosenstein's, both numbers are null with the contradiction first among their warnings,
    Rosenstein's divergence reads "contradicted", and the verdict (which reads the unchecked
    entries) says "not determined" too."""
    import dataclasses

    from nolds_sc import lyap_spectrum, lyap_wolf
    from nolds_sc.datasets import henon
    from nolds_sc.report import _cross_check_entries, _exponent_entry, _spectrum_entry, verdict

    x = henon(3000, random_state=0)[:, 0]
    kw = dict(dim=2, tau=1, dt=1.0)
    ros, kan, wol = lyap_rosenstein(x, **kw), lyap_kantz(x, **kw), lyap_wolf(x, **kw)
    spec = lyap_spectrum(x, **kw)

    def summary_of(kan):
        s = {"exponents": {n: _exponent_entry(r) for n, r in
                           (("rosenstein", ros), ("kantz", kan), ("wolf", wol))},
             "spectrum": _spectrum_entry(spec)}
        s["exponents"]["rosenstein"].update(divergence=ros.divergence, fit_range=ros.fit.fit_range)
        unchecked = (dict(s["exponents"]), s["spectrum"])
        _cross_check_entries(s, ros, kan, wol, spec)
        return s, verdict(*unchecked)

    s, said = summary_of(kan)
    assert s["exponents"]["rosenstein"]["exponent"] == ros.exponent
    assert s["exponents"]["rosenstein"]["fit_range"] == ros.fit.fit_range
    assert s["exponents"]["kantz"]["exponent"] == kan.exponent
    assert s["exponents"]["rosenstein"]["divergence"] == ros.divergence == "exponential"
    assert said.startswith("Largest Lyapunov exponent 0.")
    far = 3 * ros.ci95[1] + 1.0
    moved = dataclasses.replace(kan, exponent=far, ci95=(far - 0.01, far + 0.01))
    s, said = summary_of(moved)
    for name in ("rosenstein", "kantz"):
        e = s["exponents"][name]
        assert e["exponent"] is None and e["ci95"] == [None, None], name
        assert e["warnings"][0].startswith("not determined: the 95 % intervals"), name
    assert s["exponents"]["rosenstein"]["divergence"] == "contradicted"
    assert said.startswith("Largest Lyapunov exponent: not determined")
