"""The README's "Calibrate your own material" section, run as written: every `dem-calib`
command of its fenced code blocks, in order, through click's CliRunner on the package's
CLI, in a temporary folder holding a copy of the section's campaign files under
`campaigns/` (so their relative paths, `--out out/...` and the chained
`../out/own-material-steel/calibration.json`, are the repository's).

The `measure` commands and the light ones (`validate`, `design`, `status`, `card`) run for
real; `run` and `advise` launch every LIGGGHTS run on the FAKE launcher of the suite
(`fake_liggghts.FakeLauncher`): the funnel heap of `fake_liggghts_run`, and below, for the
single-particle tests, synthetic trajectories of known physics (the slip at atan of the
deck's friction, the roll decelerating at 5/7 g mu_r, the drop rebounding at the deck's
restitution), as `test_wall_tests.py` feeds their parsers. The real binary never runs.
"""

import json
import math
import re
import shlex
import shutil
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from click.testing import CliRunner

from dem_calib.cli import main
from dem_calib.campaign.loading import load_campaign
from dem_calib.execution.launcher import Outcome
from dem_calib.report.outputs import write_report as REAL_WRITE_REPORT
from fake_liggghts import FakeLauncher, fake_liggghts_run
from test_wall_tests import _rebound

REPO = Path(__file__).resolve().parents[1]
TITLE = "## Calibrate your own material"
G = 9.81


# --- the section's commands ----------------------------------------------------------------

def section() -> str:
    """The README's section, from its title to the next second-level title."""
    text = (REPO / "README.md").read_text()
    start = text.index(TITLE + "\n")
    end = text.find("\n## ", start + len(TITLE))
    return text[start:end if end > 0 else len(text)]


def commands(text: str) -> list[list[str]]:
    """Every `dem-calib ...` command of the fenced code blocks of `text`, split as a shell
    would (backslash continuations joined, comments dropped), without `dem-calib`."""
    out, language, block = [], None, []
    for line in text.splitlines():
        if line.startswith("```"):
            if language is None:
                language, block = line[3:].strip(), []
                continue
            if language in ("sh", "bash", "shell"):
                for command in "\n".join(block).replace("\\\n", " ").splitlines():
                    words = shlex.split(command, comments=True)
                    if words and words[0] == "dem-calib":
                        out.append(words[1:])
            language = None
        elif language is not None:
            block.append(line)
    assert language is None, "a code block of the section is not closed"
    return out


def campaign_files(text: str) -> list[str]:
    """The campaign files the section names (campaigns/....yaml)."""
    return sorted(set(re.findall(r"campaigns/[\w.-]+\.yaml", text)))


# --- the FAKE LIGGGHTS of the single-particle tests ----------------------------------------

def _pair(deck: str, name: str) -> float:
    """The particle-wall value (types 1-2) of a two-type `peratomtypepair` block."""
    return float(re.search(rf"{name} peratomtypepair 2 \S+ (\S+)", deck).group(1))


def _write(run_dir: Path, rows, title: str, marks: list[str]) -> None:
    (run_dir / "trajectory.txt").write_text(title + "\n" + "\n".join(" ".join(f"{v:.12g}" for v in r)
                                                                     for r in rows) + "\n")
    (run_dir / "log.liggghts").write_text("\n".join(f"DEMCALIB {m}" for m in marks) + "\nDEMCALIB done\n")


def _slip(run_dir: Path, s: dict, deck: str) -> None:
    """At rest until tan(phi) = mu, then sliding from rest down the plate."""
    mu, rate, r = _pair(deck, "coefficientFriction"), math.radians(s["tilt_rate_deg_s"]), 0.001
    phi_s, rows, t = math.atan(mu), [], 0.0
    while True:
        phi = rate * t
        disp = 1e-7 * phi / phi_s if phi < phi_s else \
            1e-7 + G * math.cos(phi_s) * (1 + mu * mu) * rate * ((phi - phi_s) / rate) ** 3 / 6
        rows.append([t, phi, disp])
        if disp > 2 * r:
            break
        t += 2e-3
    _write(run_dir, rows, "t phi s", [f"raft radius {r} particles 4", f"final state 1 time {t} phi {phi} s {disp} atoms 4"])


