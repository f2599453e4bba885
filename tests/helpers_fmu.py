"""Shared helpers for the fmpy- and libcosimpy-driven tests of target/fmu/RingPack.fmu.

Everything here is plain Python: reading the checked-in model description, one process-wide
logger that records every message the FMU sends, creating and initialising fmpy slaves, and
driving them through the reference engine case (3600 rpm, p_cyl from
examples/reference_engine.py) with a step schedule given in crank degrees.
"""
from __future__ import annotations

import ctypes
import dataclasses
import math
import pathlib
import sys
import threading
from typing import Iterable, Sequence

import numpy as np
from lxml import etree

from fmpy import calloc, free
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import (
    FMU2Slave,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
)

REPO_ROOT = pathlib.Path(__file__).resolve().parent.parent
EXAMPLES_DIR = REPO_ROOT / "examples"
MODEL_DESCRIPTION_PATH = REPO_ROOT / "modelDescription" / "modelDescription.xml"
REFERENCE_CSV = REPO_ROOT / "tests" / "data" / "reference_cylinder_pressure.csv"
DEFAULT_FMU_PATH = REPO_ROOT / "target" / "fmu" / "RingPack.fmu"

if str(EXAMPLES_DIR) not in sys.path:
    sys.path.insert(0, str(EXAMPLES_DIR))
import reference_engine  # noqa: E402

FMI2_OK, FMI2_WARNING, FMI2_DISCARD, FMI2_ERROR, FMI2_FATAL = range(5)
FOUR_PI = 4.0 * math.pi
DEG_PER_CYCLE = 720.0
BAR = 1.0e5


# --------------------------------------------------------------------------------------
# Model description (the checked-in copy is the source of names, references and starts).

@dataclasses.dataclass(frozen=True)
class Variable:
    name: str
    vr: int
    causality: str
    variability: str
    initial: str | None
    unit: str | None
    start: float | None
    min: float | None
    max: float | None
    description: str


def _optional_float(text):
    return None if text is None else float(text)


def read_variables(xml_path: pathlib.Path | str = MODEL_DESCRIPTION_PATH) -> dict[str, Variable]:
    """All ScalarVariables of a modelDescription.xml by name, in document order."""
    root = etree.parse(str(xml_path)).getroot()
    variables = {}
    for element in root.find("ModelVariables").findall("ScalarVariable"):
        real = element.find("Real")
        assert real is not None, f"{element.get('name')} is not a Real variable"
        variable = Variable(
            name=element.get("name"),
            vr=int(element.get("valueReference")),
            causality=element.get("causality", "local"),
            variability=element.get("variability", "continuous"),
            initial=element.get("initial"),
            unit=real.get("unit"),
            start=_optional_float(real.get("start")),
            min=_optional_float(real.get("min")),
            max=_optional_float(real.get("max")),
            description=element.get("description", ""),
        )
        variables[variable.name] = variable
    return variables


VARIABLES = read_variables()
VR = {name: variable.vr for name, variable in VARIABLES.items()}
NAME_OF_VR = {variable.vr: name for name, variable in VARIABLES.items()}
OUTPUTS = [name for name, variable in VARIABLES.items() if variable.causality == "output"]
INPUTS = [name for name, variable in VARIABLES.items() if variable.causality == "input"]
PARAMETERS = [name for name, variable in VARIABLES.items() if variable.causality == "parameter"]
OUTPUT_VRS = [VR[name] for name in OUTPUTS]

OMEGA = VARIABLES["omega"].start            # 376.99 rad/s = 3600 rpm
STEP_1DEG = math.radians(1.0) / OMEGA       # 4.6296e-5 s


# --------------------------------------------------------------------------------------
# Logging: one callback struct for the whole process.
#
# fmpy's native logger proxy (fmpy.logging.addLoggerProxy) formats the FMU's variadic
# message and forwards it to ONE Python logger stored in a global of the proxy library, so
# the process has a single logger. It records the instance name with every message, and
# the tests give each instance a unique name.

@dataclasses.dataclass(frozen=True)
class LogRecord:
    instance: str
    status: int
    category: str
    message: str


