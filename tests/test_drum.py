"""Drum deck and parser without LIGGGHTS: geometry, rotation, the surface reader on
synthetic beds of known angle, and the failure classes."""

import math
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from campaign_text import CAMPAIGN, write_campaign
from dem_calib.benchtests import bench_test, drum
from dem_calib.benchtests.common import RunFailed
from dem_calib.execution.build import build_run
from dem_calib.cli import main
from dem_calib.campaign.loading import load_campaign
from dem_calib.decks.render import DeckError, lint, render
from dem_calib.materials import rayleigh_time
from synthetic import assert_invalid_reading

EXAMPLE = Path(__file__).resolve().parents[1] / "campaigns" / "drum-example.yaml"
R, L, r = 0.04, 0.008, 0.001


@pytest.fixture(scope="module")
def campaign():
    return load_campaign(EXAMPLE)


def _settings(**kw):
    return drum.Settings.model_validate({"template": "drum", "material": "soil"} | kw)


def _vertices(stl):
    return np.array([[float(x) for x in line.split()[1:]] for line in stl.splitlines()
                     if line.strip().startswith("vertex")])


def _deck_value(deck, before, index=0):
    return float(deck.split(before, 1)[1].split()[index])


def test_defaults_need_only_template_and_material():
    s = _settings()
    assert (s.wall, s.ends, s.drum_radius, s.drum_length, s.rpm) == ("steel", "periodic", R, L, 15.0)


def test_deck_fill_rotation_and_meshes(campaign):
    spec = build_run(campaign, "drum", {}, 0, "test")
    deck = spec.files["in.deck"]
    lint(deck)
    # the grains fill 35 % of the drum at the bed's solid fraction
    n = round(0.35 * math.pi * R ** 2 * L * drum.PACKING_SETTLED / (4 / 3 * math.pi * r ** 3))
    assert n == 1680 and f"particles_in_region {n} " in deck
    # one revolution in 60/rpm s about +y through the axis; soft soil, hard steel
    assert "move/mesh mesh drum rotate origin 0.0 0.0 0.0 axis 0.0 1.0 0.0 period 4.0" in deck
    assert "soft_particles  yes" in deck and "hard_particles  yes" in deck
    assert "boundary        f p f" in deck and "cap0" not in deck
    # the drum: radius R about the y axis, y from 0 to L, inside the periodic box
    v = _vertices(spec.files["drum.stl"])
    assert np.hypot(v[:, 0], v[:, 2]) == pytest.approx(np.full(len(v), R))
    assert v[:, 1].min() == 0.0 and v[:, 1].max() == pytest.approx(L)
    assert _deck_value(deck, "region          domain block", 1) > R
    assert _deck_value(deck, "region          domain block", 3) == pytest.approx(L)
    # insertion stays inside the drum; the frames span measure_revolutions after the transient
    assert _deck_value(deck, "region fill cylinder y 0.0 0.0") < R - r
    dt = 0.3 * rayleigh_time(r, 1610, 1.0e6, 0.36)
    assert _deck_value(deck, "timestep") == pytest.approx(dt)
    assert _deck_value(deck, "run", 0) == 1
    transient = int(deck.split("variable rot_start")[1].split("run")[1].split()[0])
    assert transient * dt == pytest.approx(0.25 * 4.0, rel=1e-3)
    frame_steps = int(deck.split("label frame\nrun")[1].split()[0])
    assert 10 * frame_steps * dt == pytest.approx(0.25 * 4.0, rel=1e-3)


def test_walled_drum_has_turning_end_caps(campaign):
    spec = build_run(campaign, "drum_walled", {}, 0, "test")
    deck = spec.files["in.deck"]
    assert "boundary        f f f" in deck
    assert "mesh n_meshes 3 meshes drum cap0 cap1" in deck and deck.count("wall/gran") == 1
    assert "move/mesh mesh cap1 rotate origin 0.0 0.0 0.0 axis 0.0 1.0 0.0 period 4.0" in deck
    for name, y in (("cap0.stl", 0.0), ("cap1.stl", L)):
        v = _vertices(spec.files[name])
        assert v[:, 1] == pytest.approx(np.full(len(v), y)) and np.hypot(v[:, 0], v[:, 2]).max() == pytest.approx(R)
    # the caps lie inside the (fixed) box
    assert _deck_value(deck, "region          domain block", 2) < 0.0
    assert _deck_value(deck, "region          domain block", 3) > L


