"""dem-calib command line: parse arguments, call the library, map errors to exit codes.

Exit status: 0 success, 1 finished with failed runs or an unmet target (with a closing
summary of why), 2 bad input, 3 the machine refused (no space, no permission, a file
where a folder should be).
"""

from __future__ import annotations

import errno
import json
import signal
import sys
from pathlib import Path

import click
from pydantic import ValidationError

from .campaign.loading import CampaignErrors, check_campaign, load_campaign

from .source import CampaignError
from .decks.render import DeckError
from .execution.launcher import EngineMissing
from .execution.store import StoreBusy
from .manifest import Incomplete


class UserError(click.ClickException):
    """A user mistake: one message, exit 2. Raise it `from` the error it explains, so that
    --debug can show that error's traceback (and --json its file, line and field).
    ``errors``: the structured errors (dicts with file, line, field, message) when the
    message sums up several; ``extra``: more keys of the --json error document."""
    exit_code = 2

    def __init__(self, message: str, errors: list[dict] | None = None, extra: dict | None = None):
        super().__init__(message)
        self.errors, self.extra = errors, extra or {}


class MachineError(click.ClickException):
    """The machine refused (a full disk, no permission): one message naming the path and
    the cause, exit 3."""
    exit_code = 3


#: errors that are the user's mistakes wherever they arise
USER_ERRORS = (CampaignError, DeckError, EngineMissing, StoreBusy, Incomplete)

#: errno -> what to do, for the errors of the machine rather than of the input
MACHINE_ERRORS = {
    errno.ENOSPC: "free space on that disk (finished runs are kept) and run the same command again",
    errno.EDQUOT: "free space within your quota (finished runs are kept) and run the same command again",
    errno.EACCES: "it is not writable by you: use another --out, or mend its permissions",
    errno.EPERM: "it is not writable by you: use another --out, or mend its permissions",
    errno.EROFS: "it is on a read-only file system: use another --out",
    errno.ENOTDIR: "a part of that path is a file, not a folder: use another --out",
    errno.EMFILE: "too many open files: raise the limit (ulimit -n) or lower --jobs",
    errno.ENFILE: "too many open files on this machine: lower --jobs",
}


def machine_error(exc: OSError) -> MachineError:
    """One message for an OSError of the machine: the path, the cause, what to do."""
    where = exc.filename if exc.filename is not None else "a file"
    error = MachineError(f"{where}: {exc.strerror or exc}; {MACHINE_ERRORS[exc.errno]}")
    error.errors = [{"file": None if exc.filename is None else str(exc.filename), "line": None,
                     "field": None, "message": f"{exc.strerror or exc}; {MACHINE_ERRORS[exc.errno]}"}]
    return error


def _error_item(exc) -> dict | None:
    """file, line, field, message of an error that carries them (CampaignError: file, line,
    field; TableError: file, line, column), else None."""
    if not (hasattr(exc, "file") and hasattr(exc, "message")):
        return None
    field = getattr(exc, "field", None) or getattr(exc, "column", None)
    return {"file": None if exc.file is None else str(exc.file), "line": getattr(exc, "line", None),
            "field": field or None, "message": str(exc.message)}


def error_items(exc: BaseException) -> list[dict]:
    """The structured errors behind a command's failure, for --json: those the error (or the
    error it was raised from) carries; else one item with the message and null file, line
    and field (an option's name as the field for click's own usage errors)."""
    given = getattr(exc, "errors", None)
    if isinstance(given, list) and given and all(isinstance(e, dict) for e in given):
        return given
    for e in (exc, exc.__cause__, exc.__context__):
        if isinstance(e, CampaignErrors):
            return [_error_item(x) for x in e.errors]
        item = _error_item(e) if e is not None else None
        if item is not None:
            return [item]
    field = None
    param = getattr(exc, "param", None)
    if param is not None:
        field = (param.opts[0] if getattr(param, "opts", None) else None) or param.name
    message = exc.format_message() if isinstance(exc, click.ClickException) else str(exc)
    return [{"file": None, "line": None, "field": field, "message": message}]


def error_document(exc: BaseException, exit_code: int) -> dict:
    """The one JSON object a failed command prints with --json."""
    message = exc.format_message() if isinstance(exc, click.ClickException) else str(exc)
    return {"error": message, "errors": error_items(exc), "exit_code": exit_code} | getattr(exc, "extra", {})


def _flag(key: str):
    def callback(ctx, param, value):
        if value:
            ctx.meta[key] = True
    return callback


