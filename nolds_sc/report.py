"""One-command analysis report of a record.

build_report   run the whole analysis and return the figures, the summary and the HTML page

Stages: the embedding (mutual information, false nearest neighbours, Theiler window), the
largest exponent by Rosenstein, Kantz and Wolf with intervals, the Lyapunov spectrum with its
screen, a surrogate test (19 IAAFT surrogates, nonlinear prediction error), the correlation
dimension (Grassberger-Procaccia, dims 1-8), the 0-1 test for chaos (subsampled as it advises),
recurrence quantification (RR 1 %, the first RQA_MAX_SAMPLES samples), the power spectrum,
a Poincaré section (through the mean of the first delay coordinate, or stroboscopic by a phase
column or a period) and the phase portrait. Nothing is written here: the CLI writes the files
(whole or not at all). `progress(stage)` is called before each stage.
"""
from __future__ import annotations

import html
import io as _io
import json
import math
import warnings

import numpy as np

__all__ = ["build_report"]

STAGES = ("embedding", "rosenstein", "kantz", "wolf", "lyapunov spectrum", "surrogates",
          "correlation dimension", "0-1 test", "recurrence", "power spectrum", "section", "figures")

#: Samples of the record used for the surrogates and the recurrence plot (their cost grows
#: faster than the record; the first part of a stationary record shows the same).
SURROGATE_MAX_SAMPLES = 20_000
RQA_MAX_SAMPLES = 20_000


def _png(fig) -> bytes:
    import matplotlib.pyplot as plt

    buf = _io.BytesIO()
    fig.savefig(buf, format="png", dpi=100)
    plt.close(fig)
    return buf.getvalue()


def _fig(plotter, *args, **kwargs):
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7.5, 4.6), layout="constrained")
    plotter(*args, ax=ax, **kwargs)
    return _png(fig)


def _try(fn):
    """fn() or, when the record cannot give this measure (too short, constant, ...), the
    message: one measure that does not apply does not stop the report."""
    try:
        return fn()
    except ValueError as exc:
        return str(exc)


def _exponent_entry(r) -> dict:
    """summary.json's entry of one largest-exponent estimate, or of one the record cannot give
    (`r` the message): exponent null, the message as its warning and as `error`."""
    if isinstance(r, str):
        return {"exponent": None, "exponent_bits": None, "ci95": [None, None],
                "warnings": [f"not computed: {r}"], "error": r}
    return {"exponent": _num(r.exponent), "exponent_bits": _num(r.exponent_bits),
            "ci95": [_num(v) for v in r.ci95], "warnings": list(r.warnings)}


def _cross_check_entries(summary, ros, kan, wol, spec) -> None:
    """The largest-exponent and spectrum entries of summary.json as `nolds-sc lyap` (default
    and `--method kantz|wolf`) and `nolds-sc lyapspec` report them: null with the reason first
    among the warnings when the other estimates (Rosenstein, Kantz, the spectrum's lambda_1,
    all on the whole record) decline the number (`consensus.checked`; Rosenstein's is declined
    only when contradicted, as the default's is); the figures keep the unchecked curves."""
    from .consensus import checked, member_row

    given = {name: r for name, r in (("rosenstein", ros), ("kantz", kan), ("wolf", wol),
                                     ("spectrum", spec)) if not isinstance(r, str)}
    rows = [member_row(r, name=name) for name, r in given.items() if name != "wolf"]
    done = {name: checked(r, name=name, members=rows)[0] for name, r in given.items()}
    for name, res in done.items():
        if name == "spectrum":
            summary["spectrum"] = _spectrum_entry(res)
        else:  # Rosenstein's entry keeps its fit_range
            summary["exponents"][name] = {**summary["exponents"][name], **_exponent_entry(res)}
    summary["exponents"]["rosenstein"]["divergence"] = done["rosenstein"].divergence


