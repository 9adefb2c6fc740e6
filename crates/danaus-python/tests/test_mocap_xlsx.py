"""A motion-capture trial saved as XLSX (written here with openpyxl from the synthetic
VICON CSV the mocap tests use) gives the same result as the CSV: the same frames, stroke
plane and fits, value for value."""

import csv

import numpy as np
import openpyxl  # a test requirement (pyproject.toml [test], .ci/run): never skipped
import pytest

import danaus
from conftest import SYNTHETIC_TRIAL


def cell(text):
    """A CSV cell as a spreadsheet stores it: empty, an integer, a float or text. A float
    written by openpyxl is its shortest repr, so the reader gets the CSV's value back."""
    if text == "":
        return None
    try:
        return int(text)
    except ValueError:
        pass
    try:
        return float(text)
    except ValueError:
        return text


def write_xlsx(src, dst):
    book = openpyxl.Workbook()
    sheet = book.active
    sheet.title = "Trajectories"
    with open(src, newline="") as f:
        for row in csv.reader(f):
            sheet.append([cell(c) for c in row])
    book.save(dst)
    return dst


def test_xlsx_equals_csv(tmp_path):
    xlsx = write_xlsx(SYNTHETIC_TRIAL, tmp_path / "trial.xlsx")
    from_csv = danaus.mocap.process(SYNTHETIC_TRIAL)
    from_xlsx = danaus.mocap.process(xlsx)
    assert from_xlsx.columns == from_csv.columns and len(from_xlsx) == len(from_csv) == 99
    assert from_xlsx.frames_csv() == from_csv.frames_csv()
    for name in from_csv.columns:
        np.testing.assert_array_equal(from_xlsx[name], from_csv[name], name)
    assert from_xlsx.rate == from_csv.rate and from_xlsx.frequency == from_csv.frequency
    for key, value in from_csv.stroke_plane.items():
        np.testing.assert_array_equal(from_xlsx.stroke_plane[key], value, key)
    for angle, fit in from_csv.fit.items():
        for key, value in fit.items():
            np.testing.assert_array_equal(from_xlsx.fit[angle][key], value, f"{angle}.{key}")
    # The kinematics file's description names the trial it was fitted from.
    assert from_xlsx.kinematics_toml().replace(str(xlsx), str(SYNTHETIC_TRIAL)) == (
        from_csv.kinematics_toml()
    )


def test_xlsx_errors_name_the_file(tmp_path):
    book = openpyxl.Workbook()
    book.active.append(["not", "a", "trial"])
    bad = tmp_path / "bad.xlsx"
    book.save(bad)
    with pytest.raises(danaus.MocapError, match="bad.xlsx"):
        danaus.mocap.process(bad)