class Commands(click.Group):
    """Every command gets --json and --debug, handled here once: --json prints the
    command's result as JSON (`_say`); a user mistake becomes one message and exit 2, with
    no traceback unless --debug."""

    def add_command(self, cmd, name=None):
        if not isinstance(cmd, click.Group):
            cmd.params.append(click.Option(["--json"], is_flag=True, expose_value=False, is_eager=True,
                                           callback=_flag("dem_calib.json"),
                                           help="Print the result as JSON (progress stays on stderr)."))
            cmd.params.append(click.Option(["--debug"], is_flag=True, expose_value=False, is_eager=True,
                                           callback=_flag("dem_calib.debug"), help="Show tracebacks."))
        super().add_command(cmd, name)

    def parse_args(self, ctx, args):
        if ctx.parent is None:                  # the whole command line, for --json on usage errors
            ctx.meta["dem_calib.argv"] = list(args)
        return super().parse_args(ctx, args)

    def invoke(self, ctx):
        if ctx.parent is not None:
            return self._invoke(ctx)
        try:
            return self._invoke(ctx)
        except click.ClickException as exc:     # the top command: --json says the error as JSON
            if not _json_wanted(ctx):
                raise
            code = exc.exit_code
            click.echo(json.dumps(error_document(exc, code), indent=2, default=str))
            exc.show()
            raise click.exceptions.Exit(code) from None
        except (click.exceptions.Exit, click.Abort, KeyboardInterrupt, SystemExit):
            raise
        except Exception as exc:                # a bug: still one JSON object, the traceback on stderr
            if not _json_wanted(ctx) or ctx.meta.get("dem_calib.debug"):
                raise
            import traceback
            traceback.print_exc()
            click.echo(json.dumps({"error": f"internal error: {type(exc).__name__}: {exc} (a bug in "
                                            "dem-calib; the traceback is on stderr)",
                                   "errors": [{"file": None, "line": None, "field": None, "message": str(exc)}],
                                   "exit_code": 1}, indent=2, default=str))
            raise click.exceptions.Exit(1) from None

    def _invoke(self, ctx):
        try:
            return super().invoke(ctx)
        except (UserError, *USER_ERRORS) as exc:
            if not ctx.meta.get("dem_calib.debug"):
                if isinstance(exc, UserError):
                    raise
                raise UserError(str(exc), error_items(exc)) from None
            raise exc.__cause__ if isinstance(exc, UserError) and exc.__cause__ else exc
        except OSError as exc:
            if exc.errno not in MACHINE_ERRORS or ctx.meta.get("dem_calib.debug"):
                raise
            raise machine_error(exc) from None


def _json_wanted(ctx) -> bool:
    """--json was given (parsed, or on the command line before click could parse it)."""
    if ctx.meta.get("dem_calib.json"):
        return True
    argv = ctx.meta.get("dem_calib.argv", [])
    return "--json" in (argv[:argv.index("--")] if "--" in argv else argv)


def _as_json() -> bool:
    return bool(click.get_current_context().meta.get("dem_calib.json"))


def _say(data, text: str) -> None:
    """A command's result: `text` for a person, or `data` as JSON with --json."""
    click.echo(json.dumps(data, indent=2, default=str) if _as_json() else text)


def _default_out(out, *parts) -> Path:
    """--out, or out/<parts> (every command that writes files defaults the same way)."""
    return Path(out) if out else Path("out", *parts)


def _interrupt(signum, frame):
    """A batch system's SIGTERM cancels like Ctrl-C: runs in flight are killed, not recorded."""
    raise KeyboardInterrupt


@click.group(cls=Commands)
@click.version_option()
def main():
    """Calibrate DEM contact parameters against bench tests simulated with LIGGGHTS."""


def _check_decks(c, source) -> None:
    """Build every measured test's deck at the ranges' corners: a bench test's impossible
    geometry is bad input (file and test named), not a crash in the middle of a campaign."""
    from .execution.build import build_run
    from .space import FactorSpace
    space = FactorSpace.of(c)
    for corner in (-1.0, 1.0):
        for test in {m.test for m in c.measurements}:
            try:
                build_run(c, test, space.values([corner] * len(space.names)), 0, "validate")
            except ValueError as exc:           # at the test's line of the file
                from .source import field_error, read_yaml
                raise field_error(source, read_yaml(source)[0], ("tests", test), str(exc)) from None


def _warn(c) -> None:
    """Print a campaign's implausible values (to stderr, with file:line:field)."""
    for w in getattr(c, "warnings", []):
        click.echo(f"warning: {w}", err=True)


def _load(campaign):
    """load_campaign with this machine's profile (`execution.profile`), its warnings printed."""
    from .execution.profile import with_machine
    c = with_machine(load_campaign(campaign))
    _warn(c)
    return c