def test_rpm_and_fill_set_period_and_count(campaign):
    spec = build_run(campaign, "drum", {}, 0, "test", settings_override={"rpm": 6.0, "fill_fraction": 0.2})
    deck = spec.files["in.deck"]
    assert "period 10.0" in deck
    assert f"particles_in_region {round(1680 * 0.2 / 0.35)} " in deck


def test_build_refuses_impossible_geometry(campaign):
    with pytest.raises(ValueError, match="8 grain diameters"):
        build_run(campaign, "drum", {}, 0, "test", settings_override={"drum_radius": 0.01})
    with pytest.raises(ValueError, match="3 grain diameters"):
        build_run(campaign, "drum", {}, 0, "test", settings_override={"drum_length": 0.004})


# --- synthetic beds -------------------------------------------------------------------

def make_bed(angle_deg, fill_fraction=0.35, seed=0, layers=4):
    """Grain centres (x, y, z) filling the drum below a straight surface at angle_deg to
    the horizontal (high on the -x side, as the drum turns about +y), cut at the chord that
    holds `fill_fraction` of the cross-section; grain tops reach the chord."""
    rng = np.random.default_rng(seed)
    d = _chord_distance(fill_fraction)
    a = math.radians(angle_deg)
    normal = np.array([math.sin(a), math.cos(a)])          # surface normal, up
    g = np.arange(-R, R, 2 * r)
    X, Z = (m.ravel() for m in np.meshgrid(g, g, indexing="ij"))
    xs, ys, zs = [], [], []
    for k in range(layers):
        x = X + rng.uniform(-0.3 * r, 0.3 * r, X.size)
        z = Z + rng.uniform(-0.3 * r, 0.3 * r, Z.size)
        keep = (np.hypot(x, z) < R - r) & (x * normal[0] + z * normal[1] < -d - r)
        xs.append(x[keep]); zs.append(z[keep]); ys.append(np.full(keep.sum(), (2 * k + 1) * r))
    return np.concatenate(xs), np.concatenate(ys), np.concatenate(zs)


def _chord_distance(fill_fraction):
    lo, hi = -R, R
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        if drum._segment_fraction(mid, R) > fill_fraction:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


@pytest.mark.parametrize("angle", [20.0, 30.0, 42.0])
def test_surface_reader_returns_the_bed_angle(angle):
    x, y, z = make_bed(angle)
    surf = drum.surface_line(x, z, np.full(len(x), r), R)
    assert surf.angle_deg == pytest.approx(angle, abs=1.0)
    assert surf.fill_fraction == pytest.approx(0.35, abs=0.02) and surf.bins >= 5


def test_surface_reader_ignores_the_sign_of_the_tilt():
    x, y, z = make_bed(30.0)
    assert drum.surface_line(-x, z, np.full(len(x), r), R).angle_deg == pytest.approx(30.0, abs=1.0)


def _dump(path, x, y, z, vx, vz, radius=r):
    lines = ["ITEM: TIMESTEP", "1000", "ITEM: NUMBER OF ATOMS", str(len(x)),
             "ITEM: BOX BOUNDS ff pp ff", f"{-R - 0.006} {R + 0.006}", f"0 {L}", f"{-R - 0.006} {R + 0.006}",
             "ITEM: ATOMS id type x y z radius vx vy vz"]
    lines += [f"{i} 1 {a:.6e} {b:.6e} {c:.6e} {radius} {u:.6e} 0 {w:.6e}"
              for i, (a, b, c, u, w) in enumerate(zip(x, y, z, vx, vz), start=1)]
    path.write_text("\n".join(lines) + "\n")


def _run_dir(folder, angles, n=None, wanted=None, settled=1, atoms_final=None, turning=True, escape=False,
             ke_start=1e-5):
    """A finished drum run: frames of beds at `angles`, turning with the drum (15 rpm)."""
    omega = 2 * math.pi / 4.0
    counts = []
    for i, angle in enumerate(angles, start=1):
        x, y, z = make_bed(angle, seed=i)
        if escape and i == len(angles):
            x[0], z[0] = R + 0.003, 0.0
        f = omega if turning else 0.0
        _dump(folder / f"frame{i}.dump", x, y, z, f * z, -f * x)
        counts.append(len(x))
    n = min(counts) if n is None else n     # the synthetic frames differ a little in count
    wanted = n if wanted is None else wanted
    final = n if atoms_final is None else atoms_final
    (folder / "log.liggghts").write_text(
        f"DEMCALIB inserted atoms {n} wanted {wanted}\n"
        f"DEMCALIB settled settled {settled} time 0.33 ke 1e-9 atoms {n}\n"
        f"DEMCALIB transient time 1.33 start 0.33 ke {ke_start} atoms {n}\n"
        f"DEMCALIB final time 2.33 start 0.33 ke 1e-5 atoms {final}\nDEMCALIB done\n")
    return folder


