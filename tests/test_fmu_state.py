"""FMU state, reset and independence of instances. Everything here runs the same
floating-point operations as the reference run, so results must agree bit for bit
(compared with ==, never approximately)."""
import ctypes
import json
import pathlib
import struct
import subprocess
import sys
import threading
import zlib

import numpy as np
import pytest

from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import fmi2LastSuccessfulTime

import helpers_fmu as h
from helpers_fmu import VR, FMI2_ERROR, FMI2_FATAL, FMI2_OK, LOG

SNAPSHOT_STEP = 1500      # mid cycle 3 (1500 deg)
CONTINUE_STEPS = 1500     # to 3000 deg, across cycle boundaries 4 and 5 (incl. IVC)


def assert_identical(actual, expected):
    assert h.rows_equal(actual, expected), h.first_difference(actual, expected)


@pytest.fixture(scope="module")
def schedule(reference_run):
    return reference_run.schedule


def expected_after(reference_run, start, stop):
    return reference_run.values[start:stop]


# --------------------------------------------------------------------------------------
# fmi2GetFMUstate / fmi2SetFMUstate

def test_state_round_trip_is_bit_identical(fmu, reference_run, schedule):
    slave = h.initialized_slave(fmu)
    try:
        before = h.advance(slave, schedule, 0, SNAPSHOT_STEP)
        assert_identical(before, expected_after(reference_run, 0, SNAPSHOT_STEP))
        state = slave.getFMUstate()
        stop = SNAPSHOT_STEP + CONTINUE_STEPS
        first = h.advance(slave, schedule, SNAPSHOT_STEP, stop)
        # Taking the state changed nothing: the continuation equals the uninterrupted run.
        assert_identical(first, expected_after(reference_run, SNAPSHOT_STEP, stop))
        slave.setFMUstate(state)
        assert slave.getReal(h.OUTPUT_VRS) == list(before[-1])
        second = h.advance(slave, schedule, SNAPSHOT_STEP, stop)
        assert_identical(second, first)
        # Restore again, a third time: still the same (the state object is not consumed).
        slave.setFMUstate(state)
        third = h.advance(slave, schedule, SNAPSHOT_STEP, SNAPSHOT_STEP + 50)
        assert_identical(third, first[:50])
        slave.freeFMUstate(state)
    finally:
        h.dispose(slave)


def test_state_restores_inputs_and_time(fmu, reference_run, schedule):
    """After restoring, the inputs, the crank angle and the last successful time are those
    of the saved state, even if other inputs were set in between."""
    from fmpy.fmi2 import fmi2LastSuccessfulTime

    slave = h.initialized_slave(fmu)
    try:
        h.advance(slave, schedule, 0, 200)
        state = slave.getFMUstate()
        inputs = slave.getReal([VR[name] for name in h.INPUTS])
        time = slave.getRealStatus(fmi2LastSuccessfulTime)
        assert time == schedule.t[200]
        slave.setReal([VR["p_cyl"], VR["omega"], VR["T_liner"]], [2.0e6, 300.0, 500.0])
        h.advance(slave, schedule, 200, 260)
        slave.setFMUstate(state)
        assert slave.getReal([VR[name] for name in h.INPUTS]) == inputs
        assert slave.getRealStatus(fmi2LastSuccessfulTime) == time
        # Stepping from the restored time is accepted, from the abandoned time it is not.
        assert h.call_status(slave.doStep, schedule.t[260], schedule.h[260]) == FMI2_ERROR
        after = h.advance(slave, schedule, 200, 400)
        assert_identical(after, expected_after(reference_run, 200, 400))
        slave.freeFMUstate(state)
    finally:
        h.dispose(slave)


def test_state_taken_in_one_instance_restores_another(fmu, reference_run, schedule):
    """An fmi2FMUstate of instance A set into instance B (same FMU, same process)."""
    a = h.initialized_slave(fmu)
    b = h.initialized_slave(fmu)
    try:
        h.advance(a, schedule, 0, SNAPSHOT_STEP)
        state = a.getFMUstate()
        b.setFMUstate(state)
        continued = h.advance(b, schedule, SNAPSHOT_STEP, SNAPSHOT_STEP + 300)
        assert_identical(continued, expected_after(reference_run, SNAPSHOT_STEP, SNAPSHOT_STEP + 300))
        a.freeFMUstate(state)
    finally:
        h.dispose(a)
        h.dispose(b)


