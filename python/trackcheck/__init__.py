"""trackcheck: vertical train–track–bridge dynamics of elevated railway tracks, checked
against design rules — from Python.

The package calls the same Rust library as the ``trackcheck`` command line: designs are read
and validated by the same code, ``check`` and ``compare`` build the same
``pipeline::Plan`` and run it through ``pipeline::run``, and ``Outcome.report(format)``
returns the bytes the CLI writes with ``--output FILE``.

>>> import trackcheck
>>> dbb = trackcheck.load("presets/dbb.yaml")
>>> soft = dbb.replace({"fastener.stiffness": "40 MN/m"})
>>> sol = trackcheck.solve(soft)
>>> sol.metrics["wheel.force.max"]["value"]          # N, SI
>>> t, forces = sol.series("wheel-force")             # as solve --out writes wheel-force.csv
>>> out = trackcheck.compare(["presets/dbb.yaml", "presets/rpfs.yaml", "presets/ssfs.yaml"])
>>> out.verdict, out.exit_status
>>> print(out.report("markdown").decode())

Studies over parameter grids, serially or on a Dask cluster: :mod:`trackcheck.study`.
See docs/python.md.
"""

from __future__ import annotations

import json
import os
import warnings as _warnings
from typing import Any, Iterable, Mapping, Optional, Sequence, Union

from . import _native
from ._native import InputError, SolveError, TrackcheckError

__all__ = [
    "Design",
    "Rules",
    "Solution",
    "Outcome",
    "Plan",
    "InputError",
    "SolveError",
    "TrackcheckError",
    "TrackcheckWarning",
    "load",
    "rules",
    "params",
    "solve",
    "check",
    "compare",
    "plan_check",
    "plan_compare",
    "run",
    "study",
    "__version__",
]

__version__ = _native.version()

PathLike = Union[str, "os.PathLike[str]"]


class TrackcheckWarning(UserWarning):
    """A warning of the input checks (a value outside its plausible range, …): the rendered
    diagnostic, as the CLI prints it on stderr."""


def _warn(rendered: Sequence[str]) -> None:
    for text in rendered:
        _warnings.warn(TrackcheckWarning(text), stacklevel=3)


class Design:
    """A validated design (``pipeline::PlannedDesign``): the design and the file it came from.

    Designs are immutable: :meth:`replace` returns a new design. They pickle as their validated
    data (JSON, every number exact), so a Dask worker needs no file and no path.
    """

    __slots__ = ("_d",)

    def __init__(self, native: "_native.Design"):
        self._d = native

    @property
    def name(self) -> str:
        """The design's name (``name:``, else the file's stem)."""
        return self._d.name

    @property
    def file(self) -> str:
        """The file it was read from (for YAML text: the name given to :func:`load`)."""
        return self._d.file

    @property
    def kind(self) -> str:
        """Track kind: ``direct-fixation``, ``floating-slab`` or ``sleeper``."""
        return self._d.kind

    def get(self, key: str) -> Optional[float]:
        """The SI value of a tunable parameter (``support.stiffness``, see :func:`params`), or
        None when the design has no such part."""
        return self._d.get(key)

    def replace(self, overrides: Mapping[str, Any]) -> "Design":
        """A copy with design values overridden, checked as ``tune --vary`` checks its range.

        ``overrides`` maps dotted design-file keys (``support.stiffness``,
        ``fastener.loss-factor``, ``train.speed``; :func:`params` lists them) to a number in SI
        units (``2e7`` N/m) or a quantity with its unit (``"20 MN/m"``, ``"100 km/h"``).
        The overrides are applied in order.

        Raises :class:`InputError` (code ``trackcheck::pipeline::override``, or the design
        file's code for a value it would reject, such as ``trackcheck::input::non_positive``).
        Values outside their plausible range warn (:class:`TrackcheckWarning`).
        """
        native, warns = self._d.replace([(str(k), v) for k, v in dict(overrides).items()])
        _warn(warns)
        return Design(native)

    def to_json(self) -> str:
        """The validated design as JSON (every number exact)."""
        return self._d.to_json()

    @staticmethod
    def from_json(text: str) -> "Design":
        """A design read back from :meth:`to_json`."""
        return Design(_native.Design.from_json(text))

    def __reduce__(self):
        return (Design.from_json, (self.to_json(),))

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Design) and self.to_json() == other.to_json()

    def __hash__(self) -> int:
        return hash(self.to_json())

    def __repr__(self) -> str:
        return f"<trackcheck.Design {self.name!r} ({self.kind}) from {self.file!r}>"


