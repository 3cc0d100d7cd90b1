"""The live progress bar: plain timestamped lines (no logger source location), markup-free
case labels, and the time remaining."""

import io

from dem_calib.progress import Progress


def test_live_lines_are_plain_and_the_bar_shows_time_left():
    buf = io.StringIO()
    with Progress(buf, live=True).stage("1-box_behnken", 2) as advance:
        advance("funnel[plate_radius=0.025] 1a2b done: height_angle=38.2")
        advance("funnel 3c4d done")
    text = buf.getvalue()
    assert "funnel[plate_radius=0.025] 1a2b done" in text and "progress.py" not in text
    assert "2/2" in text and "left" in text


def test_batch_lines_count_the_runs():
    buf = io.StringIO()
    with Progress(buf, live=False).stage("2-verify", 1) as advance:
        advance("funnel done")
    assert "2-verify [1/1] funnel done" in buf.getvalue()