def test_get_state_overwrites_an_existing_state(fmu, reference_run, schedule):
    """fmi2GetFMUstate with a non-NULL state reuses it (FMI 2.0, 2.1.8)."""
    slave = h.initialized_slave(fmu)
    try:
        h.advance(slave, schedule, 0, 100)
        state = slave.getFMUstate()
        h.advance(slave, schedule, 100, 300)
        slave.fmi2GetFMUstate(slave.component, ctypes.byref(state))
        h.advance(slave, schedule, 300, 350)
        slave.setFMUstate(state)
        again = h.advance(slave, schedule, 300, 400)
        assert_identical(again, expected_after(reference_run, 300, 400))
        slave.freeFMUstate(state)
        assert not state, "fmi2FreeFMUstate sets the state to NULL"
    finally:
        h.dispose(slave)


# --------------------------------------------------------------------------------------
# Serialization

@pytest.fixture(scope="module")
def serialized_snapshot(fmu, schedule):
    slave = h.initialized_slave(fmu)
    try:
        h.advance(slave, schedule, 0, SNAPSHOT_STEP)
        state = slave.getFMUstate()
        blob = slave.serializeFMUstate(state)
        blob_again = slave.serializeFMUstate(state)
        slave.freeFMUstate(state)
    finally:
        h.dispose(slave)
    return blob, blob_again


def test_serialized_state_is_a_stable_byte_string(serialized_snapshot):
    blob, blob_again = serialized_snapshot
    assert isinstance(blob, bytes) and len(blob) > 100
    assert blob == blob_again


def test_serialized_state_continues_bit_identically_in_a_fresh_instance(fmu, reference_run, schedule,
                                                                         serialized_snapshot):
    blob, _ = serialized_snapshot
    fresh = h.new_slave(fmu)   # only instantiated: no setup, no initialization
    try:
        state = fresh.deSerializeFMUstate(blob)
        fresh.setFMUstate(state)
        # Serializing the restored state gives back the same bytes.
        assert fresh.serializeFMUstate(state) == blob
        stop = SNAPSHOT_STEP + CONTINUE_STEPS
        continued = h.advance(fresh, schedule, SNAPSHOT_STEP, stop)
        assert_identical(continued, expected_after(reference_run, SNAPSHOT_STEP, stop))
        fresh.freeFMUstate(state)
    finally:
        h.dispose(fresh)


CHILD = r"""
import json, sys
sys.path.insert(0, sys.argv[1])
import numpy as np
import helpers_fmu as h
args = json.loads(sys.argv[2])
fmu = h.FmuFiles(h.pathlib.Path(args["fmu"]), args["unzipdir"], args["guid"], args["model_identifier"])
schedule = h.Schedule.fixed(10)
slave = h.new_slave(fmu, "child")
with open(args["blob"], "rb") as f:
    blob = f.read()
state = slave.deSerializeFMUstate(blob)
slave.setFMUstate(state)
values = h.advance(slave, schedule, args["start"], args["stop"])
h.dispose(slave)
print(json.dumps([v.hex() for v in values.ravel().tolist()]))
"""


