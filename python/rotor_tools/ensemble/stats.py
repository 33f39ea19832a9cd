"""Distributions of an ensemble's rows (docs/ensembles.md, "Statistics"): per numeric column
n, mean, std, the 5/25/50/75/95 % quantiles, bootstrap 95 % confidence intervals of the mean
and of the median, the count of true for a flag (a column of 0/1 integers), the count of
positive values (e.g. the cases that whirled backward at all, whirl.backwardTime > 0), and how
the mean converges with n; per grid point when the ensemble has a grid; figures (histogram and
ECDF per quantity, convergence) and `compare`."""

from __future__ import annotations

import json
import math
import tomllib
from pathlib import Path

import numpy as np

from . import store

QUANTILES = (0.05, 0.25, 0.50, 0.75, 0.95)
RESAMPLES = 2000
SEED = 20240601  # the bootstrap's generator: the same store gives the same intervals
CONVERGENCE = (10, 20, 50, 100, 200, 500, 1000, 2000, 5000, 10000, 20000, 50000, 100000)


def load(directory):
    """(columns, ok rows sorted by case, failed rows) of a store, the fields parsed."""
    columns, rows = store.read(directory)
    rows.sort(key=lambda r: int(r["case"]))
    ok = [r for r in rows if not r.get("error")]
    failed = [r for r in rows if r.get("error")]
    return columns, ok, failed


def numeric_columns(columns, rows):
    """Columns other than case and error whose fields all parse as numbers: name -> (array,
    is_flag). A flag is a column of integers 0/1 only (Booleans are written as 0 or 1)."""
    out = {}
    for c in columns:
        if c in ("case", "error"):
            continue
        texts = [r[c] for r in rows]
        try:
            values = [store.parse_value(t) for t in texts]
        except ValueError:
            continue
        if not values or any(v is None for v in values):
            continue
        flag = all(t in ("0", "1") for t in texts)
        out[c] = (np.array(values, dtype=float), flag)
    return out


