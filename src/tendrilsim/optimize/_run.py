"""The optimisation loop: Optuna's TPE or pymoo's NSGA-II/III asks, the sweep's Dask evaluates.

Each generation's designs (points of the unit cube, one coordinate per variable) become rows
exactly as a sampled sweep's (:meth:`tendrilsim.sweep.Design.row_at`), times every scene, and
run on the sweep's Dask cluster (:func:`tendrilsim.sweep._run.run_batch`, local processes by
default). A generation is stored as one Parquet chunk of the sweep storage when it has run, so
the folder reads as one table of every run.

Resuming is a replay: the algorithm is seeded and deterministic, so it is run again from the
start, and a generation whose chunk is stored is read back instead of evaluated (its stored
unit-cube points must be the ones asked, bit for bit, or the folder is refused). A run killed
at any moment (Ctrl-C, ``kill -9``) therefore continues to the same designs as one that was not.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from tendrilsim.errors import InputError
from tendrilsim.optimize._margins import (
    MISSING,
    NO_VALUE,
    OptimizeResult,
    design_rows,
    margins,
)
from tendrilsim.optimize._spec import OptimizeSpec, load_optimize
from tendrilsim.sweep._design import Row, unit_samples
from tendrilsim.sweep._run import Rows, result_columns, run_batch

__all__ = [
    "MISSING",
    "NO_VALUE",
    "OptimizeResult",
    "design_rows",
    "evaluate_generation",
    "margins",
    "run_optimize",
]

INSTALL_HINT = "pip install 'tendrilsim[optimize]'"

#: timings of the last :func:`run_optimize` (s): ``startup`` (cluster start and warm-up),
#: ``evaluate`` (generations run on the cluster, wall), ``optimizer`` (pymoo's ask and tell and
#: the margins), ``read`` (generations read back on resume), ``runs`` (run now), ``workers``
last_report: dict[str, float] = {}


def require_optimizer() -> None:
    """InputError naming the extra if Optuna, pymoo or the sweep engine is missing."""
    from tendrilsim.sweep._engine import require_engine

    require_engine()
    missing = []
    for mod in ("optuna", "pymoo"):
        try:
            __import__(mod)
        except ImportError:
            missing.append(mod)
    if missing:
        raise InputError(
            f"optimisation needs {', '.join(missing)}, which is not installed; install it with: "
            f"{INSTALL_HINT}"
        )


def _algorithm(spec: OptimizeSpec) -> Any:
    from pymoo.algorithms.moo.nsga2 import NSGA2
    from pymoo.algorithms.moo.nsga3 import NSGA3
    from pymoo.core.population import Population
    from pymoo.util.ref_dirs import get_reference_directions

    d = len(spec.design.axes)
    x0 = unit_samples(spec.initial, spec.population, d, spec.seed)
    sampling = Population.new("X", x0)
    if spec.algorithm == "nsga3":
        m = len(spec.objectives)
        parts = max(1, round(spec.population ** (1 / max(1, m - 1))) - 1) if m > 1 else 1
        ref = get_reference_directions("das-dennis", m, n_partitions=parts)
        return NSGA3(ref_dirs=ref, pop_size=spec.population, sampling=sampling)
    return NSGA2(pop_size=spec.population, sampling=sampling)


class Asker:
    """One generation at a time: ``ask()`` the designs (unit cube, (n, d)), ``tell(F, G)``.

    pymoo's NSGA-II / NSGA-III (``algorithm = "nsga2" | "nsga3"``), or Optuna's TPE sampler
    (``"tpe"``: a batch of ``population`` trials asked together per generation). Both seeded:
    the same results give the same next designs.
    """

    def __init__(self, spec: OptimizeSpec) -> None:
        self.spec = spec
        self.gen = 0

    @staticmethod
    def of(spec: OptimizeSpec) -> Asker:
        return _OptunaAsker(spec) if spec.algorithm == "tpe" else _PymooAsker(spec)

    def has_next(self) -> bool:
        return self.gen < self.spec.generations

    def ask(self) -> NDArray[np.float64]:
        raise NotImplementedError

    def tell(self, F: NDArray[np.float64], G: NDArray[np.float64]) -> None:
        raise NotImplementedError


class _PymooAsker(Asker):
    def __init__(self, spec: OptimizeSpec) -> None:
        super().__init__(spec)
        self.algo = _algorithm(spec)
        self.algo.setup(
            _problem(spec), termination=("n_gen", spec.generations), seed=spec.seed, verbose=False
        )
        self.pop: Any = None

    def has_next(self) -> bool:
        return bool(self.algo.has_next())

    def ask(self) -> NDArray[np.float64]:
        self.pop = self.algo.ask()
        return np.asarray(self.pop.get("X"), dtype=float)

    def tell(self, F: NDArray[np.float64], G: NDArray[np.float64]) -> None:
        self.pop.set("F", F, "G", G)
        self.algo.tell(infills=self.pop)
        self.gen += 1


class _OptunaAsker(Asker):
    def __init__(self, spec: OptimizeSpec) -> None:
        super().__init__(spec)
        try:
            import optuna
        except ImportError:
            raise InputError(
                "optimizer.algorithm = 'tpe' needs optuna, which is not installed; install it "
                f"with: {INSTALL_HINT}"
            ) from None
        import warnings

        optuna.logging.set_verbosity(optuna.logging.WARNING)
        with warnings.catch_warnings():  # multivariate TPE is marked experimental
            warnings.simplefilter("ignore")
            sampler = optuna.samplers.TPESampler(
                seed=spec.seed, n_startup_trials=spec.population, multivariate=True
            )
        self.study = optuna.create_study(
            directions=["minimize"] * len(spec.objectives), sampler=sampler
        )
        # the first population is the file's initial sampling, as for pymoo
        d = len(spec.design.axes)
        for x in unit_samples(spec.initial, spec.population, d, spec.seed):
            self.study.enqueue_trial({f"x{j}": float(v) for j, v in enumerate(x)})
        self.trials: list[Any] = []

    def ask(self) -> NDArray[np.float64]:
        d = len(self.spec.design.axes)
        self.trials = [self.study.ask() for _ in range(self.spec.population)]
        return np.array(
            [[t.suggest_float(f"x{j}", 0.0, 1.0) for j in range(d)] for t in self.trials],
            dtype=float,
        )

    def tell(self, F: NDArray[np.float64], G: NDArray[np.float64]) -> None:
        for t, f, g in zip(self.trials, F, G, strict=True):
            for j, gj in enumerate(g):
                t.set_constraint(f"g{j}", float(gj))
            vals = [float(x) for x in f]
            self.study.tell(t, vals if len(vals) > 1 else vals[0])
        self.gen += 1


def _problem(spec: OptimizeSpec) -> Any:
    from pymoo.core.problem import Problem

    d = len(spec.design.axes)
    return Problem(
        n_var=d, n_obj=len(spec.objectives), n_ieq_constr=len(spec.constraints) + 1,
        xl=np.zeros(d), xu=np.ones(d),
    )  # fmt: skip


#: columns only some versions' summaries report: column -> where the summary has it
OPTIONAL_COLUMNS = {"hold_force": "grasp.hold_force"}


def check_reported(spec: OptimizeSpec, runs: Any) -> None:
    """InputError if a constraint or objective reads a column that the runs' summaries do not
    report at all: a grasped run without a hold force means this version has none."""
    used = {c.column for c in spec.constraints} | {o.column for o in spec.objectives}
    for col, where in OPTIONAL_COLUMNS.items():
        if col not in used or col not in runs:
            continue
        grasped = runs[runs["outcome"] == "grasped"]
        if len(grasped) and grasped[col].isna().all():
            raise InputError(
                f"{spec.source}: {col}: the robot summary of this tendrilsim does not report "
                f"{where} (a grasped run has none), so it cannot be constrained or optimised; "
                "use torque_margin or payload_capacity for the hold instead"
            )


#: a task's work below this (s) is cheap: Dask's cost per task (about 13 ms, docs/sweeps.md)
#: and the imbalance of one task per thread are then the smaller evil
CHEAP_TASK = 0.5


def evaluate_generation(
    cl: Any, prepared: Any, rows: list[Row], threads: int, version: str, results: tuple[str, ...],
    run_time: float | None = None,
) -> dict[str, list[Any]]:  # fmt: skip
    """Run ``rows`` on the cluster; the result columns in the rows' order.

    Four tasks per worker thread (the workers finish together although runs differ in length),
    or one per thread where the last generation's runs took ``run_time`` (s, the mean) so
    little that four tasks would cost more in Dask's overhead than they save.
    """
    from distributed import wait

    tasks = 4 * threads
    if run_time is not None and run_time * len(rows) / tasks < CHEAP_TASK:
        tasks = threads
    per = max(1, math.ceil(len(rows) / tasks))
    futs = []
    for a in range(0, len(rows), per):
        chunk = rows[a : a + per]
        futs.append(
            cl.submit(
                run_batch, prepared, Rows([(r.index, r.overrides) for r in chunk]), version,
                pure=False,
            )
        )  # fmt: skip
    try:
        wait(futs)
        parts = [f.result() for f in futs]
    except BaseException:
        for f in futs:
            f.cancel()
        raise
    out: dict[str, list[Any]] = {c: [] for c in ("scenario", *results)}
    for p in parts:
        for c in out:
            out[c].extend(p[c])
    return out


def _schema(spec: OptimizeSpec) -> Any:
    import pyarrow as pa

    from tendrilsim.sweep._store import manifest_for, schema_for

    man = manifest_for(spec.store_sweep())
    base = schema_for(man)
    fields = [base.field(a.column) for a in spec.design.axes]
    if spec.scenes is not None:
        sman = manifest_for(spec.scenes)
        sbase = schema_for(sman)
        fields += [sbase.field(a.column) for a in spec.scenes.axes]
    fields += [pa.field(f"unit.{a.column}", pa.float64()) for a in spec.design.axes]
    fields += [base.field(c) for c in result_columns(spec.design.prepared)]
    fields += [
        pa.field("generation", pa.int64()), pa.field("design", pa.int64()),
        pa.field("scene_index", pa.int64()), pa.field("scenario", pa.int64()),
    ]  # fmt: skip
    return pa.schema(fields, metadata=base.metadata)


def _table(
    spec: OptimizeSpec,
    schema: Any,
    rows: list[Row],
    X: Any,
    res: dict[str, list[Any]],
    generation: int,
    first_design: int,
) -> Any:
    import pyarrow as pa

    k = spec.n_scenes
    cols: dict[str, list[Any]] = {name: [] for name in schema.names}
    for i, r in enumerate(rows):
        for c, v in r.columns.items():
            cols[c].append(v)
        for j, a in enumerate(spec.design.axes):
            cols[f"unit.{a.column}"].append(float(X[i // k, j]))
        cols["generation"].append(generation)
        cols["design"].append(first_design + i // k)
        cols["scene_index"].append(i % k)
    for c, vals in res.items():
        cols[c] = [None if (isinstance(v, float) and v != v) else v for v in vals]
    return pa.Table.from_pydict(cols, schema=schema)


def run_optimize(
    spec: OptimizeSpec | str | Path,
    out: str | Path | None = None,
    *,
    workers: int | None = None,
    scheduler: str | None = None,
    client: Any = None,
    progress: Callable[[int, int], None] | None = None,
    figures: bool = True,
    best: int = 5,
) -> OptimizeResult:
    """Search the design space of an optimisation file; return the runs, designs and front.

    Parameters
    ----------
    spec : OptimizeSpec or path
        An optimisation file (``docs/design.md``, Optimisation) or :func:`load_optimize`'s.
    out : path, optional
        The folder: every generation is stored there as a Parquet chunk of the sweep storage
        when it has run; running the same file into it again continues after a crash,
        ``kill -9`` or Ctrl-C to the same designs. Without it nothing is stored.
    workers, scheduler, client
        The Dask cluster, as for :func:`tendrilsim.sweep` (local processes by default).
    progress : callable, optional
        ``progress(runs_done, budget)`` after every generation.
    figures : bool
        Draw the figures into ``OUT/_figures`` (the front, objectives against variables,
        constraint margins).
    best : int
        How many of the best feasible designs to write as scenario files.

    Returns
    -------
    OptimizeResult

    Raises
    ------
    InputError
        Invalid file, folder or options (before any run).
    tendrilsim.sweep.SweepError
        The cluster failed (stored generations are kept).
    KeyboardInterrupt
        On Ctrl-C, after the cluster is closed (stored generations are kept).
    """
    from tendrilsim.sweep._engine import (
        SweepError,
        _close,
        _start,
        _warm,
        start_fork_server,
    )

    if workers is not None and not (isinstance(workers, int) and 1 <= workers <= 1024):
        raise InputError(f"--workers: must be a whole number in 1..1024, got {workers!r}")
    if workers is not None and (scheduler is not None or client is not None):
        raise InputError("--workers is for the local cluster; an existing cluster has its own")
    sp = spec if isinstance(spec, OptimizeSpec) else load_optimize(spec)
    if scheduler is None and client is None:
        start_fork_server()
    require_optimizer()
    import pandas as pd
    import pyarrow.parquet as pq

    from tendrilsim import __version__
    from tendrilsim.sweep._store import SweepStore

    store = SweepStore.open(out, sp.store_sweep()) if out is not None else None
    schema = _schema(sp)
    results = result_columns(sp.design.prepared)
    tables: list[Any] = []
    stored = {a: b for a, b in store.done_ranges()} if store is not None else {}
    algo = Asker.of(sp)
    cl = cluster = None
    threads = 1
    prepared = None
    own_client = client is None
    done = 0
    k = sp.n_scenes
    import time

    last_report.clear()
    rep = {"startup": 0.0, "evaluate": 0.0, "optimizer": 0.0, "read": 0.0, "runs": 0.0}
    mean_run: float | None = None
    try:
        gen = 0
        start = 0
        n_design = 0
        while algo.has_next():
            t0 = time.perf_counter()
            X = algo.ask()
            rows = design_rows(sp, X, start)
            stop = start + len(rows)
            table = None
            t1 = time.perf_counter()
            rep["optimizer"] += t1 - t0
            if store is not None and stored.get(start) == stop:
                path = store.root / f"part-{start:012d}-{stop:012d}.parquet"
                table = pq.read_table(path, schema=schema)
                got = np.column_stack(
                    [table.column(f"unit.{a.column}").to_numpy() for a in sp.design.axes]
                )[::k]
                if got.shape != X.shape or not np.array_equal(got, X):
                    raise InputError(
                        f"-o {store.root}: generation {gen} stored there is not the one this "
                        "file's optimiser asks for (another pymoo version, or the folder was "
                        "changed); start in a new folder"
                    )
                rep["read"] += time.perf_counter() - t1
            elif start in stored:
                raise InputError(f"-o {store.root}: chunk at run {start} does not match")  # type: ignore[union-attr]
            else:
                if cl is None:
                    cl, cluster, threads = _start(workers, scheduler, client)
                    _warm(cl, sp.design)
                    prepared = cl.scatter(sp.design.prepared, broadcast=True, hash=False)
                    rep["workers"] = float(threads)
                    rep["startup"] = time.perf_counter() - t1
                    t1 = time.perf_counter()
                try:
                    res = evaluate_generation(
                        cl, prepared, rows, threads, __version__, results, mean_run
                    )
                    times = [t for t in res["run_time"] if t == t]
                    mean_run = sum(times) / len(times) if times else None
                except (KeyboardInterrupt, InputError):
                    raise
                except Exception as exc:
                    raise SweepError(
                        f"generation {gen} failed on the cluster ({type(exc).__name__}: {exc});"
                        " the generations already stored are kept, run again to continue"
                    ) from exc
                if res["scenario"] != [r.index for r in rows]:  # pragma: no cover
                    raise SweepError(f"generation {gen}: the workers returned other rows")
                rep["evaluate"] += time.perf_counter() - t1
                rep["runs"] += len(rows)
                table = _table(sp, schema, rows, X, res, gen, n_design)
                if store is not None:
                    store.write_chunk(start, stop, table)
            tables.append(table)
            t2 = time.perf_counter()
            df = table.to_pandas()
            check_reported(sp, df)
            F, G = margins(sp, df)
            algo.tell(F, G)
            rep["optimizer"] += time.perf_counter() - t2
            done = stop
            if progress is not None:
                progress(done, sp.budget)
            start = stop
            n_design += len(X)
            gen += 1
    finally:
        last_report.update(rep)
        if cl is not None:
            _close(cl, cluster, own_client)
        if store is not None:
            store.close()
    import pyarrow as pa

    runs = pa.concat_tables(tables).to_pandas() if tables else schema.empty_table().to_pandas()
    assert isinstance(runs, pd.DataFrame)
    from tendrilsim.optimize._report import report

    return report(sp, runs, store.root if store is not None else None, figures, best)