def _engine_error(source) -> CampaignError | None:
    """The engine's executable cannot be found: an error naming engine.executable."""
    import shutil
    from .source import field_error, read_yaml
    doc, data = read_yaml(source)
    engine = data.get("engine") if isinstance(data.get("engine"), dict) else {}
    exe = engine.get("executable", "liggghts")
    if not isinstance(exe, str):
        return None
    if shutil.which(exe) or (Path(exe).is_file() and Path(exe).stat().st_mode & 0o111):
        return None
    return field_error(source, doc, ("engine", "executable"),
                       f"{exe!r} is not found on PATH (a typo? Debian's LIGGGHTS is 'liggghts': "
                       "apt-get install -y liggghts)")


@main.command(short_help='Check a campaign: schema, ranges, templates, decks.')
@click.argument("campaign", type=click.Path(dir_okay=False))
def validate(campaign):
    """Check a campaign file: schema, ranges, plausibility, templates and rendered decks;
    every error of the file at once, in file order, and every warning."""
    c, errors, warnings = check_campaign(campaign)
    for w in warnings:
        click.echo(f"warning: {w}", err=True)
    from .execution.profile import sets_executable, with_machine
    engine = None if sets_executable() else _engine_error(campaign)
    if c is not None:
        try:
            with_machine(c)
        except CampaignError as exc:
            errors.append(exc)
    if engine and not any(e.field.startswith("engine") for e in errors):
        errors.append(engine)
    if errors:
        errors = sorted(errors, key=lambda e: (e.file != campaign, e.file, e.line or 0))
        every = CampaignErrors(errors)
        raise UserError(str(every), error_items(every),
                        {"campaign": campaign, "ok": False, "warnings": warnings}) from every
    _check_decks(c, campaign)
    counts = {"parameters": len(c.parameters), "tests": len(c.tests),
              "measurements": len(c.measurements) + sum(len(level.measurements) for level in c.levels),
              "stages": len(c.stages)} | ({"levels": len(c.levels)} if c.levels else {})
    _say({"campaign": campaign, "ok": True, **counts, "errors": [], "warnings": warnings},
         f"{campaign}: ok (" + ", ".join(_n(v, k.rstrip("s")) for k, v in counts.items())
         + (f", {_n(len(warnings), 'warning')}" if warnings else "") + ")")


@main.command(short_help='Response surface and ANOVA of any CSV table.')
@click.argument("table", type=click.Path())
@click.option("--factor", "factors", multiple=True, required=True, metavar="NAME:LOW:HIGH",
              help="A factor column and its actual values at coded -1 and +1; repeat, letters A, B, ... follow this order.")
@click.option("--response", required=True, metavar="COLUMN", help="Column of the response.")
@click.option("--model", type=click.Choice(["auto", "linear", "2fi", "quadratic"]), default="auto",
              show_default=True, help="Polynomial order; auto picks it from Design-Expert's fit summary.")
@click.option("--target", type=float, default=None, help="Solve the surface for this response value.")
@click.option("--reduce", "reduce_terms", is_flag=True, help="Backward elimination of terms with p > 0.1 (hierarchical).")
@click.option("--out", type=click.Path(file_okay=False), default=None,
              help="Folder for anova.csv and fit.json (default: out/fit-<table name>).")
def fit(table, factors, response, model, target, reduce_terms, out):
    """Fit a response surface to TABLE (CSV, factors in actual units); write OUT/anova.csv
    and OUT/fit.json. Exit 1 when --target is outside what the ranges can give."""
    from .analysis.table_fit import TableError, fit_document, fit_table, parse_factor, summary_text, write_fit
    try:
        result = fit_table(table, [parse_factor(f) for f in factors], response, model=model,
                           reduce_terms=reduce_terms, target=target)
        for w in result.data_warnings:
            click.echo(f"warning: {w}", err=True)
        written = write_fit(result, _default_out(out, f"fit-{Path(table).stem}"))
    except TableError as exc:
        raise UserError(str(exc)) from exc
    _say(fit_document(result) | {"written": [str(p) for p in written]},
         summary_text(result) + "\nwrote " + ", ".join(str(p) for p in written))
    if result.solution is not None and not result.solution.reachable:
        sys.exit(1)


@main.command(short_help="Print and write the first design stage's matrix.")
@click.argument("campaign", type=click.Path(dir_okay=False))
@click.option("--out", type=click.Path(file_okay=False), default=None,
              help="Folder for design_<stage>.csv (default: out/<campaign name>).")
