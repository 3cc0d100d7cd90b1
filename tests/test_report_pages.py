"""report.pdf as a reader gets it, written from a FAKE LIGGGHTS (tests/fake_liggghts.py)
whose heap angle barely answers to the factors: every page A4 portrait, and page 1 saying
what the answer rests on (a weak surface, its verification runs) and which parameters
keep their declared values."""

import re

import numpy as np
import pytest
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from PIL import Image

from campaign_text import CAMPAIGN, write_campaign
from dem_calib.campaign.loading import load_campaign
from dem_calib.execution.local import LocalExecutor
from dem_calib.pipeline import run_campaign
from dem_calib.progress import Progress
from dem_calib.report import pdf
from dem_calib.report.pages import DECLARED
from dem_calib.report.layout import LETTER, Book, fit_to_page
from fake_liggghts import FakeLauncher, fake_liggghts_run
from synthetic import dump_text, make_heap

A4_PT = (595.0, 842.0)


def _weak_heap(run_dir, timeout_s):
    """The fake's run, its heap then replaced by one of 43 deg + 0.5 mu_s + seed noise of
    sd 2 deg: a surface whose factors are not told from the noise."""
    outcome = fake_liggghts_run(run_dir, timeout_s)
    deck = (run_dir / "in.deck").read_text()
    seed = int(re.search(r"insert/pack seed (\d+)", deck).group(1))
    mu = float(re.search(r"coefficientFriction peratomtypepair 2 (\S+)", deck).group(1))
    x, y, z = make_heap(43.0 + 0.5 * mu + np.random.default_rng(seed).normal(0.0, 2.0), r_foot=0.03,
                        seed=seed % 1000)
    (run_dir / "final.dump").write_text(dump_text(1000, x, y, z - 0.01, range(1, len(x) + 1)))
    return outcome


@pytest.fixture(scope="module")
def weak(tmp_path_factory):
    """The campaign run once on the weak heap: its result."""
    folder = tmp_path_factory.mktemp("weak")
    campaign = load_campaign(write_campaign(folder, CAMPAIGN.replace("value: 38.0", "value: 43.5")))
    return run_campaign(campaign, folder / "out", executor=LocalExecutor(2), progress=Progress(live=False),
                        launcher=FakeLauncher(_weak_heap))


class _Pages:
    """Stands in for PdfPages: keeps each page's size (inches) and its texts."""

    def __init__(self):
        self.sizes, self.texts = [], []

    def savefig(self, fig):
        self.sizes.append(tuple(fig.get_size_inches()))
        self.texts.append("\n".join(t.get_text() for t in fig.texts))


def _page_one(result) -> str:
    pages = _Pages()
    pdf._answer_page(Book(pages, None), result)
    return pages.texts[0]


def test_every_page_and_figure_png_is_a4_portrait(weak):
    path = pdf.write_report(weak)
    boxes = [tuple(map(float, m)) for m in re.findall(rb"/MediaBox \[\s*0 0 ([\d.]+) ([\d.]+)\s*\]",
                                                      path.read_bytes())]
    pngs = sorted((path.parent / "figures").glob("*.png"))
    assert len(boxes) == len(pngs) > 10
    assert all(abs(w - A4_PT[0]) < 1 and abs(h - A4_PT[1]) < 1 for w, h in boxes)
    for png in pngs:                                  # 110 dpi pages: 909 x 1286 pixels
        w, h = Image.open(png).size
        assert abs(w / h - A4_PT[0] / A4_PT[1]) < 0.005, png.name


def test_a_figure_is_scaled_into_the_page_keeping_its_aspect():
    fig = Figure(figsize=(5.5, 4.5), layout="constrained")
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    fit_to_page(fig, LETTER)
    fig.canvas.draw()
    assert tuple(fig.get_size_inches()) == pytest.approx(LETTER)
    assert ax.get_position().y0 > 0.3                 # top of the page, not stretched down it


def test_page_one_says_a_weak_surface_rests_on_its_verification_runs(weak):
    text = " ".join(_page_one(weak).split())
    assert "What the answer rests on" in text
    row = next(r for r in pdf.surface_support(weak) if r["response"] == "angle_of_repose")
    assert row["weak"] and row["model_p"] > 0.05
    check = weak.calibration["verification"][0]
    assert f"model p {pdf._p_text(row['model_p'])} > 0.05" in text
    assert "is weak" in text and "so the calibration rests on its verification runs" in text
    assert f"{check['n']} seeds at the calibrated values read" in text
    assert re.search(r"mean \d+\.\d deg, sd \d+\.\d deg", text)       # in the reading's unit


def test_an_uninformed_parameter_is_shown_as_its_declared_value(weak, monkeypatch):
    params = weak.calibration["parameters"]
    entry = dict(params["soil-soil.restitution"], value=0.5, declared=0.5, informed=False, identified=False,
                 not_informed_why="over its range funnel.angle_of_repose moves 0.1 (tolerance 1)")
    monkeypatch.setitem(params, "soil-soil.restitution", entry)
    text = " ".join(_page_one(weak).split())
    assert "Calibrated and declared parameters" in text
    assert DECLARED in text
    assert "soil-soil.restitution keeps its declared value, 0.500, as no measured reading answers to it: over " \
           "its range funnel.angle_of_repose moves 0.1 (tolerance 1)" in text
    row = text.split("restitution", 1)[1].split("soil-soil", 1)[0]     # its row of the parameter table
    assert DECLARED in row and "NOT identified" not in row
    assert "soil-soil 0.500 calibrated calibrated 50000" in text        # fixed values: declared, not calibrated
