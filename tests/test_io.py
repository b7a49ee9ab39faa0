"""read_series: formats, column selection, time column, and every bad input with its message."""
import os

import numpy as np
import pytest

from nolds_sc import read_series
from tests.conftest import DATA


def write(tmp_path, name, text):
    p = tmp_path / name
    p.write_text(text)
    return str(p)


def test_csv_with_header_and_time_column(tmp_path):
    p = write(tmp_path, "a.csv", "t,x,y\n0.0,1,10\n0.5,2,20\n1.0,3,30\n")
    ts = read_series(p, column="y")
    np.testing.assert_array_equal(ts.data, [10, 20, 30])
    assert ts.dt == 0.5 and ts.time_column == "t" and ts.columns == ("y",)
    assert ts.dt_source == "time column 't'"


def test_semicolon_csv_with_decimal_commas(tmp_path):
    p = write(tmp_path, "a.csv", "time;signal\n0,0;1,5\n0,1;2,5\n0,2;3,5\n")
    ts = read_series(p, column="signal")
    np.testing.assert_allclose(ts.data, [1.5, 2.5, 3.5])
    assert ts.dt == pytest.approx(0.1)


def test_tisean_style_whitespace_without_header(tmp_path):
    p = write(tmp_path, "a.dat", "# written by TISEAN\n1.0  2.0\n3.0 4.0\n\n5.0\t6.0\n")
    ts = read_series(p, column=1)
    np.testing.assert_array_equal(ts.data, [2, 4, 6])
    assert ts.columns == ("1",) and ts.dt == 1.0 and ts.time_column is None


def test_whitespace_with_header(tmp_path):
    p = write(tmp_path, "a.txt", "time x\n0 1\n2 2\n4 3\n")
    ts = read_series(p)
    np.testing.assert_array_equal(ts.data, [1, 2, 3])
    assert ts.dt == 2.0


def test_npy_one_and_two_dimensional(tmp_path):
    p1 = str(tmp_path / "a.npy")
    np.save(p1, np.arange(5.0))
    np.testing.assert_array_equal(read_series(p1).data, np.arange(5.0))
    p2 = str(tmp_path / "b.npy")
    np.save(p2, np.arange(10.0).reshape(5, 2))
    np.testing.assert_array_equal(read_series(p2, column=1).data, [1, 3, 5, 7, 9])


def test_several_columns_case_insensitive_names(tmp_path):
    p = write(tmp_path, "a.csv", "T,X,Y\n0,1,2\n1,3,4\n")
    ts = read_series(p, column=["x", 2])
    assert ts.data.shape == (2, 2) and ts.columns == ("X", "Y")
    assert ts.time_column == "T"


def test_time_column_with_units_in_brackets_and_t_s(tmp_path):
    p = write(tmp_path, "a.csv", "time [s],v\n0,1\n0.25,2\n0.5,3\n")
    assert read_series(p, column="v").dt == 0.25
    p = write(tmp_path, "b.csv", "t_s,x_c5_m\n0,1\n0.001,2\n0.002,3\n")
    assert read_series(p, column="x_c5_m").dt == pytest.approx(0.001)


def test_explicit_dt_overrides_and_default_column_is_noted(tmp_path):
    p = write(tmp_path, "a.csv", "t,x,y\n0,1,2\n1,2,3\n2,3,4\n")
    ts = read_series(p, dt=0.1)
    assert ts.dt == 0.1 and ts.columns == ("x",)
    assert any("no column given" in n for n in ts.notes)
    assert any("dt=0.1 was given" in n for n in ts.notes)


def test_shipped_samples_read():
    ts = read_series(os.path.join(DATA, "lorenz.csv"), column="x")
    assert len(ts) == 20_000 and ts.dt == pytest.approx(0.01)
    h = read_series(os.path.join(DATA, "henon.txt"), column=[0, 1])
    assert h.data.shape == (5000, 2)


@pytest.mark.parametrize(
    "name, text, kwargs, message",
    [
        ("empty.csv", "", {}, "empty"),
        ("blank.csv", "\n\n# only a comment\n", {}, "empty"),
        ("header.csv", "t,x\n", {}, "header but no data rows"),
        ("a.csv", "t,x\n0,1\n1,2\n", {"column": "z"}, "unknown column 'z'; available columns: 't', 'x'"),
        ("a.csv", "t,x\n0,1\n1,2\n", {"column": 5}, "index 5 is out of range"),
        ("a.csv", "t,x\n0,1\n1,abc\n2,3\n", {"column": "x"},
         "column 'x', data row 2 \\(line 3 of the file\\): 'abc' is not a number"),
        ("a.csv", "t,x\n0,1\n1,nan\n2,inf\n3,4\n", {"column": "x"},
         "column 'x' has 2 missing, NaN or infinite value\\(s\\), the first at data row 2 \\(line 3"),
        ("a.csv", "t,x\n0,1\n1,\n2,3\n", {"column": "x"}, "missing, NaN or infinite"),
        ("a.csv", "t,x\n0,1\n1,2\n2.5,3\n3,4\n", {"column": "x"}, "not uniformly sampled.*resample"),
        ("a.csv", "t,x\n0,1\n1,2\n1,3\n", {"column": "x"}, "not strictly increasing"),
        ("a.csv", "t\n0\n1\n", {}, "only column is the time column"),
        ("a.csv", "t,x\n0,1\n1,2\n", {"dt": -1.0}, "dt must be a positive number"),
    ],
)
def test_bad_inputs_have_clear_messages(tmp_path, name, text, kwargs, message):
    p = write(tmp_path, name, text)
    with pytest.raises(ValueError, match=message):
        read_series(p, **kwargs)


def test_missing_file(tmp_path):
    with pytest.raises(FileNotFoundError, match="no such file"):
        read_series(str(tmp_path / "nope.csv"))


def test_npy_with_nan(tmp_path):
    p = str(tmp_path / "a.npy")
    np.save(p, np.array([1.0, np.nan, 3.0]))
    with pytest.raises(ValueError, match="column '0' has 1 missing, NaN or infinite value\\(s\\), the first at data row 2"):
        read_series(p)


def test_input_file_is_not_modified(tmp_path):
    p = write(tmp_path, "a.csv", "t,x\n0,1\n1,2\n2,3\n")
    before = open(p, "rb").read()
    stat = os.stat(p)
    read_series(p)
    assert open(p, "rb").read() == before and os.stat(p).st_mtime_ns == stat.st_mtime_ns
