# The reference study's published values (Fang et al. 2025, Agronomy 15, 955), set beside
# dem-calib's by
#   dem-calib replicate campaigns/fang2025-study.yaml out/fang2025-soil out/soil-steel-wall \
#       out/fang2025-film out/picking-0 out/picking-1 out/picking_d2p5mm-0 out/peel --out out/replication
# which writes replication.csv and replication.pdf. Each row names where dem-calib's
# counterpart comes from:
#   parameter:    a contact value in an output's calibration.json (calibrated or held);
#                 rolling friction in the study's convention, the LIGGGHTS value beside it
#   verification: a verified measurement in calibration.json: measured, simulated_mean,
#                 abs_error_percent
#   simulated:    the mean of a response over `dem-calib simulate` folders (result.json)
#   fit:          dem-calib's fit of the study's own run table (as `dem-calib fit` does):
#                 an ANOVA cell, r2 / adj_r2 / pred_r2, or a prediction at actual values
#   none:         no dem-calib counterpart yet (reason given)
# `output` names a campaign (its output folder's campaign.json) or, for simulate folders,
# the test (result.json); a list is tried in order. An output not given to `replicate`
# (not run yet) leaves the row's dem_calib value empty and names the source.
# The study's Table 2 and Table 5 ship as data/fang2025-table2.csv and -table5.csv; its
# Tables 3 and 6 are given cell by cell under `anova` as printed ("<0.0001" a bound, null
# a blank cell).
study: Fang et al. 2025, Agronomy 15, 955
rolling_friction_convention: edem    # the study's rolling-friction values are EDEM's

tables:
  table2:    # Section 3.1: film-film, restitution (Table 1: 0.2-0.6) and rolling friction (0.4-0.8)
    file: data/fang2025-table2.csv
    response: angle_deg
    factors: {restitution: [0.2, 0.6], rolling_friction: [0.4, 0.8]}
  table5:    # Section 3.2: soil-soil Box-Behnken, coded as printed and in Table 4's actual values
    file: data/fang2025-table5.csv
    response: angle_deg
    factors: {restitution: [0.4, 0.6], static_friction: [0.7, 0.8], rolling_friction: [0.2, 0.32]}

