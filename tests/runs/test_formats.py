"""runs.formats: a table's format by its suffix, and what names a bag."""

from __future__ import annotations

import pytest

from robodyn.errors import InputError
from robodyn.runs.formats import format_of, is_bag


def test_the_table_format_is_the_suffix_any_case():
    assert format_of("run.csv") == ".csv" and format_of("RUN.PARQUET") == ".parquet"
    with pytest.raises(InputError, match=r"run.xlsx: unknown trajectory format '.xlsx'"):
        format_of("run.xlsx")


def test_a_bag_is_a_folder_a_bag_suffix_or_a_metadata_file(tmp_path):
    assert is_bag(str(tmp_path)) and is_bag("drive.mcap") and is_bag("drive.DB3")
    assert is_bag("old.bag") and is_bag("run/metadata.yaml")
    assert not is_bag("run.csv") and not is_bag("states.yaml")
