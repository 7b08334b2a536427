"""verify_target's comparison and bus-log split, on frames made here: it must name the first
frame that differs in a decision, and must not be fooled by timing signals or identity."""
from pixelrig_msgs import codec

import pytest

from pixelrig_campaign import verify_target as vt


def frame(name, **values):
    msg = codec.message(name)
    full = {s.name: (s.minimum or 0) for s in msg.signals}
    full.update(values)
    return msg.frame_id, codec.encode(name, full)


def replay(*frames):
    r = vt.Replay()
    r.frames = [(step, fid, data) for step, (fid, data) in frames]
    return r


def test_identical_outputs_agree_whatever_the_cycle_times():
    host = replay((1, frame("VatCommand", quadrant_face1=2, sequence=1)),
                  (1, frame("StepAck", step=1, participant=1, cycle_time_us=40)),
                  (10, frame("HkCycle", cycle_median_us=35, cycle_max_us=80, cycles=10)))
    target = replay((1, frame("VatCommand", quadrant_face1=2, sequence=1)),
                    (1, frame("StepAck", step=1, participant=1, cycle_time_us=900, overrun=1)),
                    (10, frame("HkCycle", cycle_median_us=700, cycle_max_us=4000, overruns=3, cycles=10)))
    c = vt.compare(host, target)
    assert c.identical and c.frames == 3


def test_a_different_decision_is_named_with_its_step_frame_and_signal():
    host = replay((1, frame("StepAck", step=1, participant=1)),
                  (2, frame("VatCommand", quadrant_face1=2, sequence=1)))
    target = replay((1, frame("StepAck", step=1, participant=1)),
                    (2, frame("VatCommand", quadrant_face1=3, sequence=1)))
    c = vt.compare(host, target)
    assert not c.identical
    assert "frame 2 (step 2, t = 0.2 s)" in c.first_difference
    assert "VatCommand.quadrant_face1" in c.first_difference and "host 2" in c.first_difference


def test_a_different_step_in_an_ack_or_another_frame_is_a_difference():
    c = vt.compare(replay((1, frame("StepAck", step=1, participant=1))),
                   replay((1, frame("StepAck", step=2, participant=1))))
    assert not c.identical and "StepAck.step" in c.first_difference
    c = vt.compare(replay((1, frame("HkMode", mode=1))), replay((1, frame("HkCounters", unknown_id=1))))
    assert not c.identical and "host sent HkMode, target sent HkCounters" in c.first_difference


def test_build_identity_is_left_out_and_a_missing_frame_is_not():
    host = replay((1, frame("BuildInfo", build_id_prefix=0x123456)), (1, frame("HkMode", mode=1)))
    target = replay((1, frame("BuildInfo", build_id_prefix=0xABCDEF)), (1, frame("HkMode", mode=1)))
    assert vt.compare(host, target).identical
    c = vt.compare(host, replay((1, frame("HkMode", mode=1)), (2, frame("HkMode", mode=1))))
    assert not c.identical and "host sent 1 comparable frames, target 2" in c.first_difference


def test_the_bus_log_splits_into_fsw_input_and_output(tmp_path):
    lines = []
    for fid, data in (frame("GyroRates", counter=1), frame("StepTick", step=1),
                      frame("StepAck", step=1, participant=2),       # the cage's ack: neither
                      frame("VatCommand", sequence=1), frame("StepAck", step=1, participant=1)):
        lines.append(f"(1700000000.{len(lines):06d}) vcan0 {fid:03X}#{data.hex().upper()}")
    lines.append("(1700000000.000009) vcan0 7F0#DEAD")                # garbage: fsw's input too
    lines.append("(1700000000.000010) vcan0 20000040#0000000000000000")  # a bus-off, as candump logs it
    log = tmp_path / "bus.log"
    log.write_text("\n".join(lines) + "\n")
    rec = vt.read_bus_log(log)
    names = [codec.message(f).name if f != 0x7F0 else "garbage" for f, _, error in rec.inputs if not error]
    assert names == ["GyroRates", "StepTick", "garbage"]
    # The error frame is fsw's input too, with its class (CAN_ERR_BUSOFF), not a data frame.
    assert [(f, error) for f, _, error in rec.inputs][-1] == (0x40, True)
    # qemu-user cannot receive it: both replays go without, and say how many were left out.
    kept = rec.without_error_frames()
    assert kept.error_frames_left_out == 1 and [f for f, _, _ in kept.inputs] == [f for f, _, e in rec.inputs if not e]
    assert [codec.message(f).name for f, _ in rec.recorded_output] == ["VatCommand", "StepAck"]


def test_an_overrun_is_the_machine_not_a_decision_but_other_faults_and_events_are():
    overrun = vt.event_ids({"CycleOverrun"}).pop()
    host = replay((10, frame("Event", event_id=2, sequence=2, argument=65537)),
                  (10, frame("HkMode", mode=1, faults=0)),
                  (20, frame("Event", event_id=3, sequence=3)))
    target = replay((10, frame("Event", event_id=2, sequence=2, argument=65537)),
                    (10, frame("Event", event_id=overrun, severity=2, sequence=3, argument=1)),
                    (10, frame("HkMode", mode=1, faults=4)),
                    (20, frame("Event", event_id=3, sequence=4)))
    assert vt.compare(host, target).identical
    sensor_fault = replay((10, frame("Event", event_id=2, sequence=2, argument=65537)),
                          (10, frame("HkMode", mode=1, faults=5)), (20, frame("Event", event_id=3, sequence=3)))
    c = vt.compare(host, sensor_fault)
    assert not c.identical and "HkMode.faults" in c.first_difference
    other_event = replay((10, frame("Event", event_id=2, sequence=2, argument=65537)),
                         (10, frame("HkMode", mode=1, faults=0)), (20, frame("Event", event_id=4, sequence=3)))
    c = vt.compare(host, other_event)
    assert not c.identical and "Event.event_id" in c.first_difference


def test_a_line_that_is_not_a_frame_line_is_named(tmp_path):
    log = tmp_path / "bus.log"
    log.write_text("(1700000000.000001) vcan0 123#11\n(1700000000.000002) vcan0 12Z#11\n")
    with pytest.raises(vt.RigError, match=r"bus.log line 2: malformed bus log line"):
        vt.read_bus_log(log)
