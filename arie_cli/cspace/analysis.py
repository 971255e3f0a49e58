"""Algorithm 1 over the constrained region: tilt choice, the ARIE test per stage and subspace,
the (theta_z, z) yaw alignment for polygons, back-projection for stepped shafts and the
rotate-back schedule.

:func:`analyze_region(pair, *, tilt_deg=None, tilt_axis="x", friction=DEFAULT_FRICTION,
uncertainty_deg=1.5, uncertainty_mm=0.5, progress=None) -> CSpaceResult`

All results are in the hole frame, mm and degrees; ``CSpaceResult.to_json()`` gives the keys
of ``arie analyze`` (rounded, deterministic).

Non-convex pairs (Algorithm 1's else-branch; ``pair.convex`` False): Omega is not convex, so
the R^3 region is searched in subspaces, in this order, each reported in ``arie[]`` with its
reason, the first ARIE kept: the tilt about the chosen axis (X_h), the other (Y_h), then tilts
whose end falls toward a corner of the mouth (:func:`corner_tilt_axes`: re-entrant corners --
the diagonal between two arms -- then convex ones), then horizontal axes every
``_AXIS_STEP_DEG`` deg, then larger tilts. In each, the stable point is the minimum the
aligned peg descends to and the starts are a disc of O_p inside its basin
(``region.test_region(capture="basin")``); the (theta_z, z) entry counts only at a yaw where
the peg fits the bore upright. Where none is an ARIE, ``plan`` names every region and the
largest position error one of them covers.

The (theta_z, z) region of a polygon bore is taken at the first stage's orientation; where it is
no ARIE, the same axis at the larger tilts and -- a convex pair -- the other of X_h and Y_h are
tried for both regions, each only about an axis the mirrored yaw probes suit
(:func:`_raise_for_yaw`), and the first orientation with both replaces the stage.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from arie_cli.cspace.exact import HoleModel, PegModel
from arie_cli.cspace.heightmap import Orientation, Scene
from arie_cli.cspace.region import (
    HeightGrid, RegionTest, descend, end_below_rim, pushed_aside, refine_min, test_region,
)
from arie_cli.cspace.tilt import choose_tilt, fits, min_tilt_deg
from arie_cli.errors import GeometryError, InputError
from arie_cli.features.model import PairFeatures
from arie_cli.options import RANGES, DesignOptions
from arie_cli.tolerances import (
    CSPACE_ANALYSIS_MAX_S, CSPACE_ROTATE_BACK_MAX_STEP_DEG, CSPACE_ROTATE_BACK_XTOL_MM, CSPACE_YAW_SAMPLES, DEFAULT_FRICTION,
    DEFAULT_UNCERTAINTY_DEG, DEFAULT_UNCERTAINTY_MM,
)

_ND = 6          # decimals in JSON (mm: 1 nm; deg: 1e-6)
_MAX_TILT_TRY_DEG = RANGES["tilt_deg"].hi    # the largest tilt Algorithm 1 tries (= the --tilt bound)
_CORNER_TURN_DEG = 10.0          # an outline vertex turning more than this is a corner (not an arc's facet)
_AXIS_STEP_DEG = 15.0            # then horizontal tilt axes this far apart around the full turn
# The yaw sweep orders depths: each is searched to _YAW_XTOL_MM (its z within ~1e-4 mm; on the
# library adjacent samples differ by 4e-3 mm or more), and that search goes on to
# _YAW_FINE_XTOL_MM wherever two depths the decision compares are within _YAW_TIE_MM.
_YAW_XTOL_MM, _YAW_FINE_XTOL_MM, _YAW_TIE_MM = 1e-4, 1e-6, 2e-3
# A polygon peg in a round bore: yaws scanned over the outline's period, and how many of the best
# are tested again at +- the orientation uncertainty (see _best_yaw).
_YAW_SCAN_N, _YAW_SCAN_KEEP = 12, 3
# The yaw held after the probes (see _held_yaw): residual yaws k T / _HELD_YAW_SAMPLES each way,
# 0 < k < _HELD_YAW_SAMPLES (at T itself the peg fits with no room), T the upright-fit turn
# found by _HELD_YAW_BISECT halvings of the yaw uncertainty.
_HELD_YAW_SAMPLES, _HELD_YAW_BISECT = 4, 30


def _r(x: float | None, nd: int = _ND):
    return None if x is None else float(round(float(x), nd)) + 0.0


@dataclass(frozen=True)
class RegionEntry:
    """One region tried by Algorithm 1."""

    subspace: tuple[str, ...]                 # ("x", "y", "z") or ("theta_z", "z")
    tilt_axis: str
    tilt_deg: float
    yaw_deg: float
    stage: int                                # peg layer index (stepped shafts), 0 otherwise
    exists: bool
    reason: str
    stable_point_mm: tuple[float, float, float] | None   # O_p, hole frame
    lowest_point_depth_mm: float | None       # L_p below the mouth plane (positive = below)
    capture_radius_mm: float | None           # about the hole axis, for L_p
    yaw_capture_deg: tuple[float, float] | None = None   # (theta_z, z): yaw range that converges
    lowest_offset_mm: tuple[float, float, float] | None = None   # L_p - O_p
    grid: HeightGrid | None = field(default=None, compare=False, repr=False)
    # over the orientation uncertainty (cspace.uncertainty; the first stage's R^3 ARIE only):
    stable_point_spread_mm: float | None = None      # largest move of the stable point
    worst_error_deg: tuple[float, float, float] | None = None   # the error limiting the capture
    errors_checked: int = 0
    error_points: tuple = field(default=(), compare=False, repr=False)   # ((error, O_p), ...)
    # None: capture_radius_mm is about the hole axis, for L_p; else the O_p (x, y) it is about
    capture_centre_mm: tuple[float, float] | None = None
    # a region with a strict stable point reached from a disc of starts: the largest position
    # error per coordinate (mm) that disc covers (radius / sqrt 2); None otherwise
    covers_up_to_mm: float | None = None

    def to_json(self) -> dict:
        d = {"subspace": list(self.subspace),
             "fixed": {"tilt_axis": self.tilt_axis, "tilt_deg": _r(self.tilt_deg),
                       "yaw_deg": _r(self.yaw_deg)},
             "stage": self.stage, "exists": self.exists, "reason": self.reason,
             "stable_point_mm": None if self.stable_point_mm is None else
             [_r(v) for v in self.stable_point_mm],
             "lowest_point_depth_mm": _r(self.lowest_point_depth_mm),
             "capture_radius_mm": _r(self.capture_radius_mm)}
        if self.yaw_capture_deg is not None:
            d["yaw_capture_deg"] = [_r(v) for v in self.yaw_capture_deg]
        if self.errors_checked:
            d["stable_point_spread_mm"] = _r(self.stable_point_spread_mm)
            d["worst_case"] = {"orientations": self.errors_checked,
                               "limiting_error_deg": None if self.worst_error_deg is None else
                               [_r(v) for v in self.worst_error_deg]}
        if self.capture_centre_mm is not None:
            d["capture_centre_mm"] = [_r(v) for v in self.capture_centre_mm]
        return d


@dataclass(frozen=True)
class RotateBack:
    """Tilt returns from theta_r to 0 in ``steps`` equal steps while pushing."""

    steps: int
    step_deg: float
    tilts_deg: tuple[float, ...]                              # tilt after each computed step
    stable_points_mm: tuple[tuple[float, float, float], ...]  # O_p at theta_r and after each step
    inserted_at_deg: float | None                             # first tilt at which the peg is in
    reason: str

    def to_json(self) -> dict:
        return {"steps": self.steps, "step_deg": _r(self.step_deg),
                "stable_points_mm": [[_r(v) for v in p] for p in self.stable_points_mm],
                "inserted_at_deg": _r(self.inserted_at_deg), "reason": self.reason}


@dataclass(frozen=True)
class YawCurve:
    """Depth of the stable point (O_p z, mm) against yaw (deg) at the chosen tilt (Fig. 6)."""

    yaw_deg: tuple[float, ...]
    z_mm: tuple[float, ...]


@dataclass(frozen=True)
class HeldYaw:
    """The yaw held after the yaw probes, relative to the first stage's own yaw (deg): the middle
    of the band of residual yaws from which the rotate-back still inserts (:func:`_held_yaw`)."""

    aim_deg: float
    band_deg: tuple[float, float] | None     # the residuals tested that pass, lowest and highest
    fit_deg: tuple[float, float] | None      # the turns each way at which the peg fits upright
    # (both None: not tested, the band is symmetric by the pair's mirror symmetry)
    samples: tuple[tuple[float, bool], ...]  # (residual, rotate-back inserts) in test order
    reason: str
    entry: RegionEntry | None = field(default=None, compare=False, repr=False)   # at the aim
    rotate_back: RotateBack | None = None    # from the aim's stable point (None: aim 0)

    def to_json(self) -> dict:
        return {"aim_deg": _r(self.aim_deg),
                "band_deg": None if self.band_deg is None else [_r(v) for v in self.band_deg],
                "fit_deg": None if self.fit_deg is None else [_r(v) for v in self.fit_deg],
                "samples": [{"residual_deg": _r(y), "inserts": ok} for y, ok in self.samples],
                "reason": self.reason}


@dataclass(frozen=True)
class CSpaceResult:
    tilt_deg: float
    tilt_axis: str
    yaw_deg: float
    min_tilt_deg: float
    tilt_reason: str
    friction: float
    uncertainty_deg: float
    uncertainty_mm: float
    arie: tuple[RegionEntry, ...]
    rotate_back: RotateBack
    yaw_curve: YawCurve | None = None
    held_yaw: HeldYaw | None = None          # polygon bores with a yaw stage (issue 10)

    @property
    def exists(self) -> bool:
        """An ARIE was found for every stage."""
        stages = {e.stage for e in self.arie}
        return all(any(e.exists and e.stage == s and e.subspace == ("x", "y", "z")
                       for e in self.arie) for s in stages)

    def _chosen(self, e: RegionEntry) -> bool:
        return e.tilt_axis == self.tilt_axis and float(e.tilt_deg) == float(self.tilt_deg)

    def stage_entries(self) -> list[RegionEntry]:
        """The R^3 entry that is the ARIE of each stage (in order): the first one found for it,
        or where a stage has several (Algorithm 1 tried larger tilts for the yaw,
        _raise_for_yaw), the one at the chosen tilt."""
        out = []
        for s in sorted({e.stage for e in self.arie}):
            ok = [e for e in self.arie if e.stage == s and e.exists and e.subspace == ("x", "y", "z")]
            if ok:
                out.append(next((e for e in ok if self._chosen(e)), ok[0]))
        return out

    def yaw_entry(self) -> RegionEntry | None:
        """The (theta_z, z) entry at the chosen tilt (the first stage's; see stage_entries)."""
        got = [e for e in self.arie if e.subspace == ("theta_z", "z")]
        return next((e for e in got if self._chosen(e)), got[0] if got else None)

    def to_json(self) -> dict:
        return {"tilt_deg": _r(self.tilt_deg), "min_tilt_deg": _r(self.min_tilt_deg),
                "tilt_reason": self.tilt_reason, "friction": _r(self.friction),
                "arie": [e.to_json() for e in self.arie],
                "rotate_back": self.rotate_back.to_json(),
                **({"held_yaw": self.held_yaw.to_json()} if self.held_yaw is not None else {})}


def _entry(test: RegionTest, o: Orientation, stage: int, extra: str = "") -> RegionEntry:
    covers = test.capture_radius_mm / math.sqrt(2.0) if test.exists else None
    return RegionEntry(("x", "y", "z"), o.tilt_axis, o.tilt_deg, o.yaw_deg, stage, test.exists,
                       test.reason + extra, test.stable_point_mm, test.lowest_point_depth_mm,
                       test.capture_radius_mm, None, test.lowest_offset_mm, test.grid,
                       capture_centre_mm=test.capture_centre_mm, covers_up_to_mm=covers)


def _stages(pair: PairFeatures) -> list[int]:
    """Peg layers (from the insertion end) that enter the bore; each is one stage."""
    bore = pair.hole.layers[0].section if pair.hole.layers else pair.hole.section
    out = []
    for k, layer in enumerate(pair.peg.layers):
        if not fits(layer.section, bore, 0.0):
            break
        out.append(k)
    if not out:
        raise GeometryError("the peg's insertion end does not fit the hole's mouth",
                            pair.peg.source or None)
    return out


def analyze_region(pair: PairFeatures, *, tilt_deg: float | None = None, tilt_axis: str = "x",
                   friction: float = DEFAULT_FRICTION,
                   uncertainty_deg: float = DEFAULT_UNCERTAINTY_DEG,
                   uncertainty_mm: float = DEFAULT_UNCERTAINTY_MM,
                   stepped: str = "single",
                   progress: Callable[[str], None] | None = None) -> CSpaceResult:
    """Algorithm 1 on ``pair`` (see module doc). Raises GeometryError / InputError.

    ``stepped``: for a peg with several layers entering the bore, "single" tries one tilt for
    the whole peg first (the paper's plan) and falls back to a stage per layer; "per_layer"
    goes straight to a stage (and tilt) per layer."""
    # the ranges are declared once, with the options (arie_cli.options.RANGES)
    DesignOptions(tilt_deg=tilt_deg, tilt_axis=tilt_axis, friction=friction,
                  uncertainty_deg=uncertainty_deg, uncertainty_mm=uncertainty_mm)
    if stepped not in ("single", "per_layer"):
        raise InputError(f"stepped must be 'single' or 'per_layer', not {stepped!r}")
    say = progress or (lambda msg: None)
    hole = HoleModel.from_features(pair.hole)
    bore = pair.hole.layers[0].section if pair.hole.layers else pair.hole.section
    stages = _stages(pair)
    polygon = pair.peg.layers[0].section.kind != "round" or bore.kind != "round"
    clock = _Clock(CSPACE_ANALYSIS_MAX_S, pair.peg.source or None)
    peg = PegModel.from_features(pair.peg)   # the whole peg (upper layers follow the lower): built once
    # a non-convex pair: the starts are a disc inside the basin, not about the hole axis
    # (region.test_region, capture="basin"), and the tilt axes tried include horizontal axes
    # other than X_h and Y_h (_candidates)
    setup = _Setup(pair, hole, peg, bore, tilt_deg, tilt_axis, friction, uncertainty_deg, uncertainty_mm, polygon,
                   say, clock, {}, "axis" if pair.convex else "basin")
    entries: list[RegionEntry] = []
    found: _Chain | None = None
    if len(stages) > 1 and stepped == "single":
        # A stepped shaft: first the paper's plan, ONE tilt for the whole peg. At the tilt the
        # widest entering layer needs, the narrower layers below it hang in the bore and that
        # layer's shoulder meets the rim in a three-point contact; the rotate-back then carries
        # the peg through the intermediate contacts. Only if that region is no ARIE does every
        # layer get a stage (and a tilt) of its own.
        single = _chain(setup, [stages[-1]], single=True)
        entries += single.entries
        if single.chosen:
            found, stages = single, [stages[-1]]
    if found is None:
        found = _chain(setup, stages)
        entries += found.entries
    chosen = found.chosen
    yaw_curve = None
    held = None
    tilt0, reason0 = found.tilt_deg, found.tilt_reason
    if bore.kind != "round" and chosen:
        say("(theta_z, z): depth against yaw")
        e2, yaw_curve = _yaw_subspace(chosen[0][1], friction, uncertainty_deg, pair, clock, setup.tests,
                                      setup.capture)
        entries.append(e2)
        if not e2.exists and len(chosen) == 1 and tilt_deg is None:
            raised = _raise_for_yaw(setup, chosen[0][0], e2, float(found.min_tilt_deg), entries)
            if raised is not None:
                was = chosen[0][0]
                chosen, (e2, yaw_curve) = [raised[0]], raised[1]
                now = raised[0][0]
                tilt0 = float(now.tilt_deg)
                to = (f"raised to {tilt0:.2f} deg" if now.tilt_axis == was.tilt_axis else
                      f"moved to {tilt0:.2f} deg about {now.tilt_axis}")
                reason0 = (f"{found.tilt_reason}; {to} by Algorithm 1 because the (theta_z, z) region at "
                           f"{float(was.tilt_deg):.2f} deg about {was.tilt_axis} is not an ARIE ({raised[2]})")
    if chosen:
        say("rotate-back schedule")
        last = chosen[-1]
        rb = _rotate_back(clock, hole, peg,
                          chosen[0][0], last[0], friction, pair, stages[-1])
        if (bore.kind != "round" and len(chosen) == 1 and rb.steps > 0 and e2.exists
                and pair.peg.layers[chosen[0][0].stage].section.kind != "round"):
            say("rotate-back: the residual yaws it inserts from")
            held = _held_yaw(setup, chosen[0][0], float(chosen[0][0].yaw_deg), rb, stages[-1])
    else:
        rb = RotateBack(0, 0.0, (), (), None, "no ARIE at the chosen tilt: no rotate-back")
    return CSpaceResult(tilt_deg=float(tilt0), tilt_axis=chosen[0][0].tilt_axis if chosen else tilt_axis,
                        yaw_deg=float(chosen[0][0].yaw_deg) if chosen else 0.0,
                        min_tilt_deg=float(found.min_tilt_deg), tilt_reason=reason0,
                        friction=float(friction), uncertainty_deg=float(uncertainty_deg),
                        uncertainty_mm=float(uncertainty_mm), arie=tuple(entries),
                        rotate_back=rb, yaw_curve=yaw_curve, held_yaw=held)


@dataclass(frozen=True)
class _Setup:
    """What every stage's search shares: the pair, its models and the design options."""

    pair: PairFeatures
    hole: HoleModel
    peg: PegModel                    # the whole peg
    bore: object                     # the bore's Section
    tilt_deg: float | None           # forced tilt, or None (chosen)
    tilt_axis: str
    friction: float
    uncertainty_deg: float
    uncertainty_mm: float
    polygon: bool
    say: Callable[[str], None]
    clock: "_Clock"
    tests: dict                      # the R^3 tests done so far (see _region_test)
    capture: str = "axis"            # region.test_region's capture: "axis" or "basin" (non-convex)


class _Clock:
    """Wall-time bound of one analysis: past ``limit_s`` a GeometryError names the file and the
    step it stopped in (a pair too complex for the analysis never runs on without a word)."""

    def __init__(self, limit_s: float, path):
        import time

        self._now = time.monotonic
        self.start, self.limit_s, self.path = self._now(), float(limit_s), path

    def check(self, where: str) -> None:
        if self._now() - self.start > self.limit_s:
            raise GeometryError(f"the configuration-space analysis stopped after {self.limit_s:g} s "
                                f"({where}): the pair is too complex for it", self.path)


@dataclass(frozen=True)
class _Chain:
    """The regions one chain of stages tried, the ARIEs it found (with their scenes), and the
    first stage's minimum tilt, tilt and the reason for that tilt."""

    entries: list
    chosen: list
    min_tilt_deg: float
    tilt_deg: float
    tilt_reason: str


def _chain(setup: _Setup, stages: list[int], single: bool = False) -> _Chain:
    """The stages' regions in order, each at its own tilt; stops at the first stage without an
    ARIE. ``single``: one stage standing for the whole stepped peg."""
    pair, hole, bore, tilt_deg, tilt_axis = setup.pair, setup.hole, setup.bore, setup.tilt_deg, setup.tilt_axis
    friction, uncertainty_deg, uncertainty_mm, polygon, say = (setup.friction, setup.uncertainty_deg,
                                                              setup.uncertainty_mm, setup.polygon, setup.say)
    entries: list[RegionEntry] = []
    chosen: list[tuple[RegionEntry, Scene]] = []
    min_tilt0 = reason0 = tilt0 = None
    for stage in stages:
        sec = pair.peg.layers[stage].section
        mt = min_tilt_deg(sec, bore, tilt_axis)
        if tilt_deg is not None:
            t, why = float(tilt_deg), "forced by --tilt"
        else:
            t, why = choose_tilt(mt, friction, uncertainty_deg)
            if single:
                why += (f"; one tilt for the whole stepped peg (layer {stage + 1}'s shoulder on the "
                        "rim, the layers below it in the bore)")
        if stage == stages[0]:
            min_tilt0, reason0, tilt0 = mt, why, t
        peg = setup.peg
        found = None
        yaw_free = bore.kind == "round" and sec.kind != "round"
        best_yaw = _best_yaw(setup, stage, t, tilt_axis, sec) if yaw_free else None
        if best_yaw is not None and stage == stages[0]:
            why = reason0 = f"{why}; {best_yaw[1]}"
        for o in _candidates(t, tilt_axis, mt, polygon or not _round_pair(pair),
                             None if best_yaw is None else best_yaw[0],
                             larger_tilts=tilt_deg is None,
                             corner_axes=None if pair.convex else corner_tilt_axes(bore)):
            say(f"stage {stage}: R^3 region at tilt {o.tilt_deg:.2f} deg about {o.tilt_axis}")
            setup.clock.check(f"stage {stage + 1}, the R^3 region at tilt {o.tilt_deg:.2f} deg "
                              f"about {o.tilt_axis}")
            scene = Scene(hole, peg, o)
            test = _region_test(setup.tests, scene, friction, stage, capture=setup.capture)
            e = _entry(test, o, stage)
            if found is None and e.exists and chosen:
                e = _back_project(e, scene, chosen[-1][0], friction)
            elif e.exists and not chosen:
                # a non-convex pair tries many regions: one whose nominal capture does not cover
                # the position error is not worth the orientation-error set (the worst case is
                # no larger)
                e = _covers(e, uncertainty_mm) if not pair.convex else e
                if e.exists:
                    e = _covers(_robust(setup, e, stage), uncertainty_mm)
            entries.append(e)
            if e.exists:
                found = (e, scene)
                break
        if found is None:
            break
        chosen.append(found)
        if stage == stages[0] and found[0].tilt_deg != t:
            reason0 = (f"{why}; raised to {found[0].tilt_deg:.2f} deg by Algorithm 1 because "
                       f"the region at {t:.2f} deg is not an ARIE")
            tilt0 = found[0].tilt_deg
    return _Chain(entries, chosen, min_tilt0, tilt0, reason0)


def _region_test(tests: dict, scene: Scene, friction: float, layer: int, coarse: bool = False,
                 capture: str = "axis") -> RegionTest:
    """test_region of ``scene``, done once per (peg and hole model, orientation, friction,
    layer, capture) in one analysis: the yaw subspace's test at its deepest yaw is usually the
    test of the stage's own orientation (yaw 0), already done by the stage's search."""
    o = scene.orientation
    key = (id(scene.hole), id(scene.peg_model), o.tilt_axis, float(o.tilt_deg), float(o.yaw_deg),
           tuple(float(a) for a in o.error_deg), float(friction), int(layer), bool(coarse), capture)
    got = tests.get(key)
    if got is None:
        got = tests[key] = (scene, test_region(scene, friction=friction, layer=layer, coarse=coarse,
                                               capture=capture))   # the scene keeps the ids alive
    return got[1]


def _round_pair(pair: PairFeatures) -> bool:
    secs = [l.section for l in pair.peg.layers] + [l.section for l in pair.hole.layers]
    return all(s.kind == "round" and tuple(s.center_mm) == (0.0, 0.0) for s in secs)


def _candidates(t: float, axis: str, min_tilt: float, try_other_axis: bool,
                best_yaw: float | None = None, larger_tilts: bool = True,
                corner_axes: list[str] | None = None):
    """Orientations tried for one stage: a polygon peg in a round hole first at the yaw of the
    largest worst-case capture (:func:`_best_yaw`), then the chosen tilt at yaw 0, the other
    axis (non-round pairs), then -- a non-convex pair -- the tilts whose end falls toward a
    corner of the mouth (``corner_axes``, :func:`corner_tilt_axes`) and the horizontal axes
    every _AXIS_STEP_DEG deg from the chosen one around the full turn (a tilt's sign is its
    axis' direction), then larger tilts (a tilt too small to hold a three-point contact, or a
    sticking push) -- not when the tilt was forced (--tilt): a forced tilt is kept or the
    stage has no ARIE.

    Why other axes for a non-convex pair: about X_h or Y_h the tilted end's lowest edge may
    lie along an edge of the mouth (L_p not unique, Theorem 1: a flat or valley floor), or the
    second-lowest corner may rest on the top face between the mouth's arms from every start
    near the axis; which direction the end falls along decides which arm enters first and
    whether it is funnelled into a corner of the mouth."""
    if best_yaw is not None:
        yield Orientation(axis, t, best_yaw)
    yield Orientation(axis, t, 0.0)
    if try_other_axis:
        yield Orientation("y" if axis == "x" else "x", t, 0.0)
    if corner_axes is not None:
        from arie_cli.ir import tilt_axis_deg, tilt_axis_name

        a0 = tilt_axis_deg(axis)
        grid = [tilt_axis_name(a0 + k * _AXIS_STEP_DEG) for k in range(1, int(round(360.0 / _AXIS_STEP_DEG)))]
        done = {axis, "y" if axis == "x" else "x"}
        for name in list(corner_axes) + grid:
            if name not in done:
                done.add(name)
                yield Orientation(name, t, 0.0)
    if not larger_tilts:
        return
    for tt in _larger_tilts(t, min_tilt):
        yield Orientation(axis, tt, 0.0)


def _larger_tilts(t: float, min_tilt: float) -> list[float]:
    """The larger tilts Algorithm 1 tries after ``t`` (deg), in order: for a tilt too small to
    hold a three-point contact or a sticking push (R^3), and for a (theta_z, z) region that is no
    ARIE at ``t`` (:func:`_raise_for_yaw`)."""
    out, seen = [], {round(t, 6)}
    for f in (1.25, 1.5, 2.0, 3.0):
        tt = min(max(t * f, min_tilt + 2.0 * f), _MAX_TILT_TRY_DEG)
        if round(tt, 6) in seen:
            continue
        seen.add(round(tt, 6))
        out.append(tt)
    return out


def yaw_period_deg(section) -> float:
    """The turn about the peg axis that maps ``section``'s outline onto itself (deg): 360 / m for
    the largest rotational symmetry order m of its corners (a rectangle 180, a regular n-gon
    360 / n), 360 without symmetry. The one place the yaw period of a polygon is decided."""
    pts = np.asarray(section.outline, dtype=float)
    k = len(pts)
    if k < 2:
        return 360.0
    tol = 1e-6 * max(1.0, float(np.abs(pts).max()))
    for m in range(k, 1, -1):
        if k % m:
            continue
        a = 2.0 * math.pi / m
        rot = pts @ np.array([[math.cos(a), math.sin(a)], [-math.sin(a), math.cos(a)]])
        d = np.linalg.norm(rot[:, None, :] - pts[None, :, :], axis=2).min(axis=1)
        if d.max() <= tol:
            return 360.0 / m
    return 360.0


def _best_yaw(setup: "_Setup", stage: int, t: float, axis: str, sec) -> tuple[float, str] | None:
    """A polygon peg in a round bore may be held at any yaw about its own axis (the bore does
    not care): the yaw of the largest worst-case capture at tilt ``t``. The R^3 region is tested
    at _YAW_SCAN_N yaws over the outline's period; the best _YAW_SCAN_KEEP of them (capture
    covering the position uncertainty) are tested again at +- the orientation uncertainty (the
    robot's yaw error turns the peg about its axis the same way), and the one whose smallest
    capture over the three is largest wins. None when no yaw has a covering ARIE."""
    period = yaw_period_deg(sec)
    need = math.sqrt(2.0) * setup.uncertainty_mm

    def cap(y: float) -> float:
        setup.clock.check(f"stage {stage + 1}, the yaw of the tilt at {t:.2f} deg")
        y = float(round(y % period, 9))
        test = _region_test(setup.tests, Scene(setup.hole, setup.peg, Orientation(axis, t, y)),
                            setup.friction, stage)
        return float(test.capture_radius_mm or 0.0) if test.exists else 0.0

    setup.say(f"stage {stage}: yaw of the tilt (the bore is round)")
    scan = [(cap(k * period / _YAW_SCAN_N), k * period / _YAW_SCAN_N) for k in range(_YAW_SCAN_N)]
    top = sorted((c, y) for c, y in scan if c >= need)[::-1][:_YAW_SCAN_KEEP]
    best = None
    for c, y in top:
        u = setup.uncertainty_deg
        worst = min(c, cap(y - u), cap(y + u)) if u > 0 else c
        if worst >= need and (best is None or worst > best[0] + 1e-9):
            best = (worst, y)
    if best is None:
        return None
    worst, y = best
    return y, (f"held at yaw {y:.1f} deg about the peg axis (of {_YAW_SCAN_N} yaws over its "
               f"{period:g} deg period, the largest capture at every yaw within +-"
               f"{setup.uncertainty_deg:g} deg: {worst:.3f} mm)")


def _robust(setup: "_Setup", e: RegionEntry, stage: int) -> RegionEntry:
    """The first stage's ARIE over the orientation uncertainty (cspace.uncertainty): every error
    of the set must give an ARIE, the basin the program aims into becomes their intersection and
    the capture the worst case. A round peg's yaw changes nothing (symmetry): it is not drawn."""
    from dataclasses import replace

    from arie_cli.cspace.uncertainty import error_set, fmt_error, over_errors

    yaw = setup.pair.peg.layers[stage].section.kind != "round"
    errors = error_set(setup.uncertainty_deg, yaw)
    if not errors or e.grid is None:
        return e

    def test_at(err):
        setup.clock.check(f"stage {stage + 1}, the region at the orientation error {fmt_error(err)}")
        o = Orientation(e.tilt_axis, e.tilt_deg, e.yaw_deg, err)
        return _region_test(setup.tests, Scene(setup.hole, setup.peg, o), setup.friction, stage, coarse=True,
                            capture=setup.capture)   # a non-convex pair: the aligned peg's minimum

    setup.say(f"stage {stage}: the region over {len(errors)} orientation errors")
    rob = over_errors(e, test_at, errors, math.sqrt(2.0) * setup.uncertainty_mm)
    common = dict(stable_point_spread_mm=rob.spread_mm, worst_error_deg=rob.limiting_error_deg,
                  errors_checked=rob.checked, error_points=rob.stable_points)
    u = setup.uncertainty_deg
    box = f"+-{u:g} deg (the corners and axis extremes of the box{', yaw included' if yaw else ''})"
    if rob.basin is None:        # some error's region is no ARIE: reported, the plan is nominal
        return replace(e, reason=f"{e.reason}; over the orientation errors within {box}: {rob.failed} "
                       "(reported, not decided on: see cspace.uncertainty)", **common)
    g = e.grid
    worst = rob.worst_capture_mm
    text = (f"over {rob.checked} orientation errors within {box} every region is an ARIE, the "
            f"stable point moves up to {rob.spread_mm:.3f} mm and the starts that reach it at "
            f"every one leave {worst:.3f} mm (limited by the error {fmt_error(rob.limiting_error_deg)})")
    if rob.failed:               # the common basin is too small to aim into: aim at the nominal one
        return replace(e, reason=f"{e.reason}; {text}: less than the position uncertainty needs, "
                       "so the approach is aimed for the nominal orientation", **common)
    return replace(e, grid=HeightGrid(g.xs, g.ys, g.z, rob.basin),
                   reason=f"{e.reason}; {text}: the approach is aimed into that common basin", **common)


def corner_tilt_axes(bore) -> list[str]:
    """The tilt axes (ir.TiltAxis names) whose tilted end falls toward a corner of the mouth's
    outline: for a corner at angle psi from the mouth's centre, the horizontal axis at psi + 90
    deg (a tilt about "h<phi>" lowers the side at phi - 90). Re-entrant corners first (the end
    falls toward the diagonal between two arms: both arm tips enter their slots and funnel the
    peg in two directions), then the convex ones (one tip into the mouth's corner); each group
    in the outline's order. Corners: vertices turning by more than _CORNER_TURN_DEG (a
    tessellated arc's vertices are not)."""
    from arie_cli.cspace.exact import section_curve
    from arie_cli.ir import tilt_axis_name

    p = section_curve(bore).poly
    if p is None:
        return []
    c = p.mean(axis=0)
    e1 = p - np.roll(p, 1, axis=0)
    e2 = np.roll(p, -1, axis=0) - p
    turn = np.degrees(np.arctan2(e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0],
                                 np.einsum("ij,ij->i", e1, e2)))       # CCW outline: > 0 convex
    out: list[str] = []
    for keep in (turn < -_CORNER_TURN_DEG, turn > _CORNER_TURN_DEG):
        for k in np.nonzero(keep)[0]:
            psi = math.degrees(math.atan2(p[k, 1] - c[1], p[k, 0] - c[0]))
            name = tilt_axis_name(round(psi + 90.0, 3))
            if name not in out:
                out.append(name)
    return out


