"""Plots of any signals over any time range, with their yellow and red limits drawn:
PNG (matplotlib) or HTML (plotly; one self-contained file, no network needed to view it).

    series = collect(StoreReader(path, start_ns, stop_ns), ["HkPropulsion.fuel_pct"])
    plot_signals(series, "fuel.png")            # or "fuel.html"
"""
import bisect
import math
from pathlib import Path

from pixelrig_msgs import database

from .decoding import Decoder
from .limits import limit_table


class PlotError(ValueError):
    pass


def resolve_signals(names):
    """[(frame_id, frame name, signal name, unit)] for 'Frame.signal' names."""
    db = database()
    out = []
    for n in names:
        if "." not in n:
            raise PlotError(f"'{n}': give signals as Frame.signal, e.g. HkPropulsion.fuel_pct")
        frame, signal = n.split(".", 1)
        try:
            m = db.get_message_by_name(frame)
        except KeyError:
            raise PlotError(f"'{n}': no frame {frame} in msgs/pixelrig.dbc") from None
        try:
            s = m.get_signal_by_name(signal)
        except KeyError:
            raise PlotError(f"'{n}': {frame} has no signal {signal} ({', '.join(x.name for x in m.signals)})") from None
        out.append((m.frame_id, m.name, s.name, s.unit or ""))
    return out


def collect(frames, names, progress=None, gaps=()):
    """{name: (t_ns list, value list, unit)} of the signals, from an iterable of StoredFrames.
    gaps: the store's Gaps (StoreReader.gaps()); where one ends between two samples of a
    signal a NaN goes between them, so the line breaks there instead of crossing the gap."""
    ends = sorted(g.end_ns for g in gaps)
    wanted = resolve_signals(names)
    by_id = {}
    for frame_id, frame, signal, unit in wanted:
        by_id.setdefault(frame_id, []).append((f"{frame}.{signal}", signal))
    series = {f"{f}.{s}": ([], [], u) for _, f, s, u in wanted}
    decoder = Decoder()
    for i, f in enumerate(frames):
        if progress and i % 50000 == 0:
            progress(i)
        targets = by_id.get(f.can_id)
        if not targets or f.flags & 0x0F:
            continue
        d = decoder.decode(f.can_id, f.data)
        if d.error:
            continue
        for key, signal in targets:
            t, v, _ = series[key]
            if t and ends and math.isfinite(v[-1]):
                k = bisect.bisect_left(ends, t[-1] + 1)
                if k < len(ends) and ends[k] <= f.t_ns:
                    t.append(ends[k])
                    v.append(math.nan)
            t.append(f.t_ns)
            v.append(d.values[signal])
    return series


def _limits_of(name):
    frame, signal = name.split(".", 1)
    m = database().get_message_by_name(frame)
    return limit_table().get((m.frame_id, signal))


def plot_signals(series, path, title="pixelrig ground", gaps=()):
    """gaps: shaded on every axis (and the lines break there: collect(gaps=...))."""
    path = Path(path)
    t0 = min((t[0] for t, _, _ in series.values() if t), default=None)
    if t0 is None:
        raise PlotError("no samples of these signals in the range")
    spans = [((t0 if g.start_ns is None else g.start_ns), g.end_ns) for g in gaps]
    if path.suffix.lower() == ".png":
        _png(series, t0, path, title, spans)
    elif path.suffix.lower() in (".html", ".htm"):
        _html(series, t0, path, title, spans)
    else:
        raise PlotError(f"{path}: give an output ending in .png or .html")
    return path


def _start_text(t0):
    import datetime
    return datetime.datetime.fromtimestamp(t0 / 1e9, datetime.timezone.utc).strftime("%Y-%m-%d %H:%M:%S.%f UTC")


def _png(series, t0, path, title, spans):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(len(series), 1, sharex=True, figsize=(10, 2.6 * len(series) + 0.8), squeeze=False)
    for ax, (name, (t, v, unit)) in zip(axes[:, 0], series.items()):
        ax.plot([(x - t0) / 1e9 for x in t], v, lw=1.0, marker="." if len(t) < 200 else None)
        ax.set_ylabel(f"{name}\n[{unit}]" if unit else name, fontsize=8)
        ax.grid(alpha=0.3)
        for a, b in spans:
            ax.axvspan((a - t0) / 1e9, (b - t0) / 1e9, color="grey", alpha=0.25, lw=0)
        lim = _limits_of(name)
        if lim:
            for value, colour, style in ((lim.yellow_low, "goldenrod", "--"), (lim.yellow_high, "goldenrod", "--"),
                                         (lim.red_low, "red", "-"), (lim.red_high, "red", "-")):
                if math.isfinite(value):
                    ax.axhline(value, color=colour, ls=style, lw=0.8)
    axes[-1, 0].set_xlabel(f"time [s] from {_start_text(t0)}")
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _html(series, t0, path, title, spans):
    import plotly.graph_objects as go
    from plotly.subplots import make_subplots
    fig = make_subplots(rows=len(series), cols=1, shared_xaxes=True, subplot_titles=list(series))
    for row, (name, (t, v, unit)) in enumerate(series.items(), start=1):
        fig.add_trace(go.Scatter(x=[(x - t0) / 1e9 for x in t], y=v, mode="lines", name=name), row=row, col=1)
        fig.update_yaxes(title_text=unit, row=row, col=1)
        for a, b in spans:
            fig.add_vrect(x0=(a - t0) / 1e9, x1=(b - t0) / 1e9, fillcolor="grey", opacity=0.25, line_width=0,
                          row=row, col=1)
        lim = _limits_of(name)
        if lim:
            for value, colour, dash in ((lim.yellow_low, "goldenrod", "dash"), (lim.yellow_high, "goldenrod", "dash"),
                                        (lim.red_low, "red", "solid"), (lim.red_high, "red", "solid")):
                if math.isfinite(value):
                    fig.add_hline(y=value, line_color=colour, line_dash=dash, line_width=1, row=row, col=1)
    fig.update_xaxes(title_text=f"time [s] from {_start_text(t0)}", row=len(series), col=1)
    fig.update_layout(title=title, height=260 * len(series) + 120, showlegend=False)
    fig.write_html(str(path), include_plotlyjs=True, full_html=True)
