"""Result types of the diagnosis: one method's SES and evidence, and the whole :class:`Diagnosis`.

Built by :func:`thermobearing.diagnosis.verdict.diagnose` (docs/diagnosis.rst §3 and §5).
"""
from __future__ import annotations

import dataclasses
import json
import math
from dataclasses import dataclass, field

import numpy as np

from pathlib import Path

from thermobearing.analysis.kurtogram import Kurtogram
from thermobearing.diagnosis.evidence import FamilyEvidence, Line
from thermobearing.diagnosis.settings import FAULTS, Settings
from thermobearing.diagnosis.speed import ShaftSpeed
from thermobearing.errors import InputError
from thermobearing.io.results import FORMAT, _plain, same
from thermobearing.renames import renamed_attr


@dataclass(frozen=True)
class MethodResult:
    """One of Smith & Randall's three methods: its SES and the evidence of each family."""

    method: str
    band_Hz: tuple[float, float]
    f_Hz: np.ndarray = field(repr=False)
    ses: np.ndarray = field(repr=False)
    floor: np.ndarray = field(repr=False)
    evidence: dict          # fault -> FamilyEvidence
    contrast: dict          # fault -> score less the decoys' median
    verdict: str            # this method alone: a fault, "healthy" or "not diagnosable"
    margin: float           # best score less the next family's (>= 0)
    cage: FamilyEvidence | None = None  # the FTF comb (ball evidence through the cage modulation)
    foreign: tuple = ()     # fundamentals of combs of another source (evidence.foreign_combs), Hz
    #: The located ground-frame varying-compliance comb at Z f_c (``varying_compliance``), or None.
    vc: FamilyEvidence | None = None
    #: Families whose lines this SES explains as that comb's shaft products (no score, no rival).
    vc_explained: tuple = ()
    #: Why this method alone is ``not diagnosable`` (families, scores, what a comb lacks); "" otherwise.
    ambiguity: str = ""


