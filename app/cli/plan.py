"""`rotvis plan`: what to shoot for the accuracy wanted, before a single image is taken.

offset: the offset sweep's range and step for a distance accuracy
(`core.planning.offset_sweep`); chain: the one-sigma of every figure that a plan's
images would calibrate to, where each figure's variance comes from, and whether the
requirements given are met (`core.planning.prediction`, `core.planning.requirements`).
Each command returns the result dict that `app.cli.main.main` prints.
"""

from __future__ import annotations

from app.cli.arguments import number, separated_numbers


def add_plan_command(commands) -> None:
    p = commands.add_parser("plan", help="what to shoot for the accuracy wanted: a sweep, "
                            "or the one-sigma of every figure of a whole plan")
    plans = p.add_subparsers(dest="what", metavar="PROCEDURE", parser_class=type(p),
                             required=True)
    q = plans.add_parser("offset", help="the sweep for the optical-centre offset")
    q.add_argument("--calib", help="take the main camera's intrinsics from this file (a "
                   "calibration of rotvis, OpenCV, ROS or Kalibr)")
    q.add_argument("--camera", default="main", help="camera in --calib (default main)")
    q.add_argument("--f", type=number(above=0), default=1700.0,
                   help="focal length, px (default 1700)")
    q.add_argument("--image-size", default="1224x1025", help="WIDTHxHEIGHT (default 1224x1025)")
    q.add_argument("--board", default="11x8", help="chessboard inner corners (default 11x8)")
    q.add_argument("--spacing-mm", type=number(above=0), default=15.0,
                   help="square size (default 15)")
    q.add_argument("--distance-mm", type=number(above=0), default=850.0,
                   help="board distance (850)")
    q.add_argument("--noise-px", type=number(above=0), default=0.29, help="corner noise, px (0.29)")
    q.add_argument("--offset-mm", type=number(above=0), default=50.0,
                   help="a guess of the offset (50)")
    q.add_argument("--reading-noise-deg", type=number(low=0), default=0.003, help="the turntable's "
                   "reading noise, deg (0.003; calibration.yaml's turntable section has it "
                   "once the axes are calibrated)")
    q.add_argument("--accuracy-mm", type=number(above=0), required=True,
                   help="the distance's one-sigma "
                   "uncertainty wanted, mm")
    q.add_argument("--json", action="store_true", help="print the result as JSON")
    q.set_defaults(run=_cmd_plan_offset)
    from core.planning.noises import TWIN_CORNER_NOISE_PX
    from core.planning.requirements import KINDS

    q = plans.add_parser("chain", help="the one-sigma of every figure that a plan's images "
                         "would calibrate to and where each one's variance comes from; with "
                         "requirements, the plan of few shots that meets them all")
    q.add_argument("--scenario", default="full", help="the twin's plan to predict: the shots "
                   "of this scenario of rotvis simulate (default full; rotvis simulate --list)")
    q.add_argument("--seed", type=number(low=0, whole=True), default=0,
                   help="the scenario's seed (the intrinsics views' poses; default 0)")
    q.add_argument("--rig", help="the rig the plan is shot on (rig.yaml, as rotvis simulate "
                   "--rig takes; default: the built-in rig)")
    q.add_argument("--calib", help="the calibration so far (rotvis's file): its current "
                   "sections are not calibrated again but enter with their covariance")
    q.add_argument("--noise-from", metavar="CALIBRATION", help="predict with the noises "
                   "that this calibration's joint adjustment estimated, each camera's by "
                   "target and role, and the readings' (--calib's are taken without it)")
    q.add_argument("--noise-px", type=number(above=0), help="the corner noise, px per "
                   "coordinate, of the cameras the noises' calibration does not measure "
                   f"(default {TWIN_CORNER_NOISE_PX:g}: the twin's rendered corners)")
    q.add_argument("--reading-noise-deg", type=number(above=0), help="the turntable "
                   "readings' noise, deg (default: the noises' calibration's, else the rig's)")
    for kind in KINDS.values():
        q.add_argument(f"--{kind.option.replace('_', '-')}", type=number(above=0),
                       help=f"the one-sigma wanted of {kind.label}, {kind.unit} (of each)")
    q.add_argument("-o", "--output", metavar="PLAN.yaml", help="write the plan (its choices "
                   "and predicted one-sigmas) for rotvis simulate --plan")
    q.add_argument("--sequence", metavar="SEQUENCE.yaml", help="write the plan's turntable "
                   "shots (rig, register, sweeps, offset) as a sequence for rotvis acquire")
    q.add_argument("--hardware", metavar="HARDWARE.yaml", help="the sequence's turntable and "
                   "cameras (a hardware configuration, as the application saves it; default: "
                   "the simulated rig)")
    q.add_argument("--budget", action="append", default=[], metavar="FIGURE",
                   help="where this figure's variance comes from (a name the table prints; "
                   "repeatable)")
    q.add_argument("--json", action="store_true", help="print the result as JSON")
    q.add_argument("-q", "--quiet", action="store_true", help="no progress on standard error")
    q.set_defaults(run=_cmd_plan_chain)


