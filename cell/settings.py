"""The pipeline's settings, one frozen and validated dataclass per stage, each default written once.

A scenario TOML maps onto them key for key: section `[reach]` is `ReachSettings`, its key `margin`
the field `margin`. `settings_from_toml` checks every section and key **before** any work starts,
with strict types (a bool is not a number, a string is not a bool, a number is not a list) and
ranges, and every error names the TOML key (`[reach].margin`). Building a dataclass in Python runs
the same checks (`__post_init__`), so a bad value never reaches a stage.

Units: metres, kilograms, seconds, newtons, radians. Field metadata: `doc` (one line, with unit),
`check` (a predicate) and `expect` (what a valid value is, for the message).
"""

from __future__ import annotations

import dataclasses
import difflib
import math
import types
import typing
from dataclasses import dataclass, field

from cell.errors import SettingsError


def _setting(default, doc: str, check=None, expect: str = "", choices=None):
    """A dataclass field with its one-line doc, a validity predicate and what is expected."""
    if choices is not None:
        check, expect = (lambda v: v in choices), "one of " + ", ".join(map(repr, choices))
    return field(default=default, metadata={"doc": doc, "check": check, "expect": expect, "choices": choices})


def choices(cls, name: str) -> tuple:
    """The allowed values of a setting with a fixed set of them (e.g. `[search].algorithm`)."""
    return next(f.metadata["choices"] for f in dataclasses.fields(cls) if f.name == name)


def _positive(v) -> bool:
    return v > 0 and math.isfinite(v)


def _non_negative(v) -> bool:
    return v >= 0 and math.isfinite(v)


def bad_value(key: str, value, expected: str) -> SettingsError:
    """The error for a setting `key` (as the TOML names it, `[reach].margin`) whose `value` is not
    `expected`."""
    return SettingsError(f"{key}: expected {expected}, got {value!r}", key=key)


class _Validated:
    """Checks every field's type and range after `__init__`; `SECTION` is the TOML section name."""

    SECTION = ""

    def __post_init__(self):
        hints = typing.get_type_hints(type(self))
        for f in dataclasses.fields(self):
            value = getattr(self, f.name)
            where = f"[{self.SECTION}].{f.name}" if self.SECTION else f.name
            value = _coerce(value, hints[f.name], where)
            object.__setattr__(self, f.name, value)
            check = f.metadata.get("check")
            if check is not None and value is not None and not check(value):
                raise bad_value(where, value, f.metadata["expect"])


def _coerce(value, hint, where: str):
    """`value` as the annotated type `hint` (int → float is the only conversion), else SettingsError."""
    args = typing.get_args(hint)
    optional = typing.get_origin(hint) in (typing.Union, types.UnionType) and type(None) in args
    if optional:
        if value is None:
            return None
        hint = next(a for a in args if a is not type(None))
    if typing.get_origin(hint) is tuple:
        inner = typing.get_args(hint)[0]
        if isinstance(value, (str, bytes)) or not isinstance(value, (list, tuple)):
            raise bad_value(where, value, f"a list of {inner.__name__}")
        return tuple(_coerce(v, inner, f"{where}[{i}]") for i, v in enumerate(value))
    if hint is float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise bad_value(where, value, "a number" + (" or nothing" if optional else ""))
        return float(value)
    if hint is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise bad_value(where, value, "an integer" + (" or nothing" if optional else ""))
        return value
    if hint is bool:
        if not isinstance(value, bool):
            raise bad_value(where, value, "true or false")
        return value
    if hint is str:
        if not isinstance(value, str):
            raise bad_value(where, value, "a string")
        return value
    if isinstance(hint, type) and isinstance(value, hint):
        return value
    raise bad_value(where, value, getattr(hint, "__name__", str(hint)))