class LogBook:
    def __init__(self):
        self._lock = threading.Lock()
        self._records: list[LogRecord] = []

    def add(self, record: LogRecord):
        with self._lock:
            self._records.append(record)

    def records(self, instance: str, category: str | None = None) -> list[LogRecord]:
        with self._lock:
            return [r for r in self._records
                    if r.instance == instance and (category is None or r.category == category)]

    def messages(self, instance: str, category: str | None = None) -> list[str]:
        return [r.message for r in self.records(instance, category)]

    def errors(self, instance: str) -> list[LogRecord]:
        return [r for r in self.records(instance) if r.status >= FMI2_ERROR]

    def clear(self, instance: str):
        with self._lock:
            self._records = [r for r in self._records if r.instance != instance]


LOG = LogBook()


def _decode(value) -> str:
    return "" if value is None else value.decode("utf-8", errors="replace")


def _record_message(environment, instance_name, status, category, message):
    LOG.add(LogRecord(_decode(instance_name), int(status), _decode(category), _decode(message)))


CALLBACKS = fmi2CallbackFunctions()
CALLBACKS.logger = fmi2CallbackLoggerTYPE(_record_message)
CALLBACKS.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
CALLBACKS.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
from fmpy.logging import addLoggerProxy  # noqa: E402

addLoggerProxy(ctypes.byref(CALLBACKS))


_instance_counter = 0
_counter_lock = threading.Lock()
_load_lock = threading.Lock()   # fmpy changes the process's working directory while loading


def unique_name(prefix: str) -> str:
    global _instance_counter
    with _counter_lock:
        _instance_counter += 1
        return f"{prefix}-{_instance_counter}"


# --------------------------------------------------------------------------------------
# Slaves.

@dataclasses.dataclass(frozen=True)
class FmuFiles:
    """An extracted FMU: what FMU2Slave needs."""
    path: pathlib.Path
    unzipdir: str
    guid: str
    model_identifier: str


def load_slave(fmu: FmuFiles, name: str | None = None) -> FMU2Slave:
    """Load the binary for a new slave (not yet instantiated)."""
    name = name or unique_name("rp")
    with _load_lock:
        return FMU2Slave(guid=fmu.guid, unzipDirectory=fmu.unzipdir,
                         modelIdentifier=fmu.model_identifier, instanceName=name)


def new_slave(fmu: FmuFiles, name: str | None = None, logging_on: bool = False) -> FMU2Slave:
    """A freshly instantiated slave (state Instantiated) that logs into LOG."""
    slave = load_slave(fmu, name)
    slave.instantiate(visible=False, callbacks=CALLBACKS, loggingOn=logging_on)
    return slave


def initialize(slave: FMU2Slave, parameters: dict[str, float] | None = None, start_time: float = 0.0):
    """setupExperiment, enterInitializationMode, parameters, exitInitializationMode."""
    slave.setupExperiment(startTime=start_time)
    slave.enterInitializationMode()
    if parameters:
        slave.setReal([VR[name] for name in parameters], [float(v) for v in parameters.values()])
    slave.exitInitializationMode()


def initialized_slave(fmu: FmuFiles, name: str | None = None, logging_on: bool = False,
                      parameters: dict[str, float] | None = None) -> FMU2Slave:
    slave = new_slave(fmu, name, logging_on)
    initialize(slave, parameters)
    return slave


def dispose(slave: FMU2Slave):
    try:
        slave.terminate()
    except FMICallException:
        pass
    slave.freeInstance()


def call_status(function, *args) -> int:
    """Call an fmpy wrapper and return the FMI status (fmpy raises for Discard and worse)."""
    try:
        function(*args)
    except FMICallException as error:
        return error.status
    return FMI2_OK


# --------------------------------------------------------------------------------------
# Driving the reference case.

class Schedule:
    """Communication points of a run: step sizes given in crank degrees at constant omega.

    Node k is at crank angle angle_deg[k] (unwrapped, from theta_start) and time t[k];
    t[k + 1] = t[k] + h[k] exactly as the FMU accumulates its time. The cylinder pressure
    at the nodes comes from reference_engine.cylinder_pressure; with `derivatives` the
    input is the piecewise-linear interpolation between the nodes (set through
    fmi2SetRealInputDerivatives), otherwise a zero-order hold.
    """

    def __init__(self, steps_deg: Sequence[float], omega: float = OMEGA, start_deg: float = 0.0,
                 derivatives: bool = True, pressure_scale: float = 1.0):
        steps_deg = np.asarray(steps_deg, dtype=float)
        self.steps_deg = steps_deg
        self.omega = omega
        self.derivatives = derivatives
        self.h = [math.radians(step) / omega for step in steps_deg]
        t = [0.0]
        for h in self.h:
            t.append(t[-1] + h)
        self.t = t
        self.angle_deg = start_deg + np.concatenate(([0.0], np.cumsum(steps_deg)))
        self.p = [float(v) for v in pressure_scale * reference_engine.cylinder_pressure(self.angle_deg)]
        self.rate = [(self.p[k + 1] - self.p[k]) / self.h[k] for k in range(len(self.h))]

    def __len__(self):
        return len(self.h)

    @classmethod
    def fixed(cls, cycles: float, step_deg: float = 1.0, **kwargs) -> "Schedule":
        count = int(round(cycles * DEG_PER_CYCLE / step_deg))
        return cls([step_deg] * count, **kwargs)