def _is_text(source: str) -> bool:
    return "\n" in source


def load(source: Union[PathLike, str], *, name: Optional[str] = None) -> Design:
    """Reads and validates a design: a path to a YAML file, or the YAML text itself.

    A ``str`` that contains a newline is YAML text, any other ``str`` or path-like is a file.
    For text, ``name`` names it in diagnostics (default ``"<text>.yaml"``) and is the design's
    name when the text has no ``name:``; ``extends:`` paths in text are relative to the current
    directory.

    Raises :class:`InputError` with every problem of the file (``.code``, ``.codes``,
    ``.text`` as the CLI renders them). Warnings are issued as :class:`TrackcheckWarning`.
    """
    if isinstance(source, Design):
        return source
    if isinstance(source, str) and _is_text(source):
        native, warns = _native.load_text(source, name or "<text>.yaml")
        _warn(warns)
        return Design(native)
    designs, warns = _native.load_paths([os.fspath(source)])
    _warn(warns)
    return Design(designs[0])


def _designs(items: Union[Design, PathLike, Iterable[Union[Design, PathLike]]]) -> list:
    """Designs from Design objects and paths (paths read together, so that every problem of
    every file is reported, as the CLI does)."""
    if isinstance(items, (Design, str, os.PathLike)):
        items = [items]
    items = list(items)
    paths = [os.fspath(x) for x in items if not isinstance(x, Design)]
    loaded = []
    if paths:
        natives, warns = _native.load_paths(paths)
        _warn(warns)
        loaded = [Design(n) for n in natives]
    it = iter(loaded)
    return [x if isinstance(x, Design) else next(it) for x in items]


def params() -> dict:
    """The parameters :meth:`Design.replace` and study grids can set: ``{key: SI unit}``."""
    return dict(_native.params())


class Rules:
    """Validated design rules (``rules::RuleSet``), with the files they came from."""

    __slots__ = ("_r",)

    def __init__(self, native: "_native.Rules"):
        self._r = native

    @property
    def ids(self) -> list:
        """Rule ids, file order."""
        return list(self._r.ids)

    @property
    def files(self) -> list:
        """The rule files, by display name."""
        return list(self._r.files)

    def __repr__(self) -> str:
        return f"<trackcheck.Rules {len(self.ids)} rules from {', '.join(self.files)}>"


def rules(paths: Union[None, PathLike, Sequence[PathLike]] = None) -> Rules:
    """Reads and validates rule files, in order (none: the built-in rules/metro-elevated.yaml).

    Raises :class:`InputError` with every problem of the files."""
    if isinstance(paths, Rules):
        return paths
    if paths is None:
        paths = []
    elif isinstance(paths, (str, os.PathLike)):
        paths = [paths]
    return Rules(_native.load_rules([os.fspath(p) for p in paths]))


def _metrics_dict(rows: list) -> dict:
    return {r["id"]: {k: v for k, v in r.items() if k != "id"} for r in rows}