def _roll(run_dir: Path, s: dict, deck: str) -> None:
    """Down the slope rolling, a loss at its foot that falls with the restitution, then on
    the flat decelerating at 5/7 g mu_r until it stops."""
    mu_r, e, r = _pair(deck, "coefficientRollingFriction"), _pair(deck, "coefficientRestitution"), 0.001
    th, length = math.radians(s["slope_angle_deg"]), s["slope_length"]
    a_slope = 5 / 7 * G * (math.sin(th) - mu_r * math.cos(th))
    t_slope = math.sqrt(2 * length / a_slope)
    v_foot = (0.6 + 0.4 * e) * a_slope * t_slope
    a_flat = 5 / 7 * G * mu_r
    rows, t = [], 0.0
    while True:
        if t < t_slope:
            up, v = length - 0.5 * a_slope * t * t, a_slope * t
            rows.append([t, -up * math.cos(th) + r * math.sin(th), up * math.sin(th) + r * math.cos(th),
                         v * math.cos(th), -v * math.sin(th), v / r])
        else:
            tf = t - t_slope
            v = v_foot - a_flat * tf
            if v <= 0:
                break
            rows.append([t, 3 * r + v_foot * tf - 0.5 * a_flat * tf * tf, r - 1e-7, v, 0.0, v / r])
        t += 1e-3
    _write(run_dir, rows, "t x z vx vz omegay",
           [f"ball radius {r}", f"final state 1 time {t} x {rows[-1][1]} z {r} speed 0.0 atoms 1"])


def _drop(run_dir: Path, s: dict, deck: str) -> None:
    """A fall onto the 45-degree plate at the speed of the drop (`test_wall_tests._rebound`),
    its restitution the deck's and its tangential ratio falling with the deck's friction."""
    assert s["plate_angle_deg"] == 45.0, "the fake drop is on a 45-degree plate"
    e, mu = _pair(deck, "coefficientRestitution"), _pair(deck, "coefficientFriction")
    _rebound(run_dir, e=e, kt=0.75 - 0.5 * mu, speed=math.sqrt(2 * G * s["drop_height"]))


WALL_FAKES = {"incline_slip": _slip, "incline_roll": _roll, "collision": _drop}


def fake_run(run_dir: Path, timeout_s: float, calls: list | None = None):
    """The FAKE LIGGGHTS of this test: a heap by `fake_liggghts_run`, a single-particle test
    by its synthetic trajectory; `calls` collects the keys launched."""
    spec = json.loads((run_dir / "spec.json").read_text())
    if calls is not None:
        calls.append(run_dir.name)
    if spec["template"] == "funnel":
        return fake_liggghts_run(run_dir, timeout_s)
    WALL_FAKES[spec["template"]](run_dir, spec["settings"], (run_dir / "in.deck").read_text())
    return Outcome(0, 0.01, False)


def _stand_in_report(result):
    """A one-page FAKE report.pdf, written as the real one is (atomically): the real report
    is drawn once, by the last command writing the heap campaign's folder (`REAL_REPORT`),
    to keep this module under a minute (the report's own tests draw it in full)."""
    from dem_calib.manifest import atomic
    path = Path(result.out) / "report.pdf"
    with atomic(path) as tmp:
        tmp.write_bytes(b"%PDF-1.4\n% stand-in report of test_readme_own_material\n%%EOF\n")
    return path


#: the command whose report.pdf is drawn for real
REAL_REPORT = ("advise", "out/own-material-example")


# --- the section, run once -----------------------------------------------------------------

def _launcher(calls: list):
    """In place of `execution.launcher.Launcher`: the fake, appending each key to `calls`."""
    return lambda *a, **k: FakeLauncher(lambda run_dir, timeout_s: fake_run(run_dir, timeout_s, calls))


@pytest.fixture(scope="module")
def ran(tmp_path_factory):
    """Each command of the section in order, in a folder holding copies of its campaign
    files: [(args, exit code, output)], the folder and the run keys each command launched."""
    text = section()
    folder = tmp_path_factory.mktemp("own-material")
    for name in campaign_files(text):
        (folder / name).parent.mkdir(parents=True, exist_ok=True)
        shutil.copy(REPO / name, folder / name)
    results, launched = [], []
    with pytest.MonkeyPatch.context() as mp:
        mp.chdir(folder)
        for args in commands(text):
            calls = []
            mp.setattr("dem_calib.pipeline.Launcher", _launcher(calls))
            mp.setattr("dem_calib.simulate.Launcher", _launcher(calls))
            mp.setattr("dem_calib.report.outputs.write_report",
                       REAL_WRITE_REPORT if tuple(args[:2]) == REAL_REPORT else _stand_in_report)
            result = CliRunner().invoke(main, args)
            results.append((args, result.exit_code, result.output))
            launched.append(calls)
            assert result.exception is None or isinstance(result.exception, SystemExit), \
                f"dem-calib {shlex.join(args)}: {result.exception!r}\n{result.output}"
    return results, folder, launched


def _one(ran, *prefix, index=0):
    """(args, exit code, output) of the `index`th command starting with `prefix`."""
    found = [r for r in ran[0] if tuple(r[0][:len(prefix)]) == prefix]
    assert len(found) > index, f"the section has no `dem-calib {' '.join(prefix)}` command"
    return found[index]