def _covers(e: RegionEntry, uncertainty_mm: float) -> RegionEntry:
    """The first stage's ARIE must remove the robot's position error: every start within
    sqrt(2) u of the hole axis (errors are drawn per coordinate) must reach the stable point."""
    need = math.sqrt(2.0) * uncertainty_mm
    if e.capture_radius_mm is None or e.capture_radius_mm >= need:
        return e
    return RegionEntry(**{**e.__dict__, "exists": False,
                          "reason": e.reason + f"; but that does not cover the position uncertainty "
                          f"(needs {need:.3f} mm: sqrt(2) x {uncertainty_mm:g} mm)"})


def _back_project(e: RegionEntry, scene: Scene, prev: RegionEntry, friction: float) -> RegionEntry:
    """Stage k's ARIE counts only if stage k-1's stable point lies in its basin."""
    g = e.grid
    px, py = prev.stable_point_mm[0], prev.stable_point_mm[1]
    h = g.xs[1] - g.xs[0]
    j = int(round((px - g.xs[0]) / h))
    i = int(round((py - g.ys[0]) / h))
    inside = 0 <= i < len(g.ys) and 0 <= j < len(g.xs) and bool(g.basin[i, j])
    if inside:
        return RegionEntry(**{**e.__dict__, "reason": e.reason + f"; stage {prev.stage}'s stable "
                              "point lies in this basin (back-projection holds)"})
    return RegionEntry(**{**e.__dict__, "exists": False,
                          "reason": f"stage {prev.stage}'s stable point ({px:.3f}, {py:.3f}) mm "
                          "lies outside this stage's basin (back-projection fails)"})