def test_parser_reads_synthetic_frames(tmp_path):
    angles = [28.0, 30.0, 32.0, 29.0, 31.0]
    s = _settings(frames=len(angles))
    out = bench_test("drum").parse(_run_dir(tmp_path, angles), s)
    assert out["dynamic_angle"] == pytest.approx(30.0, abs=1.0)
    assert out["dynamic_angle_spread"] == pytest.approx(np.std(angles, ddof=1), abs=0.7)
    assert out["fill_fraction_actual"] == pytest.approx(0.35, abs=0.02)
    assert out["wall_speed_ratio"] == pytest.approx(1.0, abs=0.05) and out["frames"] == 5
    assert set(out) == set(bench_test("drum").responses)


def test_empty_run_folder_is_missing_output(tmp_path):
    with pytest.raises(RunFailed) as err:
        bench_test("drum").parse(tmp_path, _settings())
    assert err.value.kind == "missing_output"


@pytest.mark.parametrize("change,kind", [
    ({"n": 1000, "wanted": 1680}, "short_insertion"),
    ({"settled": 0}, "not_settled"),
    ({"atoms_final": 10}, "grains_lost"),
    ({"escape": True}, "grains_lost"),
    ({"turning": False}, "bed_slides"),
])
def test_parser_failure_classes(tmp_path, change, kind):
    s = _settings(frames=3)
    with pytest.raises(RunFailed) as err:
        bench_test("drum").parse(_run_dir(tmp_path, [30.0, 31.0, 29.0], **change), s)
    assert err.value.kind == kind, err.value
    assert kind in bench_test("drum").all_failures()


def test_a_missing_frame_is_missing_output(tmp_path):
    run = _run_dir(tmp_path, [30.0, 31.0, 29.0])
    (run / "frame2.dump").unlink()
    with pytest.raises(RunFailed) as err:
        bench_test("drum").parse(run, _settings(frames=3))
    assert err.value.kind == "missing_output"


# --- no text reaches the deck ------------------------------------------------------------

DRUM = CAMPAIGN.replace("cohesion: 50000", "cohesion: 0").replace(
    "n_particles: 1500}\n", "n_particles: 1500}\n  drum: {template: drum, material: soil, ends: periodic}\n")


@pytest.mark.parametrize("payload", ['"periodic\\nshell touch PWNED"', '"${shell touch PWNED}"', '"{{ 7*7 }}"'])
def test_injected_text_is_refused(tmp_path, monkeypatch, payload):
    monkeypatch.chdir(tmp_path)
    path = write_campaign(tmp_path, DRUM.replace("ends: periodic", f"ends: {payload}"))
    result = CliRunner().invoke(main, ["validate", str(path)])
    assert result.exit_code == 2, result.output
    assert "Traceback" not in result.output and not (tmp_path / "PWNED").exists()


def test_renderer_refuses_text_in_the_drum_context(tmp_path):
    c = load_campaign(write_campaign(tmp_path, DRUM))
    from dem_calib.execution.build import deck_inputs
    context = bench_test("drum").build(c.tests["drum"], deck_inputs(c, c.tests["drum"], {}, 0))[0]
    render("drum", context)
    for key, bad in (("period", "4.0\nshell touch PWNED"), ("rolling_model", "epsd2\nshell x"),
                     ("frames", float("nan"))):
        with pytest.raises(DeckError):
            render("drum", context | {key: bad})


def test_a_bed_not_yet_rolling_steadily_is_an_invalid_reading(tmp_path):
    """The frames start while the bed still turns with the drum (a quarter of the kinetic
    energy it ends with): its surface angles are no dynamic angle of repose."""
    assert_invalid_reading(bench_test("drum"), _run_dir(tmp_path, [30.0, 31.0, 29.0], ke_start=2.5e-6),
                           _settings(frames=3), "steady", "from 2.5e-06 J to 1e-05 J", "raise revolutions")
