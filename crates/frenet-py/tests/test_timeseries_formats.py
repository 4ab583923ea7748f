"""A run's time series in both formats of `[output] format` (issue 17): timeseries.csv and
timeseries.parquet written by the CLI read back by frenet.read_timeseries, pandas (pyarrow) and
polars equal what frenet.run records, bit for bit."""

import subprocess

import numpy as np
import pandas as pd
import polars as pl
from test_scenario import cli

import frenet


def bits(a):
    return np.ascontiguousarray(a, dtype=np.float64).view(np.uint64)


def test_csv_and_parquet_read_back_bit_for_bit(tmp_path):
    sc = frenet.Scenario.paper()
    sc.set("simulation.duration", 2)
    ref = frenet.run(sc)
    dirs = {}
    for fmt in ("csv", "parquet"):
        out = tmp_path / fmt
        done = subprocess.run(
            [str(cli()), "run", "-q", "--no-plots", "--duration", "2", "--set", f"output.format={fmt}", "--out", str(out)],
            capture_output=True,
            text=True,
        )
        assert done.returncode == 0, done.stderr
        assert (out / f"timeseries.{fmt}").is_file()
        assert not (out / f"timeseries.{'parquet' if fmt == 'csv' else 'csv'}").exists()
        dirs[fmt] = out
    readers = {
        "read_timeseries(csv)": frenet.read_timeseries(dirs["csv"]),
        "read_timeseries(parquet)": frenet.read_timeseries(dirs["parquet"] / "timeseries.parquet"),
        "pandas": pd.read_parquet(dirs["parquet"] / "timeseries.parquet"),
        "polars": pl.read_parquet(dirs["parquet"] / "timeseries.parquet"),
        "pandas csv": pd.read_csv(dirs["csv"] / "timeseries.csv", float_precision="round_trip"),
    }
    for who, table in readers.items():
        assert list(table.keys() if isinstance(table, dict) else table.columns) == ref.columns, who
        for name in ref.columns:
            col = table[name]
            col = col.to_numpy() if hasattr(col, "to_numpy") else col
            assert col.dtype == np.float64, (who, name)
            assert np.array_equal(bits(col), bits(ref.timeseries[name])), (who, name)