def _raise_for_yaw(setup: "_Setup", first: RegionEntry, e2: RegionEntry, min_tilt: float,
                   entries: list) -> tuple[tuple[RegionEntry, Scene], tuple[RegionEntry, "YawCurve"], str] | None:
    """Algorithm 1 for the yaw: the first stage's R^3 region at ``first``'s orientation is an
    ARIE but its (theta_z, z) region ``e2`` is not, so the yaw error would stay (no probe). The
    orientations tried instead, each only about an axis the mirrored probes suit
    (:func:`arie_cli.cspace.yaw.probes_possible`): the same axis at the larger tilts
    (:func:`_larger_tilts`), then -- a convex pair tilted about X_h or Y_h -- the other of the two
    at the stage's tilt and the larger ones. The first whose R^3 region is an ARIE over the
    orientation uncertainty (as the stage's search asks) and whose (theta_z, z) region is one too
    replaces the stage: ((entry, scene), (yaw entry, curve), why the first was not kept). Every
    region tried is appended to ``entries``. None: none is, the stage stays as it was.
    (Unseen cross_c, 16/5 in 16.16/5.16: at 19.2 deg its V descends only within +-0.25 deg before
    a shelf; at 24.0 deg over the whole window. Unseen tri5, 5.00 in 5.05: about X_h its capture
    at 19.2 deg is short of the position error, about Y_h -- no mirror line of the triangle --
    its V is one-sided and no probe suits it.)"""
    from arie_cli.cspace.yaw import probes_possible

    pair, stage = setup.pair, first.stage
    t0, yaw0 = float(first.tilt_deg), float(first.yaw_deg)
    tries = [(first.tilt_axis, tt) for tt in _larger_tilts(t0, min_tilt)]
    if pair.convex and first.tilt_axis in ("x", "y"):
        other = "y" if first.tilt_axis == "x" else "x"
        m = min_tilt_deg(pair.peg.layers[stage].section, setup.bore, other)
        tries += [(other, tt) for tt in [t0] + _larger_tilts(t0, m)]
    for axis, tt in tries:
        if not probes_possible(pair, axis) or any(
                e.subspace == ("x", "y", "z") and e.tilt_axis == axis and float(e.tilt_deg) == tt for e in entries):
            continue                    # no probe about it, or tried already (and not taken)
        o = Orientation(axis, tt, yaw0)
        setup.say(f"stage {stage}: R^3 region at tilt {tt:.2f} deg about {axis} (for the yaw)")
        setup.clock.check(f"stage {stage + 1}, the R^3 region at tilt {tt:.2f} deg about {axis}")
        scene = Scene(setup.hole, setup.peg, o)
        e = _entry(_region_test(setup.tests, scene, setup.friction, stage, capture=setup.capture), o, stage)
        if e.exists:
            e = _covers(e, setup.uncertainty_mm) if not pair.convex else e
            if e.exists:
                e = _covers(_robust(setup, e, stage), setup.uncertainty_mm)
        entries.append(e)
        if not e.exists:
            continue
        setup.say(f"(theta_z, z): depth against yaw at tilt {tt:.2f} deg about {axis}")
        y2, curve = _yaw_subspace(scene, setup.friction, setup.uncertainty_deg, pair, setup.clock, setup.tests,
                                  setup.capture)
        entries.append(y2)
        if y2.exists:
            return (e, scene), (y2, curve), e2.reason
    return None


