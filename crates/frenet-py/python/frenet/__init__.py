"""frenet from Python: path following of robot manipulators with the non-orthogonal
Serret-Frenet parametrization, on the Rust core of the `frenet` CLI.

    import frenet
    model = frenet.Model.builtin("kinova-gen3")
    tau = model.rnea(q, v, a)                   # (7,) or a batch (m, 7)
    sc = frenet.Scenario.paper()
    sc.set("controller.kinematic.k_k", 30)      # the grammar of `frenet run --set`
    r = frenet.run(sc)
    r.summary["metrics"]["e_d_norm"]["peak"], r.timeseries["t"]

Errors in user input raise ValueError (TypeError for a wrong kind of argument) with the
CLI's message. See docs/python.md.
"""

from __future__ import annotations

import json
import pathlib
from dataclasses import dataclass
from typing import Dict

import numpy as np

from ._frenet import Controller, Model, Path, Scenario, Tick, __version__, read_parquet_raw, run_raw

__all__ = ["Model", "Path", "Scenario", "Controller", "Tick", "Termination", "RunResult", "run", "read_timeseries", "__version__"]


@dataclass(frozen=True)
class Termination:
    """How a run ended: kind ("completed", "diverged", "singular", ...), the simulated time
    [s] and a detail; str() is the line `frenet run` prints."""

    kind: str
    time: float
    detail: str
    text: str

    @property
    def completed(self) -> bool:
        return self.kind == "completed"

    def __str__(self) -> str:
        return self.text


class RunResult:
    """The result of `frenet.run`: `.timeseries` (column name -> 1-D float64 array, the
    columns of timeseries.csv), `.summary` (summary.json as a dict), `.termination`."""

    def __init__(self, names, table: np.ndarray, summary: dict, termination: Termination):
        self.columns = list(names)
        self._table = table
        # The (rows, columns) table is the recorder's buffer; each column is a view of it.
        self.timeseries: Dict[str, np.ndarray] = {name: table[:, j] for j, name in enumerate(names)}
        self.summary = summary
        self.termination = termination

    def to_pandas(self):
        """The time series as a pandas DataFrame (needs pandas)."""
        try:
            import pandas as pd
        except ImportError as e:
            raise ImportError("RunResult.to_pandas needs pandas: pip install pandas") from e
        return pd.DataFrame(self._table, columns=self.columns, copy=True)

    def __repr__(self) -> str:
        return f"frenet.RunResult({self._table.shape[0]} samples, {self.termination})"


def run(scenario: Scenario, law=None, needs=()) -> RunResult:
    """Runs `scenario` as `frenet run` does, without writing files; returns a RunResult.
    A run that ends early is a result (see `.termination`), not an error.

    `law`: a joint-torque law written in Python in place of the scenario's
    `[controller.dynamic]` — a callable (or an object with a `tick` method) called once per
    step (semi-implicit) or control period (sampled) with a `frenet.Tick` (t, dt, s, q, q_dot,
    q_dot_ref and e_q_dot of the scenario's kinematic stage, e_d, p, J_v, and the model terms
    named in `needs`: "mass_matrix", "bias", "gravity"). It returns u (n numbers), or (u, d)
    with d = -du/dq_dot (n numbers, diagonal) so that the semi-implicit step takes the velocity
    feedback implicitly. An exception in the law ends the run and is raised here."""
    if not isinstance(scenario, Scenario):
        raise TypeError(f"run: expected a frenet.Scenario, found {type(scenario).__name__}")
    if law is not None and not callable(law):
        if callable(getattr(law, "tick", None)):
            law = law.tick
        else:
            raise TypeError(
                f"run: law must be callable (or have a tick method), found {type(law).__name__}"
            )
    if isinstance(needs, str):
        needs = (needs,)
    names, table, summary, (kind, time, detail, text) = run_raw(scenario, law, list(needs))
    summary = json.loads(summary)
    if law is not None:
        # The scenario's own law did not run: say what did.
        summary["scenario"]["dynamic"] = {"type": "python", "law": repr(law), "needs": list(needs)}
    return RunResult(names, table, summary, Termination(kind, time, detail, text))


def read_timeseries(path) -> Dict[str, np.ndarray]:
    """The columns of a time series written by `frenet run`: timeseries.csv or
    timeseries.parquet (`[output] format`), or a run directory holding one. Column name ->
    1-D float64 array, equal bit for bit to what the run recorded (and to `frenet.run`'s)."""
    p = pathlib.Path(path)
    if p.is_dir():
        found = [p / f for f in ("timeseries.csv", "timeseries.parquet") if (p / f).is_file()]
        if not found:
            raise ValueError(f"{p}: not a run directory (expected timeseries.csv or timeseries.parquet in it)")
        p = found[0]
    if p.suffix == ".parquet":
        names, table = read_parquet_raw(str(p))
    else:
        with open(p) as f:
            names = f.readline().rstrip("\n").split(",")
        # NumPy parses with correct rounding: the shortest round-trip text gives the same double.
        table = np.loadtxt(p, delimiter=",", skiprows=1, ndmin=2)
    return {name: table[:, j] for j, name in enumerate(names)}
