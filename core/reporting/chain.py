"""The calibration chain at a glance: each step an operator takes, in order, with its state
in a calibration (not done, done, stale, simulated) and what to do next.

The steps, and what each needs from the earlier ones:
- the intrinsics of every camera (each on its own);
- the auxiliary cameras' rig and the main camera's registration in it, and the turntable's
  axes (one wizard: the rig and the registration are what the axes are measured in);
- the optical centre's offset from the pan axis (the main camera's intrinsics);
- the alignment (optional): the camera moved until its optical centre is on the pan axis,
  checked by a sweep after the move; moving it makes what depends on its place stale
  (the registration, the axes in its frame, the offset, the positions);
- the localization of positions (the intrinsics, the axes in the main camera's frame).

The front ends word the steps in their own language from `key`; the state comes from the
sections' validity and provenance (FORMATS.md section 3.1), never from elsewhere.
"""

from __future__ import annotations

from dataclasses import dataclass

from core.calibration.document import Calibration
from core.calibration.section import Section

NOT_DONE, DONE, STALE, SIMULATED = "not done", "done", "stale", "simulated"

# the wizard (front ends' name) that takes each kind of step
WIZARD = {"intrinsics": "intrinsics", "rig": "axes", "registration": "axes", "axes": "axes",
          "offset": "offset", "alignment": "offset", "localization": "localize"}


@dataclass(frozen=True)
class ChainStep:
    """One step: `key` ("intrinsics", "rig", ...), `camera` for intrinsics; `state` one of
    NOT_DONE, DONE, STALE, SIMULATED (done, from the digital twin's images); `because`:
    why it is stale; `optional`: the chain is complete without it."""

    key: str
    state: str
    camera: str | None = None
    because: str | None = None
    since: str | None = None
    optional: bool = False

    @property
    def wizard(self) -> str:
        return WIZARD[self.key]

    @property
    def usable(self) -> bool:
        """Done, from measured or simulated images, and still holding."""
        return self.state in (DONE, SIMULATED)


def calibration_chain(calibration: Calibration, cameras: list[str]) -> list[ChainStep]:
    """The chain's steps for a rig of `cameras` (the main camera first is usual; any
    camera with intrinsics in the calibration is added), in the operator's order."""
    names = list(dict.fromkeys([*cameras, *calibration.cameras]))
    steps = [_step("intrinsics", calibration.cameras.get(name), camera=name) for name in names]
    steps += [_step("rig", calibration.rig), _step("registration", calibration.registration),
              _step("axes", calibration.turntable), _step("offset", calibration.offset)]
    offset = calibration.offset
    checked = offset is not None and offset.verification is not None
    steps.append(_step("alignment", offset if checked else None, optional=True))
    steps.append(_step("localization", calibration.localization))
    return steps


def next_step(chain: list[ChainStep]) -> ChainStep | None:
    """The first step to take (or take again) that the chain needs; None when every
    step that is not optional is usable."""
    return next((step for step in chain if not step.optional and not step.usable), None)


def _step(key: str, section: Section | None, camera: str | None = None,
          optional: bool = False) -> ChainStep:
    if section is None:
        return ChainStep(key, NOT_DONE, camera, optional=optional)
    if section.is_stale:
        return ChainStep(key, STALE, camera, section.validity.stale_because,
                         section.validity.stale_since, optional)
    state = SIMULATED if section.provenance.simulated else DONE
    return ChainStep(key, state, camera, optional=optional)