def _spectrum_entry(spec) -> dict:
    """summary.json's entry of the Lyapunov spectrum, or of one the record cannot give (`spec`
    the message: no exponents, the message as `error` and as its warning)."""
    if isinstance(spec, str):
        return {"error": spec, "exponents": [], "ci95": [], "spurious": [], "zero": None,
                "kaplan_yorke": None, "kaplan_yorke_kind": "value", "warnings": [spec]}
    return {"exponents": [_num(v) for v in spec.exponents.tolist()],
            "ci95": [[_num(v) for v in c] for c in spec.ci95.tolist()],
            "spurious": spec.spurious.tolist(), "zero": spec.zero,
            "kaplan_yorke": _num(spec.kaplan_yorke), "kaplan_yorke_kind": spec.kaplan_yorke_kind,
            "warnings": list(spec.warnings)}


def _num(v):
    return None if v is None or (isinstance(v, float) and not math.isfinite(v)) else v


#: The report's figures in the order they are shown, each with what it shows. The first is the
#: main figure, shown beside the verdict.
FIGURE_CAPTIONS = {
    "rosenstein.png": "Rosenstein: median (or mean) ln distance of each point's nearest neighbour "
                      "pair against time; the slope of the fitted straight part is the exponent, "
                      "the dashed line the saturation level",
    "kantz.png": "Kantz: ln of the mean distance within epsilon-neighbourhoods against time, for "
                 "the representative radius",
    "wolf.png": "Wolf (the paper's method): the running estimate against evolution time",
    "lyapunov_spectrum.png": "Lyapunov spectrum from local linear maps, with 95 % intervals; grey: "
                             "not determined by the data",
    "phase3d.png": "Phase portrait in three delay coordinates",
    "series.png": "The record against time (section crossings marked when few)",
    "section.png": "Poincaré section in its own coordinates",
    "power_spectrum.png": "Power spectral density; the strongest peaks marked (filled: spectral "
                          "lines, open: broad bumps)",
    "surrogates.png": "Surrogate test: the nonlinear prediction error of the record against its "
                      "IAAFT surrogates",
    "correlation_dimension.png": "Correlation dimension: local slopes of ln C(r) against ln r, "
                                 "one curve per embedding dimension",
    "chaos01.png": "0-1 test for chaos: K for each random frequency",
    "recurrence.png": "Recurrence plot",
    "delay.png": "Delay choice: mutual information against the delay; the chosen tau",
    "dimension.png": "Dimension choice: false nearest neighbours against the embedding dimension",
}


def verdict(exponents, spectrum) -> str:
    """One sentence: what the record says about its largest exponent, as `nolds-sc lyap` decides
    it (Rosenstein's number unless Kantz's or the spectrum's interval excludes it,
    `consensus.contradiction`), in plain words. `exponents` and `spectrum` as in summary.json."""
    from .consensus import contradiction

    ros = exponents["rosenstein"]
    lam, (lo, hi) = ros["exponent"], ros["ci95"]
    if lam is None:
        why = ros["warnings"][0] if ros["warnings"] else ros.get("divergence", "")
        return f"Largest Lyapunov exponent: not determined from this record ({why})."
    members = [dict(name="rosenstein", dim=0, exponent=lam, ci95=(lo, hi), status=ros.get("divergence"))]
    kan = exponents.get("kantz")
    if kan and kan["exponent"] is not None and None not in kan["ci95"]:
        members.append(dict(name="kantz", dim=0, exponent=kan["exponent"], ci95=tuple(kan["ci95"])))
    if (spectrum and spectrum["spurious"] and not spectrum["spurious"][0]
            and spectrum["exponents"][0] is not None):
        members.append(dict(name="spectrum", dim=0, exponent=spectrum["exponents"][0],
                            ci95=tuple(spectrum["ci95"][0])))
    why = contradiction(members)
    if why:
        return f"Largest Lyapunov exponent: {why.split(' at this embedding')[0]}."
    sign = ("positive: nearby states separate exponentially, as in chaotic motion" if lo > 0 else
            "consistent with zero or negative: no evidence of exponential divergence")
    return (f"Largest Lyapunov exponent {lam:.4g} nats per time unit, 95 % interval [{lo:.4g}, "
            f"{hi:.4g}] (Rosenstein, checked against Kantz and the spectrum): {sign}.")