@dataclass(frozen=True, eq=False)
class Diagnosis:
    """Result of :func:`diagnose` (docs/diagnosis.rst §3).

    Attributes
    ----------
    verdict : str
        ``healthy``, ``inner``, ``outer``, ``ball`` or ``not diagnosable``.
    scores : dict
        Score per class. Faults: the best decoy-corrected family score over the three methods
        (sum of dB over the threshold of the significant harmonics, plus ``sideband_weight`` times
        that of the sidebands, less the median of the same at decoy fundamentals). ``healthy``:
        ``min_score`` less the best fault score, clipped at 0.
    method : str or None
        The method that carried the evidence of the verdict (``raw``, ``cpw``, ``kurtogram``).
    band_Hz : (float, float)
        Demodulation band of that method (the kurtogram's band for ``kurtogram``), Hz.
    frequencies : dict
        Kinematic frequencies used, :meth:`DefectFrequencies.as_dict
        <thermobearing.model.kinematics.DefectFrequencies.as_dict>`: ``shaft_Hz``, ``outer_Hz``
        (the outer-ring spin), ``ftf_Hz``, ``bpfo_Hz``, ``bpfi_Hz``, ``bsf_Hz``, ``bdf_Hz``.
    tolerance : float
        Relative half-width of the first-harmonic search window.
    ratio, apparent_slip, apparent_outer_rpm : float or None
        For the verdict family: measured / kinematic frequency, apparent slip 1 - ratio, and the
        outer-ring speed (rpm) that would explain the ratio with no slip.
    methods : dict
        method -> :class:`MethodResult`.
    kurtogram : Kurtogram
    reason : str
        One line saying why this verdict.
    suspect : str or None
        With ``not diagnosable``: the family with significant evidence (the strongest), if any.
    significance : dict
        fault -> {"strength" (-log10 of its combined p-value), "significant", "method", "via"}
        (:func:`thermobearing.diagnosis.levels.family_significance`).
    fault_bands, band_metrics : dict
        Bands per family (outer, inner, ball, cage) and the SES metrics in them
        (:mod:`thermobearing.diagnosis.significance`), in the ``band_metrics_method`` SES.
    """

    verdict: str
    scores: dict
    method: str | None
    band_Hz: tuple
    frequencies: dict
    tolerance: float
    ratio: float | None
    apparent_slip: float | None
    apparent_outer_rpm: float | None
    methods: dict
    kurtogram: Kurtogram
    reason: str
    fs_Hz: float
    speed_rpm: float
    temperature_K: float | None
    settings: Settings
    suspect: str | None = None
    significance: dict = field(default_factory=dict)
    fault_bands: dict = field(default_factory=dict)
    band_metrics: dict = field(default_factory=dict)
    band_metrics_method: str | None = None
    impulsive: bool = False  # not diagnosable because of an unexplained impulsive band (levels.impulsive_band)
    #: The speed given (stated by the file or passed); ``speed_rpm`` is the one used.
    speed_rpm_given: float | None = None
    #: The shaft speed measured on the record (``measure_speed``), or None: the speed given was used.
    speed_measurement: ShaftSpeed | None = None

    @property
    def speed_measured_used(self) -> bool:
        """True when ``speed_rpm`` is the record's measured shaft speed: the speed given was off it
        by more than ``speed_replace`` and ``speed_replace_sigma`` standard errors (docs/diagnosis.rst
        §3, "Shaft speed")."""
        m = self.speed_measurement
        return m is not None and m.contradicts(self.settings.speed_replace, self.settings.speed_replace_sigma)

    @property
    def speed_note(self) -> str:
        """Which shaft speed was used and why, in one phrase (docs/diagnosis.rst §3, "Shaft speed")."""
        m = self.speed_measurement
        u = 100 * self.settings.speed_replace
        if m is not None:
            found = (f"{m.speed_rpm:.5g} +- {m.std_rpm:.2g} rpm measured on the record's shaft harmonics "
                     f"{', '.join(map(str, m.orders))}")
            if self.speed_measured_used:
                return (f"{found}, used: the speed given, {m.given_rpm:g} rpm, is {100 * m.offset:+.2g} % off it "
                        f"(more than speed_replace, {u:g} %)")
            if abs(m.offset) > self.settings.speed_replace:  # off, but not by enough standard errors
                text = (f"{self.speed_rpm:g} rpm, the speed given: {found}, within "
                        f"{self.settings.speed_replace_sigma:g} of its standard errors (speed_replace_sigma)")
            else:
                text = f"{self.speed_rpm:g} rpm, the speed given: {found}, within speed_replace ({u:g} %)"
            if m.other_rpm is not None:
                text += (f"; a stronger series at {m.other_rpm:.5g} rpm (another shaft?) is not taken: the speed "
                         f"given has a series of its own")
            return text
        if not self.settings.measure_speed:
            return f"{self.speed_rpm:g} rpm, the speed given (measure_speed off)"
        return (f"{self.speed_rpm:g} rpm, the speed given: the record has no shaft series "
                f"({self.settings.speed_min_lines} of {self.settings.speed_harmonics} harmonics) within "
                f"+-{100 * self.settings.speed_search:g} % of it to check it")

    @property
    def level(self) -> str:
        """Evidence level (docs/diagnosis.rst §5): ``fault`` (a family named), ``suspect`` (not
        diagnosable, with a significant family: :attr:`suspect`), ``impulsive`` (not diagnosable: no
        family, but an impulsive band no periodic source explains), ``ambiguous`` (not diagnosable,
        no family significant on its own) or ``healthy`` (no family significant)."""
        if self.verdict in FAULTS:
            return "fault"
        if self.verdict == "healthy":
            return "healthy"
        if self.suspect:
            return "suspect"
        return "impulsive" if self.impulsive else "ambiguous"

    rpm = property(lambda self: renamed_attr(self, "rpm", "speed_rpm"))  # deprecated spelling of speed_rpm
    # deprecated spelling: "slip" is the settings' allowed slip (a bound) and creep's; this is measured
    slip = property(lambda self: renamed_attr(self, "slip", "apparent_slip"))

    def __repr__(self) -> str:
        # The dataclass repr printed every line of every family of every method (about 50 000
        # characters); this one says what a reader looks at first. The fields are all still there.
        scores = ", ".join(f"{k!r}: {float(v):.1f}" for k, v in self.scores.items())
        band = f"({float(self.band_Hz[0]):.6g}, {float(self.band_Hz[1]):.6g})"
        temperature = "None" if self.temperature_K is None else f"{self.temperature_K:g}"
        return (f"Diagnosis(verdict={self.verdict!r}, level={self.level!r}, suspect={self.suspect!r}, "
                f"scores={{{scores}}}, method={self.method!r}, band_Hz={band}, speed_rpm={self.speed_rpm:g}, "
                f"fs_Hz={self.fs_Hz:g}, temperature_K={temperature}, reason={self.reason!r})")

    def evidence(self) -> dict:
        """fault -> evidence dict of the method that carried that fault's best score."""
        out = {}
        for fault in FAULTS:
            best = max(self.methods.values(), key=lambda m: m.contrast[fault])
            d = best.evidence[fault].to_dict()
            d["contrast"] = best.contrast[fault]
            d["found"] = [{"order": ln["order"], "kind": ln["kind"], "Hz": ln["found_Hz"],
                           "prominence_dB": ln["prominence_dB"]} for ln in d["lines"] if ln["significant"]]
            out[fault] = d
        return out

    def to_dict(self) -> dict:
        """Plain JSON-able dict: verdict, scores, band_Hz, evidence, and the rest."""
        kg = self.kurtogram
        d = {
            "verdict": self.verdict,
            "level": self.level,
            "suspect": self.suspect,
            "significance": self.significance,
            "fault_bands_Hz": self.fault_bands,
            "band_metrics": {"method": self.band_metrics_method, **self.band_metrics},
            "scores": {k: round(float(v), 3) for k, v in self.scores.items()},
            "method": self.method,
            "band_Hz": [float(self.band_Hz[0]), float(self.band_Hz[1])],
            "reason": self.reason,
            "speed_rpm": self.speed_rpm, "speed_rpm_given": self.speed_rpm_given,
            "speed_measurement": None if self.speed_measurement is None else self.speed_measurement.to_dict(),
            "speed_note": self.speed_note, "fs_Hz": self.fs_Hz, "temperature_K": self.temperature_K,
            "frequencies": self.frequencies,
            "tolerance": self.tolerance,
            "ratio": self.ratio, "apparent_slip": self.apparent_slip, "apparent_outer_rpm": self.apparent_outer_rpm,
            "kurtogram": {"centre_Hz": kg.centre_Hz, "bandwidth_Hz": kg.bandwidth_Hz,
                          "level": kg.level, "kurtosis_max": kg.kurtosis_max,
                          "kurtosis": "excess (Gaussian = 0)" if kg.excess else "raw (Gaussian = 2)"},
            "methods": {m: {"verdict": r.verdict, "margin": r.margin, "band_Hz": list(r.band_Hz),
                            # the SES bin used: at least as fine as resolution_Hz asked
                            "bin_Hz": float(r.f_Hz[1] - r.f_Hz[0]) if len(r.f_Hz) > 1 else None,
                            "scores": r.contrast,
                            # the located ground-frame VC comb's fundamental, and what it explained
                            "varying_compliance_Hz": None if r.vc is None else float(r.vc.ratio * r.vc.fundamental_Hz),
                            "explained_by_varying_compliance": list(r.vc_explained), "ambiguity": r.ambiguity}
                        for m, r in self.methods.items()},
            "evidence": self.evidence(),
            "settings": dataclasses.asdict(self.settings),
        }
        return _strict_json(json.loads(json.dumps(d, default=float)))

    def __eq__(self, other):  # field by field, arrays included, NaN equal to NaN (a saved copy is equal)
        return same(self, other) if type(other) is type(self) else NotImplemented

    __hash__ = None  # arrays and dicts: not hashable

    def save(self, path, *, overwrite: bool = False) -> Path:
        """Write the whole diagnosis (every method's SES and floor, the kurtogram, the evidence, the
        settings) to a NetCDF file; :meth:`load` reads it back as an equal object. An existing
        ``path`` is kept and :class:`~thermobearing.errors.OutputExistsError` raised unless
        ``overwrite=True``."""
        import xarray as xr

        from thermobearing import __version__
        from thermobearing.io.outputs import write_netcdf

        arrays = {}
        for m, r in self.methods.items():
            for name in _ARRAYS:
                arrays[f"{m}.{name}"] = ((f"{m}.bin",), np.asarray(getattr(r, name), dtype=float))
        kg = self.kurtogram
        arrays["kurtogram.kurtosis"] = (("kurtogram.row", "kurtogram.band"), np.asarray(kg.kurtosis, dtype=float))
        arrays["kurtogram.levels"] = (("kurtogram.row",), np.asarray(kg.levels, dtype=float))
        arrays["kurtogram.n_bands"] = (("kurtogram.row",), np.asarray(kg.n_bands, dtype=np.int64))
        fields = _plain(self)
        for m in fields["methods"].values():
            for name in _ARRAYS:
                m.pop(name)
        for name in ("kurtosis", "levels", "n_bands"):
            fields["kurtogram"].pop(name)
        ds = xr.Dataset(arrays, attrs={"format": FORMAT, "type": "Diagnosis", "thermobearing_version": __version__,
                                       "verdict": self.verdict, "fields_json": json.dumps(fields)})
        return write_netcdf(ds, path, overwrite)

    @classmethod
    def load(cls, path) -> "Diagnosis":
        """Read a file written by :meth:`save`."""
        import xarray as xr

        from thermobearing.io.inputs import open_regular

        open_regular(path, "diagnosis file").close()  # a missing file, a folder, a FIFO: one line
        try:
            with xr.open_dataset(path, engine="h5netcdf") as ds:
                ds = ds.load()
        except (OSError, ValueError) as exc:
            raise InputError(f"diagnosis file {str(path)!r} cannot be read: {' '.join(str(exc).split())}") from None
        if ds.attrs.get("format") != FORMAT or ds.attrs.get("type") != "Diagnosis":
            raise InputError(f"{str(path)!r} is not a diagnosis written by Diagnosis.save() (type "
                             f"{ds.attrs.get('type')!r})")
        try:
            return _rebuild(json.loads(ds.attrs["fields_json"]), ds)
        except (KeyError, TypeError, ValueError) as exc:
            raise InputError(f"diagnosis file {str(path)!r} does not hold a valid Diagnosis: "
                             f"{' '.join(str(exc).split())}") from None

    def plot(self, path=None, *, overwrite=False):
        """SES with fault-frequency cursors and the kurtogram with the band, as a matplotlib Figure.

        ``path`` (optional) also writes it there (format by suffix); an existing file is kept and
        :class:`~thermobearing.errors.OutputExistsError` raised unless ``overwrite=True``.
        See :func:`thermobearing.diagnosis.plots.plot_diagnosis`.
        """
        from thermobearing.diagnosis.plots import plot_diagnosis
        return plot_diagnosis(self, path, overwrite=overwrite)