def _cmd_plan_offset(args, progress) -> dict:
    import numpy as np

    from core.errors import InputError
    from core.formats.given import read_given_calibration
    from core.geometry.camera import CameraModel
    from core.geometry.targets import Target
    from core.planning.offset_sweep import face_on, plan_offset_sweep

    if args.calib:
        found = read_given_calibration(args.calib, args.camera).cameras.get(args.camera)
        if found is None:
            raise InputError(f"holds no intrinsics of camera {args.camera}", args.calib)
        camera = found.model
    else:
        width, height = separated_numbers(args.image_size, "x", 2, "--image-size", int)
        camera = CameraModel(np.array([[args.f, 0, (width - 1) / 2], [0, args.f,
                                                                       (height - 1) / 2],
                                       [0, 0, 1]]), np.zeros(5), (width, height))
    cols, rows = separated_numbers(args.board, "x", 2, "--board", int)
    board = Target.from_spec({"type": "chessboard", "grid": [cols, rows],
                              "spacing_mm": args.spacing_mm}, "--board")
    plan = plan_offset_sweep(camera, board, face_on(board, args.distance_mm), args.noise_px,
                             args.accuracy_mm, args.offset_mm, args.reading_noise_deg)
    if not plan.options:
        raise InputError(f"the board ({cols}x{rows} of {args.spacing_mm:g} mm at "
                         f"{args.distance_mm:g} mm) does not fit in the image")
    summary = [f"{'sweep':>14s} {'step':>6s} {'frames':>7s} {'distance std mm':>16s}"]
    for o in plan.options:
        mark = "  <- plan" if o == plan.chosen else ""
        summary.append(f"{-o.range_deg:+6.1f}..{o.range_deg:+5.1f} {o.step_deg:6.1f} "
                       f"{o.frames:7d} {o.distance_std_mm:16.4f}{mark}")
    if plan.chosen:
        c = plan.chosen
        summary.append(f"plan: turn from {-c.range_deg:g} to {c.range_deg:g} deg in steps of "
                       f"{c.step_deg:g} deg ({c.frames} frames): the distance to "
                       f"±{c.distance_std_mm:.4f} mm (one sigma), {args.accuracy_mm:g} wanted")
    else:
        best = min(plan.options, key=lambda o: o.distance_std_mm)
        summary.append(f"no sweep reaches ±{args.accuracy_mm:g} mm; the best, "
                       f"{-best.range_deg:g}..{best.range_deg:g} deg in {best.step_deg:g} deg "
                       f"steps, gives ±{best.distance_std_mm:.4f} mm: bring the board closer, "
                       "use a larger one or a longer lens")
    return {"options": [o.__dict__ for o in plan.options],
            "plan": plan.chosen.__dict__ if plan.chosen else None, "summary": summary}