def design(campaign, out):
    """Print and write the design matrix (coded and actual, standard and run order) of
    CAMPAIGN's first design stage; later stages depend on earlier results."""
    from .design import designs_text, stage_designs, write_designs
    from .space import FactorSpace
    c = load_campaign(campaign)
    try:
        designs = stage_designs(c)
    except ValueError as exc:
        raise UserError(f"{campaign}: {exc}") from None
    written = write_designs(designs, _default_out(out, c.name))
    _say({"designs": [{"stage": d.stage, "note": d.note,
                       "runs": None if d.table is None else d.table.to_dict("records")} for d in designs],
          "written": [str(p) for p in written]},
         designs_text(designs, FactorSpace.of(c).names, written))


@main.group(cls=Commands, short_help='Reduce lab measurements to contact parameters.')
def measure():
    """Reduce lab measurements to contact parameters (mean, std, n; SI units).
    Repeat an option for repeated readings; a single value holds for every repeat."""


def _reduce(fn, **readings):
    from .campaign.lab_readings import text
    try:
        r = fn(**readings)
    except ValueError as exc:
        raise UserError(str(exc)) from None
    _say(r.as_dict(), text(r))


@measure.command(short_help='Static friction = tan(slip angle) on a tilting plate.')
@click.option("--angle", "angle_deg", multiple=True, type=float, required=True, help="Slip angle, degrees (Eq. 11).")
def slip(angle_deg):
    """Static friction = tan(slip angle) of a sample on a tilting plate."""
    from .campaign import lab_readings as m
    _reduce(m.slip, angle_deg=angle_deg)


@measure.command(short_help='Rolling friction by Eq. 12 of a ball rolled off a slope.')
@click.option("--slope-length", "slope_length_m", multiple=True, type=float, required=True, help="L: release point to the slope's foot, m.")
@click.option("--slope-angle", "slope_angle_deg", multiple=True, type=float, required=True, help="theta, degrees.")
@click.option("--roll-distance", "roll_distance_m", multiple=True, type=float, required=True, help="S: roll on the flat, m.")
@click.option("--height", "height_m", multiple=True, type=float, help="H, m (checked against L sin theta).")
def roll(slope_length_m, slope_angle_deg, roll_distance_m, height_m):
    """Rolling friction by Eq. 12, H / (L cos theta + S), of a ball rolled off a slope."""
    from .campaign import lab_readings as m
    _reduce(m.roll, slope_length_m=slope_length_m, slope_angle_deg=slope_angle_deg,
            roll_distance_m=roll_distance_m, height_m=height_m or None)


@measure.command(short_help='Normal restitution of a drop onto an inclined plate.')
@click.option("--drop-height", "drop_height_m", multiple=True, type=float, required=True, help="H1: drop above the impact point, m.")
@click.option("--landing-distance", "landing_distance_m", multiple=True, type=float, required=True, help="S1: landing beyond the plate's foot, m.")
@click.option("--plate-length", "plate_length_m", multiple=True, type=float, required=True, help="S2: impact point to the floor along the plate, m.")
@click.option("--flight-time", "flight_time_s", multiple=True, type=float, required=True, help="t2: rebound to landing, s.")
@click.option("--plate-angle", "plate_angle_deg", multiple=True, type=float, default=(45.0,), show_default=True, help="alpha, degrees.")
@click.option("--fall-time", "fall_time_s", multiple=True, type=float, help="t1: release to impact, s (checked against sqrt(2 H1 / g)).")
def collision(drop_height_m, landing_distance_m, plate_length_m, flight_time_s, plate_angle_deg, fall_time_s):
    """Normal restitution and speed ratio of a drop onto an inclined plate (Eqs. 13-16)."""
    from .campaign import lab_readings as m
    _reduce(m.collision, drop_height_m=drop_height_m, landing_distance_m=landing_distance_m,
            plate_length_m=plate_length_m, flight_time_s=flight_time_s, plate_angle_deg=plate_angle_deg,
            fall_time_s=fall_time_s or None)


def _stresses(option: str, values) -> list[float]:
    """Repeated stress options as numbers (Pa); a non-number is a ValueError naming the option."""
    out = []
    for v in values:
        try:
            out.append(float(v))
        except ValueError:
            raise ValueError(f"{option} {v!r} is not a number (Pa)") from None
    return out


@measure.command(short_help='Cohesion and friction angle from direct shear rows.')
@click.option("--normal-stress", "normal_stress", multiple=True, metavar="PA",
              help="sigma: normal stress of one row, Pa; repeat, one per row (at least 3 rows, 2 stresses).")
@click.option("--shear-stress", "shear_stress", multiple=True, metavar="PA",
              help="tau: shear stress at failure of the same row, Pa; repeat, in --normal-stress order.")