def _yaw_subspace(scene: Scene, friction: float, unc_deg: float, pair: PairFeatures, clock: _Clock,
                  tests: dict, capture: str = "axis") -> tuple[RegionEntry, YawCurve]:
    """Depth of the stable point against yaw about the peg axis; a 2-D ARIE in (theta_z, z)
    exists where that curve has a strict minimum whose descending range covers the yaw
    uncertainty."""
    o = scene.orientation
    # The sweep's window is one corner pitch of the outline with the most corners (360 / n: a
    # regular polygon's period, but for a non-convex outline less than its period -- the cross's
    # 30 deg against 90 -- and that is meant): the sweep looks for the V the stage's contact
    # makes, not for the outline's other aligned yaws; a wider window at CSPACE_YAW_SAMPLES would
    # resolve that V more coarsely. The period itself is yaw_period_deg's (the held yaw, the
    # polygon-in-round yaw scan).
    n = max([s.vertices or 0 for s in (pair.peg.layers[0].section, pair.hole.section)] + [1])
    window = 360.0 / n if n >= 3 else 360.0
    yaws = np.linspace(-window / 2, window / 2, CSPACE_YAW_SAMPLES)
    depth: dict[float, tuple[float, bool, np.ndarray | None, Scene]] = {}   # yaw -> (z, fine, O_p xy, scene)
    # A non-convex pair (capture "basin"): the peg turns where the stage's push left it, so the
    # depth at each yaw is where it descends to from the stage's stable point. The lowest z*
    # near the hole (the convex pairs' rule) jumps between basins there -- an arm tip in
    # another slot: the library cross read a one-sided V (0.25 / 2.05 mm/rad) where following
    # its own basin gives 2.05 mm/rad on both sides, its mirror image.
    start = None
    if capture == "basin":
        t0 = _region_test(tests, scene, friction, 0, capture=capture)
        if t0.stable_point_mm is not None:
            start = np.array(t0.stable_point_mm[:2], dtype=float)

    def at(y: float, fine: bool = False) -> float:
        got = depth.get(y)
        if got is None:
            clock.check("the (theta_z, z) subspace")
            sc = scene.with_orientation(Orientation(o.tilt_axis, o.tilt_deg, y))
            if start is None:
                q, z = _stable_z(sc, -np.array(sc.peg.lowest_point()[:2]), _YAW_XTOL_MM)
            else:
                q, z, _, _ = descend(sc, start, 0.0, xtol=_YAW_XTOL_MM)
                if not math.isfinite(z):
                    q, z = None, -math.inf
            got = depth[y] = (z, False, q, sc)
        if fine and not got[1]:
            # the bracket's search goes on from where it stopped (rho < _YAW_XTOL_MM there)
            z, q, sc = got[0], got[2], got[3]
            if q is not None:
                clock.check("the (theta_z, z) subspace")
                q, z = refine_min(sc, q, 4.0 * _YAW_XTOL_MM, xtol=_YAW_FINE_XTOL_MM, planes=False)
            got = depth[y] = (z, True, q, sc)
        return got[0]

    def settle(ys: list[float]) -> None:
        """Search again, finely, every depth within _YAW_TIE_MM of a neighbour (in yaw order),
        and the lowest depths if several are within _YAW_TIE_MM of the lowest: the comparisons
        below then decide on settled values."""
        for _ in range(len(ys)):
            z = np.array([at(y) for y in ys])
            close = np.zeros(len(ys), dtype=bool)
            with np.errstate(invalid="ignore"):      # -inf (falls through) beside -inf: nan, not near
                near = np.abs(np.diff(z)) < _YAW_TIE_MM
            close[:-1] |= near
            close[1:] |= near
            lowest = z < z.min() + _YAW_TIE_MM
            if lowest.sum() > 1:
                close |= lowest
            todo = [y for y, c in zip(ys, close) if c and not depth[y][1]]
            if not todo:
                return
            for y in todo:
                at(y, fine=True)

    first = [float(y) for y in yaws]
    settle(first)
    zs = np.array([at(y) for y in first])
    k0 = int(np.argmin(zs))                   # resample the sharp minimum (Fig. 6's V) finely
    dy = yaws[1] - yaws[0]
    extra = [yaws[k0] + f * dy for f in (-0.75, -0.5, -0.25, -0.1, 0.1, 0.25, 0.5, 0.75)
             if yaws[0] < yaws[k0] + f * dy < yaws[-1]]
    yaws = np.append(yaws, extra)
    order = np.argsort(yaws, kind="stable")
    yaws = yaws[order]
    settle([float(y) for y in yaws])
    zs = np.array([at(float(y)) for y in yaws])
    k = int(np.argmin(zs))
    lo = k
    while lo > 0 and zs[lo - 1] > zs[lo]:
        lo -= 1
    hi = k
    while hi < len(zs) - 1 and zs[hi + 1] > zs[hi]:
        hi += 1
    ymin = float(yaws[k])
    rng = (float(yaws[lo] - ymin), float(yaws[hi] - ymin))
    strict = 0 < k < len(zs) - 1 or (lo == 0) != (hi == len(zs) - 1)
    sc = scene if ymin == o.yaw_deg else scene.with_orientation(Orientation(o.tilt_axis, o.tilt_deg, ymin))
    t = _region_test(tests, sc, friction, 0, capture=capture)   # the stage's own capture rule
    covers = rng[0] <= -unc_deg and rng[1] >= unc_deg
    # the turn ends at the deepest yaw and the rest of the program holds it: for a non-convex
    # pair it must be a yaw at which the peg's insertion layer fits the bore upright (the
    # tilted peg may sit deepest with its arms or key turned off their slots). Convex pairs
    # keep the yaw stage's own rule (issue 10 item 3, decided there).
    bore = pair.hole.layers[0].section if pair.hole.layers else pair.hole.section
    aligned = pair.convex or fits(pair.peg.layers[0].section, bore, 0.0, o.tilt_axis, math.radians(ymin))
    exists = bool(strict and covers and aligned and t.exists)
    if exists:
        reason = (f"depth against yaw has a strict minimum at {ymin:.2f} deg; every yaw error in "
                  f"[{rng[0]:.2f}, {rng[1]:.2f}] deg descends to it (covers +-{unc_deg:g} deg)")
    elif not strict:
        reason = "depth against yaw has no strict minimum (no yaw alignment from the push)"
    elif not covers:
        reason = (f"the descending yaw range [{rng[0]:.2f}, {rng[1]:.2f}] deg does not cover the "
                  f"yaw uncertainty +-{unc_deg:g} deg")
    elif not aligned:
        reason = (f"depth against yaw is lowest at {ymin:.2f} deg, where the peg does not fit the "
                  "bore upright: turning there leads away from the insertion")
    else:
        reason = "at the deepest yaw the R^3 region is not an ARIE: " + t.reason
    e = RegionEntry(("theta_z", "z"), o.tilt_axis, o.tilt_deg, ymin, 0, exists, reason,
                    t.stable_point_mm, t.lowest_point_depth_mm, t.capture_radius_mm, rng,
                    t.lowest_offset_mm, t.grid, capture_centre_mm=t.capture_centre_mm)
    return e, YawCurve(tuple(float(y) for y in yaws), tuple(float(z) for z in zs))


