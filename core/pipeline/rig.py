"""The rig step: the auxiliary cameras' poses in the reference camera from `rig` shots
(chained, then refined jointly), and the main camera's from `register` shots
(`core.procedures.rig`)."""

from __future__ import annotations

import numpy as np

from core.calibration.document import Calibration
from core.calibration.rig import DEFAULT_REFERENCE, Registration, RigSection
from core.errors import InputError
from core.geometry.estimates import CameraPose
from core.geometry.kinematics import Pose
from core.jobs import DETECTING, FITTING, Job, Progress, share
from core.messages import say
from core.pipeline.context import StepContext, StepInputs
from core.pipeline.frames import detect_frames, one_target
from core.pipeline.step import StepResult
from core.pipeline.summary import Figure, Summary, Table, number, vector
from core.procedures.checkpoints import fit_job
from core.twin.truth import Truth

ROLES = ("rig", "register")
POSE_PARAMETERS = ("rx", "ry", "rz", "tx", "ty", "tz")  # a pose's covariance: rad, then mm


def run(context: StepContext, inputs: StepInputs) -> Job[StepResult]:
    """The rig from the set's rig shots (when it has some; else the calibration's rig is
    taken), and the registration from its register shots (when it has some)."""
    from core.procedures.rig import BoardView, fit_rig, register

    imageset, options = context.imageset, context.options
    frames = [f for f in imageset.frames if f.role in ROLES]
    for index, frame in enumerate(imageset.frames):
        if frame.role in ROLES and frame.shot is None:
            raise InputError(say("a {role} frame needs its shot number: {image}",
                                 role=frame.role, image=frame.image),
                             f"frames[{index}]")
    cameras = {name: inputs.camera(name) for name in sorted({f.camera for f in frames})}
    models = {name: c.model for name, c in cameras.items()}
    spreads = {name: c.spread() for name, c in cameras.items()}
    detected = yield from share(detect_frames(
        imageset, frames, "detecting the rig's boards", options.workers, options.cache_folder,
        cameras=models), *DETECTING)
    result = StepResult(sections=[], warnings=list(detected.warnings),
                        detections=detected.detections, used=list(detected.found))
    yield Progress("fitting the rig", 0, 1, span=FITTING)

    def views(role: str) -> list[BoardView]:
        return [BoardView(f.shot, f.camera, f.image, d.ids, d.points_px)
                for f, d in detected.of_role(role)]

    rig_views, register_views = views("rig"), views("register")
    reference = DEFAULT_REFERENCE
    poses = {reference: Pose.identity()}
    if rig_views:
        target = one_target(imageset, [f.target for f, _ in detected.of_role("rig")], "rig")
        rig = yield from share(fit_job("fitting the rig", fit_rig, rig_views, models, target,
                                       reference, spreads), *FITTING)
        rig_section = RigSection(reference=reference, cameras=dict(rig.cameras),
                                 chained=dict(rig.chained), rms_px=rig.rms_px,
                                 shots=rig.shots, **context.stamp(inputs))
        result.sections.append(rig_section)
        poses.update({name: placed.pose for name, placed in rig.cameras.items()})
    elif register_views:
        existing = inputs.optional("rig")
        if existing is not None:
            poses.update({name: p.pose for name, p in existing.cameras.items()})
    if register_views:
        target = one_target(imageset, [f.target for f, _ in detected.of_role("register")],
                            "register")
        main = yield from share(fit_job("fitting the rig", register, register_views, models, target,
                                        poses, spreads=spreads), *FITTING)
        stamp = context.stamp(inputs)
        if rig_views:  # the registration was computed through the new rig
            stamp["provenance"] = _with_input(stamp["provenance"], rig_section)
        result.sections.append(Registration(
            reference=reference, main=main, shots=len({v.shot for v in register_views}),
            **stamp))
    yield Progress("fitting the rig", 1, 1, span=FITTING)
    return result


def _with_input(provenance, section):
    from dataclasses import replace

    return replace(provenance, inputs=(*provenance.inputs, section.provenance.id))