@click.option("--test-prefix", default="shear", show_default=True,
              help="Campaign test names of the rows: <prefix>_<normal stress in kPa>kpa.")
def shear(normal_stress, shear_stress, test_prefix):
    """Cohesion c and friction angle phi (Mohr-Coulomb, tau = c + sigma tan phi, least
    squares) with standard errors from direct shear rows (ASTM D3080), and the campaign's
    shear_strength rows and direct_shear test blocks, one per normal stress."""
    from .campaign import lab_readings as m
    try:
        r = m.shear(_stresses("--normal-stress", normal_stress), _stresses("--shear-stress", shear_stress),
                    test_prefix)
    except ValueError as exc:
        raise UserError(str(exc)) from exc
    _say(r.as_dict(), m.shear_text(r))


@main.command(short_help='Picking-wheel tooth trajectory and design numbers.')
@click.option("--forward-speed", type=float, required=True, help="v0: forward speed of the machine, m/s.")
@click.option("--rpm", type=float, required=True, help="n: wheel speed, rev/min.")
@click.option("--radius", type=float, required=True, help="R: hub to tooth tip, m.")
@click.option("--teeth", type=int, required=True, help="z: teeth on one circumference.")
@click.option("--depth", type=float, required=True, help="Soil depth the teeth must clear, m (Eq. 10).")
@click.option("--penetration", type=float, default=None,
              help="h: deepest tip below the soil surface, m; checked by Eq. 10 (exit 1 if it fails).")
@click.option("--rotation", type=click.Choice(["up-cut", "down-cut"]), default="up-cut", show_default=True,
              help="up-cut: the tip moves forward at its lowest point (the study's Eq. 1); "
                   "down-cut: backward, turning like the ground wheels.")
@click.option("--out", type=click.Path(file_okay=False), default=None,
              help="Folder for kinematics.json, trajectory.csv and trajectories.png (default: out/kinematics).")
def kinematics(forward_speed, rpm, radius, teeth, depth, penetration, rotation, out):
    """Tooth-tip trajectory of the elastic-tooth picking wheel and its design numbers
    (reference study Eqs. 1-10): omega, lambda, pitch, protrusion height h0, depth check."""
    from .kinematics import design
    from .report.kinematics import table_text, write_kinematics
    try:
        d = design(forward_speed, rpm, radius, teeth, depth, penetration, rotation)
    except ValueError as exc:
        raise UserError(str(exc)) from exc
    out = _default_out(out, "kinematics")
    try:
        written = write_kinematics(d, out)
    except OSError as exc:
        raise UserError(f"--out {out}: {exc.strerror or exc}") from None
    _say(d.as_dict() | {"written": [str(p) for p in written]},
         table_text(d) + "\nwrote " + ", ".join(str(p) for p in written))
    if d.depth_ok is False:
        sys.exit(1)


@main.command(short_help="A published study's values beside dem-calib's outputs.")
@click.argument("study", type=click.Path(dir_okay=False))
@click.argument("outputs", nargs=-1, metavar="[NAME=]OUT_DIR...")
@click.option("--out", type=click.Path(file_okay=False), default=None,
              help="Folder for replication.csv and replication.pdf (default: out/replication).")
def replicate(study, outputs, out):
    """Set a study's published values (STUDY.yaml) beside dem-calib's outputs: campaign
    folders (named by their campaign) and `simulate` folders (named by their test, or
    NAME=DIR); write OUT/replication.csv and OUT/replication.pdf. Values of outputs not
    given are left empty."""
    from .report.replication import replicate as replicate_study
    names, folders = [], []
    for arg in outputs:
        name, sep, folder = arg.partition("=")
        named = sep and name and not Path(arg).exists()
        names.append(name if named else None)
        folders.append(folder if named else arg)
    out = _default_out(out, "replication")
    try:
        table, written, missing = replicate_study(study, folders, names, out)
    except OSError as exc:
        raise UserError(f"--out {out}: {exc.strerror or exc}") from None
    shown = table[table.group.isin(["replication", "validation"])]
    text = shown[["quantity", "study", "dem_calib", "difference_percent"]].to_string(
        index=False, na_rep="-", float_format=lambda v: f"{v:.4g}")
    if missing:
        text += "\noutputs not given (their values are empty): " + ", ".join(missing)
    records = json.loads(table.to_json(orient="records"))       # NaN -> null
    _say({"rows": records, "outputs_missing": missing, "written": [str(p) for p in written]},
         text + "\nwrote " + ", ".join(str(p) for p in written))