def test_the_section_walks_from_lab_readings_to_the_card():
    words = [tuple(a[:2]) if a[0] == "measure" else (a[0],) for a in commands(section())]
    for needed in [("measure", "slip"), ("measure", "roll"), ("measure", "collision"), ("measure", "shear"),
                   ("validate",), ("design",), ("run",), ("advise",), ("card",)]:
        assert needed in words, needed
    assert words.index(("validate",)) < words.index(("run",)) < words.index(("advise",)) < words.index(("card",))


def _code(line: str) -> str:
    """A YAML line without its comment."""
    return re.sub(r"\s*#.*$", "", line).rstrip()


def test_the_section_shows_the_campaign_files_as_they_are():
    """The first YAML block is the step-1 file without its header comments; every line of
    the second (comments aside) is a line of the step-2 file."""
    blocks = re.findall(r"^```yaml\n(.*?)^```", section(), flags=re.S | re.M)
    steel = (REPO / "campaigns/own-material-steel.yaml").read_text()
    assert blocks[0] == steel[steel.index("\nname:") + 1:]
    heap = {_code(line) for line in (REPO / "campaigns/own-material-example.yaml").read_text().splitlines()}
    for line in blocks[1].splitlines():
        assert _code(line) in heap, line


def test_every_command_of_the_section_succeeds(ran):
    for args, code, output in ran[0]:
        assert code == 0, f"dem-calib {shlex.join(args)} exited {code}:\n{output[-3000:]}"
        assert "Traceback" not in output


def _rows(output: str) -> dict[tuple[str, str], tuple[float, float, int]]:
    """(test, response) -> (value, std, n) of the measurement rows `measure` printed."""
    out = {}
    for m in re.finditer(r"^([\w.-]+),(\w+),([-+\d.e]+),([-+\d.e]+),(\d+)$", output, flags=re.M):
        out[(m[1], m[2])] = (float(m[3]), float(m[4]), int(m[5]))
    return out


def test_the_campaign_holds_the_rows_measure_printed(ran):
    """The step-1 campaign's measurements are the rows the section's `measure` commands
    print for its readings, pasted as printed (test names the templates' own)."""
    printed = {}
    for kind in ("slip", "roll", "collision"):
        printed |= _rows(_one(ran, "measure", kind)[2])
    folder = ran[1]
    steel = load_campaign(folder / "campaigns/own-material-steel.yaml")
    assert len(steel.measurements) == 3
    for m in steel.measurements:
        assert m.test == steel.tests[m.test].template
        value, std, n = printed[(m.test, m.response)]
        assert (m.value, m.std, m.n) == (value, std, n), m


def test_measure_shear_reads_a_dry_sand(ran):
    _, _, output = _one(ran, "measure", "shear")
    phi = float(re.search(r"friction angle phi: ([\d.]+)", output).group(1))
    assert 25 < phi < 40 and "cohesionless" in output
    assert {response for _, response in _rows(output)} == {"shear_strength"}


def test_validate_passes_both_campaigns_without_a_warning(ran):
    checked = [r for r in ran[0] if r[0][0] == "validate"]
    assert len(checked) == 2
    for args, code, output in checked:
        assert code == 0 and ": ok (" in output and "warning" not in output.lower(), output


def test_design_writes_the_central_composite(ran):
    args, code, output = _one(ran, "design")
    folder = ran[1]
    campaign = load_campaign(folder / args[1])
    stage = campaign.stages[0]
    k = len(campaign.parameters)
    table = pd.read_csv(folder / args[args.index("--out") + 1] / f"design_1-{stage.kind}.csv")
    assert stage.kind == "central_composite" and len(table) == 2 ** k + 2 * k + stage.centre_points == 11
    for name, r in campaign.parameters.items():
        assert table[name].between(r.low, r.high).all()


def _out(ran, campaign_name: str) -> Path:
    args = next(a for a, _, _ in ran[0] if a[0] == "run" and campaign_name in a[1])
    return ran[1] / args[args.index("--out") + 1]


@pytest.mark.parametrize("name", ["own-material-steel", "own-material-example"])
def test_run_calibrates_every_parameter_with_an_interval(ran, name):
    out = _out(ran, name)
    cal = json.loads((out / "calibration.json").read_text())
    assert cal["verified"] and cal["met"]
    campaign = load_campaign(ran[1] / f"campaigns/{name}.yaml")
    assert set(cal["parameters"]) == set(campaign.parameters)
    for key, p in cal["parameters"].items():
        lo, hi = p["interval_95"]
        r = campaign.parameters[key]
        assert r.low <= lo <= p["value"] <= hi <= r.high, (key, p)
    for file in ("runs.csv", "report.pdf", "material.json", "material.liggghts", "parameters.csv",
                 "verification.csv", "family.csv", "outputs.json"):
        assert (out / file).stat().st_size > 0, file
    assert list(out.glob("anova_*.csv"))


