"""Drives an exported FMU through FMPy's low-level classes, FMI 3.0 or 2.0 behind one interface,
with the FMU's log messages collected (tests only)."""

from __future__ import annotations

import ctypes
from pathlib import Path

from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Slave, defaultCallbacks, fmi2CallbackFunctions, fmi2CallbackLoggerTYPE
from fmpy.fmi3 import FMU3Slave

__all__ = ["Driver", "FMICallException"]


class Driver:
    """One FMU instance; ``messages`` holds (status, text) of every log call."""

    def __init__(self, path: Path, unzip_directory: str | None = None, name: str = "instance") -> None:
        self.description = read_model_description(str(path))
        self.version = 3 if self.description.fmiVersion.startswith("3") else 2
        self.references = {v.name: v.valueReference for v in self.description.modelVariables}
        self.directory = unzip_directory or extract(str(path))
        self.messages: list[tuple[int, str]] = []
        kwargs = dict(guid=self.description.guid, unzipDirectory=self.directory,
                      modelIdentifier=self.description.coSimulation.modelIdentifier, instanceName=name)
        if self.version == 3:
            self.fmu = FMU3Slave(**kwargs)
            self.fmu.instantiate(logMessage=self._log3)
        else:
            self.fmu = FMU2Slave(**kwargs)
            self.callbacks = fmi2CallbackFunctions()
            self.callbacks.logger = fmi2CallbackLoggerTYPE(self._log2)
            self.callbacks.allocateMemory = defaultCallbacks.allocateMemory
            self.callbacks.freeMemory = defaultCallbacks.freeMemory
            from fmpy.logging import addLoggerProxy

            addLoggerProxy(ctypes.byref(self.callbacks))
            self.fmu.instantiate(callbacks=self.callbacks)

    def _log3(self, environment, status, category, message) -> None:
        self.messages.append((status, message.decode()))

    def _log2(self, environment, instance, status, category, message) -> None:
        self.messages.append((status, message.decode()))

    def initialize(self, parameters: dict[str, float] | None = None, start_time: float = 0.0) -> None:
        if self.version == 3:
            self.fmu.enterInitializationMode(startTime=start_time)
        else:
            self.fmu.setupExperiment(startTime=start_time)
            self.fmu.enterInitializationMode()
        for name, value in (parameters or {}).items():
            self.set(name, value)
        self.fmu.exitInitializationMode()

    def set(self, name: str, value: float) -> None:
        setter = self.fmu.setFloat64 if self.version == 3 else self.fmu.setReal
        setter([self.references[name]], [value])

    def get(self, *names: str) -> list[float]:
        getter = self.fmu.getFloat64 if self.version == 3 else self.fmu.getReal
        return list(getter([self.references[n] for n in names]))

    def diverged(self) -> bool:
        return bool(self.fmu.getBoolean([self.references["diverged"]])[0])

    def step(self, time: float, step: float) -> None:
        self.fmu.doStep(currentCommunicationPoint=time, communicationStepSize=step)

    def get_state(self):
        return self.fmu.getFMUState() if self.version == 3 else self.fmu.getFMUstate()

    def set_state(self, state) -> None:
        (self.fmu.setFMUState if self.version == 3 else self.fmu.setFMUstate)(state)

    def serialize(self, state) -> bytes:
        return bytes(self.fmu.serializeFMUState(state) if self.version == 3 else self.fmu.serializeFMUstate(state))

    def deserialize(self, data: bytes):
        return self.fmu.deserializeFMUState(data) if self.version == 3 else self.fmu.deSerializeFMUstate(data)

    def errors(self) -> list[str]:
        return [text for status, text in self.messages if status >= 3]

    def close(self) -> None:
        self.fmu.terminate()
        self.fmu.freeInstance()
