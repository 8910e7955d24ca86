"""The host side: one FMU instance driven through fmpy (FMI 2.0 ``FMU2Slave`` or 3.0
``FMU3Slave``), by name.

A small facade for the co-simulation master (:mod:`twin.fmu.cosim`), the build-time checks
and the benchmark: values are set and read by variable name (typed by the model
description), log messages are collected in ``messages``, and :meth:`Slave.close` frees the
instance and its unzipped directory. Value references are resolved once, so a step in a loop
costs only the fmpy calls. (The pythonfmu backend and its slave scripts are gone: every FMU
twin builds is native C; this is fmpy's side of the interface.)
"""

from __future__ import annotations

import shutil
import weakref
from ctypes import byref

from fmpy import extract, read_model_description

from ..errors import FmuError

_LEVELS = ["OK", "WARNING", "DISCARD", "ERROR", "FATAL", "PENDING"]
_BY_NAME: weakref.WeakValueDictionary = weakref.WeakValueDictionary()
"""Live FMI 2.0 instances by name: fmpy's native logger proxy keeps one Python logger per
process (the last registered), so a message is routed by the instance name it carries."""


_DEFAULT_CALLBACKS = None


def reset_fmpy_logger() -> None:
    """Point fmpy's process-wide FMI 2.0 logger back at its default printer.

    fmpy's native logger proxy keeps one Python logger per process: the last one
    registered (``simulate_fmu(logger=...)`` or :class:`Slave`). Once that callback is
    freed, any later FMI 2.0 instance using fmpy's default callbacks calls freed
    memory when its FMU logs (a segfault). Call this after such a run ends: it
    registers fmpy's printer through callbacks that live as long as the process.
    """
    global _DEFAULT_CALLBACKS
    from fmpy import calloc, free
    from fmpy.fmi2 import (
        fmi2CallbackAllocateMemoryTYPE,
        fmi2CallbackFreeMemoryTYPE,
        fmi2CallbackFunctions,
        fmi2CallbackLoggerTYPE,
        printLogMessage,
    )
    from fmpy.logging import addLoggerProxy

    if _DEFAULT_CALLBACKS is None:
        callbacks = fmi2CallbackFunctions()
        callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        _DEFAULT_CALLBACKS = (callbacks, fmi2CallbackLoggerTYPE(printLogMessage))
    callbacks, printer = _DEFAULT_CALLBACKS
    callbacks.logger = printer  # the proxy replaced it with itself last time
    addLoggerProxy(byref(callbacks))