def _cmd_plan_chain(args, progress) -> dict:
    from dataclasses import replace
    from pathlib import Path

    from core.calibration.document import Calibration, load_calibration
    from core.errors import InputError
    from core.files import check_writable
    from core.jobs import Progress
    from core.planning.noises import TWIN_CORNER_NOISE_PX, Noises
    from core.planning.requirements import KINDS
    from core.planning.scenario import choices_document, predict_scenario, save_plan
    from core.planning.search import MOST_STEPS, Unreachable, search
    from core.twin.rig import default_rig, load_rig
    from core.twin.scenarios import PlanChoices

    for written in (args.output, args.sequence):  # before any work (the rule of commands)
        if written:
            check_writable(Path(written).parent)
    rig = load_rig(args.rig) if args.rig else default_rig()
    so_far = load_calibration(args.calib) if args.calib else None
    noise = args.noise_px or TWIN_CORNER_NOISE_PX
    measured = load_calibration(args.noise_from) if args.noise_from else so_far
    noises = Noises.measured(measured or Calibration(), noise, rig.turntable.reading_noise_deg)
    if args.reading_noise_deg:
        noises = replace(noises, reading_deg=args.reading_noise_deg)
    requirements = {k: getattr(args, k) for k in KINDS if getattr(args, k) is not None}
    made = {}

    def predict_for(choices: PlanChoices):
        made["plan"] = predict_scenario(args.scenario, args.seed, rig, choices, noises, so_far)
        made["count"] = made.get("count", 0) + 1
        progress(Progress("predicting plans (of at most)", made["count"], MOST_STEPS + 2))
        return made["plan"].prediction

    try:
        if requirements:
            searched = search(predict_for, requirements)
            if made["plan"].choices != searched.choices:  # the largest, found last resort
                predict_for(searched.choices)
            plan, judgements, steps = made["plan"], searched.judgements, searched.steps
        else:
            predict_for(PlanChoices())
            plan, judgements, steps = made["plan"], [], []
    except KeyError as exc:
        raise InputError(f"--{exc.args[0].replace('_', '-')}: the {args.scenario} plan "
                         "measures none of these figures") from None
    except Unreachable as exc:
        j = exc.judgement
        raise InputError(
            f"--{j.kind.option.replace('_', '-')} {j.limit:g}: {j.kind.label} cannot reach "
            f"{j.limit:g} {j.kind.unit} with these targets, cameras and noises: the largest "
            f"plan gives {j.predicted:.4g} {j.kind.unit} (written at most "
            f"{j.written_at_most:.4g} 19 times in 20), and the largest share of "
            f"{j.worst}'s variance is {j.largest.part} ({100 * j.largest.fraction:.0f} %)"
        ) from None
    prediction, planned = plan.prediction, plan.planned
    roles = plan.frames_by_role()
    summary = [f"the twin's {args.scenario} scenario, seed {args.seed}: {len(planned.frames)} "
               "frames (" + ", ".join(f"{r} {n}" for r, n in roles.items()) + ")",
               (f"corner noise {noise:g} px" if not noises.by_group else
                f"corner noise as measured ({min(noises.by_group.values()):.3g} to "
                f"{max(noises.by_group.values()):.3g} px; {noise:g} px elsewhere)") +
               f", readings' noise {noises.reading_deg:g} deg", *plan.notes]
    if requirements:
        summary.append(f"plan: {_choices_line(plan.choices)}")
        summary += [f"  raised {knob.replace('_', ' ')} for the {part}" for knob, part in steps]
    summary.append(f"{'figure':<40s} {'one-sigma':>12s}")
    for name, sigma in prediction.sigmas.items():
        relative = f"  ({sigma.value / abs(sigma.figure) * 1e6:.0f} ppm)" \
            if sigma.figure else ""
        summary.append(f"{name:<40s} {sigma.value:10.4g} {sigma.unit}{relative}")
    summary += [f"{j.kind.label} to {j.limit:g} {j.kind.unit}: predicted {j.predicted:.4g} "
                f"{j.kind.unit}, written at most {j.written_at_most:.4g} {j.kind.unit} 19 "
                f"times in 20 (the worst, {j.worst}): met" for j in judgements]
    budgets = {}
    for name in args.budget:
        if name not in prediction.sigmas:
            raise InputError(f"--budget {name}: not a figure of the plan (the table's names)")
        sigma = prediction.sigmas[name]
        shares = prediction.budget(name)
        budgets[name] = [{"part": s.part, "variance": s.variance, "fraction": s.fraction}
                         for s in shares]
        summary.append(f"budget of {name} ({sigma.value:.4g} {sigma.unit}):")
        summary += [f"  {s.part:<28s} {100 * s.fraction:5.1f} %  "
                    f"{s.variance ** 0.5:.4g} {sigma.unit}" for s in shares if s.fraction >= 0.001]
    if args.sequence:
        from core.acquisition.hardware import hardware_from_document, simulated_hardware
        from core.acquisition.sequences import save_sequence
        from core.files import read_yaml
        from core.planning.scenario import BY_THE_OPERATOR, plan_sequence

        hardware = hardware_from_document(read_yaml(args.hardware), args.hardware) \
            if args.hardware else simulated_hardware()
        sequence, left = plan_sequence(plan, hardware, rig)
        save_sequence(args.sequence, sequence)
        summary.append(f"wrote {args.sequence}: {len(sequence.shots)} shots for rotvis acquire")
        summary += [f"  left to the operator: {n} {role} frames ({BY_THE_OPERATOR[role]})"
                    for role, n in left.items()]
    if args.output:
        save_plan(args.output, plan, requirements)
        summary.append(f"wrote {args.output} (rotvis simulate {args.scenario} --plan "
                       f"{args.output} shoots it on the simulated rig)")
    return {"scenario": args.scenario, "seed": args.seed, "frames": len(planned.frames),
            "frames_by_role": roles, "choices": choices_document(plan.choices),
            "corner_noise_px": {"elsewhere": noise, **noises.by_group},
            "reading_noise_deg": noises.reading_deg,
            "sigmas": {n: {"value": s.value, "unit": s.unit} for n, s in
                       prediction.sigmas.items()},
            "requirements": [{"option": j.kind.option, "limit": j.limit,
                              "predicted": j.predicted, "written_at_most": j.written_at_most,
                              "met": j.met, "worst": j.worst}
                             for j in judgements],
            "budgets": budgets, "summary": summary}


def _choices_line(choices) -> str:
    """A plan's choices in one line: "intrinsics views 8 (main 30), rig pan step 30°, ..."."""
    own = ", ".join(f"{camera} {views}" for camera, views in choices.views_by_camera)
    return (f"intrinsics views {choices.intrinsics_views}{f' ({own})' if own else ''}, "
            f"rig pan step {choices.rig_pan_step_deg:g}°, register places "
            f"{choices.register_places}, pan sweep step {choices.pan_sweep_step_deg:g}°, tilt "
            f"sweep step {choices.tilt_sweep_step_deg:g}°, offset sweep step "
            f"{choices.offset_sweep_step_deg:g}°, shots per position {choices.shots_per_position}")