def build_report(ts, *, phase=None, period=None, surrogates: int = 19, progress=lambda s: None):
    """Analyse the TimeSeries `ts` (one column) and return (files, summary).

    `files` maps file names to bytes (PNG figures, summary.json, index.html); `summary` is the
    dict written as summary.json. `phase` (an angle series) or `period` choose a stroboscopic
    section; otherwise a plane section of the delay embedding is used. `surrogates` is the
    number of surrogates of the surrogate test (on the first SURROGATE_MAX_SAMPLES samples; 0
    skips the test). `progress` is called with the name of each stage as it begins
    ("embedding", "rosenstein", ...; by default nothing is done).
    """
    import matplotlib.pyplot as plt  # whatever the caller's backend: figures are closed here

    from . import plots
    from .kantz import lyap_kantz
    from .poincare import poincare_section, stroboscopic_section
    from .results import EstimateWarning
    from .rosenstein import lyap_rosenstein
    from .selection import choose_embedding
    from .spectrum import power_spectrum
    from .spectrum_lyap import lyap_spectrum
    from .surrogates import surrogate_test
    from .wolf import lyap_wolf

    x, dt = np.asarray(ts.data, float), ts.dt
    files, summary = {}, {"file": ts.path, "column": ts.columns[0], "n_samples": int(x.size),
                          "dt": dt, "dt_source": ts.dt_source, "notes": list(ts.notes)}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", EstimateWarning)
        progress("embedding")
        emb = choose_embedding(x)
        summary["embedding"] = emb.to_dict()
        kw = dict(dim=emb.dim, tau=emb.tau, theiler=emb.theiler, dt=dt)
        progress("rosenstein")
        ros = lyap_rosenstein(x, **kw)
        progress("kantz")
        kan = _try(lambda: lyap_kantz(x, **kw))
        progress("wolf")
        wol = _try(lambda: lyap_wolf(x, **kw))
        progress("lyapunov spectrum")
        spec = _try(lambda: lyap_spectrum(x, **kw))
        summary["spectrum"] = _spectrum_entry(spec)
        summary["exponents"] = {
            name: _exponent_entry(r) for name, r in (("rosenstein", ros), ("kantz", kan),
                                                    ("wolf", wol))}
        summary["exponents"]["rosenstein"]["divergence"] = ros.divergence
        summary["exponents"]["rosenstein"]["fit_range"] = ros.fit.fit_range
        # the verdict decides as `nolds-sc lyap` does, from the unchecked Kantz and spectrum
        unchecked = (dict(summary["exponents"]), summary["spectrum"])
        _cross_check_entries(summary, ros, kan, wol, spec)
        if surrogates:
            progress("surrogates")
            sur = _try(lambda: surrogate_test(x[:SURROGATE_MAX_SAMPLES], dim=emb.dim, tau=emb.tau,
                                              theiler=emb.theiler, n_surrogates=surrogates))
            summary["surrogates"] = (
                {"error": sur} if isinstance(sur, str) else
                {"n": sur.n, "statistic": sur.statistic, "p_value": sur.p_value,
                 "reject": sur.reject, "statistic_data": _num(sur.statistic_data),
                 "statistic_surrogates": sur.statistic_surrogates.tolist(),
                 "samples_used": int(min(x.size, SURROGATE_MAX_SAMPLES))})
        toolbox, toolbox_figures = _toolbox_stages(x, emb, dt, progress)
        summary.update(toolbox)
        progress("power spectrum")
        psd = power_spectrum(x, dt=dt)
        summary["power_spectrum"] = {"broadband": psd.broadband,
                                     "peaks": [{"frequency": q["frequency"], "power": q["power"],
                                                "line": q["line"]} for q in psd.peaks[:5]]}
        progress("section")
        from .embed import delay_embed

        # three delay coordinates: a plane through the first leaves a two-dimensional picture
        pts = np.asarray(delay_embed(x, dim=3, tau=emb.tau))
        if phase is not None or period is not None:
            t = ts.time[: pts.shape[0]]
            sec = stroboscopic_section(t, pts, phase=None if phase is None else phase[: pts.shape[0]],
                                       period=period)
        else:
            sec = poincare_section(pts, plane=(0, float(pts[:, 0].mean())), dt=dt, t0=ts.t0)
        summary["section"] = {"kind": sec.kind, "n_points": sec.n_points, "params": sec.params}
    progress("figures")
    files["series.png"] = _fig(plots.plot_series, ts.time, x, ylabel=ts.columns[0],
                               markers=sec.times[:200] if sec.n_points < 200 else None,
                               marker_label="section crossings")
    files["delay.png"] = _fig(plots.plot_delay, emb.delay, dt=dt) if emb.delay else None
    files["dimension.png"] = _fig(plots.plot_dimension, emb.dimension) if emb.dimension else None
    files["rosenstein.png"] = _fig(plots.plot_divergence, ros)
    # a measure the record is too short for has its message in summary.json and no figure
    for name, plotter, res in (("kantz.png", plots.plot_divergence, kan),
                               ("wolf.png", plots.plot_running, wol),
                               ("lyapunov_spectrum.png", plots.plot_spectrum_lyap, spec),
                               ("surrogates.png", plots.plot_surrogates,
                                sur if surrogates else None)):
        files[name] = None if res is None or isinstance(res, str) else _fig(plotter, res)
    files["power_spectrum.png"] = _fig(plots.plot_power_spectrum, psd)
    for name, (plotter, res) in toolbox_figures.items():
        files[name] = _fig(plotter, res)
    files["section.png"] = _fig(plots.plot_section, sec,
                                labels=("x(t)", f"x(t + {emb.tau} dt)", f"x(t + {2 * emb.tau} dt)"))
    ax = plots.plot_phase_portrait(x, dim=3, tau=emb.tau, title=f"Phase portrait (tau = {emb.tau})")
    files["phase3d.png"] = _png(ax.figure)
    plt.close("all")
    files = {k: v for k, v in files.items() if v is not None}
    summary["figures"] = ([f for f in FIGURE_CAPTIONS if f in files]
                          + sorted(f for f in files if f not in FIGURE_CAPTIONS))
    summary["verdict"] = verdict(*unchecked)
    files["summary.json"] = json.dumps(summary, indent=2, allow_nan=False).encode()
    files["index.html"] = _html(summary, [f for f in summary["figures"]]).encode()
    return files, summary