def advance(slave: FMU2Slave, schedule: Schedule, start: int, stop: int,
            record: Sequence[int] = OUTPUT_VRS) -> np.ndarray:
    """Steps start..stop-1 of the schedule; the recorded outputs after each step."""
    vr_p = [VR["p_cyl"]]
    rows = []
    for k in range(start, stop):
        slave.setReal(vr_p, [schedule.p[k]])
        if schedule.derivatives:
            slave.setRealInputDerivatives(vr_p, [1], [schedule.rate[k]])
        slave.doStep(schedule.t[k], schedule.h[k])
        rows.append(slave.getReal(record))
    return np.array(rows, dtype=float).reshape(len(rows), len(record))


@dataclasses.dataclass
class Run:
    """A recorded run: outputs at node 0 (after initialization) and after every step."""
    schedule: Schedule
    names: list[str]
    initial: np.ndarray       # shape (n_outputs,)
    values: np.ndarray        # shape (n_steps, n_outputs)

    def __getitem__(self, name: str) -> np.ndarray:
        """Output `name` at nodes 1..n (after each step)."""
        return self.values[:, self.names.index(name)]

    def at_start(self, name: str) -> float:
        return float(self.initial[self.names.index(name)])

    @property
    def angle_deg(self) -> np.ndarray:
        """Unwrapped crank angle of nodes 1..n."""
        return self.schedule.angle_deg[1:]

    @property
    def completed_cycles(self) -> int:
        return int((self.angle_deg[-1] + 1e-6) // DEG_PER_CYCLE)

    def per_cycle(self, name: str = "blowby.per_cycle") -> np.ndarray:
        """Value of a per-cycle output for cycles 1..completed (index 0 = cycle 1), read
        in the middle of the following cycle (or at the end of the run for the last)."""
        values = []
        series = self[name]
        for cycle in range(1, self.completed_cycles + 1):
            index = int(np.searchsorted(self.angle_deg, cycle * DEG_PER_CYCLE + 360.0))
            values.append(series[min(index, len(series) - 1)])
        return np.array(values)

    def cycle_peaks(self, name: str) -> np.ndarray:
        """Maximum of output `name` over each completed cycle (index 0 = cycle 1)."""
        series = self[name]
        peaks = []
        for cycle in range(1, self.completed_cycles + 1):
            mask = (self.angle_deg > (cycle - 1) * DEG_PER_CYCLE) & (self.angle_deg <= cycle * DEG_PER_CYCLE + 1e-9)
            peaks.append(series[mask].max())
        return np.array(peaks)


def simulate(fmu: FmuFiles, schedule: Schedule, parameters: dict[str, float] | None = None,
             name: str | None = None, logging_on: bool = False) -> Run:
    """A complete run of `schedule` in a new instance (freed afterwards)."""
    slave = initialized_slave(fmu, name, logging_on, parameters)
    try:
        initial = np.array(slave.getReal(OUTPUT_VRS))
        values = advance(slave, schedule, 0, len(schedule))
    finally:
        dispose(slave)
    return Run(schedule, list(OUTPUTS), initial, values)


def rows_equal(a: np.ndarray, b: np.ndarray) -> bool:
    """Bit-for-bit equality of two recorded output arrays (NaN never expected)."""
    return a.shape == b.shape and bool(np.array_equal(a, b))


def first_difference(a: np.ndarray, b: np.ndarray, names: Iterable[str] = OUTPUTS) -> str:
    """Human-readable location of the first difference between two recordings."""
    names = list(names)
    if a.shape != b.shape:
        return f"shapes differ: {a.shape} vs {b.shape}"
    rows, cols = np.nonzero(a != b)
    if rows.size == 0:
        return "identical"
    row, col = rows[0], cols[0]
    return (f"first difference after step {row} in {names[col]}: {a[row, col]!r} vs {b[row, col]!r} "
            f"({rows.size} differing values)")
