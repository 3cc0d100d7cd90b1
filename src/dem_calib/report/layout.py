"""Pages of text and tables that fit: a cursor runs down an A4 page, long text wraps,
table cells wrap to their column, and a table that reaches the bottom continues on the
next page under its header again. Every page and figure also goes to `figures/*.png`."""

from __future__ import annotations

import re
import textwrap
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from ..manifest import atomic  # noqa: E402

A4 = (8.27, 11.69)
_PAGE_PT = (A4[0] * 72, A4[1] * 72)
LEFT, RIGHT, TOP, BOTTOM = 0.06, 0.95, 0.955, 0.04
_CHAR = 0.6           # mean glyph width of DejaVu Sans over its font size (generous: bold, capitals)


def chars_fitting(width_fraction: float, size: float) -> int:
    """How many characters of font `size` fit in `width_fraction` of the page width."""
    return max(4, int(width_fraction * _PAGE_PT[0] / (size * _CHAR)))


def wrap(text: str, width_fraction: float, size: float) -> list[str]:
    """`text` wrapped to `width_fraction` of the page (explicit newlines kept)."""
    n = chars_fitting(width_fraction, size)
    out = []
    for part in str(text).split("\n"):
        out += textwrap.wrap(part, n, break_long_words=True, break_on_hyphens=False) or [""]
    return out


class Book:
    """The report: figures saved to the PDF and, numbered, as PNG into `figures/`."""

    def __init__(self, pdf, figures_dir: Path | None):
        self.pdf, self.dir, self.count = pdf, figures_dir, 0
        if figures_dir is not None:
            figures_dir.mkdir(parents=True, exist_ok=True)
            for old in figures_dir.glob("*.png"):
                old.unlink()

    def save(self, fig, name: str) -> None:
        self.count += 1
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
        self.fig = plt.figure(figsize=A4)
        title = self.title if self.pages == 1 else f"{self.title} (continued)"
        for i, line in enumerate(wrap(title, RIGHT - LEFT, 14)):
            self.fig.text(LEFT, TOP - i * 0.022, line, fontsize=14, weight="bold", va="top")
        self.y = TOP - 0.022 * len(wrap(title, RIGHT - LEFT, 14)) - 0.012

    @staticmethod
    def _step(size: float) -> float:
        return size * 1.4 / _PAGE_PT[1]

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
        lines = wrap(text, RIGHT - LEFT - indent - (0.02 if bullet else 0), size)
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
            return [wrap(c, w - pad, size) if c else [""] for c, w in zip(row, widths)]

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
