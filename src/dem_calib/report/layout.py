"""Pages of text and tables that fit: a cursor runs down an A4 page, long text wraps,
table cells wrap to their column, and a table that reaches the bottom continues on the
next page under its header again. Every page and figure also goes to `figures/*.png`.

One page size for the whole report: `Book.save` puts every figure on a page of the
book's size (A4 portrait, or US Letter), the figure scaled into it between margins, so a
plot drawn at 5.5 x 4.5 in is not a page of its own size."""

from __future__ import annotations

import re
import textwrap
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from ..manifest import atomic  # noqa: E402

A4 = (8.27, 11.69)                     # inches: 210 x 297 mm
LETTER = (8.5, 11.0)
PAGE_SIZES = {"a4": A4, "letter": LETTER}
#: margins (inches) of a figure scaled onto a page: sides, top, bottom
MARGIN_SIDE, MARGIN_TOP, MARGIN_BOTTOM = 0.5, 0.6, 0.6
#: a figure drawn smaller than the page grows by at most this factor (its fonts keep their size)
MAX_GROWTH = 1.5
LEFT, RIGHT, TOP, BOTTOM = 0.06, 0.95, 0.955, 0.04
_CHAR = 0.6           # mean glyph width of DejaVu Sans over its font size (generous: bold, capitals, digits)
_PROSE = 0.55         # the same for running text (measured 0.46-0.53: spaces, lower case)


def chars_fitting(width_fraction: float, size: float, page_width: float = A4[0], glyph: float = _CHAR) -> int:
    """How many characters of font `size` (pt), `glyph` em wide on average, fit in
    `width_fraction` of a page `page_width` inches wide."""
    return max(4, int(width_fraction * page_width * 72 / (size * glyph)))


def wrap(text: str, width_fraction: float, size: float, page_width: float = A4[0],
         glyph: float = _CHAR) -> list[str]:
    """`text` wrapped to `width_fraction` of the page (explicit newlines kept)."""
    n = chars_fitting(width_fraction, size, page_width, glyph)
    out = []
    for part in str(text).split("\n"):
        out += textwrap.wrap(part, n, break_long_words=True, break_on_hyphens=False) or [""]
    return out


def page_inches(name: str | tuple = "A4") -> tuple[float, float]:
    """(width, height) in inches of 'A4' or 'Letter' (portrait), or a (width, height) given."""
    if isinstance(name, tuple):
        return (float(name[0]), float(name[1]))
    try:
        return PAGE_SIZES[str(name).lower()]
    except KeyError:
        raise ValueError(f"unknown page size {name!r}; use one of A4, Letter") from None


def _remap(box, rect):
    """`box` (a Bbox in figure fractions) moved into `rect` (x, y, w, h, figure fractions)."""
    from matplotlib.transforms import Bbox
    x, y, w, h = rect
    return Bbox.from_extents(x + box.x0 * w, y + box.y0 * h, x + box.x1 * w, y + box.y1 * h)


def fit_to_page(fig, page: tuple[float, float] = A4):
    """`fig` made a page of size `page` (inches): its drawing scaled into the page between
    the margins, top-centred, keeping its aspect (grown at most MAX_GROWTH times, shrunk as
    much as it needs). A figure of the page's size is left as it is. Returns `fig`."""
    w, h = fig.get_size_inches()
    if abs(w - page[0]) < 0.02 and abs(h - page[1]) < 0.02:
        return fig
    room_w, room_h = page[0] - 2 * MARGIN_SIDE, page[1] - MARGIN_TOP - MARGIN_BOTTOM
    scale = min(room_w / w, room_h / h, MAX_GROWTH)
    bw, bh = w * scale, h * scale
    rect = ((page[0] - bw) / 2 / page[0], (page[1] - MARGIN_TOP - bh) / page[1], bw / page[0], bh / page[1])
    engine = fig.get_layout_engine()
    kind = type(engine).__name__ if engine is not None else ""
    if kind == "ConstrainedLayoutEngine":
        engine.set(rect=rect)                      # the engine lays it out again in the rect
        fig.set_size_inches(*page, forward=False)
        return fig
    if kind == "TightLayoutEngine":
        fig.set_size_inches(*page, forward=False)
        engine.set(rect=(rect[0], rect[1], rect[0] + rect[2], rect[1] + rect[3]))
        return fig
    # laid out already (tight_layout() once, subplots_adjust, corner's grid): every axes,
    # figure text and figure legend moved into the rect as they were placed on the figure
    for ax in fig.axes:
        ax.set_position(_remap(ax.get_position(original=True), rect), which="both")
    for text in fig.texts:
        if text.get_transform() == fig.transFigure:
            x, y = text.get_position()
            text.set_position((rect[0] + x * rect[2], rect[1] + y * rect[3]))
    for legend in fig.legends:
        legend.set_bbox_to_anchor(_remap(legend.get_bbox_to_anchor().transformed(fig.transFigure.inverted()), rect),
                                  transform=fig.transFigure)
    for name in ("_suptitle", "_supxlabel", "_supylabel"):
        text = getattr(fig, name, None)
        if text is not None and text not in fig.texts:
            x, y = text.get_position()
            text.set_position((rect[0] + x * rect[2], rect[1] + y * rect[3]))
    fig.set_size_inches(*page, forward=False)
    return fig


