"""workflow/scripts/report_parts.py: the report's caveat on error bars that rest on few blocks,
and how it writes a number with its error. Synthetic runs tables; no programs."""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "workflow", "scripts"))
import report_parts  # noqa: E402


def test_boxes_with_fewer_than_ten_blocks_in_all_are_named_with_the_uncertainty():
    runs = {"L": [52.6, 210.4, 420.8], "blocks": [18, 3, 4], "seeds": [1, 3, 1]}
    text = report_parts.few_blocks_caveat(runs)
    # 3 blocks in each of 3 seeds are 9 in all: 1/sqrt(16) = 25 %; 4 blocks: 1/sqrt(6) = 41 %.
    assert "L = 210.4 (9 blocks, 25 %)" in text
    assert "L = 420.8 (4 blocks, 41 %)" in text
    assert "52.6" not in text


def test_no_caveat_where_every_box_has_ten_blocks_or_the_table_has_no_blocks():
    assert report_parts.few_blocks_caveat({"L": [52.6, 105.2], "blocks": [10, 40]}) == ""
    assert report_parts.few_blocks_caveat({"L": [52.6]}) == ""


def test_a_value_is_written_to_the_second_significant_digit_of_its_error():
    assert report_parts.fmt(1.2004, 0.0046) == "1.2004 ± 0.0046"
    assert report_parts.fmt(0.52167, 0.020275) == "0.522 ± 0.020"
    assert report_parts.fmt(29.804, 0.074) == "29.804 ± 0.074"
    assert report_parts.fmt(1354.43, 334.4) == "1354 ± 334"


def test_a_value_without_an_error_keeps_its_significant_digits_and_no_value_is_a_dash():
    assert report_parts.fmt(1762.0) == "1762"
    assert report_parts.fmt(0.186123, float("nan"), 3) == "0.186"
    assert report_parts.fmt(1.05, 0.0) == "1.05"
    assert report_parts.fmt(float("nan"), 0.1) == "-"