def summarize(calibration: Calibration, truth: Truth | None) -> list[Summary]:
    """The auxiliary cameras' poses in the reference, then the main camera's, each with
    its one-sigma (deg, mm), RMS and views, and its error when the truth is known."""
    true = truth.calibration if truth else None
    out = []
    rig = calibration.rig
    if rig is not None:
        figures, rows, details = [], [], []
        for name, placed in rig.cameras.items():
            real = true.rig.cameras.get(name) if true and true.rig else None
            figures += _pose_figures(f"rig.{name}", name, placed, real.pose if real else None)
            start = rig.chained.get(name)
            rows.append(_pose_row(name, placed, start))
            details.append(_pose_detail(f"rig.{name}", f"camera {name}", placed))
        title = (say("rig, in {reference} ({shots} shots, RMS {rms} px)",
                     reference=rig.reference, shots=rig.shots, rms=number(rig.rms_px, 3))
                 if rig.shots is not None and rig.rms_px is not None
                 else say("rig, in {reference}", reference=rig.reference))
        out.append(Summary("rig", title, rig, tuple(figures), (), (
            Table("rig.poses", "camera poses in the reference camera (x_ref = R x_cam + t)",
                  ("camera", "t (mm)", "rotation ± 1σ", "translation ± 1σ", "RMS", "views",
                   "chain's start off by"), tuple(rows), detail=True), *details)))
    registration = calibration.registration
    if registration is not None:
        real = true.registration.main.pose if true and true.registration else None
        title = (say("main camera at pan = tilt = 0, in {reference}, from {shots} register "
                     "shots", reference=registration.reference, shots=registration.shots)
                 if registration.shots else say("main camera at pan = tilt = 0, in {reference}",
                                                reference=registration.reference))
        out.append(Summary("registration", title, registration,
                           tuple(_pose_figures("registration", "main", registration.main,
                                               real)), (),
                           (Table("registration.pose", "the main camera's pose in the "
                                  "reference camera", ("camera", "t (mm)", "rotation ± 1σ",
                                                       "translation ± 1σ", "RMS", "views",
                                                       "chain's start off by"),
                                  (_pose_row("main", registration.main, None),), detail=True),
                            _pose_detail("registration", "the main camera at pan = tilt = 0",
                                         registration.main))))
    return out


def _pose_figures(key: str, name: str, placed: CameraPose, real: Pose | None) -> list[Figure]:
    from core.procedures.rig import rotation_error_deg

    truth = None
    if real is not None:
        truth = (f"off the truth by {number(rotation_error_deg(placed.pose, real), 4)}°, "
                 f"{number(float(np.linalg.norm(placed.pose.t - real.t)), 3)} mm")
    figures = [Figure(f"{key}.t", say("{camera} at t", camera=name), tuple(placed.pose.t),
                      "mm", decimals=2, truth=truth)]
    if placed.covariance is not None:  # a pose imported from another tool's file has none
        figures += [Figure(f"{key}.rotation_std",
                           say("{camera}: rotation's one-sigma", camera=name),
                           placed.rotation_std_deg, "°", decimals=4),
                    Figure(f"{key}.translation_std",
                           say("{camera}: translation's one-sigma", camera=name),
                           placed.translation_std_mm, "mm", decimals=3)]
    if placed.rms_px is not None:
        figures.append(Figure(f"{key}.rms", say("{camera}: RMS", camera=name), placed.rms_px,
                              "px", decimals=3))
    return figures


def _pose_row(name: str, placed: CameraPose, start: Pose | None) -> tuple[str, ...]:
    """One camera's pose in a row; `start`: the chain's first estimate, to say how far
    the joint refinement moved it."""
    from core.procedures.rig import rotation_error_deg

    moved = ""
    if start is not None:
        moved = (f"{number(rotation_error_deg(placed.pose, start), 4)}°, "
                 f"{number(float(np.linalg.norm(placed.pose.t - start.t)), 3)} mm")
    known = placed.covariance is not None
    return (name, vector(placed.pose.t, 3),
            f"± {number(placed.rotation_std_deg, 4)}°" if known else "",
            f"± {number(placed.translation_std_mm, 3)} mm" if known else "",
            "" if placed.rms_px is None else f"{number(placed.rms_px, 3)} px",
            "" if placed.views is None else str(placed.views), moved)


def _pose_detail(key: str, what: str, placed: CameraPose) -> Table:
    """R, t, and (when known) each parameter's one-sigma and the 6 x 6 covariance of a
    pose."""
    rows = [("R", *(vector(row, 8) for row in placed.pose.R)),
            ("t (mm)", vector(placed.pose.t, 4), "", "")]
    if placed.covariance is not None:
        stds = np.sqrt(np.clip(np.diag(placed.covariance), 0, None))
        sigma = [f"{number(float(np.degrees(s)), 5)}°" for s in stds[:3]]
        sigma += [f"{number(float(s), 4)} mm" for s in stds[3:]]
        rows.append(("1σ of " + ", ".join(POSE_PARAMETERS), ", ".join(sigma), "", ""))
        rows += [(f"covariance {name}", " ".join(f"{v:.3g}" for v in row), "", "")
                 for name, row in zip(POSE_PARAMETERS, placed.covariance, strict=True)]
    return Table(f"{key}.detail", f"pose of {what} (covariance: rotation vector in rad, "
                 "translation in mm, in the reference's frame)", ("", "", "", ""),
                 tuple(rows), detail=True)
