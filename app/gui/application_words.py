"""Core's sentences that name the command line (an option such as --calib, a step as
`rotvis batch --steps` calls it, a command), as the application says them: what to do
in its own windows instead (which wizard, which box). The command line keeps core's
words; `app.gui.i18n.translated` takes these in their place, in every language.

Each key is a template of core's (`core.messages.say`) and its value the application's
template, with no placeholder that the key lacks."""

from __future__ import annotations

from app.gui.qt import QtCore

APPLICATION_WORDS = {
    "the calibration has no turntable axes (no turntable section): run the axes step "
    "first": QtCore.QT_TRANSLATE_NOOP(
        "Application", "the calibration has no turntable axes: take them first with the "
        "wizard Auxiliary cameras and axes"),
    "{section}: stale since {since} ({because}); run the {step} step again, or give "
    "--allow-stale to use what is stale anyway": QtCore.QT_TRANSLATE_NOOP(
        "Application", "{section}: stale since {since} ({because}); take it again with "
        "its wizard"),
    "the {format} format holds the whole rig: it takes no camera (--camera is for "
    "{formats})": QtCore.QT_TRANSLATE_NOOP(
        "Application", "the {format} format holds the whole rig: it takes no camera"),
    "camera {camera}: its intrinsics are for {expected} px images, its images here are "
    "{size} px: intrinsics of another camera or resolution? (calibrate it on these "
    "images, or give its own with --calib)": QtCore.QT_TRANSLATE_NOOP(
        "Application", "camera {camera}: its intrinsics are for {expected} px images, its "
        "images here are {size} px: intrinsics of another camera or resolution? (calibrate "
        "it on these images with the wizard Camera intrinsics)"),
    "{name} is outside the set's folder{more}: rotvis reads only the set's own files "
    "(--allow-outside to read them anyway)": QtCore.QT_TRANSLATE_NOOP(
        "Application", "{name} is outside the set's folder{more}: rotvis reads only the "
        "set's own files (copy them into the set's folder)"),
    "camera {camera} has no pose in {reference}: give rig shots or an earlier "
    "calibration (--calib)": QtCore.QT_TRANSLATE_NOOP(
        "Application", "camera {camera} has no pose in {reference}: take the rig shots "
        "with the wizard Auxiliary cameras and axes"),
    "{count} file(s) outside the set's folder were read, as allowed (--allow-outside): "
    "{files}": QtCore.QT_TRANSLATE_NOOP(
        "Application", "{count} file(s) outside the set's folder were read: {files}"),
    "no intrinsics for camera {camera}: the earlier calibration has those of {cameras} "
    "only; give intrinsics frames of it, or an earlier calibration that has it (--calib)":
    QtCore.QT_TRANSLATE_NOOP(
        "Application", "no intrinsics for camera {camera}: calibration.yaml has those of "
        "{cameras} only; calibrate {camera} first with the wizard Camera intrinsics"),
    "no intrinsics for camera {camera}: give intrinsics frames or an earlier calibration "
    "(--calib)": QtCore.QT_TRANSLATE_NOOP(
        "Application", "no intrinsics for camera {camera}: calibrate it first with the "
        "wizard Camera intrinsics"),
    "the calibration has no turntable axes (a turntable section, or the offset step's pan "
    "axis): run the axes step first or give --calib": QtCore.QT_TRANSLATE_NOOP(
        "Application", "the calibration has no turntable axes: take them first with the "
        "wizard Auxiliary cameras and axes"),
    "the sweep covers only {low:g} to {high:g} deg: the distance is uncertain to "
    "±{std_mm:.2f} mm; {wider_low:g} to {wider_high:g} deg in steps of {step:g} would "
    "give ±{better_mm:.3f} mm if the board stays in view (rotvis plan offset)":
    QtCore.QT_TRANSLATE_NOOP(
        "Application", "the sweep covers only {low:g} to {high:g} deg: the distance is "
        "uncertain to ±{std_mm:.2f} mm; {wider_low:g} to {wider_high:g} deg in steps of "
        "{step:g} would give ±{better_mm:.3f} mm if the board stays in view (the offset "
        "wizard's planner)"),
    "camera {camera}: Kalibr's radtan distortion has no {coefficient} (it is {value:.6g} "
    "here): radtan holds k1, k2, p1, p2 only; calibrate the camera's intrinsics with "
    "--model radtan (k3 held at 0) for a file Kalibr takes": QtCore.QT_TRANSLATE_NOOP(
        "Application", "camera {camera}: Kalibr's radtan distortion has no {coefficient} (it "
        "is {value:.6g} here): for a file Kalibr takes, calibrate this camera again in the "
        "Camera intrinsics wizard with the distortion model without k3, then export"),
}