def _toolbox_stages(x, emb, dt, progress):
    """The correlation dimension, the 0-1 test and the recurrence quantification of the record:
    ({summary key: entry}, {figure name: (plotter, result)}). A measure the record cannot give
    has {"error": message} and no figure."""
    from .corrdim import correlation_dimension, plot_corrdim
    from .recurrence import plot_recurrence, rqa
    from .zero_one import chaos01, plot_chaos01

    summary, figures = {}, {}
    progress("correlation dimension")
    cd = _try(lambda: correlation_dimension(x, tau=emb.tau, theiler=emb.theiler, dt=dt))
    summary["correlation_dimension"] = (
        {"error": cd} if isinstance(cd, str) else
        {"dimension": _num(cd.dimension), "ci95": [_num(v) for v in cd.ci95],
         "saturated": bool(cd.saturated), "saturation_dim": cd.saturation_dim,
         "takens_dimension": _num(cd.takens_dimension), "reason": cd.reason,
         "warnings": list(cd.warnings)})
    progress("0-1 test")
    z1 = _try(lambda: chaos01(x, subsample="auto"))
    summary["chaos01"] = ({"error": z1} if isinstance(z1, str) else
                          {"K": _num(z1.K), "spread": [_num(v) for v in z1.spread],
                           "subsample": z1.subsample, "warnings": list(z1.warnings)})
    progress("recurrence")
    rq = _try(lambda: rqa(x[:RQA_MAX_SAMPLES], rate=0.01, dim=emb.dim, tau=emb.tau,
                          theiler=emb.theiler))
    summary["rqa"] = ({"error": rq} if isinstance(rq, str) else
                      {**{k: _num(getattr(rq, k)) for k in ("RR", "DET", "L", "Lmax", "ENTR",
                                                            "LAM", "TT")},
                       "radius": rq.radius, "samples_used": int(min(x.size, RQA_MAX_SAMPLES)),
                       "warnings": list(rq.warnings)})
    for name, plotter, res in (("correlation_dimension.png", plot_corrdim, cd),
                               ("chaos01.png", plot_chaos01, z1),
                               ("recurrence.png", plot_recurrence, rq)):
        if not isinstance(res, str):
            figures[name] = (plotter, res)
    return summary, figures