def _stable_z(scene: Scene, centre: np.ndarray, xtol: float) -> tuple[np.ndarray | None, float]:
    """Lowest z* near the hole (coarse grid + exact refinement to ``xtol``): (O_p xy, z), mm;
    (None, -inf) where the peg falls through somewhere in the window."""
    hw = scene.hole.mouth.rmax * 1.2
    xs = centre[0] + np.linspace(-hw, hw, 41)
    ys = centre[1] + np.linspace(-hw, hw, 41)
    gx, gy = np.meshgrid(xs, ys)
    # z* >= T(q + L_p) - L_p,z for the peg's lowest point L_p over a flat face of height T (a
    # term z* itself takes). z* is evaluated first where L_p is not over the highest flat face
    # (over the mouth), then where that bound does not exceed the lowest of those by 1e-9 mm;
    # the other starts (L_p resting on the top face: 65-70 % of the window for the square and
    # keyed bores) can be neither the lowest nor falling through -- the same start, bit for
    # bit, as from the whole window.
    low = scene.peg.lowest_point()
    lb = np.full(gx.shape, -np.inf)
    for f in scene.hole.faces:
        if f.chamfer_of is None:
            lb = np.maximum(lb, f.value(low[0] + gx, low[1] + gy) - low[2])
    z = np.full(gx.shape, np.inf)          # inf: not evaluated, finite and above the lowest there
    fin = np.isfinite(lb)
    todo = ~fin | (lb < lb[fin].max()) if fin.any() else ~fin   # all but L_p on the highest face
    if todo.any():
        z[todo] = scene.zstar(gx[todo], gy[todo])
    zmin = float(z[todo].min()) if todo.any() else np.inf
    rest = ~todo & ~(lb > zmin + 1e-9)
    if rest.any():
        z[rest] = scene.zstar(gx[rest], gy[rest])
    if not np.isfinite(z[todo | rest]).all():
        return None, -np.inf
    i, j = np.unravel_index(int(np.argmin(z)), z.shape)
    return refine_min(scene, np.array([xs[j], ys[i]]), 1.5 * (xs[1] - xs[0]), xtol=xtol, planes=False)