def bootstrap(x, statistic, resamples=RESAMPLES, seed=SEED, level=0.95):
    """Percentile bootstrap interval of statistic (np.mean or np.median along axis 1)."""
    x = np.asarray(x, dtype=float)
    if len(x) < 2:
        return (math.nan, math.nan)
    rng = np.random.default_rng(seed)
    values = []
    chunk = max(1, min(resamples, 2_000_000 // len(x)))
    done = 0
    while done < resamples:
        k = min(chunk, resamples - done)
        sample = x[rng.integers(0, len(x), size=(k, len(x)))]
        values.append(statistic(sample, axis=1))
        done += k
    values = np.concatenate(values)
    alpha = (1 - level) / 2
    low, high = np.quantile(values, [alpha, 1 - alpha])
    return (float(low), float(high))


def describe(x, flag=False):
    x = np.asarray(x, dtype=float)
    n = len(x)
    quantiles = np.quantile(x, QUANTILES) if n else [math.nan] * len(QUANTILES)
    out = {
        "n": n,
        "mean": float(np.mean(x)) if n else math.nan,
        "std": float(np.std(x, ddof=1)) if n > 1 else math.nan,
        "quantiles": {f"{int(q * 100)}%": float(v) for q, v in zip(QUANTILES, quantiles)},
        "mean_ci": bootstrap(x, np.mean),
        "median_ci": bootstrap(x, np.median),
    }
    out["positive"] = int(np.sum(x > 0))
    if flag:
        out["true"] = int(np.sum(x == 1))
    return out


def convergence(x):
    """[(n, mean of the first n cases, its bootstrap 95 % CI)] at n = 10, 20, 50, … and at N."""
    x = np.asarray(x, dtype=float)
    ns = [n for n in CONVERGENCE if n < len(x)] + [len(x)]
    return [(n, float(np.mean(x[:n])), bootstrap(x[:n], np.mean)) for n in ns if n > 0]


def grid_names(directory):
    """The grid's variables of a store's ensemble file (DIR/ensemble.toml), sorted by name."""
    path = Path(directory) / store.COPY
    if not path.is_file():
        return []
    return sorted(tomllib.loads(path.read_text(encoding="utf-8")).get("grid", {}))


def _columns(columns, ok, failed):
    result = {"cases": len(ok) + len(failed), "failed": len(failed), "columns": {}}
    for name, (x, flag) in numeric_columns(columns, ok).items():
        entry = describe(x, flag)
        entry["convergence"] = convergence(x)
        result["columns"][name] = entry
    return result


def summary(directory):
    """The statistics of a store as a dict (also written to DIR/stats.json by the CLI): over
    all cases, and with a grid per grid point under "points" (each {"point": {name: value
    text}, "cases", "failed", "columns"}), in the order of the cases. The pooled figures of a
    grid mix its points' distributions: the points' are the ones to read."""
    columns, ok, failed = load(directory)
    result = _columns(columns, ok, failed)
    names = grid_names(directory)
    if names:
        points = _by_point(names, sorted(ok + failed, key=lambda r: int(r["case"])))
        result["points"] = [
            {"point": dict(zip(names, key)),
             **_columns(columns, [r for r in rows if not r.get("error")],
                        [r for r in rows if r.get("error")])}
            for key, rows in points.items()]
    return result


def _by_point(names, rows):
    """The rows grouped by their grid point (the values of the grid's variables `names`), in
    the order the points first appear."""
    points = {}
    for row in rows:
        points.setdefault(tuple(row[n] for n in names), []).append(row)
    return points


def _g(v):
    return "nan" if v is None or (isinstance(v, float) and math.isnan(v)) else f"{v:.6g}"


def table(result) -> str:
    """The statistics as text: per grid point where the ensemble has a grid, else pooled."""
    lines = [f"{result['cases']} cases, {result['failed']} failed"]
    if "points" not in result:
        return "\n".join(lines + _table(result))
    for p in result["points"]:
        point = ", ".join(f"{k} = {v}" for k, v in p["point"].items())
        lines += ["", f"grid point {point}: {p['cases']} cases, {p['failed']} failed"] + _table(p)
    return "\n".join(lines)


def _table(result) -> list[str]:
    lines = []
    head = (f"{'quantity':<26}{'n':>6} {'mean':>12} {'mean 95% CI':>27} {'std':>11} "
            + " ".join(f"{q:>11}" for q in ("5%", "25%", "50%", "75%", "95%"))
            + f" {'median 95% CI':>27} {'true':>6} {'> 0':>6}")
    lines.append(head)
    for name, e in result["columns"].items():
        lo, hi = e["mean_ci"]
        mlo, mhi = e["median_ci"]
        q = e["quantiles"]
        lines.append(f"{name:<26}{e['n']:>6} {_g(e['mean']):>12} {'[' + _g(lo) + ', ' + _g(hi) + ']':>27} "
                     f"{_g(e['std']):>11} "
                     + " ".join(f"{_g(q[k]):>11}" for k in ("5%", "25%", "50%", "75%", "95%"))
                     + f" {'[' + _g(mlo) + ', ' + _g(mhi) + ']':>27} {e.get('true', ''):>6}"
                     + f" {e['positive']:>6}")
    lines.append("")
    lines.append("convergence of the mean (n: mean [95% CI])")
    for name, e in result["columns"].items():
        steps = ", ".join(f"{n}: {_g(m)} [{_g(lo)}, {_g(hi)}]" for n, m, (lo, hi) in e["convergence"])
        lines.append(f"  {name}: {steps}")
    return lines


def _ecdf(ax, x, label=None):
    xs = np.sort(x)
    ax.step(xs, np.arange(1, len(xs) + 1) / len(xs), where="post", label=label)


def _safe(name):
    return name.replace("/", "_").replace(" ", "_")


def _point_groups(directory, columns, ok):
    """[(label, numeric columns of the point's rows)] per grid point, [] without a grid."""
    names = grid_names(directory)
    if not names:
        return []
    return [(", ".join(f"{n} = {v}" for n, v in zip(names, key)), numeric_columns(columns, rs))
            for key, rs in _by_point(names, ok).items()]


def plots(directory, out=None) -> list[Path]:
    """Histogram + ECDF per quantity (one per grid point, overlaid, where the ensemble has a
    grid) and one convergence figure, PNGs in DIR/plots/."""
    from ..plotting import pyplot

    plt = pyplot()
    columns, ok, _ = load(directory)
    out = Path(out) if out else Path(directory) / "plots"
    out.mkdir(parents=True, exist_ok=True)
    written = []
    data = numeric_columns(columns, ok)
    groups = _point_groups(directory, columns, ok)
    for name, (x, _) in data.items():
        fig, (a, b) = plt.subplots(1, 2, figsize=(9, 3.5))
        if groups:
            # one histogram and one ECDF per grid point, the points' names in the legend
            for label, values in groups:
                values = values[name][0]
                a.hist(values, bins=min(50, max(5, int(math.sqrt(len(values))))), alpha=0.5,
                       label=label)
                _ecdf(b, values, label)
            b.legend(fontsize=7)
        else:
            a.hist(x, bins=min(50, max(5, int(math.sqrt(len(x))))))
            _ecdf(b, x)
        a.set_xlabel(name)
        a.set_ylabel("cases")
        b.set_xlabel(name)
        b.set_ylabel("fraction of cases ≤ x")
        fig.suptitle(f"{name} ({len(x)} cases{', per grid point' if groups else ''})")
        fig.tight_layout()
        path = out / f"{_safe(name)}.png"
        fig.savefig(path, dpi=90)
        plt.close(fig)
        written.append(path)
    if data:
        k = len(data)
        cols = min(3, k)
        rows = math.ceil(k / cols)
        fig, axes = plt.subplots(rows, cols, figsize=(4 * cols, 3 * rows), squeeze=False)
        for ax, (name, (x, _)) in zip(axes.flat, data.items()):
            conv = convergence(x)
            ns = [c[0] for c in conv]
            ax.plot(ns, [c[1] for c in conv], "o-")
            ax.fill_between(ns, [c[2][0] for c in conv], [c[2][1] for c in conv], alpha=0.3)
            ax.set_xscale("log")
            ax.set_title(name, fontsize=9)
            ax.set_xlabel("cases n")
        for ax in list(axes.flat)[k:]:
            ax.set_visible(False)
        fig.suptitle("running mean and its bootstrap 95 % CI")
        fig.tight_layout()
        path = out / "convergence.png"
        fig.savefig(path, dpi=90)
        plt.close(fig)
        written.append(path)
    return written


def compare(dir_a, dir_b):
    """{quantity: (entry of A, entry of B)} for the numeric columns both stores have."""
    a, b = summary(dir_a), summary(dir_b)
    common = [n for n in a["columns"] if n in b["columns"]]
    return a, b, {n: (a["columns"][n], b["columns"][n]) for n in common}


def compare_table(dir_a, dir_b) -> str:
    a, b, pairs = compare(dir_a, dir_b)
    lines = [f"A = {dir_a}: {a['cases']} cases, {a['failed']} failed",
             f"B = {dir_b}: {b['cases']} cases, {b['failed']} failed",
             f"{'quantity':<26} {'A mean [95% CI]':>40} {'A median':>12} "
             f"{'B mean [95% CI]':>40} {'B median':>12}"]
    for name, (ea, eb) in pairs.items():
        def cell(e):
            lo, hi = e["mean_ci"]
            return f"{_g(e['mean'])} [{_g(lo)}, {_g(hi)}]"
        lines.append(f"{name:<26} {cell(ea):>40} {_g(ea['quantiles']['50%']):>12} "
                     f"{cell(eb):>40} {_g(eb['quantiles']['50%']):>12}")
    return "\n".join(lines)


def compare_plots(dir_a, dir_b, out) -> list[Path]:
    """Overlaid ECDFs of A and B per common quantity, PNGs in `out`."""
    from ..plotting import pyplot

    plt = pyplot()
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    ca, oka, _ = load(dir_a)
    cb, okb, _ = load(dir_b)
    da, db = numeric_columns(ca, oka), numeric_columns(cb, okb)
    written = []
    for name in [n for n in da if n in db]:
        fig, ax = plt.subplots(figsize=(5, 3.5))
        _ecdf(ax, da[name][0], f"A ({len(da[name][0])})")
        _ecdf(ax, db[name][0], f"B ({len(db[name][0])})")
        ax.set_xlabel(name)
        ax.set_ylabel("fraction of cases ≤ x")
        ax.legend()
        fig.tight_layout()
        path = out / f"{_safe(name)}.png"
        fig.savefig(path, dpi=90)
        plt.close(fig)
        written.append(path)
    return written


def write_json(result, path):
    Path(path).write_text(json.dumps(result, indent=1), encoding="utf-8")


# RotorTwoBearings (docs/two-planes.md section 9): the drop's figures per case from the rows.
TIE = 1e-9  # s: first impacts closer than this are simultaneous (the event location is ~1e-12 s)


def two_plane_cases(directory):
    """Per case of a RotorTwoBearings drop store (default outputs): which bearing touched first
    ("A", "B", "both" within TIE, "none"), the first impact's time after run.fail and velocity,
    and from the final state each station's whirl (the sign of x v_y − y v_x of its orbit about
    the bearing centre, misalignment 0) and whether the two stations sit on the same side of the
    axis (cylindrical, u_A·u_B > 0) or opposite sides (conical). The whirl and shape are of the
    last instant: one sample per case, a distribution over the cases, not a time average."""
    columns, ok, failed = load(directory)
    copy = tomllib.loads((Path(directory) / store.COPY).read_text(encoding="utf-8"))
    fail = float(copy["run"]["fail"])
    base = copy.get("base", {})
    z = {k: float(base.get(f"bearing{k}.z", -0.12 if k == "A" else 0.12)) for k in "AB"}
    cases = []
    for r in ok:
        t = {k: (float(r[f"bearing{k}.impactTime"]) if int(r[f"bearing{k}.count"]) > 0 else None)
             for k in "AB"}
        if t["A"] is None and t["B"] is None:
            first = "none"
        elif t["B"] is None or (t["A"] is not None and t["B"] - t["A"] > TIE):
            first = "A"
        elif t["A"] is None or t["A"] - t["B"] > TIE:
            first = "B"
        else:
            first = "both"
        key = "A" if first in ("A", "both") else "B"
        s = {n: float(r[f"rotor.{n}"]) for n in ("x", "y", "vx", "vy", "betaX", "betaY", "wX", "wY")}
        u, whirl = {}, {}
        for k in "AB":
            ux, uy = s["x"] + z[k] * s["betaY"], s["y"] - z[k] * s["betaX"]
            vx, vy = s["vx"] + z[k] * s["wY"], s["vy"] - z[k] * s["wX"]
            u[k] = (ux, uy)
            whirl[k] = "forward" if ux * vy - uy * vx >= 0 else "backward"
        dot = u["A"][0] * u["B"][0] + u["A"][1] * u["B"][1]
        case = {"case": int(r["case"]), "first": first,
                "impact_time": (t[key] - fail) if first != "none" else None,
                "impact_velocity": float(r[f"bearing{key}.impactVelocity"]) if first != "none" else None,
                "shape": "cylindrical" if dot > 0 else "conical"}
        for k in "AB":
            case[f"Nmax{k}"] = float(r[f"bearing{k}.Nmax"])
            case[f"heat{k}"] = float(r[f"bearing{k}.energy.friction"])
            case[f"count{k}"] = int(r[f"bearing{k}.count"])
            case[f"whirl{k}"] = whirl[k]
        cases.append(case)
    return cases, len(failed)


def two_plane_summary(directory):
    """The statistics of two_plane_cases: counts of the first bearing, the whirl and the shape;
    describe() of the first impact's time and velocity and of each bearing's peak force, heat
    and onsets."""
    cases, failed = two_plane_cases(directory)
    count = lambda key: {v: sum(c[key] == v for c in cases) for v in sorted({c[key] for c in cases})}
    out = {"cases": len(cases), "failed": failed,
           "first": count("first"), "shape": count("shape"),
           "whirlA": count("whirlA"), "whirlB": count("whirlB")}
    touched = [c for c in cases if c["first"] != "none"]
    out["impact_time"] = describe([c["impact_time"] for c in touched])
    out["impact_velocity"] = describe([c["impact_velocity"] for c in touched])
    for name in ("NmaxA", "NmaxB", "heatA", "heatB", "countA", "countB"):
        out[name] = describe([c[name] for c in cases])
    return out