def _executor(name: str, scheduler: str | None, jobs: int, mpi_ranks: int):
    """The executor of `run --executor`; a remote scheduler is reached now (exit 2 if not)."""
    if name == "local":
        from .execution.local import LocalExecutor
        return LocalExecutor(jobs)
    from .execution.dask import DaskExecutor, DaskUnavailable, _import_distributed
    try:
        _import_distributed()
        executor = DaskExecutor(scheduler) if scheduler else DaskExecutor(n_workers=jobs)
        if scheduler:
            executor.connect(mpi_ranks)
    except DaskUnavailable as exc:
        raise UserError(str(exc)) from None
    return executor


@main.command(short_help='Run every stage of a campaign; resumes finished runs.')
@click.argument("campaign", type=click.Path(dir_okay=False))
@click.option("--out", type=click.Path(file_okay=False), default=None,
              help="Output folder (default: out/<campaign name>).")
@click.option("--jobs", type=click.IntRange(1), default=None, help="Runs at once (default: engine.jobs).")
@click.option("--executor", "executor_name", type=click.Choice(["local", "dask"]), default="local",
              show_default=True, help="local: a process pool here; dask: Dask workers (a LocalCluster "
              "of --jobs workers, or the cluster of --scheduler).")
@click.option("--scheduler", default=None, metavar="ADDR|FILE",
              help="Dask scheduler address (tcp://host:port) or scheduler file (JSON); needs --executor dask.")
@click.option("--retry-failed", is_flag=True,
              help="Run failed runs again, permanent failures too (transient ones are tried again anyway).")
def run(campaign, out, jobs, executor_name, scheduler, retry_failed):
    """Run every stage of CAMPAIGN; re-running resumes and skips finished runs, and tries
    runs that failed for the machine's reasons (timeout, killed, no space) again."""
    if scheduler is not None and executor_name != "dask":
        raise UserError("--scheduler needs --executor dask")
    if scheduler is not None and jobs is not None:
        raise UserError("--jobs does not apply with --scheduler: the cluster's workers "
                        "(their --resources cores=N) decide how many runs go at once")
    if scheduler is not None and not Path(scheduler).is_file() and (
            not scheduler.strip() or any(ch.isspace() for ch in scheduler)):
        raise UserError(f"--scheduler {scheduler!r}: expected an address like tcp://host:8786 "
                        "or a scheduler file")
    c = _load(campaign)
    _check_decks(c, campaign)
    executor = _executor(executor_name, scheduler, jobs or c.engine.jobs, c.engine.mpi_ranks)
    out = _default_out(out, c.name)
    try:
        if not c.levels:
            doc = _run_and_report(c, out, jobs, executor, retry_failed)
        else:
            doc = _run_levels(c, out, jobs, executor, retry_failed)
    finally:
        getattr(executor, "close", lambda: None)()
    _finish(doc)


def _finish(doc: dict) -> None:
    """Print a run's --json document; exit 1 when it gives reasons."""
    if _as_json():
        _say(doc, "")
    if doc["exit_reasons"]:
        sys.exit(1)


def _run_levels(c, out: Path, jobs, executor, retry_failed: bool) -> dict:
    """Each moisture level in turn into out/levels/<name>/ (one shared run store), then
    levels.csv and levels.pdf; the --json document of every level, whose exit reasons
    (prefixed by their level) make the command exit 1."""
    from .manifest import begin
    from .pipeline import level_folder
    from .progress import Progress
    from .report.levels import level_lines, level_rows, write_levels
    progress, docs = Progress(), []
    out.mkdir(parents=True, exist_ok=True)
    begin(out)
    for j, level in enumerate(c.levels):
        progress.log(f"level {level.name} (moisture {level.moisture:.3g} kg/kg)")
        docs.append(_run_and_report(c.at_level(j), level_folder(out, level.name), jobs, executor, retry_failed)
                    | {"level": level.name, "moisture": level.moisture})
    written = write_levels(c, out)
    for line in level_lines(level_rows(c, out)):
        progress.log(line)
    progress.log("wrote " + ", ".join(str(p) for p in written))
    reasons = [f"level {d['level']}: {r}" for d in docs for r in d["exit_reasons"]]
    return {"out": str(out), "levels": docs, "exit_reasons": reasons, "written": [str(p) for p in written]}