#: The arrays of a :class:`MethodResult`, stored as NetCDF variables by :meth:`Diagnosis.save`.
_ARRAYS = ("f_Hz", "ses", "floor")


def _family(d):
    if d is None:
        return None
    return FamilyEvidence(**{**d, "lines": tuple(Line(**ln) for ln in d["lines"])})


def _rebuild(fields: dict, ds) -> Diagnosis:
    """The :class:`Diagnosis` of :meth:`Diagnosis.save`'s fields and arrays."""
    methods = {}
    for m, r in fields["methods"].items():
        methods[m] = MethodResult(**{
            **r, "band_Hz": tuple(r["band_Hz"]), "foreign": tuple(r["foreign"]), "vc_explained": tuple(r["vc_explained"]),
            "evidence": {k: _family(v) for k, v in r["evidence"].items()},
            "cage": _family(r["cage"]), "vc": _family(r["vc"]),
            **{name: ds[f"{m}.{name}"].values for name in _ARRAYS}})
    k = fields["kurtogram"]
    kurtogram = Kurtogram(**{**k, "limits_Hz": tuple(k["limits_Hz"]), "global_max": tuple(k["global_max"]),
                             "kurtosis": ds["kurtogram.kurtosis"].values, "levels": ds["kurtogram.levels"].values,
                             "n_bands": ds["kurtogram.n_bands"].values.astype(int)})
    if "slip" in fields:  # a file written before apparent_slip was the spelling
        fields = {**fields, "apparent_slip": fields["slip"]}
        del fields["slip"]
    m = fields.get("speed_measurement")
    speed = None if m is None else ShaftSpeed(**{**m, "orders": tuple(m["orders"])})
    return Diagnosis(**{**fields, "band_Hz": tuple(fields["band_Hz"]), "methods": methods, "kurtogram": kurtogram,
                        "settings": Settings(**fields["settings"]), "speed_measurement": speed})


def _strict_json(v):
    """NaN and +-inf (a line over an all-zero floor, a family never located) as None: RFC 8259 JSON."""
    if isinstance(v, float):
        return v if math.isfinite(v) else None
    if isinstance(v, dict):
        return {k: _strict_json(x) for k, x in v.items()}
    if isinstance(v, list):
        return [_strict_json(x) for x in v]
    return v
