"""Typed errors that say what went wrong and where, so every front end can explain them.

`InputError` and its subclasses are the user's to fix (bad file, bad argument,
too little data): the command line turns them into one line and exit status 2.
`DeviceError` is the hardware's (a port, a controller, a camera): one line and exit
status 1; `WorkerLost`, a worker process gone, likewise. Anything else is a defect or
an environment failure (exit status 1, with the trace).
"""

from core.messages import say


class RotvisError(Exception):
    """Base of every error rotvis raises on purpose."""


class InputError(RotvisError):
    """Bad input: a file, an entry in it, or an argument. `where` names the place."""

    def __init__(self, message: str, where: str | None = None):
        self.message = message
        self.where = where
        super().__init__(f"{where}: {message}" if where else message)


class SchemaError(InputError):
    """A YAML file of another program, of a future schema version, or not YAML at all."""


class TargetNotFound(InputError):
    """The target was not detected in enough images to go on."""


class DegenerateGeometry(InputError):
    """The data cannot determine what is asked: too few views, all views alike, and so on."""


class DeviceError(RotvisError):
    """A device failed: it cannot be opened, does not answer, answers garbage, reports an
    error or an alarm, or went away. `device` names it (driver and port); `said` is the
    controller's own words, when it gave any; `sentence` is the message with them."""

    def __init__(self, device: str, message: str, said: str | None = None):
        self.device = device
        self.message = message
        self.said = said
        self.sentence = (say("{message} (it said: {said})", message=message, said=said)
                         if said else message)
        super().__init__(f"{device}: {self.sentence}")


class WorkerLost(RotvisError):
    """A worker process of a pool (`core.workers`) ended before its task was done."""


class Cancelled(RotvisError):
    """A long job was cancelled by its caller between two steps."""


class Stopped(Cancelled):
    """The operator stopped every axis: the move under way ended where the axes halted,
    and no axis of `device` moves again until motion is allowed again."""

    def __init__(self, device: str, axis: str | None = None):
        self.device, self.axis = device, axis
        moved = f"axis {axis}" if axis else "the axes"
        super().__init__(f"{device}: {moved} stopped by the operator")


class StaleInput(InputError):
    """A step was given a section that no longer holds (its inputs changed after it was
    computed): `label` names the section, `because` and `since` say why and since when,
    `step` is the step that computes it again."""

    def __init__(self, label: str, because: str, since: str, step: str):
        self.label, self.because, self.since, self.step = label, because, since, step
        super().__init__(say("{section}: stale since {since} ({because}); run the {step} "
                             "step again, or give --allow-stale to use what is stale anyway",
                             section=label, since=since, because=because, step=step))