def _run_and_report(c, out: Path, jobs, executor, retry_failed: bool = False) -> dict:
    """Run campaign `c` into `out` (resuming), write its tables and report, then the
    manifest, all while holding the folder; its --json document, whose exit_reasons
    (logged) say why the command exits 1 (runs failed, a target missed)."""
    from .execution.dask import StoreNotShared
    from .pipeline import calibrate
    from .progress import Progress
    from .report.closing import advice_sentences, exit_reasons
    from .stages.advise import AdviceResult
    from .stages.loop import LoopResult
    from .numbers import fmt_pm
    from .benchtests import response_unit
    signal.signal(signal.SIGTERM, _interrupt)
    progress = Progress()
    try:
        result, written = calibrate(c, out, jobs=jobs, progress=progress, executor=executor,
                                    retry_failed=retry_failed)
    except KeyboardInterrupt:
        progress.log("interrupted: finished runs are kept; the folder's outputs count as incomplete "
                     "(no outputs.json) until the same command is run again")
        sys.exit(130)
    except StoreNotShared as exc:
        raise UserError(str(exc)) from None
    except OSError as exc:
        if exc.filename is None:              # a write deep in a writer: the folder it wrote to
            exc.filename = str(out)
        raise
    cal = result.calibration
    for check in cal.get("verification", []):
        unit = response_unit(c, check["test"], check["response"])
        progress.log(f"verification {check['test']}.{check['response']}: measured "
                     f"{fmt_pm(check['measured'], check.get('measured_std'), unit, True)}, simulated "
                     f"{fmt_pm(check['simulated_mean'], check['simulated_std'], unit, True)} (n={check['n']}), "
                     f"met={check['met']}")
    loop, advice = (getattr(result.latest(kind), field, None) or {}
                    for kind, field in ((LoopResult, "loop"), (AdviceResult, "advice")))
    if loop:
        progress.log(f"loop: {loop.get('conclusion')}")
    if advice:
        progress.log(f"advice: {advice['advice']}")
    for line in advice_sentences(cal.get("advice_check") or []):
        progress.log(line)
    progress.log("wrote " + ", ".join(str(p) for p in written))
    failed = bool(result.failed or not cal.get("met", False))
    reasons = (exit_reasons(result) or ["calibration.json says met: false"]) if failed else []
    for reason in reasons:
        progress.log(f"exit 1: {reason}")
    return {"out": str(out), "met": bool(cal.get("met", False)), "runs": len(result.runs), "exit_reasons": reasons,
            "failed": int(result.failed), "verification": cal.get("verification", []),
            "unidentified": cal.get("unidentified", []),
            "loop": loop.get("conclusion"), "advice": advice.get("advice"),
            "written": [str(p) for p in written]}


def _finished_campaign(folder: str, kind: str):
    """The campaign a finished output folder holds (its campaign.json), with a stage of
    `kind` added at the end if it had none."""
    from .execution.store import read_json
    from .manifest import problems
    from .campaign.schema import Campaign
    data = read_json(Path(folder) / "campaign.json")
    if not data:
        raise UserError(f"{folder}: no campaign.json here; is it the --out folder of a dem-calib run?")
    incomplete = problems(Path(folder))
    if incomplete:
        click.echo(f"note: {folder}: its outputs are incomplete ({'; '.join(incomplete)}); "
                   "the campaign's outputs are written again", err=True)
    try:
        c = Campaign.model_validate(data)
        if not any(s.kind == kind for s in c.stages):
            c = Campaign.model_validate(data | {"stages": [*data.get("stages", []), {"kind": kind}]})
    except ValidationError as exc:
        err = exc.errors()[0]
        raise UserError(f"{Path(folder) / 'campaign.json'}: {'.'.join(map(str, err['loc']))}: "
                        f"{err['msg'].removeprefix('Value error, ')} "
                        "(the file is written by `dem-calib run`; run the campaign again)") from None
    from .execution.profile import with_machine
    return with_machine(c)


@main.command(short_help='Close the loop on a finished campaign: misfit, effects.')
@click.argument("folder", type=click.Path(file_okay=False))
@click.option("--jobs", type=click.IntRange(1), default=None, help="Runs at once (default: engine.jobs).")
def diagnose(folder, jobs):
    """Close the loop on the finished campaign in FOLDER: misfit, candidate effects,
    loop.json. Every finished run is reused; a loop stage is added if the campaign had none."""
    from .execution.local import LocalExecutor
    c = _finished_campaign(folder, "loop")
    _finish(_run_and_report(c, Path(folder), jobs, LocalExecutor(jobs or c.engine.jobs)))


@main.command(short_help='Rank measurements to add to a finished calibration.')
@click.argument("folder", type=click.Path(file_okay=False))
@click.option("--jobs", type=click.IntRange(1), default=None, help="Runs at once (default: engine.jobs).")
def advise(folder, jobs):
    """Which measurement to add, for the finished calibration in FOLDER: candidate
    measurements simulated along the family of equally fitting parameter sets, ranked;
    advise.json. Every finished run is reused; an advise stage is added if the campaign
    had none."""
    from .execution.local import LocalExecutor
    c = _finished_campaign(folder, "advise")
    _finish(_run_and_report(c, Path(folder), jobs, LocalExecutor(jobs or c.engine.jobs)))