def _held_yaw(setup: "_Setup", first: RegionEntry, y0: float, rb: RotateBack, last_layer: int) -> HeldYaw:
    """Where to hold the yaw after the yaw probes (issue 10). The probes leave a residual yaw of
    either sign (a few tenths of a degree in simulation), but the rotate-back need not insert
    from both: where the lowest corner meets the mouth's corner askew (the triangle) one sign
    turns the corner's edge onto the wall and the descent after a step is too shallow to beat
    friction (unseen tri8, 8.00 in 8.09: every residual of +0.09 to +0.37 deg sticks at
    13-15 deg, every one of -0.09 to -0.28 deg inserts). So the rotate-back is tested, with the
    orientation rigid and the plan's own step count, from the first stage's stable point at
    the residuals +-k T/4 (k = 1..3; T each way the largest turn at which the peg fits the bore
    upright, at most the yaw uncertainty; at T itself there is no room), outward from 0 until
    one fails; the band is the run of passing residuals through 0 and the program holds its
    middle (0 for a symmetric band:
    the square's is {0} -- every residual sticks in the rigid test -- and keeps yaw 0). The
    middle is tested again with the full region test; if it fails there, the passing sample
    nearest it (toward 0 on a tie). ``y0``: the first stage's own yaw (its rotate-back's and
    the upright fit's), which the program returns to after the probes."""
    from arie_cli.cspace.yaw import mirror_symmetric
    from arie_cli.ir import tilt_axis_deg, tilt_axis_name

    stage, axis, t = first.stage, first.tilt_axis, float(first.tilt_deg)
    peg_sec = setup.pair.peg.layers[stage].section
    u = float(setup.uncertainty_deg)
    # The reflection through the vertical plane of the lean (the line square to the tilt axis)
    # keeps the tilt and turns a residual yaw into its opposite: a pair that is its own mirror
    # image there (every layer of peg and bore) has a symmetric band, whose middle is 0.
    lean = tilt_axis_name(tilt_axis_deg(axis) + 90.0)
    secs = [la.section for la in setup.pair.peg.layers] + [la.section for la in setup.pair.hole.layers] + [setup.bore]
    if y0 == 0.0 and all(mirror_symmetric(sec, lean) for sec in secs):
        return HeldYaw(0.0, None, None, (),
                       f"the pair is its own mirror image through the vertical plane of the lean (the line at "
                       f"{tilt_axis_deg(lean):.3f} deg), which keeps the tilt and turns a residual yaw into its "
                       "opposite: the rotate-back inserts from a band of residual yaws symmetric about 0, and "
                       "the first stage's yaw is held (not tested)")

    def fit(y: float) -> bool:
        return fits(peg_sec, setup.bore, 0.0, axis, math.radians(y0 + y))

    def fit_limit(sign: int) -> float:
        if u <= 0.0 or not fit(0.0):
            return 0.0
        if fit(sign * u):
            return u
        lo, hi = 0.0, u
        for _ in range(_HELD_YAW_BISECT):
            m = 0.5 * (lo + hi)
            lo, hi = (m, hi) if fit(sign * m) else (lo, m)
        return lo

    got: dict[tuple[float, bool], tuple[RegionEntry, RotateBack] | None] = {}

    def inserts(y: float, coarse: bool = True) -> tuple[RegionEntry, RotateBack] | None:
        key = (round(y, 12), coarse)
        if key not in got:
            setup.clock.check(f"the rotate-back at a residual yaw of {y:+.3f} deg")
            o = Orientation(axis, t, y0 + y)
            test = _region_test(setup.tests, Scene(setup.hole, setup.peg, o), setup.friction, stage,
                                coarse=coarse, capture=setup.capture)
            res = None
            if test.exists:
                e = _entry(test, o, stage)
                r = _rotate_back(setup.clock, setup.hole, setup.peg, e, e, setup.friction, setup.pair,
                                 last_layer, counts=(rb.steps,))
                res = (e, r) if r.steps > 0 else None
            got[key] = res
        return got[key]

    limits = (fit_limit(-1), fit_limit(+1))
    samples: list[tuple[float, bool]] = []
    ends = [0.0, 0.0]
    passing = [0.0]
    for side, sign in ((0, -1), (1, +1)):
        h = limits[side] / _HELD_YAW_SAMPLES
        for k in range(1, _HELD_YAW_SAMPLES if h > 0 else 1):    # not T itself: no room there
            y = sign * k * h
            ok = fit(y) and inserts(y) is not None
            samples.append((y, ok))
            if not ok:
                break
            ends[side] = y
            passing.append(y)
    band = (ends[0], ends[1])
    # to the document's 1e-6 deg: the two fit turns of a symmetric pair agree only to the
    # bisection's last step, and a band symmetric to that is symmetric
    mid = round(0.5 * (band[0] + band[1]), _ND) + 0.0
    fit_deg = (-limits[0], limits[1])
    fit_txt = f"the peg fits upright within [{fit_deg[0]:+.3f}, {fit_deg[1]:+.3f}] deg"
    tried = ", ".join(f"{y:+.3f}{'' if ok else ' (fails)'}" for y, ok in samples)
    head = (f"rotate-back from residual yaws ({fit_txt}; orientation rigid, {rb.steps} steps): "
            f"{tried or 'none tested'}; it inserts over [{band[0]:+.3f}, {band[1]:+.3f}] deg")
    if mid == 0.0:
        return HeldYaw(0.0, band, fit_deg, tuple(samples),
                       head + ", whose middle is 0: the first stage's yaw is held")
    full = inserts(mid, coarse=False)
    aim = mid
    if full is None:
        aim = min(passing, key=lambda y: (abs(y - mid), abs(y)))
        full = inserts(aim, coarse=False) if aim != 0.0 else None
    why = (head + f": after the probes the peg is held at {aim:+.3f} deg from the first stage's yaw, "
           + ("the band's middle" if aim == mid else
              f"the passing residual nearest the band's middle ({mid:+.3f} deg does not insert)"))
    if full is None:
        return HeldYaw(0.0, band, fit_deg, tuple(samples),
                       head + (f"; the full region test at {aim:+.3f} deg finds no insertion" if aim != 0.0 else
                               f"; {mid:+.3f} deg does not insert in the full region test and no passing "
                               "residual is nearer it than 0") + ": the first stage's yaw is held")
    return HeldYaw(aim, band, fit_deg, tuple(samples), why, full[0], full[1])