class Solution:
    """One solved design.

    ``metrics``: every registered metric by id, each a dict with ``value`` (SI, or None when
    the design has no such part), ``unit`` (SI symbol), ``title``, ``where`` (text),
    ``location`` (``item``, ``position_m``, ``time_s``, ``band_hz``) and ``unavailable``.

    :meth:`series` gives every history and spectrum ``trackcheck solve --out DIR`` writes, as
    numpy arrays (the CSV holds the same numbers to six significant figures).
    """

    __slots__ = ("_s", "_tables", "metrics", "design")

    def __init__(self, native: "_native.Solution", design: Design):
        self._s = native
        self._tables = {f: (h, c) for f, h, c in native.tables()}
        self.metrics: dict = _metrics_dict(native.metrics())
        self.design = design

    @property
    def speed(self) -> float:
        """Train speed, m/s."""
        return self._s.speed

    @property
    def span(self) -> float:
        """Cell (span) length, m."""
        return self._s.span

    def series_names(self) -> list:
        """The tables, named as the files of ``solve --out`` without ``.csv``
        (``wheel-force``, ``passage``, ``passage-spectrum``, ``fastener-envelope``, …)."""
        return [f[: -len(".csv")] for f in self._tables]

    def _table(self, name: str):
        key = name if name.endswith(".csv") else name + ".csv"
        if key not in self._tables:
            raise KeyError(
                f"no series {name!r}; series: {', '.join(self.series_names())}"
            )
        return self._tables[key]

    def columns(self, name: str) -> list:
        """The column names of series ``name`` (the CSV header without the abscissa)."""
        return list(self._table(name)[0][1:])

    def abscissa(self, name: str) -> str:
        """The abscissa of series ``name``: ``time (s)``, ``frequency (Hz)`` or
        ``position (m)``."""
        return self._table(name)[0][0]

    def series(self, name: str, column: Union[None, int, str] = None):
        """``(x, values)`` of series ``name`` as numpy arrays: ``x`` the time (s), frequency
        (Hz) or position (m) column, ``values`` shape ``(len(x), columns)``, one column per
        series in the order of :meth:`columns` (SI units in each column name). With
        ``column`` (an index or a column name) ``values`` is that one column."""
        import numpy as np

        header, cols = self._table(name)
        x = np.asarray(cols[0], dtype=float)
        values = np.asarray(cols[1:], dtype=float).T.reshape(len(x), len(cols) - 1)
        if column is None:
            return x, values
        if isinstance(column, str):
            try:
                column = header[1:].index(column)
            except ValueError:
                raise KeyError(
                    f"no column {column!r} in {name}; columns: {', '.join(header[1:])}"
                ) from None
        return x, values[:, column]

    def summary(self, format: str = "table") -> bytes:
        """The summary ``trackcheck solve`` prints (every metric's maximum and the solver's
        settings), in ``format``."""
        return self._s.summary(format)

    def __repr__(self) -> str:
        return f"<trackcheck.Solution of {self.design.name!r} at {self.speed * 3.6:g} km/h>"


def solve(
    design: Union[Design, PathLike],
    *,
    threads: Optional[int] = None,
    max_memory: Optional[int] = None,
) -> Solution:
    """Solves one design with the periodic method, as ``trackcheck solve`` does (the design's
    own irregularity; the first realisation of a spectrum). The GIL is released during the
    solve. ``threads``: threads of the frequency sweep (default: every core); ``max_memory``:
    the memory limit in bytes (default: the CLI's).

    Raises :class:`InputError` when the design's estimated memory exceeds the limit,
    :class:`SolveError` when the solve fails."""
    design = load(design)
    native = _native.solve(design._d, threads, max_memory)
    return Solution(native, design)


_VERDICT_ORDER = {"pass": 0, "pass-with-warnings": 1, "fail": 2}