def _html(s, figures):
    e = html.escape
    ex = s["exponents"]

    def fmt(v, d=4):
        return "n/a" if v is None else f"{v:.{d}g}"

    rows = "".join(
        f"<tr><td>{e(m)}</td><td>{fmt(r['exponent'])}</td><td>[{fmt(r['ci95'][0])}, "
        f"{fmt(r['ci95'][1])}]</td><td>{fmt(r['exponent_bits'])}</td>"
        f"<td>{e('; '.join(r['warnings'])) or 'none'}</td></tr>" for m, r in ex.items())
    sp = s["spectrum"]
    from .spectrum_lyap import kaplan_yorke_text

    ky = sp["kaplan_yorke"]
    ky_text = kaplan_yorke_text(float("nan") if ky is None else ky, sp.get("kaplan_yorke_kind", "value"))
    spec_rows = "".join(
        f"<tr><td>&lambda;<sub>{i + 1}</sub></td><td>{fmt(v)}</td><td>[{fmt(c[0])}, {fmt(c[1])}]</td>"
        f"<td>{'spurious / not determined' if sp['spurious'][i] else ''}"
        f"{' zero exponent' if sp['zero'] == i else ''}</td></tr>"
        for i, (v, c) in enumerate(zip(sp["exponents"], sp["ci95"])))
    if "error" in sp:
        spec_rows = f"<tr><td colspan=4>not computed: {e(sp['error'])}</td></tr>"
    emb = s["embedding"]
    sur = s.get("surrogates")
    sur_text = ("not run" if sur is None else f"not computed: {e(sur['error'])}" if "error" in sur
                else f"{sur['n']} IAAFT surrogates, statistic {e(sur['statistic'])}: p = {sur['p_value']:.3g} "
                f"&rarr; linear-noise null {'<b>rejected</b>' if sur['reject'] else '<b>not rejected</b>'}")
    def measure(key, text):
        d = s.get(key)
        if d is None:
            return "not run"
        return f"not computed: {e(d['error'])}" if "error" in d else text(d)

    cd_text = measure("correlation_dimension", lambda d: (
        f"<b>{fmt(d['dimension'], 3)}</b> [{fmt(d['ci95'][0], 3)}, {fmt(d['ci95'][1], 3)}] "
        f"(saturates from dim {d['saturation_dim']}; Takens-Theiler {fmt(d['takens_dimension'], 3)})"
        if d["dimension"] is not None else f"not determined: {e(d['reason'] or '')}"))
    z1_text = measure("chaos01", lambda d: (
        f"K = <b>{fmt(d['K'], 3)}</b> (quartiles over the frequencies {fmt(d['spread'][0], 3)}, "
        f"{fmt(d['spread'][1], 3)}; every {d['subsample']}-th sample): "
        + ("near 1, as for chaos" if d["K"] is not None and d["K"] > 0.8 else
           "near 0, as for regular motion" if d["K"] is not None and d["K"] < 0.2 else
           "between 0 and 1: inconclusive")))
    rq_text = measure("rqa", lambda d: (
        f"RR {fmt(d['RR'], 3)}, DET {fmt(d['DET'], 3)}, L {fmt(d['L'], 3)}, Lmax {d['Lmax']}, "
        f"ENTR {fmt(d['ENTR'], 3)}, LAM {fmt(d['LAM'], 3)}, TT {fmt(d['TT'], 3)} "
        f"(radius {fmt(d['radius'], 3)}, first {d['samples_used']:,} samples)"))
    def fig(f):
        cap = FIGURE_CAPTIONS.get(f, f)
        return (f'<figure><img src="{e(f)}" alt="{e(cap)}"><figcaption>{e(cap)} '
                f'(<code>{e(f)}</code>)</figcaption></figure>')

    main_fig = fig(figures[0]) if figures else ""
    imgs = "".join(fig(f) for f in figures[1:])
    pb = s["power_spectrum"]["broadband"]
    return f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8">
