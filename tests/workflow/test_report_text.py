"""workflow/scripts/report_parts.py: the report's caveat on error bars that rest on few blocks.
Synthetic runs tables; no programs."""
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