def test_serialized_state_works_in_another_process(fmu, reference_run, serialized_snapshot, tmp_path):
    """The blob is pointer-free: written to a file and read by a new Python process."""
    blob, _ = serialized_snapshot
    path = tmp_path / "state.bin"
    path.write_bytes(blob)
    stop = SNAPSHOT_STEP + 200
    arguments = {"fmu": str(fmu.path), "unzipdir": str(fmu.unzipdir), "guid": fmu.guid,
                 "model_identifier": fmu.model_identifier, "blob": str(path),
                 "start": SNAPSHOT_STEP, "stop": stop}
    result = subprocess.run([sys.executable, "-c", CHILD, str(pathlib.Path(__file__).parent), json.dumps(arguments)],
                            capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    values = np.array([float.fromhex(v) for v in json.loads(result.stdout.strip().splitlines()[-1])])
    values = values.reshape(stop - SNAPSHOT_STEP, len(h.OUTPUT_VRS))
    assert_identical(values, expected_after(reference_run, SNAPSHOT_STEP, stop))


def test_serialized_state_carries_its_parameters(fmu):
    """A state taken with non-default parameters, restored into a fresh instance with the
    defaults, continues as the original (the parameters are part of the state)."""
    parameters = {"ring2.end_gap": 5.0e-4, "land2.volume": 5.0e-7}
    schedule = h.Schedule.fixed(1.2)
    original = h.initialized_slave(fmu, parameters=parameters)
    fresh = h.new_slave(fmu)
    try:
        h.advance(original, schedule, 0, 400)
        state = original.getFMUstate()
        blob = original.serializeFMUstate(state)
        original.freeFMUstate(state)
        expected = h.advance(original, schedule, 400, len(schedule))
        restored = fresh.deSerializeFMUstate(blob)
        fresh.setFMUstate(restored)
        fresh.freeFMUstate(restored)
        names = list(parameters)
        assert fresh.getReal([VR[name] for name in names]) == list(parameters.values())
        continued = h.advance(fresh, schedule, 400, len(schedule))
        assert_identical(continued, expected)
    finally:
        h.dispose(original)
        h.dispose(fresh)


HEADER = 20   # magic (8), format version, payload length, CRC-32 of the payload (4 each)


def _with_checksum(blob):
    """The blob with its header's CRC-32 recomputed (zlib's CRC-32 is the FMU's), so that an
    altered payload gets past the checksum to the checks behind it."""
    changed = bytearray(blob)
    changed[16:20] = zlib.crc32(bytes(changed[HEADER:])).to_bytes(4, "little")
    return bytes(changed)


def _other_guid(blob, guid):
    """The blob with one character of the GUID it records changed, checksum repaired."""
    position = blob.find(guid.encode())
    assert position >= 0, "the serialized state records the GUID of its model description"
    changed = bytearray(blob)
    changed[position + 1] ^= 1
    return _with_checksum(bytes(changed))


@pytest.mark.parametrize("corruption", ["garbage", "truncated", "trailing byte", "empty", "other GUID"])
def test_corrupt_serialized_state_is_refused(fmu, serialized_snapshot, corruption):
    blob, _ = serialized_snapshot
    bad = {"garbage": b"not a RingPack state at all" * 10, "truncated": blob[: len(blob) // 2],
           "trailing byte": blob + b"\0", "empty": b"", "other GUID": _other_guid(blob, fmu.guid)}[corruption]
    name = h.unique_name("corrupt")
    slave = h.initialized_slave(fmu, name)
    try:
        LOG.clear(name)
        assert h.call_status(slave.deSerializeFMUstate, bad) == FMI2_ERROR
        assert len(LOG.errors(name)) == 1
        # The instance itself is untouched and still steps.
        slave.doStep(0.0, h.STEP_1DEG)
    finally:
        h.dispose(slave)


def _refused_and_the_instance_goes_on(fmu, reference_run, schedule, bad, expected):
    """`bad` is refused by fmi2DeSerializeFMUstate (fmpy raises for fmi2Error) with one
    error message containing `expected`; the instance it was given to continues the
    reference run bit for bit."""
    name = h.unique_name("corrupt")
    slave = h.initialized_slave(fmu, name)
    try:
        h.advance(slave, schedule, 0, 100)
        LOG.clear(name)
        assert h.call_status(slave.deSerializeFMUstate, bad) == FMI2_ERROR
        errors = LOG.errors(name)
        assert len(errors) == 1 and expected in errors[0].message, [e.message for e in errors]
        assert_identical(h.advance(slave, schedule, 100, 160), expected_after(reference_run, 100, 160))
    finally:
        h.dispose(slave)


def test_a_changed_payload_byte_is_refused_by_the_checksum(fmu, reference_run, schedule, serialized_snapshot):
    blob, _ = serialized_snapshot
    changed = bytearray(blob)
    changed[HEADER + 200] ^= 0x04
    _refused_and_the_instance_goes_on(fmu, reference_run, schedule, bytes(changed), "checksum")


def test_a_state_of_another_guid_is_refused_behind_a_valid_checksum(fmu, reference_run, schedule,
                                                                   serialized_snapshot):
    blob, _ = serialized_snapshot
    _refused_and_the_instance_goes_on(fmu, reference_run, schedule, _other_guid(blob, fmu.guid),
                                      "different model description")


@pytest.mark.parametrize("version", [4, 5])
def test_a_state_of_a_previous_format_version_is_refused(fmu, reference_run, schedule, serialized_snapshot,
                                                         version):
    """5 lacked the rings' traverse counters (ring{i}.flutter), 4 was the hand-written layout."""
    blob, _ = serialized_snapshot
    old = blob[:8] + version.to_bytes(4, "little") + blob[12:]
    _refused_and_the_instance_goes_on(fmu, reference_run, schedule, old, f"version {version}")


@pytest.mark.parametrize("length", [0, 7, 12, HEADER, HEADER + 1, "half", "all but one"])
def test_a_truncated_state_is_refused(fmu, reference_run, schedule, serialized_snapshot, length):
    blob, _ = serialized_snapshot
    cut = {"half": len(blob) // 2, "all but one": len(blob) - 1}.get(length, length)
    expected = "bad magic" if cut < 8 else "truncated"
    _refused_and_the_instance_goes_on(fmu, reference_run, schedule, blob[:cut], expected)


# The mode follows the GUID in the payload: its length (one byte, 38) and its 38 bytes.
MODE_OFFSET = HEADER + 1 + 38
MODES = {"Instantiated": 0, "InitializationMode": 1, "StepComplete": 2, "Fatal": 6}


@pytest.mark.parametrize("mode, expected", [("Instantiated", "before any simulation"),
                                            ("InitializationMode", "initialization mode"),
                                            ("Fatal", "fatal")])
def test_a_state_with_its_mode_word_altered_is_refused(fmu, reference_run, schedule, serialized_snapshot,
                                                        mode, expected):
    """It was accepted, and the next fmi2DoStep was fmi2Fatal."""
    blob, _ = serialized_snapshot
    assert blob[MODE_OFFSET] == MODES["StepComplete"], "the snapshot was taken stepping"
    changed = bytearray(blob)
    changed[MODE_OFFSET] = MODES[mode]
    _refused_and_the_instance_goes_on(fmu, reference_run, schedule, _with_checksum(bytes(changed)), expected)


def test_nan_over_payload_words_is_refused_or_runs_with_finite_outputs(fmu, serialized_snapshot):
    """NaN written over 8-byte words of the payload (checksum repaired), at two alignments:
    each state is refused, or restores and steps with every output finite. One instance
    takes them all and still steps at the end."""
    blob, _ = serialized_snapshot
    nan = struct.pack("<d", float("nan"))
    name = h.unique_name("nan")
    slave = h.new_slave(fmu, name)
    accepted = refused = 0
    try:
        for alignment in (0, 3):
            for at in range(HEADER + alignment, len(blob) - 8, 8 * 5):
                bad = _with_checksum(blob[:at] + nan + blob[at + 8:])
                try:
                    state = slave.deSerializeFMUstate(bad)
                except FMICallException as error:
                    assert error.status == FMI2_ERROR
                    refused += 1
                    continue
                accepted += 1
                slave.setFMUstate(state)
                slave.freeFMUstate(state)
                time = slave.getRealStatus(fmi2LastSuccessfulTime)
                if h.call_status(slave.doStep, time, h.STEP_1DEG) == FMI2_OK:
                    values = slave.getReal(list(VR.values()))
                    assert np.all(np.isfinite(values)), at
        assert refused > 0 and refused + accepted > 100
        assert not [r for r in LOG.records(name) if r.status >= FMI2_FATAL]
        state = slave.deSerializeFMUstate(blob)
        slave.setFMUstate(state)
        slave.freeFMUstate(state)
        slave.doStep(slave.getRealStatus(fmi2LastSuccessfulTime), h.STEP_1DEG)
    finally:
        h.dispose(slave)


# --------------------------------------------------------------------------------------
# fmi2Reset

def test_reset_reruns_identically(fmu, reference_run, schedule):
    slave = h.initialized_slave(fmu)
    try:
        first = h.advance(slave, schedule, 0, 1500)
        slave.reset()
        h.initialize(slave)
        second = h.advance(slave, schedule, 0, 1500)
        assert_identical(first, second)
        assert_identical(second, expected_after(reference_run, 0, 1500))
    finally:
        h.dispose(slave)


def test_reset_returns_parameters_and_inputs_to_start_values(fmu):
    slave = h.initialized_slave(fmu, parameters={"ring1.end_gap": 4.0e-4, "theta_start": 1.0})
    try:
        slave.setReal([VR["p_cyl"], VR["omega"]], [3.0e6, 200.0])
        slave.doStep(0.0, 1e-4)
        slave.reset()
        slave.setupExperiment(startTime=0.0)
        slave.enterInitializationMode()
        names = h.INPUTS + h.PARAMETERS + ["theta", "blowby.mass", "land2.p"]
        values = dict(zip(names, slave.getReal([VR[name] for name in names])))
        assert values["ring1.end_gap"] == h.VARIABLES["ring1.end_gap"].start
        assert values["theta_start"] == 0.0 and values["theta"] == 0.0
        assert values["p_cyl"] == h.VARIABLES["p_cyl"].start
        assert values["omega"] == h.VARIABLES["omega"].start
        assert values["blowby.mass"] == 0.0
        assert values["land2.p"] == h.VARIABLES["p_crankcase"].start
        for name in h.INPUTS + h.PARAMETERS:
            assert values[name] == h.VARIABLES[name].start, name
    finally:
        h.dispose(slave)


def test_reset_with_changed_parameters_reruns_identically(fmu):
    parameters = {"ring2.end_gap": 5.0e-4, "theta_start": 0.0}
    schedule = h.Schedule.fixed(1.5)
    slave = h.initialized_slave(fmu, parameters=parameters)
    try:
        first = h.advance(slave, schedule, 0, len(schedule))
        slave.terminate()          # reset from Terminated, as a master does between runs
        slave.reset()
        h.initialize(slave, parameters)
        second = h.advance(slave, schedule, 0, len(schedule))
        assert_identical(first, second)
    finally:
        h.dispose(slave)


# --------------------------------------------------------------------------------------
# Independent instances

def test_two_interleaved_instances_match_a_single_run(fmu, reference_run, schedule):
    """A and B run in lockstep in one process; B runs a different (scaled) input so that any
    shared state would show up in A."""
    scaled = h.Schedule.fixed(3, pressure_scale=0.7)
    alone = h.simulate(fmu, scaled).values
    a = h.initialized_slave(fmu)
    b = h.initialized_slave(fmu)
    c = h.initialized_slave(fmu)
    try:
        rows_a, rows_b, rows_c = [], [], []
        for k in range(len(scaled)):
            rows_a.append(h.advance(a, schedule, k, k + 1)[0])
            rows_b.append(h.advance(b, scaled, k, k + 1)[0])
            rows_c.append(h.advance(c, schedule, k, k + 1)[0])
        assert_identical(np.array(rows_a), expected_after(reference_run, 0, len(scaled)))
        assert_identical(np.array(rows_c), np.array(rows_a))
        assert_identical(np.array(rows_b), alone)
        assert not h.rows_equal(np.array(rows_b), np.array(rows_a))
    finally:
        for slave in (a, b, c):
            h.dispose(slave)


def test_two_threads_match_single_runs(fmu, reference_run):
    """Two threads, each with its own FMU2Slave from the same extracted directory, run at the
    same time (ctypes releases the GIL inside the FMU); one runs the reference input, the
    other a scaled input. Each result equals its single-threaded run."""
    cycles = 3
    schedules = {"reference": h.Schedule.fixed(cycles), "scaled": h.Schedule.fixed(cycles, pressure_scale=1.2)}
    expected = {"reference": reference_run.values[: len(schedules["reference"])],
                "scaled": h.simulate(fmu, schedules["scaled"]).values}
    results, errors = {}, {}
    barrier = threading.Barrier(len(schedules))

    def work(key):
        try:
            slave = h.load_slave(fmu, h.unique_name(f"thread-{key}"))
            barrier.wait(timeout=30)
            slave.instantiate(visible=False, callbacks=h.CALLBACKS, loggingOn=False)
            h.initialize(slave)
            results[key] = h.advance(slave, schedules[key], 0, len(schedules[key]))
            h.dispose(slave)
        except BaseException as error:  # reported in the main thread
            errors[key] = error

    threads = [threading.Thread(target=work, args=(key,)) for key in schedules]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join(timeout=120)
    assert not any(thread.is_alive() for thread in threads)
    assert errors == {}
    for key in schedules:
        assert_identical(results[key], expected[key])


def test_freeing_one_instance_leaves_the_other_running(fmu, reference_run, schedule):
    a = h.initialized_slave(fmu)
    b = h.initialized_slave(fmu)
    try:
        h.advance(a, schedule, 0, 100)
        h.advance(b, schedule, 0, 100)
        h.dispose(b)
        b = None
        rest = h.advance(a, schedule, 100, 400)
        assert_identical(rest, expected_after(reference_run, 100, 400))
    finally:
        h.dispose(a)
        if b is not None:
            h.dispose(b)