<title>nolds-sc report: {e(s['column'])} in {e(s['file'])}</title>
<style>body{{font-family:sans-serif;max-width:1100px;margin:2em auto;padding:0 1em}}
table{{border-collapse:collapse;margin:1em 0}}td,th{{border:1px solid #ccc;padding:4px 8px;text-align:left}}
figure{{display:inline-block;margin:0.5em;vertical-align:top}}img{{max-width:520px;border:1px solid #ddd}}</style>
</head><body data-images-loaded="0">
<h1>Analysis of column <code>{e(s['column'])}</code> in <code>{e(s['file'])}</code></h1>
<p class="verdict"><b>{e(s.get('verdict', ''))}</b></p>
{main_fig}
<p>{s['n_samples']:,} samples, dt = {s['dt']:.6g} ({e(s['dt_source'])}).
Embedding: tau = {emb['tau']} samples, dim = {emb['dim']}, Theiler window = {emb['theiler']} samples
(chosen automatically: {e(', '.join(emb['auto'])) or 'none'}).</p>
<h2>Largest Lyapunov exponent (nats per time unit)</h2>
<table><tr><th>method</th><th>exponent</th><th>95 % interval</th><th>bits per time unit</th><th>warnings</th></tr>{rows}</table>
<p>Surrogate test: {sur_text}.</p>
<h2>Lyapunov spectrum</h2>
<table><tr><th></th><th>exponent</th><th>95 % interval</th><th></th></tr>{spec_rows}</table>
<p>Kaplan-Yorke dimension: {e(ky_text)}.</p>
<h2>Dimension, 0-1 test and recurrence</h2>
<p>Correlation dimension: {cd_text}.</p>
<p>0-1 test for chaos: {z1_text}.</p>
<p>Recurrence quantification: {rq_text}.</p>
<h2>Power spectrum</h2><p>Class: <b>{e(pb['class'])}</b>; {100 * pb['fraction_outside_lines']:.1f} % of the power outside spectral lines.</p>
<h2>More figures</h2>{imgs}
<script>
(function () {{
  var imgs = document.images, done = 0, ok = 0;
  function one() {{ done++; if (done === imgs.length) {{
    for (var i = 0; i < imgs.length; i++) if (imgs[i].naturalWidth > 0) ok++;
    document.body.setAttribute("data-images-loaded", String(ok)); }} }}
  for (var i = 0; i < imgs.length; i++) {{
    if (imgs[i].complete) one(); else {{ imgs[i].onload = one; imgs[i].onerror = one; }} }}
}})();
</script>
</body></html>
"""