def test_the_heap_campaign_s_report_is_drawn_in_full(ran):
    out = _out(ran, "own-material-example")
    assert len(re.findall(rb"/Type\s*/Page[^s]", (out / "report.pdf").read_bytes())) > 1
    assert len(list((out / "figures").glob("*.png"))) > 1


def test_status_reads_the_finished_folder(ran):
    args, code, output = _one(ran, "status")
    assert "done" in output and "failed" not in output and "outputs: complete" in output, output


@pytest.mark.xfail(strict=True, reason="status counts only the advise stage's runs as the campaign's: the advise "
                   "stage's own Runner (stages/advise.py) starts an empty key set, and the progress journal it "
                   "writes last holds only its keys, so the design's and verification's runs are listed as "
                   "'from before an edit'")
def test_status_counts_every_run_of_the_campaign(ran):
    args, code, output = _one(ran, "status")
    out = ran[1] / args[1]
    result = CliRunner().invoke(main, ["status", str(out), "--json"])
    doc = json.loads(result.stdout)
    assert doc["runs"] == len(list((out / "runs").iterdir())) and doc["other"] == []


def test_the_sand_steel_step_identifies_its_three_parameters(ran):
    cal = json.loads((_out(ran, "own-material-steel") / "calibration.json").read_text())
    assert all(p["identified"] for p in cal["parameters"].values())


def test_the_heap_leaves_a_family_and_the_advisor_names_what_pins_it(ran):
    out = _out(ran, "own-material-example")
    cal = json.loads((out / "calibration.json").read_text())
    assert not any(p["identified"] for p in cal["parameters"].values())
    advice = json.loads((out / "advise.json").read_text())
    first = advice["candidates"][0]
    assert first["template"] == "incline_slip" and first["wall"] == "sand"
    assert "sand-sand.static_friction" in first["pins"]


def test_the_heap_campaign_runs_the_heaps_the_section_counts(ran):
    """23 heaps (11 design, 4 verification, 8 for the advisor) and 8 slips."""
    index = next(i for i, (a, _, _) in enumerate(ran[0]) if a[0] == "run" and "own-material-example" in a[1])
    out = _out(ran, "own-material-example")
    templates = [json.loads((out / "runs" / key / "spec.json").read_text())["template"] for key in ran[2][index]]
    assert (templates.count("funnel"), templates.count("incline_slip"), len(templates)) == (23, 8, 31)
    assert "23 heaps" in " ".join(section().split())


def test_advise_on_the_finished_folder_reuses_every_run(ran):
    index = next(i for i, (a, _, _) in enumerate(ran[0]) if a[0] == "advise")
    assert ran[2][index] == [], "advise launched runs the run before it had made"


def test_card_sizes_every_block_to_the_types_given(ran):
    args, code, output = _one(ran, "card")
    types = args[args.index("--types") + 1].split(",")
    card = (ran[1] / args[1] / f"material-{len(types)}types.liggghts").read_text()
    for prop in ("coefficientRestitution", "coefficientFriction", "coefficientRollingFriction"):
        assert re.search(rf"{prop} peratomtypepair {len(types)} ", card), prop
    assert re.search(rf"youngsModulus peratomtype( \S+){{{len(types)}}}\n", card)
    # sand-sand from the heap, both steel types sand-steel from step 1's calibration
    friction = np.array(re.search(r"coefficientFriction peratomtypepair 3 (.*)", card).group(1).split(),
                        dtype=float).reshape(3, 3)
    heap = json.loads((_out(ran, "own-material-example") / "calibration.json").read_text())["parameters"]
    steel = json.loads((_out(ran, "own-material-steel") / "calibration.json").read_text())["parameters"]
    assert friction[0, 0] == pytest.approx(heap["sand-sand.static_friction"]["value"], rel=1e-5)
    assert friction[0, 1] == friction[0, 2] == pytest.approx(steel["sand-steel.static_friction"]["value"], rel=1e-5)


def test_the_command_table_lists_every_command():
    """Every command of `dem-calib --help` (and every `measure` reduction) has a row in the
    README's command table."""
    text = (REPO / "README.md").read_text()
    table = text[text.index("## Commands\n"):text.index("\n## ", text.index("## Commands\n") + 1)]
    rows = [line for line in table.splitlines() if line.startswith("| `dem-calib ")]
    names = [(name,) for name in main.commands if name != "measure"] + \
        [("measure", name) for name in main.commands["measure"].commands]
    for name in names:
        assert any(row.startswith(f"| `dem-calib {' '.join(name)} ") for row in rows), name