@dataclass(frozen=True)
class ContactSettings(_Validated):
    """`[contact]`: the hands on the object and the robot-contact candidates (`cell.contact`)."""

    SECTION = "contact"
    clearance: float = _setting(0.15, "m, smallest distance from the robot contact to each hand",
                                _non_negative, "a finite distance >= 0 m")
    spacing: float = _setting(0.02, "m, surface sampling step of the candidates", _positive,
                              "a finite distance > 0 m (e.g. 0.02)")
    hand_tolerance: float = _setting(0.02, "m, how far a hand may be from the object's surface",
                                     _non_negative, "a finite distance >= 0 m")
    pad_coverage: float = _setting(0.9, "fraction of each jaw's pad face that must lie over material",
                                   lambda v: 0 < v <= 1, "a fraction in (0, 1]")
    pad_tolerance: float = _setting(0.005, "m, how far from the contact plane the surface under a pad "
                                    "may lie (pad compliance, round features)", _non_negative,
                                    "a finite distance >= 0 m")


@dataclass(frozen=True)
class SearchSettings(_Validated):
    """`[search]`: the grasp search over the candidates (`cell.plan_contacts`, engine `cell.moo`)."""

    SECTION = "search"
    algorithm: str = _setting("auto", "auto (the exact front, every candidate evaluated; mopso only for a "
                              "costly objective on a large set, see cell.grasp.plan), exhaustive, mopso, nsga2 "
                              "or mogwo", choices=("auto", "exhaustive", "mopso", "nsga2", "mogwo"))
    variant: str = _setting("", "the optimiser's variant (cell.moo.VARIANTS), empty for its default "
                            "(mopso: smpso; the article's update: coello)")
    pop_size: int = _setting(100, "population / swarm / pack size", lambda v: v >= 2, "an integer >= 2")
    n_iter: int = _setting(100, "iterations (the first is the initial population)", lambda v: v >= 1,
                           "an integer >= 1")

    def __post_init__(self):
        super().__post_init__()
        from cell.moo.minimize import VARIANTS

        optimiser = "mopso" if self.algorithm == "auto" else self.algorithm
        if self.variant and self.variant not in VARIANTS.get(optimiser, ()):
            known = ", ".join(VARIANTS.get(optimiser, ())) or "none: leave it empty"
            raise bad_value("[search].variant", self.variant, f"empty or a variant of {optimiser} ({known})")


@dataclass(frozen=True)
class ReachSettings(_Validated):
    """`[reach]`: grasp frames, IK and the collision filter (`cell.reach`), and the selection."""

    SECTION = "reach"
    margin: float = _setting(0.02, "m, clearance kept by every link not touching the object",
                             _non_negative, "a finite distance >= 0 m")
    jaw_gap: float = _setting(0.01, "m, the jaws open this much wider than the contact's width",
                              _non_negative, "a finite distance >= 0 m")
    n_rotations: int = _setting(8, "grasp frames tried per contact about its closing axis (even)",
                                lambda v: v >= 2 and v % 2 == 0, "an even integer >= 2")
    max_tilt: float = _setting(math.pi / 3, "rad, largest tilt of the approach about the closing axis",
                               lambda v: 0 <= v <= math.pi, "an angle in [0, pi] rad")
    pregrasp: float = _setting(0.10, "m, pre-grasp back-off along the approach", _non_negative,
                               "a finite distance >= 0 m")
    max_layers: int = _setting(3, "non-dominated layers tried before giving up", lambda v: v >= 1,
                               "an integer >= 1")
    check_all: bool = _setting(False, "true: classify every candidate, not only up to the chosen one")
    posture_margin: float = _setting(0.6, "rad, joint-limit margin beyond which a posture scores no "
                                     "better (cell.reach.posture)", _positive, "a finite angle > 0 rad")
    posture_manipulability: float = _setting(0.08, "Yoshikawa manipulability beyond which a posture "
                                             "scores no better", _positive, "a finite value > 0")
    posture_clearance: float = _setting(0.3, "m, distance to the person beyond which a posture scores "
                                        "no better", _positive, "a finite distance > 0 m")
    posture_travel: float = _setting(math.pi, "rad, largest joint turn from the start at which a posture "
                                     "scores nothing for its travel", _positive, "a finite angle > 0 rad")