def _rotate_back(clock: _Clock, hole: HoleModel, peg: PegModel, first: RegionEntry, last: RegionEntry,
                 friction: float, pair: PairFeatures, last_layer: int,
                 counts: tuple[int, ...] | None = None) -> RotateBack:
    """Largest equal step (<= CSPACE_ROTATE_BACK_MAX_STEP_DEG) such that, pushing after each
    step, the previous stable point descends to the next orientation's stable point (lies in
    its basin) until the peg is inserted. ``counts``: the step counts to try (default: from the
    largest step up to three times as many)."""
    theta = first.tilt_deg
    axis = first.tilt_axis
    n0 = max(1, math.ceil(theta / CSPACE_ROTATE_BACK_MAX_STEP_DEG - 1e-9))
    why = ""
    for n in (sorted(set(counts)) if counts else sorted({n0, n0 + 1, math.ceil(1.5 * n0), 2 * n0, 3 * n0})):
        step = theta / n
        q = np.array(first.stable_point_mm[:2])
        z_prev = float(first.stable_point_mm[2])
        pts = [tuple(first.stable_point_mm)]
        tilts = []
        ok, inserted_at = True, None
        for i in range(1, n + 1):
            clock.check(f"rotate-back, {n} steps")
            t = theta - i * step
            sc = Scene(hole, peg, Orientation(axis, t, first.yaw_deg))
            # the push after the step: the peg leaves where the step put it (z* at the new
            # orientation, above its old height where the step lifts it) along the way of
            # steepest descent of z*; it slides there only if z* falls by more than mu times
            # the length of that way (the mean slope beats the friction cone)
            q = pushed_aside(sc, q, z_prev)
            z0 = float(sc.zstar(q[:1], q[1:], fine=True)[0])
            qd, zd, path, _ = descend(sc, q, 0.0, xtol=CSPACE_ROTATE_BACK_XTOL_MM)
            tilts.append(t)
            if friction > 0 and path > 0 and math.isfinite(zd) and z0 - zd <= friction * path:
                ok = False
                why = (f"with {n} steps the stable point at {t + step:.2f} deg is not in the basin "
                       f"of the next orientation ({t:.2f} deg): the way down z* from it falls "
                       f"{z0 - zd:.4f} mm over {path:.4f} mm, a mean slope of {(z0 - zd) / path:.3f}, "
                       f"not more than mu = {friction:g} (the push sticks)")
                break
            qr, zr = refine_min(sc, qd, 4.0 * CSPACE_ROTATE_BACK_XTOL_MM, xtol=CSPACE_ROTATE_BACK_XTOL_MM,
                                planes=False) if math.isfinite(zd) else (qd, zd)
            if end_below_rim(sc, last_layer, zr):
                inserted_at = t
                if math.isfinite(zr):
                    pts.append((float(qr[0]), float(qr[1]), float(zr)))
                break
            q, z_prev = qr, float(zr)
            pts.append((float(qr[0]), float(qr[1]), float(zr)))
        if ok and inserted_at is None:
            ok = False
            why = (f"with {n} steps the peg is back at 0 deg without its lower end passing the rim "
                   "(the push stops on the mouth)")
        if ok:
            reason = (f"{n} steps of {step:.3f} deg: each stable point lies in the basin of the next "
                      "orientation")
            reason += f"; inserted at {inserted_at:.3f} deg (the lower end passes the rim)"
            return RotateBack(n, step, tuple(tilts), tuple(pts), inserted_at, reason)
    return RotateBack(0, 0.0, (), (tuple(first.stable_point_mm),), None,
                      why or "no rotate-back step found")
