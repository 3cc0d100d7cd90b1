"""Malformed outputs of a rendered deck, for the bench-test conformance suite: what a damaged
run could leave in its folder, none of which any parser may read as a result.

The output files are found in the deck itself: `write_dump` and `dump ... custom` files
(dumps), `fix ... ave/time ... file` (tables) and `fix ... print ... file` (prints); a name
holding a loop variable (`frame${frame}.dump` with `variable frame loop 10`) is every name
of the loop. A well-formed file of each kind is generated first (numbers of the right
count); the malformed ones are made from it. The suite writes them into a run folder and
judges that folder as the engine judges a finished run (`execution.run.judge`).
"""

from __future__ import annotations

import re
import shlex
from dataclasses import dataclass

from ..execution.launcher import LOG

ROWS = 20       # rows of a well-formed table or print file, atoms of a well-formed dump
COUNTS = {"natoms", "nsoil", "nfilm", "nsilo"}   # deck variables that count atoms: given many


@dataclass(frozen=True)
class Output:
    """One file a deck writes: its name, kind ('dump', 'table', 'print') and columns (a
    dump's column names; for a table or print file, the words of each row)."""
    name: str
    kind: str
    columns: tuple[str, ...]


def _names(name: str, deck: str) -> list[str]:
    """A file name with its loop variables expanded (`variable v loop N`: 1..N)."""
    m = re.search(r"\$\{(\w+)\}", name)
    if m is None:
        return [name]
    n = int(re.search(rf"^variable\s+{m.group(1)}\s+loop\s+(\d+)", deck, re.MULTILINE).group(1))
    return [x for i in range(1, n + 1) for x in _names(name.replace(m.group(0), str(i), 1), deck)]


def outputs(deck: str) -> list[Output]:
    """Every output file of a rendered deck."""
    out = []
    for line in deck.splitlines():
        words = shlex.split(line, comments=True) if line.strip() else []
        if not words:
            continue
        if words[0] == "write_dump" and words[2] == "custom":
            names, kind, columns = _names(words[3], deck), "dump", tuple(words[4:])
        elif words[0] == "dump" and words[3] == "custom":
            names, kind, columns = _names(words[5], deck), "dump", tuple(words[6:])
        elif words[0] == "fix" and words[3] == "ave/time" and "file" in words:
            end = words.index("file")
            names, kind, columns = [words[end + 1]], "table", ("step", *words[7:end])
        elif words[0] == "fix" and words[3] == "print" and "file" in words:
            end = words.index("file")
            names, kind, columns = [words[end + 1]], "print", tuple(words[5].split())
        else:
            continue
        if "modify" in columns:
            columns = columns[:columns.index("modify")]
        out += [Output(n, kind, columns) for n in names]
    return out


def _value(i: int, j: int) -> str:
    return f"{0.001 * (i + 1) + 0.0001 * j:.6g}"


def well_formed(o: Output) -> str:
    """Text of a well-formed file of its kind (numbers, not physics)."""
    if o.kind == "dump":
        rows = [" ".join(str(i + 1) if c == "id" else "1" if c == "type" else _value(i, j)
                         for j, c in enumerate(o.columns)) for i in range(ROWS)]
        head = ["ITEM: TIMESTEP", "1000", "ITEM: NUMBER OF ATOMS", str(ROWS), "ITEM: BOX BOUNDS ff ff ff",
                "-1 1", "-1 1", "-1 1", "ITEM: ATOMS " + " ".join(o.columns)]
        return "\n".join(head + rows) + "\n"
    title = ["# Time-averaged data", "# " + " ".join(o.columns)] if o.kind == "table" else [" ".join(o.columns)]
    rows = [" ".join(str(100 * i) if (j == 0 and o.kind == "table") else _value(i, j) for j in range(len(o.columns)))
            for i in range(ROWS)]
    return "\n".join(title + rows) + "\n"


def _column_missing(o: Output, text: str) -> str:
    """Every data row one value short."""
    lines = text.splitlines()
    first = 9 if o.kind == "dump" else 2 if o.kind == "table" else 1
    return "\n".join(lines[:first] + [ln.rsplit(" ", 1)[0] for ln in lines[first:]]) + "\n"


def _truncated(text: str) -> str:
    """Cut in the middle of a line past the file's middle (no final newline)."""
    cut = len(text) // 2
    while text[cut] == "\n" or text[cut - 1] == "\n":
        cut += 1
    return text[:cut]


#: malformed versions of a well-formed output file
FILE_DAMAGE = {"garbage": lambda o, text: "x{\n", "truncated": lambda o, text: _truncated(text),
               "column_missing": _column_missing}


def marks(deck: str, value=lambda var: "1") -> str:
    """The log of the deck's `print "DEMCALIB ..."` lines, each `${var}` by `value(var)`."""
    lines = re.findall(r'^print\s+"(DEMCALIB [^"]*)"', deck, re.MULTILINE)
    return "\n".join(re.sub(r"\$\{(\w+)\}", lambda m: value(m.group(1)), ln) for ln in lines) + "\n"


def good_log(deck: str) -> str:
    """Marks that let a parser go on to read the files: flags and times 1, counts many."""
    return marks(deck, lambda var: "1000000" if var in COUNTS else "1")


def malformed_runs(deck: str) -> dict[str, dict[str, str]]:
    """Case name -> the files a damaged run leaves (beside its input files)."""
    files = {o.name: well_formed(o) for o in outputs(deck)}
    by_name = {o.name: o for o in outputs(deck)}
    log = good_log(deck)
    cases = {"no files": {}, "empty log": {LOG: ""} | files,
             "marks cut short": {LOG: "\n".join(ln.rsplit(" ", 1)[0] for ln in log.splitlines()) + "\n"} | files}
    if marks(deck, lambda var: "x") != marks(deck):          # marks that print values
        cases["marks without numbers"] = {LOG: marks(deck, lambda var: "x")} | files
    for damage, make in FILE_DAMAGE.items():
        cases[f"every output {damage}"] = {LOG: log} | {n: make(by_name[n], t) for n, t in files.items()}
    return cases