@dataclass(frozen=True)
class LoadSettings(_Validated):
    """`[load]`: the post-grasp motions (both partners' loads) and the limits on them."""

    SECTION = "load"
    accel: float = _setting(2.0, "m/s², linear acceleration of the post-grasp motions", _non_negative,
                            "a finite acceleration >= 0 m/s²")
    ang_accel: float = _setting(2.0, "rad/s², angular acceleration of the post-grasp motions",
                                _non_negative, "a finite acceleration >= 0 rad/s²")
    #: Default: half of 15 kg × 9.81 m/s², the reference mass for two-handed lifting by a working
    #: population that includes women, the young and the old (ISO 11228-1 / EN 1005-2 "m_ref"; 25 kg
    #: covers adult men only), shared by both hands. Ideal conditions; lower it for frequent carrying.
    hand_force_limit: float = _setting(73.6, "N, largest force on each human hand over the motions",
                                       _positive, "a finite force > 0 N (e.g. 73.6)")


BODY_REGIONS = ("head", "neck", "trunk", "upper arms", "forearms", "hands", "thighs", "lower legs")
"""The person's body regions as ISO/TS 15066 (Table A.2) groups them (a foot counts as lower leg)."""


@dataclass(frozen=True)
class HumanSettings(_Validated):
    """`[human]`: the co-carrier's body in the cell (`cell.human`).

    The default stature, 1.75 m, is the median (50th percentile) stature of men aged 18–65 in
    DIN 33402-2:2005 (German adult population); the human URDF is scaled to it."""

    SECTION = "human"
    stature: float = _setting(1.75, "m, the person's stature (soles to the top of the head)",
                              lambda v: 1.4 <= v <= 2.1, "a stature in [1.4, 2.1] m")
    regions: tuple[str, ...] = _setting(
        BODY_REGIONS, "ISO/TS 15066 body regions given collision geometry (the others are only drawn)",
        lambda v: len(v) > 0 and set(v) <= set(BODY_REGIONS),
        "a non-empty list of body regions among " + ", ".join(map(repr, BODY_REGIONS)))


@dataclass(frozen=True)
class MotionSettings(_Validated):
    """`[motion]`: the path from the start configuration to the grasp and its timing (`cell.motion`).

    Acceleration: URDFs give no acceleration limits. Franka publishes joint limits of 15, 7.5, 10,
    12.5, 15, 20, 20 rad/s² (Panda datasheet, "Robot and interface specifications"); Universal Robots
    none per joint (URScript's `movej` defaults to 1.4 rad/s²). `max_acceleration` applies to every
    joint, under Franka's smallest. `person_speed`: ISO 10218-1:2011 §5.6 reduced speed, 250 mm/s.
    """

    SECTION = "motion"
    time_budget: float = _setting(1.0, "s, wall time the transit planner may spend per attempt",
                                  _positive, "a finite time > 0 s")
    attempts: int = _setting(8, "transit plans tried (seeds derived from the plan's) before NoPath",
                             lambda v: v >= 1, "an integer >= 1")
    transits: int = _setting(4, "transits planned and timed before the fastest checked one is kept "
                             "(capped by attempts)", lambda v: v >= 1, "an integer >= 1")
    link_step: float = _setting(0.01, "m, largest motion of any robot point between two collision checks",
                                _positive, "a finite distance > 0 m (e.g. 0.01)")
    approach_step: float = _setting(0.005, "m, TCP step of the IK-tracked straight approach",
                                    _positive, "a finite distance > 0 m (e.g. 0.005)")
    touch_distance: float = _setting(0.03, "m, the jaws may touch the object only this close to the grasp",
                                     _non_negative, "a finite distance >= 0 m")
    max_acceleration: float = _setting(5.0, "rad/s² (m/s² for the jaws), every joint", _positive,
                                       "a finite acceleration > 0 rad/s²")
    velocity_scale: float = _setting(1.0, "fraction of the URDF's joint velocity limits used",
                                     lambda v: 0 < v <= 1, "a fraction in (0, 1]")
    person_distance: float = _setting(0.5, "m, TCP closer than this to the person's body: speed capped",
                                      _non_negative, "a finite distance >= 0 m")
    person_speed: float = _setting(0.25, "m/s, the TCP speed cap near the person", _positive,
                                   "a finite speed > 0 m/s")


