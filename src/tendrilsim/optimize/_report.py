"""What an optimisation leaves: the designs table, the Pareto front, the best feasible designs as
scenario files, the summary (the binding constraint when nothing is feasible) and figures.

Layout of ``OUT/`` (besides the sweep storage of every run, ``part-*.parquet``)::

    _optimize.json              the summary (what ``tendrilsim optimize`` prints)
    _designs.parquet            one row per design: variables, worst objectives and margins
    _front.parquet              the feasible designs no feasible design dominates
    _best/best-01.toml, ...     the best feasible designs as runnable scenario files
    _figures/front.png, objectives.png, margins.png
"""

from __future__ import annotations

import json
import math
import warnings
from pathlib import Path
from typing import Any

import numpy as np

from tendrilsim.optimize._margins import NO_VALUE, OptimizeResult, margins
from tendrilsim.optimize._spec import OptimizeSpec
from tendrilsim.sweep._design import Design
from tendrilsim.sweep._spec import set_path

__all__ = ["binding", "dump_toml", "report"]


def _designs(spec: OptimizeSpec, runs: Any) -> Any:
    """One row per design: variables, worst objective values, constrained values, margins."""
    import pandas as pd

    k = spec.n_scenes
    if len(runs) == 0:
        return pd.DataFrame()
    runs = runs.sort_values("scenario", kind="stable").reset_index(drop=True)
    F, G = margins(spec, runs)
    first = runs.iloc[::k].reset_index(drop=True)
    out = pd.DataFrame(
        {c: first[c] for c in ["design", "generation", *[a.column for a in spec.design.axes]]}
    )
    for j, o in enumerate(spec.objectives):
        v = np.where(F[:, j] >= NO_VALUE, np.nan, F[:, j])
        out[o.column] = v if o.sense == "minimize" else -v
    n = len(out)
    for j, c in enumerate(spec.constraints):
        if c.kind != "in":
            v = runs[c.column].to_numpy(dtype=float).reshape(n, k)
            with warnings.catch_warnings():  # a design without any value: NaN, said so
                warnings.simplefilter("ignore", RuntimeWarning)
                worst = np.nanmax(v, axis=1) if c.kind == "max" else np.nanmin(v, axis=1)
            if c.column not in out:
                out[c.column] = worst
        else:
            vals = runs[c.column].to_numpy(dtype=object).reshape(n, k)
            out[f"{c.column}.all"] = [",".join(sorted({str(x) for x in row})) for row in vals]
        out[f"margin.{j}"] = G[:, j]
    out["valid"] = G[:, -1] <= 0
    out["violation"] = np.clip(G, 0, None).sum(axis=1)
    out["feasible"] = out["violation"] <= 0
    errs = runs["error"].to_numpy(dtype=object).reshape(n, k)
    out["error"] = [next((e for e in row if isinstance(e, str)), None) for row in errs]
    return out


def _front(spec: OptimizeSpec, designs: Any) -> Any:
    from pymoo.util.nds.non_dominated_sorting import NonDominatedSorting

    feas = designs[designs["feasible"]] if len(designs) else designs
    if len(feas) == 0:
        return feas
    F = np.column_stack(
        [
            feas[o.column].to_numpy(float) * (1 if o.sense == "minimize" else -1)
            for o in spec.objectives
        ]
    )
    # one row per distinct design point (a design asked twice is one design)
    idx = NonDominatedSorting().do(F, only_non_dominated_front=True)
    front = feas.iloc[np.sort(idx)]
    keys = [a.column for a in spec.design.axes]
    front = front.drop_duplicates(subset=keys)
    return front.sort_values(
        spec.objectives[0].column, ascending=spec.objectives[0].sense == "minimize"
    )


def binding(spec: OptimizeSpec, designs: Any, runs: Any) -> dict[str, Any] | None:
    """The constraint that binds at the design nearest to feasible (the least total violation,
    among the valid designs if there is one), with by how much; None if a design is feasible."""
    if len(designs) == 0 or designs["feasible"].any():
        return None
    # the least total violation among the valid designs (an invalid one only if all are)
    order = designs.assign(_invalid=~designs["valid"].astype(bool))
    best = order.sort_values(["_invalid", "violation"], kind="stable").iloc[0]
    k = spec.n_scenes
    d = int(best["design"])
    rows = runs[runs["design"] == d]
    out: dict[str, Any] = {"design": d, "violated": []}
    for j, c in enumerate(spec.constraints):
        g = float(best[f"margin.{j}"])
        if g <= 0:
            continue
        item: dict[str, Any] = {"constraint": c.label, "margin": g}
        if c.kind == "in":
            item["values"] = sorted({str(v) for v in rows[c.column]})
        else:
            v = rows[c.column].to_numpy(float)
            if c.limit_column is not None:
                lim = rows[c.limit_column].to_numpy(float)
            else:
                lim = np.full(len(rows), float(c.limit))  # type: ignore[arg-type]
            miss = (v - lim) if c.kind == "max" else (lim - v)
            if np.isnan(miss).all():
                item["value"] = None
                item["by"] = None
                item["note"] = f"no run reported {c.column}"
            else:
                w = int(np.nanargmax(miss))
                item["value"] = float(v[w])
                item["limit"] = float(lim[w])
                item["by"] = float(miss[w])
                item["unit"] = c.unit
                if k > 1:
                    item["scene"] = int(rows["scene_index"].iloc[w])
        out["violated"].append(item)
    if not bool(best["valid"]):
        out["violated"].append(
            {
                "constraint": "every run valid, with a value of every objective",
                "margin": 1.0,
                "error": best.get("error"),
            }
        )
    out["violated"].sort(key=lambda it: -float(it["margin"]))
    out["binding"] = out["violated"][0]["constraint"] if out["violated"] else None
    return out