class Slave:
    """An instantiated co-simulation FMU.

    Attributes:
        name: Instance name.
        version: 2 or 3.
        variables: Model variables by name (fmpy ``ScalarVariable``).
        messages: ``(level, text)`` of every message the FMU logged.
    """

    def __init__(self, path, name: str):
        self.name = name
        self.messages: list[tuple[str, str]] = []
        md = read_model_description(str(path))
        if md.coSimulation is None:
            raise FmuError(f"{path}: not a co-simulation FMU")
        self.version = int(md.fmiVersion[0])
        self.variables = {v.name: v for v in md.modelVariables}
        self.model_name = md.modelName
        self._unzip = extract(str(path))
        kwargs = {"guid": md.guid, "unzipDirectory": self._unzip,
                  "modelIdentifier": md.coSimulation.modelIdentifier, "instanceName": name}
        if self.version == 2:
            from fmpy import calloc, free
            from fmpy.fmi2 import (
                FMU2Slave,
                fmi2CallbackAllocateMemoryTYPE,
                fmi2CallbackFreeMemoryTYPE,
                fmi2CallbackFunctions,
                fmi2CallbackLoggerTYPE,
            )
            from fmpy.logging import addLoggerProxy

            self.fmu = FMU2Slave(**kwargs)
            callbacks = fmi2CallbackFunctions()
            callbacks.logger = fmi2CallbackLoggerTYPE(self._log2)
            callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
            callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
            addLoggerProxy(byref(callbacks))
            self._callbacks = callbacks  # keep the ctypes callbacks alive
            _BY_NAME[name] = self
            self.fmu.instantiate(callbacks=callbacks, loggingOn=True)
            self._real = (self.fmu.getReal, self.fmu.setReal)
            self._int = (self.fmu.getInteger, self.fmu.setInteger)
        else:
            from fmpy.fmi3 import FMU3Slave

            self.fmu = FMU3Slave(**kwargs)
            self.fmu.instantiate(loggingOn=True, logMessage=self._log3)
            self._real = (self.fmu.getFloat64, self.fmu.setFloat64)
            self._int = (self.fmu.getInt32, self.fmu.setInt32)
        self._bool = (self.fmu.getBoolean, self.fmu.setBoolean)
        self._fatal = False

    # --- logging callbacks (ctypes) -------------------------------------------
    def _log2(self, env, instance, status, category, message):
        name = instance.decode("utf-8", "replace") if instance else self.name
        target = _BY_NAME.get(name, self)
        target.messages.append((_LEVELS[status], message.decode("utf-8", "replace")))

    def _log3(self, env, status, category, message):
        self.messages.append((_LEVELS[status], message.decode("utf-8", "replace")))

    # --- values ---------------------------------------------------------------
    def refs(self, names) -> list[int]:
        """Value references of ``names``; an unknown name is an error listing the known ones."""
        unknown = [n for n in names if n not in self.variables]
        if unknown:
            raise FmuError(f"{self.name}: no variable {', '.join(unknown)} "
                           f"(known: {', '.join(self.variables)})")
        return [self.variables[n].valueReference for n in names]

    def _kind(self, name: str):
        self.refs([name])  # an unknown name is an error naming the known ones
        t = self.variables[name].type
        if t in ("Real", "Float64"):
            return self._real
        if t in ("Integer", "Int32"):
            return self._int
        if t == "Boolean":
            return self._bool
        raise FmuError(f"{self.name}: variable {name} has the unsupported type {t}")

    def set(self, values: dict) -> None:
        """Set variables by name (parameters, inputs), each with its own type."""
        for name, value in values.items():
            setter = self._kind(name)[1]
            vr = self.refs([name])
            if setter is self._int[1]:
                setter(vr, [int(value)])
            elif setter is self._bool[1]:
                setter(vr, [bool(value)])
            else:
                setter(vr, [float(value)])

    def getter(self, names):
        """A function returning the current values of ``names`` (all of one type), as a list."""
        names = list(names)
        if not names:
            return list
        get = self._kind(names[0])[0]
        if any(self._kind(n)[0] is not get for n in names):
            raise FmuError(f"{self.name}: getter() needs variables of one type")
        vrs = self.refs(names)
        return lambda: get(vrs)

    def setter(self, names):
        """A function setting the real variables ``names`` from a sequence of floats."""
        vrs = self.refs(names)
        set_ = self._real[1]
        return lambda values: set_(vrs, list(values))

    def outputs(self, type_: str | None = None) -> list[str]:
        """Names of the outputs (optionally of one type: ``"real"``, ``"integer"``,
        ``"boolean"``)."""
        groups = {"real": ("Real", "Float64"), "integer": ("Integer", "Int32"),
                  "boolean": ("Boolean",)}
        return [n for n, v in self.variables.items() if v.causality == "output"
                and (type_ is None or v.type in groups[type_])]

    # --- life cycle -------------------------------------------------------------
    def enter_initialization(self, start_time: float, stop_time: float) -> None:
        if self.version == 2:
            self.fmu.setupExperiment(startTime=start_time, stopTime=stop_time)
            self.fmu.enterInitializationMode()
        else:
            self.fmu.enterInitializationMode(startTime=start_time, stopTime=stop_time)

    def exit_initialization(self) -> None:
        self.fmu.exitInitializationMode()

    def do_step(self, t: float, h: float) -> None:
        """Advance from t by h [s]; a failed call is an FmuError with the FMU's last message."""
        from fmpy.fmi1 import FMICallException

        try:
            self.fmu.doStep(t, h)
        except FMICallException as exc:
            self._fatal = exc.status == 4
            last = self.messages[-1][1] if self.messages else "no message"
            raise FmuError(f"{self.name}: doStep at t = {t:g} s failed ({exc}): {last}") from exc

    def close(self) -> None:
        """Terminate (unless a call failed fatally) and free the instance; remove its files."""
        from fmpy.fmi1 import FMICallException

        try:
            if not self._fatal:
                self.fmu.terminate()
        except FMICallException as exc:  # a failed FMU may refuse; freeing it is still right
            self.messages.append(("ERROR", f"terminate failed: {exc}"))
        finally:
            self.fmu.freeInstance()
            if self.version == 2:
                reset_fmpy_logger()  # this instance's logger callback goes away with it
            shutil.rmtree(self._unzip, ignore_errors=True)