SECTIONS: dict[str, type] = {cls.SECTION: cls for cls in (
    ContactSettings, SearchSettings, ReachSettings, LoadSettings, HumanSettings, MotionSettings)}


@dataclass(frozen=True)
class Settings:
    """Every stage's settings and the plan's seed (`seed`: the one source of every random choice)."""

    contact: ContactSettings = field(default_factory=ContactSettings)
    search: SearchSettings = field(default_factory=SearchSettings)
    reach: ReachSettings = field(default_factory=ReachSettings)
    load: LoadSettings = field(default_factory=LoadSettings)
    human: HumanSettings = field(default_factory=HumanSettings)
    motion: MotionSettings = field(default_factory=MotionSettings)
    seed: int = 0

    def __post_init__(self):
        if isinstance(self.seed, bool) or not isinstance(self.seed, int) or self.seed < 0:
            raise bad_value("seed", self.seed, "an integer >= 0")
        for name, cls in SECTIONS.items():
            if not isinstance(getattr(self, name), cls):
                raise bad_value(f"[{name}]", getattr(self, name), f"a {cls.__name__}")

    def replace(self, section: str, **changes) -> "Settings":
        """A copy with `changes` applied to one section (`settings.replace("reach", check_all=True)`)."""
        if section not in SECTIONS:
            raise bad_value("section", section, "one of " + ", ".join(SECTIONS))
        return dataclasses.replace(self, **{section: section_from_toml(
            SECTIONS[section], {**dataclasses.asdict(getattr(self, section)), **changes})})


def section_from_toml(cls, table, where: str | None = None):
    """An instance of the settings dataclass `cls` from a TOML table; every key checked."""
    where = where or f"[{cls.SECTION}]"
    if not isinstance(table, dict):
        raise bad_value(where, table, "a table of keys")
    check_keys(table, {f.name: False for f in dataclasses.fields(cls)}, where)
    return cls(**table)


def settings_from_toml(data: dict, sections=tuple(SECTIONS)) -> Settings:
    """`Settings` from the stage sections of a parsed scenario (`[contact]`, `[search]`, ... and
    top-level `seed`); other top-level keys are the caller's to check."""
    values = {name: section_from_toml(SECTIONS[name], data[name]) for name in sections if name in data}
    if "seed" in data:
        values["seed"] = data["seed"]
    return Settings(**values)


def check_keys(table: dict, spec: dict[str, bool], where: str, error=SettingsError) -> None:
    """Every key of `table` is in `spec` (name → required) and every required key is there; an unknown
    key's error suggests the closest known one."""
    for key in table:
        if key not in spec:
            close = difflib.get_close_matches(key, spec, n=1)
            hint = f"; did you mean {close[0]!r}?" if close else ""
            raise error(f"{where}: unknown key {key!r}{hint} (known: {', '.join(spec)})", key=f"{where}.{key}")
    missing = [k for k, required in spec.items() if required and k not in table]
    if missing:
        raise error(f"{where}: missing key(s) {', '.join(map(repr, missing))}", key=f"{where}.{missing[0]}")


def _toml(value) -> str:
    if isinstance(value, bool):
        return str(value).lower()
    if isinstance(value, str):
        return f'"{value}"'
    if isinstance(value, float):
        short = f"{value:.6g}"
        return short + ("" if "." in short else ".0") if float(short) == value and "e" not in short else repr(value)
    if isinstance(value, tuple):
        return "[" + ", ".join(_toml(v) for v in value) + "]"
    return repr(value)


def describe(cls) -> str:
    """The TOML lines of one section with its defaults and docs (for documentation and `--help`)."""
    rows = [(f"{f.name} = {_toml(f.default)}", f.metadata.get("doc", "")) for f in dataclasses.fields(cls)]
    width = max((len(key) for key, _ in rows), default=0)
    return "\n".join([f"[{cls.SECTION}]"] + [f"{key:<{width}}  # {doc}" for key, doc in rows])