class Outcome:
    """Everything a ``check`` or ``compare`` produced.

    - ``verdict``: ``"pass"``, ``"pass-with-warnings"`` or ``"fail"``: the worst verdict of
      the judged designs (the candidates; the reference too under ``judge_baseline``);
    - ``verdicts``: every design's verdict by name;
    - ``exit_status``: the CLI's exit status (0 pass, 1 fail);
    - ``findings``: one dict per rule and design, as in the CLI's JSON report;
    - :meth:`report`: the report in any CLI format, the same bytes as the CLI;
    - :meth:`to_pandas`: the findings as a DataFrame.
    """

    __slots__ = ("_o", "_json", "plan")

    def __init__(self, native: "_native.Outcome", plan: "Plan"):
        self._o = native
        self._json = None
        self.plan = plan

    def _report_json(self) -> dict:
        if self._json is None:
            self._json = json.loads(self._o.report("json"))
        return self._json

    @property
    def exit_status(self) -> int:
        """0 when every judged design passes its deny rules, else 1 (as the CLI exits)."""
        return self._o.exit_status

    @property
    def verdicts(self) -> dict:
        """Every design's verdict (``pass``, ``pass-with-warnings``, ``fail``) by name."""
        return {d["name"]: d["verdict"] for d in self._report_json()["designs"]}

    @property
    def verdict(self) -> str:
        """The worst verdict of the judged designs."""
        judged = [d["verdict"] for d in self._report_json()["designs"] if d["judged"]]
        return max(judged, key=_VERDICT_ORDER.__getitem__) if judged else "pass"

    @property
    def findings(self) -> list:
        """Findings by rule (file order), then design (ranked order, the reference last):
        dicts as in the CLI's JSON report (``rule``, ``design``, ``status``, ``measured``,
        ``limit``, ``utilisation``, ``margin``, ``location``, ``message``, …)."""
        return self._report_json()["findings"]

    @property
    def summary(self) -> str:
        """The report's summary line."""
        return self._o.summary

    @property
    def metrics(self) -> dict:
        """Every design's metrics (as solved), by design name, as :attr:`Solution.metrics`."""
        names = self.plan.designs
        return {n: _metrics_dict(rows) for n, rows in zip(names, self._o.metrics())}

    def report(self, format: str = "table", *, verbose: bool = False) -> bytes:
        """The report in ``format`` (``table``, ``markdown``, ``csv``, ``json``, ``html``,
        ``latex``, ``junit``, ``github``): the bytes ``trackcheck check|compare --format
        FORMAT --output FILE`` writes (with ``--verbose`` when ``verbose``)."""
        return self._o.report(format, verbose)

    def to_pandas(self):
        """The findings as a pandas DataFrame: one row per rule and design, measured value,
        limit and margin in SI units (their ``*_unit`` columns: ``m``, ``N``, ``m/s²``,
        ``dB``, or ``1`` for ratios), utilisation."""
        import pandas as pd

        rows = []
        for f in self.findings:
            row = {
                "design": f["design"],
                "rule": f["rule"],
                "rank": f.get("rank"),
                "status": f["status"],
                "effect": f["effect"],
                "utilisation": f.get("utilisation"),
            }
            for k in ("measured", "limit", "margin"):
                v = f.get(k)
                row[k] = v["value"] if v else None
                row[k + "_unit"] = v["unit"] if v else None
            row["where"] = f.get("at")
            rows.append(row)
        return pd.DataFrame(rows)

    def __repr__(self) -> str:
        return f"<trackcheck.Outcome {self.verdict} (exit {self.exit_status}): {self.summary}>"


class Plan:
    """What a run does, as plain data (``pipeline::Plan``): the validated designs, the rules,
    the baseline, the load case and the options. It round-trips through JSON exactly and
    pickles as that JSON, so it can be run in another process or on another machine."""

    __slots__ = ("_p",)

    def __init__(self, native: "_native.Plan"):
        self._p = native

    @property
    def designs(self) -> list:
        """Names of the plan's designs, plan order."""
        return list(self._p.designs)

    def to_json(self) -> str:
        """The plan as JSON."""
        return self._p.to_json()

    @staticmethod
    def from_json(text: str) -> "Plan":
        """A plan read back from :meth:`to_json` (checked; :class:`InputError` if it does not
        hold together)."""
        return Plan(_native.Plan.from_json(text))

    def __reduce__(self):
        return (Plan.from_json, (self.to_json(),))

    def __repr__(self) -> str:
        return f"<trackcheck.Plan of {', '.join(self.designs)}>"


