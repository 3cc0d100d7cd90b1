"""The `loop` stage: the calibrated model against every measurement, and what it lacks.

1. Simulate every measurement case at the calibrated point with seed replicates.
2. Scale the residuals by the combined noise and test the misfit (chi-square).
3. If it is significant, simulate the sensitivity of every declared parameter and of
   every candidate effect (same seeds as step 1), and score each candidate by the misfit a
   bounded Gauss-Newton step explains with the declared parameters free to move too (a
   declared parameter without effect at the calibrated point is held, unless that point
   is on a bound of its range).
4. Add the winner and recalibrate with its parameter among the factors: a quadratic design
   in the extended space (or, `recalibration: gaussian_process`, a Latin hypercube and
   then batches placed as the sequential stage places them),
   surfaces (or Gaussian processes) fitted to it and to every earlier run that lies in that
   space, all measurements solved jointly; check by simulation with fresh seeds (with
   corrective Gauss-Newton steps while the misfit stays significant), and report the error
   before and after, on the calibration and the held-out measurements.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from ..analysis.correction import Check, correct
from ..analysis.gaussian_process import fit_gaussian_process
from ..analysis.response_surface import ResponseSurface, fit_response_surface
from ..analysis.target import solve_targets
from ..doe.box_behnken import box_behnken
from ..doe.central_composite import central_composite
from ..doe.coding import to_coded
from ..doe.latin_hypercube import latin_hypercube
from ..measurements import calibration_targets, case_label, case_of, family_measurement, measurement_cases
from ..execution.runner import Job
from ..space import FactorSpace, on_bound
from ..analysis.attribution import combined_sigma, misfit, score, stats_within
from ..analysis import acquisition as seq
from ..analysis.identification import family, measurement_se, surrogate_noise
from ..analysis.effects import Candidate
from ..analysis.effects import candidates as effect_candidates

#: seed indices of the loop's runs: base and probes share them, checks get fresh ones
LOOP_SEED_BASE, CHECK_SEED_BASE, DESIGN_SEED_BASE = 200_000, 300_000, 400_000
#: point ids of the recalibration design's runs
DESIGN_POINT_BASE = 1000
#: no effect: the declared parameters recalibrated jointly on every measurement
DECLARED_ONLY = Candidate("declared parameters", "setting:none", 0.0, 1.0, (0.0, 1.0),
                          "the declared parameters recalibrated jointly on every measurement")
#: probe step of a declared parameter, as a fraction of its range (large: the difference
#: of two noisy means must stand out of the seed noise)
PROBE_FRACTION = 0.5
#: a declared parameter whose simulated effect stays under this many standard errors on
#: every measurement is held: its noisy sensitivity would only fit noise
MIN_EFFECT_Z = 2.0
#: ... where the standard error is at least this fraction of the residual's: a deck with
#: no random numbers has no seed noise, and a trace of an effect on it is not one
MIN_EFFECT_OF_SIGMA = 0.1


def extended_design(k: int, recalibration: str = "box_behnken") -> np.ndarray:
    """Coded design for k factors: for quadratic surfaces Box-Behnken with one centre point
    (k >= 3), the face-centred central composite (k = 2), three levels (k = 1); one centre
    point is enough, earlier runs near the calibrated point add replicates. For Gaussian
    processes a Latin hypercube of 2 k points."""
    if recalibration == "gaussian_process":
        return latin_hypercube(k, 2 * k)
    if k >= 3:
        return box_behnken(k, 1)
    return central_composite(2, 1) if k == 2 else np.array([[-1.0], [0.0], [1.0]])


def _stats(runs: pd.DataFrame, point: int, measurements) -> pd.DataFrame:
    """Mean, std and count of each measurement's response among the point's finished runs."""
    rows = []
    at = runs[(runs.point == point) & (runs.status == "done")]
    for m in measurements:
        col = f"resp_{m.response}"
        vals = at.loc[at.case == case_label(case_of(m)), col].dropna() if col in at else pd.Series(dtype=float)
        rows.append({"mean": vals.mean() if len(vals) else np.nan,
                     "std": vals.std(ddof=1) if len(vals) > 1 else np.nan, "n": len(vals)})
    return pd.DataFrame(rows)


def _errors(measurements, sim: pd.DataFrame, sigma: np.ndarray) -> dict:
    """Error of the simulated means against every measurement, and RMS summaries."""
    per = []
    for m, (_, s), sg in zip(measurements, sim.iterrows(), sigma):
        err = s["mean"] - m.value
        per.append({"test": m.test, "response": m.response, "conditions": m.conditions,
                    "held_out": m.held_out, "measured": m.value, "measured_std": m.std,
                    "simulated": None if np.isnan(s["mean"]) else float(s["mean"]),
                    "simulated_std": None if np.isnan(s["std"]) else float(s["std"]), "n": int(s["n"]),
                    "error": None if np.isnan(err) else float(err),
                    "error_percent": None if np.isnan(err) else float(100 * err / m.value),
                    "z": None if np.isnan(err) or np.isnan(sg) else float(-err / sg)})

    def rms(key, held_out):
        v = [p[key] for p in per if p["held_out"] == held_out and p[key] is not None]
        return float(np.sqrt(np.mean(np.square(v)))) if v else None
    return {"rms_percent": rms("error_percent", False), "rms_z": rms("z", False),
            "rms_percent_held_out": rms("error_percent", True), "rms_z_held_out": rms("z", True),
            "per_measurement": per}


class Loop:
    """Holds what the steps share: the runner, the measurements and their cases."""

    def __init__(self, runner, campaign, result, name, stage, progress):
        self.runner, self.campaign, self.name, self.stage, self.progress = runner, campaign, name, stage, progress
        self.measurements = list(campaign.measurements)
        self.cases = measurement_cases(self.measurements)
        self.fit_cases = measurement_cases([m for m in self.measurements if not m.held_out])
        self.theta = {k: p["value"] for k, p in result.calibration["parameters"].items()}
        self.declared = list(result.space.names)
        self.bounds = {n: (min(campaign.parameters[n].low, lo), max(campaign.parameters[n].high, hi))
                       for n, lo, hi in zip(result.space.names, result.space.lows, result.space.highs)}
        self.previous = result.runs       # every earlier stage's runs, reused by the recalibration
        self.frames = []
        self.fit_mask = np.array([not m.held_out for m in self.measurements])

    def simulate(self, points: list[tuple[int, dict, dict, str]], seed_base: int) -> list[pd.DataFrame]:
        """Run (point id, values, settings, label) points for every case and replicate."""
        jobs = [Job({"stage": self.name, "point": pid, "replicate": r, "effect": label} | values,
                    values, case, seed_base + r, settings)
                for pid, values, settings, label in points for case in self.cases
                for r in range(self.stage.replicates)]
        runs = self.runner.run_jobs(self.name, jobs)
        self.frames.append(runs)
        return [_stats(runs, pid, self.measurements) for pid, *_ in points]

    def residuals(self, sim: pd.DataFrame) -> tuple[np.ndarray, np.ndarray]:
        """(measured - simulated mean, its standard error) per measurement."""
        ms = self.measurements
        sigma = combined_sigma([m.std for m in ms], [m.n or 1 for m in ms], sim["std"], sim["n"])
        return np.array([m.value for m in ms]) - sim["mean"].to_numpy(), sigma

    def on_bound(self, n: str) -> str | None:
        """'low' or 'high' when declared parameter n's calibrated value is on its range's bound."""
        lo, hi = self.bounds[n]
        return on_bound(float(to_coded(self.theta[n], lo, hi)))

    def probe_step(self, n: str) -> float:
        lo, hi = self.bounds[n]
        h = PROBE_FRACTION * (hi - lo)
        return h if self.theta[n] + h <= hi else -h

    def run(self) -> tuple[pd.DataFrame, dict]:
        ms, fit = self.measurements, self.fit_mask
        (base,) = self.simulate([(0, self.theta, {}, "calibrated")], LOOP_SEED_BASE)
        r, sigma = self.residuals(base)
        usable = fit & np.isfinite(r) & np.isfinite(sigma)
        # the calibration used one constraint per target, up to one per declared parameter
        self.fitted = min(len(calibration_targets(self.campaign)), len(self.declared)) or 1
        test = misfit((r / sigma)[usable], fitted=self.fitted)
        before = _errors(ms, base, sigma)
        out = {"misfit": test, "alpha": self.stage.alpha, "candidates": [], "chosen": None,
               "parameters_before": dict(self.theta), "parameters_after": dict(self.theta),
               "error_before": before, "error_after": before, "steps": []}
        self.progress.log(f"{self.name}: misfit chi2 = {test['statistic']:.1f} on {test['df']} df, "
                          f"p = {test['p']:.3g}")
        if test["p"] >= self.stage.alpha:
            out["conclusion"] = "the misfit is within the noise: nothing is added"
            return pd.concat(self.frames, ignore_index=True), out

        tests = sorted({m.test for m in ms})
        cands = effect_candidates(self.campaign, tests, self.stage.candidates)
        steps = {n: self.probe_step(n) for n in self.declared}
        points = [(1 + j, self.theta | {n: self.theta[n] + steps[n]}, {}, f"probe {n}")
                  for j, n in enumerate(self.declared)]
        for j, c in enumerate(cands):
            pid = 1 + len(self.declared) + j
            values = self.theta if c.is_setting else self.theta | {c.key: c.probe}
            points.append((pid, values, c.settings, f"probe {c.label}"))
        probes = self.simulate(points, LOOP_SEED_BASE)
        sens = np.column_stack([p["mean"].to_numpy() - base["mean"].to_numpy() for p in probes])
        noise = np.column_stack([np.sqrt((base["std"].to_numpy() ** 2 + p["std"].to_numpy() ** 2) / p["n"].to_numpy())
                                 for p in probes])
        ok = usable & np.all(np.isfinite(sens), axis=1)
        k = len(self.declared)
        floor = np.fmax(noise[ok], MIN_EFFECT_OF_SIGMA * sigma[ok, None])
        acts = [bool(np.nanmax(np.abs(sens[ok, j]) / floor[:, j]) >= MIN_EFFECT_Z) for j in range(k)]
        out["declared_sensitive"] = dict(zip(self.declared, acts))
        # a parameter on a bound of its range is not held: the missing effect may have pushed
        # it there, where its probe shows no effect that it has over the rest of the range
        cornered = [self.on_bound(n) is not None for n in self.declared]
        for n, a, c in zip(self.declared, acts, cornered):
            if c and not a:
                self.progress.log(f"{self.name}: {n} shows no effect at the calibrated point, on the "
                                  f"{self.on_bound(n)} bound of its range: it stays free")
        free = [j for j in range(k) if acts[j] or cornered[j]]      # a held parameter does not move
        names = [self.declared[j] for j in free]
        bounds = [tuple(sorted(((lo - self.theta[n]) / steps[n], (hi - self.theta[n]) / steps[n])))
                  for n, (lo, hi) in ((n, self.bounds[n]) for n in names)]
        scored = []
        for j, c in enumerate(cands):
            s = score(r[ok], sigma[ok], sens[np.ix_(ok, free)], bounds, sens[ok, k + j], c.step_bounds(),
                      fixed_step=c.is_setting)
            for key in ("declared_steps", "declared_steps_without"):
                s[key] = dict(zip(names, s[key]))
            scored.append(({"name": c.effect, "parameter": c.key, "direction": c.direction,
                            "description": c.description, "current": c.current, "probe": c.probe, **s}, c))
        scored.sort(key=lambda d: -d[0]["score"])
        out["candidates"] = [d for d, _ in scored]
        best = next(((d, c) for d, c in scored if d["p"] < self.stage.alpha and d["score"] > 0), None)
        if best is None:
            declared_only = out["candidates"][0]["chi2_declared_only"] if out["candidates"] else None
            out["conclusion"] = "the misfit is significant but no candidate effect explains it beyond its penalty"
            if declared_only is not None and names and stats_within(declared_only, test["df"], self.stage.alpha):
                # the calibration point is off: recalibrate on every measurement jointly
                self.progress.log(f"{self.name}: moving the declared parameters alone leaves chi2 "
                                  f"{declared_only:.1f} of {test['statistic']:.1f}; recalibrating them jointly")
                out |= self.recalibrate(DECLARED_ONLY, names, sigma, before)
                out["conclusion"] = (f"no effect is added: moving the declared parameters alone leaves chi2 "
                                     f"{declared_only:.1f} of {test['statistic']:.1f}, so they were recalibrated "
                                     "jointly on every measurement; " + out["conclusion"])
            else:
                out["conclusion"] += ": nothing is added"
            return pd.concat(self.frames, ignore_index=True), out
        (d, cand) = best
        out["chosen"] = d["name"]
        self.progress.log(f"{self.name}: {cand.label} explains {d['explained']:.1f} of "
                          f"chi2 {d['chi2_declared_only']:.1f} (score {d['score']:.1f})")
        out |= self.recalibrate(cand, names, sigma, before)
        return pd.concat(self.frames, ignore_index=True), out

    def pool(self, cand) -> pd.DataFrame:
        """Every finished run that is a point of the extended model (declared parameters
        plus `cand`): the earlier stages' and the loop's own runs at the effect's current
        value (a parameter effect only), its probe, its design and its checks."""
        runs = pd.concat([self.previous, *self.frames], ignore_index=True)
        effect = runs["effect"] if "effect" in runs else pd.Series(np.nan, index=runs.index)
        mine = {f"probe {cand.label}", f"design with {cand.label}", f"with {cand.label}"}
        same_model = {"calibrated", *(f"probe {n}" for n in self.declared)}
        switched = cand.is_setting and bool(cand.settings)       # another model: earlier runs are not its points
        keep = effect.isin(mine) | (False if switched else effect.isin(same_model) | effect.isna())
        runs = runs[keep & (runs.status == "done")].copy()
        if not cand.is_setting:
            runs[cand.key] = runs[cand.key].fillna(cand.current) if cand.key in runs else cand.current
        return runs

    def fit_surfaces(self, cand, space: FactorSpace) -> dict:
        """Quadratic surface of every calibration measurement over the extended space,
        fitted to every run in `pool` that lies inside it; {index: surface}."""
        pool, names = self.pool(cand), list(space.names)
        coded = pd.DataFrame(to_coded(pool[names].to_numpy(float), space.lows, space.highs), columns=names,
                             index=pool.index)
        inside = (coded.abs() <= 1 + 1e-6).all(axis=1)
        gp = self.stage.recalibration == "gaussian_process"
        need = len(names) + 2 if gp else (len(names) + 1) * (len(names) + 2) // 2 + 2
        surfaces = {}
        for i, m in enumerate(self.measurements):
            col = f"resp_{m.response}"
            if m.held_out or col not in pool:
                continue
            at = inside & (pool.case == case_label(case_of(m))) & pool[col].notna()
            y = pool.loc[at, col].to_numpy()
            if len(y) >= need and np.ptp(y) > 0:     # a reading no factor moves has no surface
                try:
                    surfaces[i] = (fit_gaussian_process(coded[at].to_numpy(), y, names) if gp
                                   else fit_response_surface(coded[at], y, "quadratic", names))
                except ValueError as exc:           # failed runs left the design short of a term
                    self.progress.log(f"{self.name}: no surface for {self._label(i)} with {cand.label}: {exc}")
        return surfaces

    def recalibrate(self, cand, moving: list[str], sigma0: np.ndarray, before) -> dict:
        """Recalibrate with the chosen effect among the factors, then check by simulation.

        The extended space holds the declared parameters that move the readings and the
        effect's parameter over their ranges (a model switch: the declared ones with the
        switch applied). A quadratic design (`extended_design`) is run there for every
        calibration measurement, every measurement's quadratic surface is fitted to those
        runs plus every earlier run that lies in the space, and the parameters that fit
        all measurements jointly (least squares scaled by their noise) are solved on the
        surfaces. The solution is simulated with fresh seeds; while the misfit stays
        significant, a corrective step (`analysis.correction.correct`, the verification's:
        the slopes of the surfaces refitted with the checks) is simulated in turn. The
        checked point with the smallest misfit is the result."""
        names = moving + ([] if cand.is_setting else [cand.key])
        ranges = [self.bounds[n] for n in moving] + ([] if cand.is_setting else [cand.bounds])
        space = FactorSpace(tuple(names), *(np.array(b, float) for b in zip(*ranges))) if names else None
        out = {"factors": {n: list(map(float, r)) for n, r in zip(names, ranges)}, "settings": cand.settings}
        x = np.zeros(0)
        if names:
            design = extended_design(len(names), self.stage.recalibration)
            self.run_design(design, 0, cand, space)
            surfaces = self.fit_surfaces(cand, space)
            if self.stage.recalibration == "gaussian_process":
                surfaces, placed = self.place(surfaces, cand, space, sigma0, len(design))
                design = np.vstack([design, placed])
            out |= {"design_points": len(design), "intervals": self.intervals(surfaces, cand, space),
                    "surfaces": {self._label(i): {"runs": len(s.y), "r2": getattr(s, "r2", None),
                                                  "pred_r2": getattr(s, "pred_r2", None),
                                                  "noise_std": getattr(s, "noise_std", None)}
                                 for i, s in surfaces.items()}}
            if surfaces:
                sol = solve_targets({self._label(i): s for i, s in surfaces.items()},
                                    {self._label(i): self.measurements[i].value for i in surfaces},
                                    scales={self._label(i): float(sigma0[i]) for i in surfaces})
                x = np.asarray(sol.point, float)
                out |= {"solved": dict(zip(names, map(float, space.actual(x)))), "predicted": sol.predicted}
        fitted = max(self.fitted, len(names))
        history, sigma_of = [], {}

        def check(x, i: int) -> Check:
            values = dict(self.theta) | (dict(zip(names, map(float, space.actual(x)))) if names else {})
            (after,) = self.simulate([(100 + i, values, cand.settings, f"with {cand.label}")], CHECK_SEED_BASE + 1000 * i)
            r, sigma = self.residuals(after)
            ok = self.fit_mask & np.isfinite(r) & np.isfinite(sigma)
            test = misfit((r / sigma)[ok], fitted=fitted)
            history.append({"step": i + 1, "parameters": values | {f"setting:{k}": v for k, v in cand.settings.items()},
                            "misfit": test, "error": _errors(self.measurements, after, sigma)})
            self.progress.log(f"{self.name}: with {cand.label}, check {i + 1}: misfit chi2 = "
                              f"{test['statistic']:.1f} on {test['df']} df, p = {test['p']:.3g}")
            sigma_of[i] = sigma
            return Check(test["statistic"], np.where(ok, -r / sigma, np.nan), test["p"] >= self.stage.alpha or not names)

        def slopes(x) -> np.ndarray:
            """Slopes of the surfaces refitted with every check, over the latest check's noise."""
            surfaces, sigma = self.fit_surfaces(cand, space), sigma_of[max(sigma_of)]
            return np.array([surfaces[j].gradient(x) / sigma[j] if j in surfaces else np.full(len(names), np.nan)
                             for j in range(len(self.measurements))])

        *_, best = correct(x, check, slopes, self.stage.steps, log=lambda said: self.progress.log(f"{self.name}: {said}"))
        chosen = history[best]
        coded = to_coded(np.array([[chosen["parameters"][n] for n in names]]), space.lows, space.highs)[0] if names else []
        bounds = [{"finding": "on_bound", "parameter": n, "bound": b, "value": chosen["parameters"][n]}
                  for n, c in zip(names, coded) if (b := on_bound(float(c)))]
        return {"parameters_after": chosen["parameters"], "error_after": chosen["error"],
                "misfit_after": chosen["misfit"], "recalibration": out, "steps": history, "findings": bounds,
                "conclusion": (f"{cand.effect} added ({cand.description})" if cand is not DECLARED_ONLY
                               else cand.description) + f"; RMS error {before['rms_percent']:.2f}% -> "
                              f"{chosen['error']['rms_percent']:.2f}% on the calibration measurements"
                              + "".join(f"; {f['parameter']} ended on the {f['bound']} bound of its range "
                                        ": the range may be too narrow" for f in bounds)}

    def run_design(self, coded: np.ndarray, first: int, cand, space: FactorSpace):
        """Run coded points of the extended space (point ids and seeds from `first` on) for
        every calibration measurement's case."""
        jobs = []
        for i, c in enumerate(coded, start=first):
            values = self.theta | dict(zip(space.names, space.actual(c)))
            row = {"stage": self.name, "point": DESIGN_POINT_BASE + i, "replicate": 0,
                   "effect": f"design with {cand.label}"} | values
            jobs += [Job(row, values, case, DESIGN_SEED_BASE + i, cand.settings) for case in self.fit_cases]
        self.frames.append(self.runner.run_jobs(self.name, jobs))

    def place(self, surfaces: dict, cand, space: FactorSpace, sigma0: np.ndarray, first: int):
        """After the Latin hypercube, batches placed as the sequential stage places them
        (where one run most narrows the joint solution of every measurement) until the 95 %
        intervals shrink by less than `shrink` in a batch or the design has `design_points`
        points -> (surfaces, the placed coded points)."""
        k = len(space.names)
        budget = self.stage.design_points or 4 * k
        batch = max(1, self.campaign.engine.jobs // len(self.fit_cases))
        x = seq.candidates(k)
        placed, widths = np.zeros((0, k)), None
        while surfaces and first + len(placed) + batch <= budget:
            by_label = {self._label(i): s for i, s in surfaces.items()}
            ms = {self._label(i): self.measurements[i] for i in surfaces}
            measured = {label: (m.value, measurement_se((m.value, m.std, m.n))) for label, m in ms.items()}
            w = seq.weights(seq.log_plausibility(by_label, measured, x))
            lo, hi = seq.intervals(x, w, space.lows, space.highs)
            if widths is not None and not np.any(hi - lo < (1 - self.stage.shrink) * widths):
                break
            widths = hi - lo
            picks = x[[i for i, _ in seq.propose(by_label, {self._label(i): float(sigma0[i]) for i in surfaces},
                                                  x, w, batch)]]
            self.run_design(picks, first + len(placed), cand, space)
            placed = np.vstack([placed, picks])
            surfaces = self.fit_surfaces(cand, space)
        self.progress.log(f"{self.name}: {len(placed)} design points placed after the Latin hypercube's {first}")
        return surfaces, placed

    def intervals(self, surfaces: dict, cand, space: FactorSpace) -> dict | None:
        """95 % intervals of the recalibrated parameters (the family of the extended
        model on its surfaces), so the before/after says which ones stay unpinned. As the
        verification's, the family takes each polynomial surface's seed noise and own error
        as the replicated points of the extended model show them (`surrogate_noise`)."""
        if not surfaces:
            return None
        ms, noise, error = self.measurements, {}, {}
        for i, s in surfaces.items():
            if isinstance(s, ResponseSurface):
                seed, error[self._label(i)] = surrogate_noise(s, self.replicated_points(cand, space, ms[i]))
                if seed is not None:
                    noise[self._label(i)] = seed
        try:
            fam = family({self._label(i): s for i, s in surfaces.items()},
                         {self._label(i): family_measurement(ms[i]) for i in surfaces},
                         space.names, space.lows, space.highs, noise_std=noise, model_std=error)
        except ValueError:
            return None
        return fam.to_dict()["parameters"]

    def replicated_points(self, cand, space: FactorSpace, m) -> list[tuple[pd.DataFrame, np.ndarray]]:
        """(coded point, simulated values) of every point of the extended model inside its
        box where measurement m's case ran with more than one seed."""
        pool, names, col = self.pool(cand), list(space.names), f"resp_{m.response}"
        if col not in pool:
            return []
        at = pool[(pool.case == case_label(case_of(m))) & pool[col].notna()]
        coded = pd.DataFrame(to_coded(at[names].to_numpy(float), space.lows, space.highs), columns=names,
                             index=at.index).round(9)
        out = []
        for _, group in coded[(coded.abs() <= 1 + 1e-6).all(axis=1)].groupby(names):
            if len(group) > 1:
                out.append((group.iloc[[0]], at.loc[group.index, col].to_numpy(float)))
        return out

    def _label(self, i: int) -> str:
        m = self.measurements[i]
        return f"{i}:{case_label(case_of(m))}.{m.response}"


def close_loop(runner, campaign, result, name, stage, progress) -> tuple[pd.DataFrame, dict]:
    """Run the loop stage; (its runs, loop.json)."""
    return Loop(runner, campaign, result, name, stage, progress).run()