def _toml_value(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, float)):
        if isinstance(v, float) and not math.isfinite(v):
            return "nan" if v != v else ("inf" if v > 0 else "-inf")
        return repr(v)
    if isinstance(v, str):
        return json.dumps(v)
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    if isinstance(v, dict):
        return (
            "{" + ", ".join(f"{json.dumps(str(a))} = {_toml_value(b)}" for a, b in v.items()) + "}"
        )
    raise TypeError(f"cannot write {v!r} as TOML")


def dump_toml(data: dict[str, Any], header: str = "") -> str:
    """A scenario table as TOML text (tables, arrays of tables, strings, numbers, lists)."""
    lines = [f"# {h}" for h in header.splitlines()] if header else []

    def table(d: dict[str, Any], prefix: str) -> None:
        plain = {
            a: b for a, b in d.items()
            if not isinstance(b, dict)
            and not (isinstance(b, list) and b and all(isinstance(x, dict) for x in b))
        }  # fmt: skip
        if prefix and (plain or not d):
            lines.append("")
            lines.append(f"[{prefix}]")
        for a, b in plain.items():
            lines.append(f"{_key(a)} = {_toml_value(b)}")
        for a, b in d.items():
            if a in plain:
                continue
            name = f"{prefix}.{_key(a)}" if prefix else _key(a)
            if isinstance(b, dict):
                table(b, name)
            else:
                for item in b:
                    lines.append("")
                    lines.append(f"[[{name}]]")
                    sub = {x: y for x, y in item.items() if not isinstance(y, dict)}
                    for x, y in sub.items():
                        lines.append(f"{_key(x)} = {_toml_value(y)}")
                    for x, y in item.items():
                        if isinstance(y, dict):
                            table(y, f"{name}.{_key(x)}")

    table(data, "")
    return "\n".join(lines).lstrip("\n") + "\n"


def _key(k: Any) -> str:
    k = str(k)
    return k if k.replace("_", "").replace("-", "").isalnum() else json.dumps(k)


def scenario_of(spec: OptimizeSpec, unit: Any, scene: int | None = None) -> dict[str, Any]:
    """The base scenario (as written) with the design at unit-cube point ``unit`` applied (and
    scene ``scene``'s fields, if given)."""
    overrides = list(Design(spec.design).row_at(0, unit).overrides)
    if scene is not None and spec.scenes is not None:
        overrides += Design(spec.scenes).row(scene).overrides
    raw = spec.design.prepared
    for path, value in overrides:
        if path is not None:
            raw = set_path(raw, path, value)
    return raw


def _write(path: Path, data: bytes) -> None:
    from tendrilsim.sweep._store import _atomic_write

    _atomic_write(path, data)