class Book:
    """The report: figures saved to the PDF and, numbered, as PNG into `figures/`, every
    one a page of `page_size` ('A4' portrait, or 'Letter')."""

    def __init__(self, pdf, figures_dir: Path | None, page_size: str | tuple = "A4"):
        self.pdf, self.dir, self.count = pdf, figures_dir, 0
        self.page = page_inches(page_size)
        if figures_dir is not None:
            figures_dir.mkdir(parents=True, exist_ok=True)
            for old in figures_dir.glob("*.png"):
                old.unlink()

    def save(self, fig, name: str) -> None:
        self.count += 1
        fit_to_page(fig, self.page)
        self.pdf.savefig(fig)
        if self.dir is not None:
            slug = re.sub(r"[^A-Za-z0-9.=_-]+", "_", name).strip("_")[:120]
            with atomic(self.dir / f"{self.count:02d}_{slug}.png") as tmp:
                fig.savefig(tmp, dpi=110)
        plt.close(fig)


class Sheet:
    """Text and tables laid top-down over as many pages as they need."""

    def __init__(self, book: Book, title: str, name: str):
        self.book, self.title, self.name, self.pages = book, title, name, 0
        self.fig = None
        self._new_page()

    def _new_page(self) -> None:
        if self.fig is not None:
            self.book.save(self.fig, f"{self.name}_{self.pages}")
        self.pages += 1
        self.fig = plt.figure(figsize=self.book.page)
        title = self.title if self.pages == 1 else f"{self.title} (continued)"
        lines = self._wrap(title, RIGHT - LEFT, 14)
        step = 18.5 / (self.book.page[1] * 72)        # a title line: 18.5 pt
        for i, line in enumerate(lines):
            self.fig.text(LEFT, TOP - i * step, line, fontsize=14, weight="bold", va="top")
        self.y = TOP - step * len(lines) - 0.012

    def _wrap(self, text: str, width_fraction: float, size: float, glyph: float = _CHAR) -> list[str]:
        return wrap(text, width_fraction, size, self.book.page[0], glyph)

    def _step(self, size: float) -> float:
        """One line of font `size`, as a fraction of the page's height."""
        return size * 1.4 / (self.book.page[1] * 72)

    def _room(self, height: float) -> None:
        if self.y - height < BOTTOM:
            self._new_page()

    def space(self, lines: float = 0.6) -> None:
        self.y -= self._step(8) * lines

    def heading(self, text: str, size: float = 10.5) -> None:
        self._room(self._step(size) * 3)
        self.y -= self._step(size) * 0.4
        self.fig.text(LEFT, self.y, text, fontsize=size, weight="bold", va="top")
        self.y -= self._step(size) * 1.2

    def para(self, text: str, size: float = 8, indent: float = 0.0, bullet: str = "") -> None:
        lines = self._wrap(text, RIGHT - LEFT - indent - (0.02 if bullet else 0), size, _PROSE)
        for i, line in enumerate(lines):
            self._room(self._step(size))
            if bullet and i == 0:
                self.fig.text(LEFT + indent, self.y, bullet, fontsize=size, va="top")
            self.fig.text(LEFT + indent + (0.02 if bullet else 0), self.y, line, fontsize=size, va="top")
            self.y -= self._step(size)

    def table(self, header: list[str], rows: list[list[str]], widths: list[float], size: float = 7.5,
              align: list[str] | None = None, bold_rows: set[int] | None = None) -> None:
        """Columns of `widths` (fractions of the page; scaled to fit); header cells and
        cells wrap to their column; continued on a new page, header repeated."""
        total = sum(widths)
        widths = [w * min(1.0, (RIGHT - LEFT) / total) for w in widths]
        align = align or ["left"] + ["right"] * (len(header) - 1)
        xs = [LEFT]
        for w in widths[:-1]:
            xs.append(xs[-1] + w)
        step = self._step(size)
        pad = 0.006

        def cells(row):
            return [self._wrap(c, w - pad, size) if c else [""] for c, w in zip(row, widths)]

        def draw_row(row_cells, bold=False):
            for x, w, lines, a in zip(xs, widths, row_cells, align):
                at = x + (w - pad if a == "right" else 0)
                for i, line in enumerate(lines):
                    self.fig.text(at, self.y - i * step, line, fontsize=size, va="top", ha=a,
                                  weight="bold" if bold else "normal")
            self.y -= step * max(len(c) for c in row_cells)

        def rule():
            self.fig.add_artist(plt.Line2D([LEFT, xs[-1] + widths[-1]], [self.y + step * 0.25] * 2,
                                           transform=self.fig.transFigure, lw=0.6, color="black"))

        head = cells(header)
        head_h = step * max(len(c) for c in head)

        def draw_header():
            self.y -= step * 0.3
            rule()
            draw_row(head, bold=True)
            rule()
            self.y -= step * 0.2

        self._room(head_h + step * 2)
        draw_header()
        for i, row in enumerate(rows):
            body = cells(row)
            h = step * max(len(c) for c in body)
            if self.y - h < BOTTOM:
                self._new_page()
                draw_header()
            draw_row(body, bold=bool(bold_rows and i in bold_rows))
        rule()
        self.y -= step * 0.4

    def close(self) -> None:
        self.book.save(self.fig, f"{self.name}_{self.pages}")
        self.fig = None