def _cases(cases: Optional[PathLike]) -> Optional[str]:
    return None if cases is None else os.fspath(cases)


def plan_check(
    design: Union[Design, PathLike],
    rules: Union[None, Rules, PathLike, Sequence[PathLike]] = None,
    baseline: Union[None, Design, PathLike] = None,
    cases: Optional[PathLike] = None,
    *,
    deny_warnings: bool = False,
    judge_baseline: bool = False,
) -> Plan:
    """The plan of :func:`check` (``trackcheck check``), without running it."""
    loaded = _designs([design] + ([baseline] if baseline is not None else []))
    native, warns = _native.plan_check(
        loaded[0]._d,
        globals()["rules"](rules)._r,
        loaded[1]._d if baseline is not None else None,
        _cases(cases),
        deny_warnings,
        judge_baseline,
    )
    _warn(warns)
    return Plan(native)


def plan_compare(
    designs: Iterable[Union[Design, PathLike]],
    rules: Union[None, Rules, PathLike, Sequence[PathLike]] = None,
    baseline: Optional[str] = None,
    cases: Optional[PathLike] = None,
    *,
    deny_warnings: bool = False,
    judge_baseline: bool = False,
) -> Plan:
    """The plan of :func:`compare` (``trackcheck compare``), without running it."""
    loaded = _designs(designs)
    native, warns = _native.plan_compare(
        [d._d for d in loaded],
        globals()["rules"](rules)._r,
        baseline,
        _cases(cases),
        deny_warnings,
        judge_baseline,
    )
    _warn(warns)
    return Plan(native)


def run(plan: Plan, *, threads: Optional[int] = None, max_memory: Optional[int] = None) -> Outcome:
    """Runs a plan through the library's pipeline (``pipeline::run``); the GIL is released
    during the solves. Raises :class:`InputError` or :class:`SolveError`."""
    return Outcome(_native.run(plan._p, threads, max_memory), plan)


def check(
    design: Union[Design, PathLike],
    rules: Union[None, Rules, PathLike, Sequence[PathLike]] = None,
    baseline: Union[None, Design, PathLike] = None,
    cases: Optional[PathLike] = None,
    *,
    deny_warnings: bool = False,
    judge_baseline: bool = False,
    threads: Optional[int] = None,
    max_memory: Optional[int] = None,
) -> Outcome:
    """Solves one design and judges it against the rules, as ``trackcheck check DESIGN
    [--rules FILE]... [--baseline REF] [--cases FILE] [--deny-warnings] [--judge-baseline]``.

    ``rules``: rule files or a :class:`Rules` (default: the built-in rules); ``baseline``: a
    reference design for the relative rules; ``cases``: a load-case file
    (``trackcheck-cases/1``)."""
    plan = plan_check(
        design, rules, baseline, cases, deny_warnings=deny_warnings, judge_baseline=judge_baseline
    )
    return run(plan, threads=threads, max_memory=max_memory)


def compare(
    designs: Iterable[Union[Design, PathLike]],
    rules: Union[None, Rules, PathLike, Sequence[PathLike]] = None,
    baseline: Optional[str] = None,
    cases: Optional[PathLike] = None,
    *,
    deny_warnings: bool = False,
    judge_baseline: bool = False,
    threads: Optional[int] = None,
    max_memory: Optional[int] = None,
) -> Outcome:
    """Solves several designs and ranks them against the rules, as ``trackcheck compare
    DESIGN... [--rules FILE]... [--baseline NAME] [--cases FILE]``.

    ``baseline`` names the reference design of the relative rules (default: the first design
    when a rule is relative)."""
    plan = plan_compare(
        designs, rules, baseline, cases, deny_warnings=deny_warnings, judge_baseline=judge_baseline
    )
    return run(plan, threads=threads, max_memory=max_memory)


from . import study  # noqa: E402  (study uses the names above)
