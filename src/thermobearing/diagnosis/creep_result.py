"""Result types of the creep estimate (docs/howto/creep.rst): one :class:`Estimate` of the outer-ring
speed and the :class:`CreepResult` of :func:`thermobearing.diagnosis.creep.estimate_creep`."""
from __future__ import annotations

from dataclasses import asdict, dataclass, field

from thermobearing.io.results import SavedAsJson
from thermobearing.renames import renamed_attr


@dataclass(frozen=True, eq=False)
class Estimate(SavedAsJson):
    """One creep estimate: outer-ring speed (rpm, signed), interval, Cramér-Rao bound, verdict."""

    method: str
    available: bool
    verdict: str
    reason: str
    outer_rpm: float | None = None
    std_rpm: float | None = None
    low_rpm: float | None = None
    high_rpm: float | None = None
    crb_rpm: float | None = None
    sign_source: str | None = None
    bound_rpm: float = 0.0  # systematic bound added to each side of the interval (kinematic slip + lines)
    interference_rpm: float = 0.0  # the part of bound_rpm due to neighbouring lines (analysis.tones)
    correlation: str = ""  # how std_rpm holds the correlation of the lines' errors: measured, or unknown
    lines: list = field(default_factory=list, repr=False)  # each harmonic or pair used: in to_dict() and save()

    def to_dict(self) -> dict:
        return asdict(self)


@dataclass(frozen=True, eq=False)
class CreepResult(SavedAsJson):
    """Result of :func:`estimate_creep` (docs/howto/creep.rst): both estimates, their combination,
    the shaft speed used and the settings.

    ``ratio`` (fault-line ratio), ``sidebands`` (load-zone sidebands) and ``combined`` are
    :class:`Estimate` s of the outer-ring speed in rpm; :attr:`verdict` is the combined one's.
    ``fault_Hz`` / ``fault_std_Hz``: the fault series' fundamental and its standard error.
    :meth:`plot` draws the three intervals; :meth:`save` / :meth:`load` a JSON file.
    """

    defect: str
    defect_source: str
    speed_rpm: float
    speed_rpm_std: float
    speed_rpm_source: str
    fault_Hz: float
    fault_std_Hz: float
    confidence_level: float
    tolerance_rpm: float
    ratio: Estimate
    sidebands: Estimate
    combined: Estimate
    agree: bool | None

    @property
    def verdict(self) -> str:
        return self.combined.verdict

    shaft_rpm = property(lambda self: renamed_attr(self, "shaft_rpm", "speed_rpm"))  # deprecated spellings
    shaft_std_rpm = property(lambda self: renamed_attr(self, "shaft_std_rpm", "speed_rpm_std"))
    shaft_source = property(lambda self: renamed_attr(self, "shaft_source", "speed_rpm_source"))
    level = property(lambda self: renamed_attr(self, "level", "confidence_level"))

    def to_dict(self) -> dict:
        d = asdict(self)
        d["verdict"] = self.verdict
        return d

    @classmethod
    def from_fields(cls, data: dict):
        data = dict(data)
        for key in ("ratio", "sidebands", "combined"):
            data[key] = Estimate.from_fields(data[key])
        return super().from_fields(data)

    def plot(self, path=None, *, overwrite=False):
        """The three estimates with their intervals, zero and the +-``tolerance_rpm`` band, as a
        matplotlib Figure; ``path`` also writes it (an existing file only with ``overwrite=True``)."""
        from thermobearing.diagnosis.plots import plot_creep
        return plot_creep(self, path, overwrite=overwrite)