replication:
  # ---- soil-soil (Section 3.2), calibrated to the funnel heap
  - quantity: soil-soil restitution
    section: "3.2"
    study: 0.52
    source: {kind: parameter, output: fang2025-soil, name: soil-soil.restitution}
    note: >-
      The study solved its Table 5 surface in EDEM; dem-calib calibrates in LIGGGHTS on its
      own funnel heaps, so the surfaces differ. One angle cannot identify three parameters:
      Table 5's surface reaches the angle along a two-dimensional set spanning every factor's
      whole range, so either point is a choice by a rule, not a measurement.
  - quantity: soil-soil static friction
    section: "3.2"
    study: 0.74
    source: {kind: parameter, output: fang2025-soil, name: soil-soil.static_friction}
    note: >-
      As for restitution: the surfaces differ between EDEM and LIGGGHTS and one angle leaves
      the three factors unidentified. 0.74 also lies outside the 0.3-0.7 range the study
      took from the literature (Section 3.2), inside its refined Table 4 range (0.7-0.8).
  - quantity: soil-soil rolling friction (EDEM convention)
    section: "3.2"
    study: 0.22
    source: {kind: parameter, output: fang2025-soil, name: soil-soil.rolling_friction}
    note: >-
      Rolling-friction convention: EDEM limits the rolling torque by mu_r |Fn| R, LIGGGHTS by
      mu_r |Fn| R* with R* = R/2 for two equal spheres, so a particle-particle value runs
      doubled in LIGGGHTS (dem_calib_liggghts). Both values here are in EDEM's convention.
      Beyond the factor of two the rolling models themselves may differ (dem-calib's decks
      use LIGGGHTS' epsd2 unless told cdt), and the study's values copied into LIGGGHTS do
      not reproduce its heap: calibrate inside the code that runs.
  # ---- soil-steel (Section 2.4.1): the study reduces lab readings with Eqs. 11-16
  - quantity: soil-steel restitution
    section: "2.4.1"
    study: 0.43
    source: {kind: parameter, output: [fang2025-soil, soil-steel-wall], name: soil-steel.restitution}
    note: >-
      The study's 0.43 is the rebound speed over the impact speed (0.84 / 1.96 m/s, Eqs.
      13-16), a speed ratio of an oblique impact, not the normal restitution a LIGGGHTS deck
      takes. dem-calib simulates the drop onto the 45-degree plate and matches the landing
      distance S1 = 9.8 mm itself (row below).
  - quantity: soil-steel static friction
    section: "2.4.1"
    study: 0.50
    source: {kind: parameter, output: [fang2025-soil, soil-steel-wall], name: soil-steel.static_friction}
    note: >-
      tan(26.5 deg) = 0.499 by Eq. 11. dem-calib matches the slip angle of a simulated raft of
      non-rotating grains on a tilting plate; it slips a little above tan(angle) = mu, so the
      calibrated value lies slightly below Eq. 11's.
  - quantity: soil-steel rolling friction
    section: "2.4.1"
    study: 0.31
    source: {kind: parameter, output: [fang2025-soil, soil-steel-wall], name: soil-steel.rolling_friction}
    note: >-
      Eq. 12, H / (L cos theta + S) = 70.7 / (70.7 + 158) = 0.31, assumes no energy is lost
      where the slope meets the floor; a simulated ball loses much there, so Eq. 12 reads
      high. dem-calib matches the rolled distance S = 158 mm itself, which needs a far
      smaller coefficient. Particle-wall values are the same in EDEM's and LIGGGHTS'
      conventions (R* = R on a wall).
  - quantity: soil-steel slip angle, simulated at the calibrated point
    section: "2.4.1"
    unit: deg
    study: 26.5
    source: {kind: verification, output: [fang2025-soil, soil-steel-wall], test: slip, response: slip_angle}
    note: >-
      The study's value is the lab reading (five slips); it does not simulate the test.
      dem-calib's is the verified simulation at its calibrated contact.
  - quantity: soil-steel roll distance S, simulated at the calibrated point
    section: "2.4.1"
    unit: m
    study: 0.158
    source: {kind: verification, output: [fang2025-soil, soil-steel-wall], test: roll, response: roll_distance}
    note: The lab reading (mean S); the study only reduces it with Eq. 12.
  - quantity: soil-steel landing distance S1, simulated at the calibrated point
    section: "2.4.1"
    unit: m
    study: 0.0098
    source: {kind: verification, output: [fang2025-soil, soil-steel-wall], test: collision, response: landing_distance}
    note: The lab reading (mean of ten drops); the study only reduces it with Eqs. 13-16.
  # ---- the soil's angle of repose (Sections 2.3, 3.2, abstract)
  - quantity: soil angle of repose, measured (funnel)
    section: "2.3"
    unit: deg
    study: 43.6
    source: {kind: verification, output: fang2025-soil, test: funnel, response: height_angle, value: measured}
    note: >-
      Section 2.3: the mean of five funnel heaps read in four directions is 43.6 deg, the
      lab's value. dem-calib calibrates to it.
  - quantity: soil angle of repose called 'experiment' (abstract, Section 3.2)
    section: "3.2"
    unit: deg
    study: 42.42
    source: {kind: verification, output: fang2025-soil, test: funnel, response: height_angle, value: measured}
    note: >-
      The study is inconsistent here. Section 3.2 and the abstract call 43.6 deg the
      simulation and 42.42 deg the experiment, while Section 2.3 reports 43.6 deg as
      measured. 42.42 deg is Table 5's run 2 (A +1, B -1, C 0), a simulated design run, not
      a lab reading. dem-calib's value is the measured 43.6 of Section 2.3.
  - quantity: soil angle of repose, simulated at the calibrated point
    section: "3.2"
    unit: deg
    study: 43.6
    source: {kind: verification, output: fang2025-soil, test: funnel, response: height_angle}
    note: >-
      The study reports one EDEM heap at its optimum (no seed replicates); dem-calib's is the
      mean of its verification seeds in LIGGGHTS. Geometry differs: the study gives neither
      its funnel nor its plate size (dem-calib's are in the campaign), and the 0.5-1 mm
      grains are simulated larger in both codes. dem-calib reads the funnel method's
      fixed-base cone angle atan(H / R98), whose seed spread on this heap is a quarter of the
      sector slope fit's; the slope at the same point is in the campaign's runs.csv.
  - quantity: soil angle error, simulation vs experiment
    section: "3.2"
    unit: "%"
    study: 2.7
    source: {kind: verification, output: fang2025-soil, test: funnel, response: height_angle, value: abs_error_percent}
    note: >-
      The study's 2.7 % is (43.6 - 42.42) / 42.42 = 2.78 %: its simulated optimum against
      its own simulated run 2. Against the measured 43.6 deg its simulation has no error.
      dem-calib's is |simulated mean - measured| / measured.
  - quantity: soil angle by Table 5's quadratic at the study's optimum
    section: "3.2"
    unit: deg
    study: 43.6
    source: {kind: fit, table: table5, predict: {restitution: 0.52, static_friction: 0.74, rolling_friction: 0.22}}
    note: >-
      dem-calib's fit of Table 5 at A 0.52, B 0.74, C 0.22 (coded 0.2, -0.2, -0.67) gives the
      43.6 deg the study reports as simulated: its optimum was solved for 43.6, the measured
      value, not for the 42.42 it calls the experiment.
  - quantity: Table 5 quadratic R2
    section: "3.2"
    study: 0.99
    printed: "more than 99%"
    source: {kind: fit, table: table5, statistic: r2}
    note: >-
      The text says the model "could accurately predict more than 99% of scenarios" and that
      "all three factors were significant"; Table 6's own R2 is 62.39 / 63.34 = 0.985. Fitted
      to Table 5's runs the quadratic explains much less, and two of the three factors are
      not significant at 0.05 (Table 6 rows).
  - quantity: Table 5 quadratic predicted R2
    section: "3.2"
    study: null
    printed: not printed
    source: {kind: fit, table: table5, statistic: pred_r2}
    note: >-
      Not printed by the study. A negative predicted R2 means the surface predicts a left-out
      run worse than the mean of the runs does.
  # ---- film-film (Section 3.1), calibrated to the cylinder-lift heap
  - quantity: film-film restitution
    section: "3.1"
    study: 0.4
    source: {kind: parameter, output: fang2025-film, name: film-film.restitution}
    note: >-
      Calibrated on flexible film sheets (fang2025-film.yaml: 3 x 3 spheres held by springs;
      rigid flakes could not reach the lab's 43-degree heap) and verified at 43.0 degrees,
      but not identified: one heap angle leaves restitution anywhere in 0.21-0.59. Section
      3.1 gives restitution 0.4 and rolling friction 0.57; the Conclusions give them the
      other way round ("rolling friction coefficient and collision recovery coefficient
      were calibrated at 0.4 and 0.57, respectively"). The study's film model (its Figure
      8b) and cylinder size are not given.
  - quantity: film-film rolling friction (EDEM convention)
    section: "3.1"
    study: 0.57
    source: {kind: parameter, output: fang2025-film, name: film-film.rolling_friction}
    note: >-
      Not calibrated: held at the study's value, since a sheet's spheres do not spin and
      rolling friction has no effect on the sheets. Both in EDEM's convention; LIGGGHTS runs
      twice the value (dem_calib_liggghts).
  - quantity: film-film static friction
    section: "3.1"
    study: 0.52
    source: {kind: parameter, output: fang2025-film, name: film-film.static_friction}
    note: >-
      Calibrated on flexible film sheets against the 43-degree heap: 0.459, 95 % interval
      0.357-0.622 (not identified by one heap angle over 12 runs; the run before gave
      0.489, 0.456-0.519). The study measures it by slip (tan 27.5 deg = 0.52) and holds
      it; the sheets' heap answers to it most (ANOVA p 0.005, restitution p 0.14).
  - quantity: film angle, measured (cylinder lift)
    section: "3.1"
    unit: deg
    study: 43.0
    source: {kind: verification, output: fang2025-film, test: lift, response: angle_of_repose, value: measured}
    note: >-
      Section 3.1: the mean of ten cylinder-lift heaps is 43 deg, which the study then "took
      as the static friction angle" of film on film (a heap's angle is not a friction
      angle). dem-calib calibrates to 43.0.
  - quantity: film angle called 'experiment' (abstract, Section 3.1)
    section: "3.1"
    unit: deg
    study: 43.7
    source: {kind: verification, output: fang2025-film, test: lift, response: angle_of_repose, value: measured}
    note: >-
      The study is inconsistent here: the same section that measured 43 deg then reports
      "simulation: 43 deg, and experiment: 43.7 deg", as the abstract does. No 43.7 deg
      measurement is described. dem-calib's value is the measured 43.
  - quantity: film angle, simulated at the calibrated point
    section: "3.1"
    unit: deg
    study: 43.0
    source: {kind: verification, output: fang2025-film, test: lift, response: angle_of_repose}
    note: >-
      One EDEM heap against the mean of dem-calib's six verification seeds on 1,200
      LIGGGHTS flexible film sheets (seed sd 0.8 degree; fang2025-film.yaml).
  - quantity: film angle error, simulation vs experiment
    section: "3.1"
    unit: "%"
    study: 1.6
    source: {kind: verification, output: fang2025-film, test: lift, response: angle_of_repose, value: abs_error_percent}
    note: (43.7 - 43) / 43.7 = 1.60 %, against the 43.7 deg whose source the study does not give.
  - quantity: film angle by Table 2's quadratic at the study's optimum
    section: "3.1"
    unit: deg
    study: 43.0
    source: {kind: fit, table: table2, predict: {restitution: 0.4, rolling_friction: 0.57}}
    note: >-
      dem-calib's fit of Table 2 at e 0.4, mu_r 0.57, against the study's simulated 43 deg.
      Table 2's 11 runs sit on only 6 distinct points, as many as the quadratic has
      coefficients, so the surface passes through them with no test of its form.
  # ---- contacts the study measured with film (Sections 2.4.2-2.4.3): soil-film-wall and film-steel-wall
  - quantity: soil-film restitution
    section: "2.4.2"
    study: 0.5
    source: {kind: parameter, output: soil-film-wall, name: soil-film.restitution}
    note: >-
      A speed ratio of an oblique impact (0.71 / 1.37 m/s), as for soil-steel, not the
      normal restitution a deck takes; dem-calib matches the landing distance S1 = 13 mm
      (row below), which asks a speed ratio near 0.52.
  - quantity: soil-film static friction
    section: "2.4.2"
    study: 0.55
    source: {kind: parameter, output: soil-film-wall, name: soil-film.static_friction}
    note: tan(28.8 deg) = 0.55 by Eq. 11; dem-calib matches the simulated raft's slip angle.
  - quantity: soil-film rolling friction
    section: "2.4.2"
    study: 0.46
    source: {kind: parameter, output: soil-film-wall, name: soil-film.rolling_friction}
    note: >-
      Eq. 12 with H 100, L 140 mm, 45 deg, S 120 mm gives 0.457; the study calls it a
      "dynamic friction coefficient" measured by the "slip method". Eq. 12 assumes no loss
      where the slope meets the floor; a simulated ball loses much there, so it reads
      high, as for soil-steel.
  - quantity: soil-film slip angle, simulated at the calibrated point
    section: "2.4.2"
    unit: deg
    study: 28.8
    source: {kind: verification, output: soil-film-wall, test: slip, response: slip_angle}
    note: The lab reading (soil grains on film laid on glass); the study does not simulate it.
  - quantity: soil-film roll distance S, simulated at the calibrated point
    section: "2.4.2"
    unit: m
    study: 0.120
    source: {kind: verification, output: soil-film-wall, test: roll, response: roll_distance}
    note: The lab reading; the study only reduces it with Eq. 12.
  - quantity: soil-film landing distance S1, simulated at the calibrated point
    section: "2.4.2"
    unit: m
    study: 0.013
    source: {kind: verification, output: soil-film-wall, test: collision, response: landing_distance}
    note: The lab reading; the study only reduces it with Eqs. 13-16.
  - quantity: film-steel restitution
    section: "2.4.3"
    study: 0.5
    source: {kind: parameter, output: film-steel-wall, name: film-steel.restitution}
    note: >-
      A speed ratio (0.83 / 1.67 m/s; 1.67 m/s is not the free-fall speed from the stated
      150 mm, 1.72 m/s); S1 and t by the same equations give a normal restitution of 0.57.
      dem-calib drops a flexible sheet of film, whose normal rebound is the deck's value.
  - quantity: film-steel static friction
    section: "2.4.3"
    study: 0.45
    source: {kind: parameter, output: film-steel-wall, name: film-steel.static_friction}
    note: tan(24 deg) = 0.445; the text cites "Equation (6)" (the tooth pitch) for it, meaning Eq. 11.
  - quantity: film-steel rolling friction
    section: "2.4.3"
    study: 0.40
    source: {kind: parameter, output: film-steel-wall, name: film-steel.rolling_friction}
    note: >-
      Eq. 12 with H 100, L 140 mm, 45 deg, S 150 mm gives 0.40. dem-calib rolls a crumpled
      piece (a ball of the film's spheres: a flat piece cannot go 150 mm at the slip's
      friction) and its S pins the rolling friction; Eq. 12 books the ball's loss where the
      slope meets the floor as rolling friction, so it reads high.
  - quantity: film-steel slip angle, simulated at the calibrated point
    section: "2.4.3"
    unit: deg
    study: 24.0
    source: {kind: verification, output: film-steel-wall, test: slip, response: slip_angle}
    note: The lab reading (film pieces on 65Mn steel), simulated with a flat sheet.
  - quantity: film-steel landing distance S1, simulated at the calibrated point
    section: "2.4.3"
    unit: m
    study: 0.030
    source: {kind: verification, output: film-steel-wall, test: collision, response: landing_distance}
    note: The lab reading (a film piece dropped 150 mm onto the 45-degree plate), simulated with a flat sheet.
  - quantity: film-steel roll distance S, simulated at the calibrated point
    section: "2.4.3"
    unit: m
    study: 0.150
    source: {kind: verification, output: film-steel-wall, test: roll, response: roll_distance}
    note: >-
      The lab reading ("five different forms" of film released 140 mm up the 45-degree
      plate), simulated with a crumpled piece, a ball: a flat piece slides, and a Coulomb
      slider with the friction of the 24-degree slip goes at most 124 mm even with no loss
      where the slope meets the floor (a sheet stops at 20 mm, a rigid flake at 25).

validation:
  - quantity: picking torque, one tooth about its root, simulated
    section: "3.3"
    unit: N m
    study: 5.5
    printed: 5-6
    source: {kind: simulated, output: picking, response: tooth_torque_root_mean}
    note: >-
      The study's "torque magnitude of the elastic teeth during the film picking process"
      (Figure 11, a time series on a tooth) comes from an EDEM-RecurDyn coupling with 2 mm
      soil grains; an elastic tooth bends about its root, so dem-calib compares it with one
      tooth's torque about the root of its bar, averaged while the tooth's tip is in the
      soil at full depth. From a 1:5 Froude-scaled model (lengths x k, speeds x sqrt(k)),
      reported at full size (model torque x k^-4), with 4 mm grains that are not scaled, so
      its soil is coarse beside the teeth (bench/film_picking.md). The study does not give
      the bin, the soil's depth and state, or how many teeth are in the soil.
  - quantity: picking torque, one tooth about its root, 2.5 mm grains
    section: "3.3"
    unit: N m
    study: 5.5
    printed: 5-6
    source: {kind: simulated, output: picking_d2p5mm, response: tooth_torque_root_mean}
    note: >-
      The same pass with 2.5 mm model grains (12.5 mm at full size; 40,000 grains, about 7
      times the cost). The torque does not converge with grain size: with the study's
      contact values, 3 seeds each, the root torque is 12.3 +- 0.4, 10.7 +- 0.2 and 9.87 +-
      0.05 N m at 4, 3 and 2.5 mm, a straight line in the grain diameter. Carried to the
      study's 2 mm at full size (0.4 mm in the model), far beyond the measured range, the
      line gives 6.5 +- 0.3 N m. The k^-4 scaling holds: the pass at 1:6.7 with its grains
      and pieces scaled alike gives 12.6 +- 0.4 against 12.3 +- 0.4 N m
      (bench/picking_convergence.py, bench/film_picking.md).
  - quantity: picking torque, one elastic tooth about its root
    section: "3.3"
    unit: N m
    study: 5.5
    printed: 5-6
    source: {kind: simulated, output: picking_elastic, response: tooth_torque_root_mean}
    note: >-
      Each tooth turns back about its root by its root torque over a torsional stiffness of
      50 N m/rad at full size (a spring tine of 6-8 mm wire; the study does not give its
      tooth's stiffness), in the deck, step by step (tooth_deflection_mean gives the turn).
  - quantity: picking torque, one tooth about the axle, simulated
    section: "3.3"
    unit: N m
    study: null
    source: {kind: simulated, output: picking, response: tooth_torque_axis_mean}
    note: >-
      The same tooth's torque about the axle: the arm is the wheel radius, not the tooth's
      length. Not printed by the study; beside the root's to show what the arm does.
  - quantity: picking torque, whole wheel about its axle, simulated
    section: "3.3"
    unit: N m
    study: null
    source: {kind: simulated, output: picking, response: torque_mean}
    note: >-
      Every tooth in the soil together (two rows of six teeth), about the axle: the drive
      torque, not the quantity of Figure 11. Not printed by the study.
  - quantity: pick rate, simulated
    section: "3.4"
    study: 0.90
    printed: 90%
    source: {kind: simulated, output: picking, response: pick_rate}
    note: >-
      The study counts film "picked" in ten simulations without saying how; dem-calib counts
      pieces lifted a flake side above the settled surface during the pass, in a scaled bin
      with a few tens of pieces at most. The pick rate answers to how much of the width the
      teeth sweep and how deep they reach (the next two rows, bench/film_picking.md).
  - quantity: pick rate with one row of teeth, simulated
    section: "3.4"
    study: null
    source: {kind: simulated, output: picking_one_row, response: pick_rate}
    note: >-
      One row of teeth in the middle of the 40 mm model bin instead of two: pieces beside
      the row's lane escape. Not printed by the study; beside it to show what the rate
      answers to.
  - quantity: pick rate with the tips 80 mm deep, simulated
    section: "3.4"
    study: null
    source: {kind: simulated, output: picking_shallow, response: pick_rate}
    note: >-
      Tips 80 mm deep (Eq. 10 asks 155 mm for the 0-150 mm layer): the pieces buried below
      the tips stay. Not printed by the study.
  - quantity: pick rate, film as sheets, simulated
    section: "3.4"
    study: 0.90
    printed: 90%
    source: {kind: simulated, output: picking_sheets, response: pick_rate}
    note: >-
      The same pass with the film pieces as the film-film calibration's flexible sheets (3 x 3
      touching spheres held by springs, placed by dem-calib and read from a data file) in
      place of rigid flakes of the same size and mass; bench/film_picking.md compares them.
  - quantity: pick rate, film as sheets, tips 80 mm deep, simulated
    section: "3.4"
    study: null
    source: {kind: simulated, output: picking_sheets_shallow, response: pick_rate}
    note: >-
      Sheets with the tips 80 mm deep, beside the rigid pieces' row above: where the tips
      leave pieces behind, whether a sheet escapes more or less often than a rigid flake.
      Not printed by the study.
  - quantity: pick rate, experiment
    section: "3.4"
    study: 0.92
    printed: 92%
    source: {kind: simulated, output: picking, response: pick_rate}
    note: >-
      Ten lab tests (Section 3.4). The "2% error" is (92 - 90) / 92 = 2.2 %. Section 3.5's
      field test gives a pick rate of 88 % (next row), not the 92 % of Section 3.4.
  - quantity: pick rate, field test at 100 rpm
    section: "3.5"
    study: 0.88
    printed: 88%
    source: {kind: simulated, output: picking_100rpm, response: pick_rate}
    note: >-
      The field test ran the wheel at 100 rpm (Sections 2.1 and 4 give 80 rpm) with an air
      suction unit behind it; dem-calib simulates the pick only, at the test's rpm.
  - quantity: film peel force, simulated
    section: "3.4"
    unit: N
    study: 0.34
    source: {kind: simulated, output: peel, response: peel_force}
    note: >-
      The study gives neither the film strip's size nor its burial depth, nor whether the
      force is the peak or the mean. dem-calib's strip is drawn along its plane at the
      study's 0.01 m/s; its peak is about the soil-film friction times the cover's weight,
      so it scales with the strip's area and depth: fang2025-validation.yaml's 100 x 40 mm
      under 20 mm is chosen to make mu x W about 0.37 N (2 mm grains, 24,000 of them), so
      the row checks friction times cover, not the study's unstated size.
  - quantity: film peel force, experiment
    section: "3.4"
    unit: N
    study: 0.37
    source: {kind: simulated, output: peel, response: peel_force}
    note: >-
      Five lab pulls. The "8.1% error" is (0.37 - 0.34) / 0.37 = 8.1 %. The study's force
      analysis (Figure 12) is not given in numbers.

anova:
  - name: Table 3
    section: "3.1"
    table: table2
    terms:
      Model: {sum_sq: 191.73, df: 5, F: 40.55, p: "<0.0001"}
      A: {sum_sq: 10.44, df: 1, F: 29.57, p: 0.0004}
      B: {sum_sq: 45.64, df: 1, F: 155.90, p: "<0.0001"}
      AB: {sum_sq: 10.73, df: 1, F: 108.66, p: 0.0004}
      A^2: {sum_sq: 15.05, df: 1, F: 24.07, p: 0.0002}
      B^2: {sum_sq: 36.67, df: 1, F: null, p: "<0.0001"}
      Pure error: {sum_sq: 0.7792, df: 5}
      Cor total: {sum_sq: 192.51, df: 10}
    notes:
      sum_sq: Sums of squares follow from Table 2 to the printed digits, except B's.
      df: >-
        The df follow from Table 2, whose 11 runs are not a standard two-factor design: they
        sit on 6 distinct points, as many as the quadratic's coefficients, so lack of fit
        has 0 df (no Residual or Lack of fit row), three runs have leverage 1 and the
        predicted R2 is undefined.
      F: >-
        The only error term is pure error (0.7792 on 5 df), so every F is its mean square
        over 0.1558; the printed F values share no denominator and do not follow from the
        data.
      p: >-
        The p values follow from the data, not from the printed F: the printed F on (1, 5) df
        would give other p values.
    term_notes:
      B sum_sq: The printed 45.64 lost a leading digit; Table 2 gives 145.64.
      B^2 F: No F is printed for B^2.
      A^2 p: >-
        Significance marks are inconsistent: A and AB both have p 0.0004 but are marked "*"
        and "**", and A^2 (p 0.0002) is unmarked.
  - name: Table 6
    section: "3.2"
    table: table5
    terms:
      Model: {sum_sq: 62.39, df: 9, F: 51.31, p: "<0.0001"}
      A: {sum_sq: 3.29, df: 1, F: 24.35, p: 0.0017}
      B: {sum_sq: 45.03, df: 1, F: 333.29, p: "<0.0001"}
      C: {sum_sq: 7.24, df: 1, F: 53.58, p: 0.0002}
      AB: {sum_sq: 1.16, df: 1, F: 8.55, p: 0.0222}
      AC: {sum_sq: 0.1296, df: 1, F: 0.9592, p: 0.3600}
      BC: {sum_sq: 0.3422, df: 1, F: 2.53, p: 0.1555}
      A^2: {sum_sq: 4.51, df: 1, F: 33.42, p: 0.0007}
      B^2: {sum_sq: 0.3492, df: 1, F: 2.58, p: 0.1519}
      C^2: {sum_sq: 0.0831, df: 1, F: 0.6152, p: 0.4586}
      Residual: {sum_sq: 0.9457, df: 7}
      Lack of fit: {sum_sq: 0.5502, df: 3, F: 1.85, p: 0.2779}
      Pure error: {sum_sq: 0.3955, df: 4}
      Cor total: {sum_sq: 63.34, df: 16}
    notes:
      sum_sq: >-
        Table 6 was not computed from Table 5's responses. It is internally consistent (Model
        + Residual = Cor total, every F its mean square over 0.9457 / 7, every p from its F),
        but its corrected total, which depends on the 17 responses alone, differs from Table
        5's, so no reordering of runs reconciles them.
      df: Only the df follow from Table 5 (a 17-run Box-Behnken design with 5 centre points).
      F: Every printed F is its mean square over Table 6's own residual (0.9457 / 7); from Table 5 they differ.
      p: >-
        From Table 5's runs A and B are not significant at 0.05, so "all three factors were
        significant" does not hold. The printed significance marks are inconsistent: A (p
        0.0017) and C (p 0.0002) carry "*", B "**", and AB (p 0.0222) and A^2 (p 0.0007) none.
    term_notes:
      Pure error: >-
        Table 5's five centre runs are all 44.71 deg: identical replicates, as reruns of one
        deck with one seed give, so the pure error is exactly 0 and lack of fit cannot be tested.
        Table 6 prints 0.3955 on 4 df. Replicates must differ by seed.
      Lack of fit: >-
        With zero pure error the lack-of-fit F and p are undefined (empty); Table 6 prints F
        1.85, p 0.2779.
      Model p: Printed "<0.0001"; from Table 5's runs the model is significant at 0.05 only.