@main.command(short_help='Run one bench test of a campaign once.')
@click.argument("campaign", type=click.Path(dir_okay=False))
@click.option("--test", "test", required=True, help="Bench test of the campaign.")
@click.option("--set", "sets", multiple=True, metavar="KEY=VALUE",
              help="A parameter (soil-soil.static_friction=0.8) or a test setting (n_particles=2000).")
@click.option("--seed", type=click.IntRange(0), default=0, help="Seed index (a prime seed is derived).")
@click.option("--out", type=click.Path(file_okay=False), default=None,
              help="Folder for the run and result.json (default: out/<campaign name>-<test>-<seed>).")
def simulate(campaign, test, sets, seed, out):
    """Run one bench test of CAMPAIGN once; write OUT/result.json."""
    from .progress import Progress
    from .execution.runner import readings
    from .simulate import check_seed, simulate_once, split_sets
    c = _load(campaign)
    pairs = {}
    for item in sets:
        key, sep, value = item.partition("=")
        if not sep or not key.strip():
            raise UserError(f"--set {item!r}: expected KEY=VALUE")
        if key.strip() in pairs:
            raise UserError(f"--set {key.strip()}: given twice ({key.strip()}={pairs[key.strip()]} and "
                            f"{item.strip()}); give each key once")
        pairs[key.strip()] = value.strip()
    check_seed(seed)
    values, settings = split_sets(c, test, pairs, campaign)
    for w in getattr(values, "warnings", []):
        click.echo(f"warning: {w}", err=True)
    out = _default_out(out, f"{c.name}-{test}-{seed}")
    out.mkdir(parents=True, exist_ok=True)
    try:
        result = simulate_once(c, test, values, settings, seed, out, Progress())
    except ValueError as exc:                    # the bench test's geometry is impossible
        raise CampaignError(campaign, None, f"tests: {test}", str(exc)) from None
    lines = [f"{test} seed {seed}: {result['status']}"
             + (f" ({result['failure']}: {result['reason']})" if result.get("reason") else "")]
    lines += [f"  {r}" for group in readings(c, test, result.get("responses") or {}) for r in group]
    _say(result, "\n".join(lines + [f"wrote {out / 'result.json'}"]))
    if result["status"] != "done":
        sys.exit(1)


def _n(count: int, word: str) -> str:
    """'1 finished run', '3 finished runs'."""
    return f"{count} {word}{'' if count == 1 else 's'}"


@main.command(short_help="Material card of a calibration for a deck's atom types.")
@click.argument("folder", type=click.Path(file_okay=False))
@click.option("--types", "types", required=True, metavar="MATERIAL=TYPE,...",
              help="The production deck's atom types: soil=1,steel=2,steel=3 (a material may fill several; "
                   "every type up to the deck's count needs one).")
@click.option("--file", "out", type=click.Path(dir_okay=False), default=None,
              help="File to write (default: FOLDER/material-<N>types.liggghts).")
def card(folder, types, out):
    """Write the material card of the finished calibration in FOLDER for a production deck
    with its own atom types: every property block sized to the deck's type count."""
    from .report.material import write_card_for
    given = []
    for item in types.split(","):
        material, sep, number = item.strip().partition("=")
        if not sep or not number.strip().isdigit():
            raise UserError(f"--types {item.strip()!r}: expected MATERIAL=TYPE, e.g. soil=1")
        given.append((material.strip(), int(number)))
    try:
        path = write_card_for(Path(folder), given, Path(out) if out else None)
    except ValueError as exc:
        raise UserError(f"--types {types}: {exc}" if "material.json" not in str(exc) else str(exc)) from None
    _say({"written": str(path)}, f"wrote {path}")


@main.command(short_help='Runs per state in an output folder; reads only.')
@click.argument("folder", type=click.Path(file_okay=False))
def status(folder):
    """Runs per state in a campaign's output FOLDER: finished (done, failed), running or
    interrupted, damaged; failures with reasons and whether they are tried again; the
    running driver's stage; folders from before a campaign edit apart; whether the
    outputs are complete (outputs.json). Reads only."""
    from .execution.store import folder_state
    from .report.status import status_text
    if not (Path(folder) / "runs").is_dir():
        raise UserError(f"{folder}: no runs/ folder here; is it a campaign's --out folder?")
    s = folder_state(Path(folder))
    if _as_json():
        click.echo(json.dumps({"folder": str(folder)} | s, indent=2, default=str))
        return
    click.echo(status_text(folder, s))


if __name__ == "__main__":
    main()