def report(spec: OptimizeSpec, runs: Any, out: Path | None, figures: bool, best: int) -> Any:
    """Build the :class:`OptimizeResult`, and with ``out`` write the files."""
    from tendrilsim import __version__

    designs = _designs(spec, runs)
    front = _front(spec, designs) if len(designs) else designs
    bind = binding(spec, designs, runs) if len(designs) else None
    n_feas = int(designs["feasible"].sum()) if len(designs) else 0
    summary: dict[str, Any] = {
        "tendrilsim": __version__,
        "name": spec.name,
        "optimizer": spec.describe(),
        "kind": spec.kind,
        "runs": len(runs),
        "designs": len(designs),
        "distinct_designs": (
            len(designs.drop_duplicates(subset=[a.column for a in spec.design.axes]))
            if len(designs)
            else 0
        ),
        "feasible": n_feas,
        "front": len(front),
        "objectives": [o.label for o in spec.objectives],
        "constraints": [c.label for c in spec.constraints],
        "outcomes": (
            {str(k): int(v) for k, v in runs["outcome"].fillna("invalid").value_counts().items()}
            if len(runs)
            else {}
        ),
        "best": [],
        "binding": bind,
    }  # fmt: skip
    keys = [a.column for a in spec.design.axes]
    files: list[Path] = []
    chosen = front.head(best) if len(front) else front
    for _, r in chosen.iterrows():
        item = {c: _plain(r[c]) for c in ["design", *keys, *[o.column for o in spec.objectives]]}
        summary["best"].append(item)
    if bind is not None:  # nothing feasible: the design nearest to it, to study or rerun
        r = designs[designs["design"] == bind["design"]].iloc[0]
        bind["values"] = {c: _plain(r[c]) for c in [*keys, *[o.column for o in spec.objectives]]}
    if out is not None:
        import pyarrow as pa
        import pyarrow.parquet as pq

        for name, df in (("_designs.parquet", designs), ("_front.parquet", front)):
            tmp = out / f".{name}.tmp"
            pq.write_table(pa.Table.from_pandas(df, preserve_index=False), tmp)
            tmp.replace(out / name)
            files.append(out / name)
        bdir = out / "_best"
        bdir.mkdir(exist_ok=True)
        for old in [*bdir.glob("best-*.toml"), *bdir.glob("nearest*.toml")]:
            old.unlink()
        design_rows = runs.drop_duplicates("design").set_index("design")
        named = [(f"best-{i + 1:02d}", item) for i, item in enumerate(summary["best"])]
        if bind is not None:
            named.append(("nearest", {"design": bind["design"], **bind["values"]}))
        for stem, item in named:
            u = [
                float(design_rows.loc[item["design"], f"unit.{a.column}"]) for a in spec.design.axes
            ]
            vals = ", ".join(
                f"{c} = {item[c]:.6g}" if isinstance(item[c], float) else f"{c} = {item[c]}"
                for c in keys
            )
            objs = ", ".join(
                f"{o.column} = {_fmt(item[o.column])} {o.unit}".rstrip() for o in spec.objectives
            )
            what = "nearest to feasible (none is)" if stem == "nearest" else "a feasible design"
            header = (
                f"design {item['design']} of {spec.name!r}, {what} "
                f"(tendrilsim optimize {spec.source})\n{vals} (SI)\n{objs}"
                + (" (worst over the scenes)" if spec.n_scenes > 1 else "")
            )
            k = spec.n_scenes
            paths = []
            for sc in range(k) if spec.scenes is not None else [None]:
                raw = scenario_of(spec, u, sc)
                where = (
                    ""
                    if sc is None
                    else f"\nscene {sc} of {k}: "
                    + ", ".join(
                        f"{a.column} = {v}"
                        for a, v in zip(
                            spec.scenes.axes,  # type: ignore[union-attr]
                            Design(spec.scenes).row(sc).columns.values(),  # type: ignore[arg-type]
                            strict=True,
                        )
                    )
                )
                text = dump_toml(raw, header + where)
                suffix = "" if k == 1 else f"-scene-{sc:02d}"
                p = bdir / f"{stem}{suffix}.toml"
                _write(p, text.encode())
                files.append(p)
                paths.append(str(p))
            if stem == "nearest" and bind is not None:
                bind["scenario_file"] = paths[0] if len(paths) == 1 else paths
            else:
                item["scenario_file"] = paths[0] if len(paths) == 1 else paths
        _write(out / "_optimize.json", json.dumps(summary, indent=2, default=_plain).encode())
        files.append(out / "_optimize.json")
        if figures and len(designs):
            from tendrilsim.optimize._figures import save_figures

            files += save_figures(spec, designs, front, out / "_figures")
    return OptimizeResult(
        runs=runs, designs=designs, front=front, summary=summary, out=out, files=files
    )


def _fmt(v: Any) -> str:
    return f"{v:.6g}" if isinstance(v, float) else str(v)


def _plain(v: Any) -> Any:
    if isinstance(v, np.generic):
        v = v.item()
    if isinstance(v, float) and not math.isfinite(v):
        return None
    return v


def describe(summary: dict[str, Any]) -> list[str]:
    """The summary as lines for the terminal."""
    lines = [
        f"optimizer     {summary['optimizer']}",
        f"evaluated     {summary['runs']:,} runs, {summary['designs']:,} designs "
        f"({summary['distinct_designs']:,} distinct), {summary['feasible']:,} feasible",
    ]
    if summary.get("outcomes"):
        lines.append(
            "outcomes      " + ", ".join(f"{k} {v:,}" for k, v in summary["outcomes"].items())
        )
    if summary["front"]:
        lines.append(
            f"front         {summary['front']} designs ({'; '.join(summary['objectives'])})"
        )
        for b in summary["best"]:
            vals = ", ".join(
                f"{k} = {v:.4g}" if isinstance(v, float) else f"{k} = {v}"
                for k, v in b.items() if k not in ("design", "scenario_file")
            )  # fmt: skip
            lines.append(
                f"  design {b['design']}: {vals}"
                + (f"  -> {b['scenario_file']}" if "scenario_file" in b else "")
            )
    else:
        bind = summary.get("binding")
        lines.append("feasible      none")
        if bind:
            lines.append(
                f"binding       {bind['binding']} (at design {bind['design']}, the nearest "
                "to feasible)"
            )
            for it in bind["violated"]:
                if it.get("by") is not None:
                    lines.append(
                        f"  {it['constraint']}: {it['value']:.4g} against {it['limit']:.4g} "
                        f"{it.get('unit', '')}, by {it['by']:.4g} {it.get('unit', '')}".rstrip()
                    )
                elif "values" in it:
                    lines.append(f"  {it['constraint']}: got {', '.join(it['values'])}")
                else:
                    lines.append(f"  {it['constraint']}: {it.get('note') or it.get('error')}")
    return lines
