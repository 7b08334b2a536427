"""msgs/codegen/generate_cpp.py refuses a DBC whose scaling cannot be generated or checked:
a reversed range, a scale of 0, a bound or offset that is not finite (1e400), a float
bound beyond a 32-bit float; one line naming the DBC, the frame and the signal, exit 1,
never a traceback. The shipped DBC passes."""
import importlib.util
from pathlib import Path

import pytest

MSGS = Path(__file__).resolve().parent.parent
DBC = MSGS / "pixelrig.dbc"

_spec = importlib.util.spec_from_file_location("generate_cpp", MSGS / "codegen" / "generate_cpp.py")
generate_cpp = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(generate_cpp)

PARTICIPANT = ' SG_ participant : 32|4@1+ (1,0) [1|2] "" Plant'
ARGUMENT = ' SG_ value : 32|32@1- (1,0) [-3.4E+038|3.4E+038] "" Fsw'


def generate(tmp_path, old, new):
    text = DBC.read_text()
    assert old in text
    dbc = tmp_path / "edited.dbc"
    dbc.write_text(text.replace(old, new))
    return generate_cpp.main(["generate_cpp.py", str(dbc), str(tmp_path / "out")]), dbc


@pytest.mark.parametrize("old,new,what", [
    (PARTICIPANT, PARTICIPANT.replace("[1|2]", "[2|1]"), "StepAck.participant: range [2|1] is reversed"),
    (PARTICIPANT, PARTICIPANT.replace("(1,0)", "(0,0)"), "StepAck.participant: scale 0 must be finite and not 0"),
    (PARTICIPANT, PARTICIPANT.replace("[1|2]", "[1|1e400]"), "StepAck.participant: maximum inf must be finite"),
    (PARTICIPANT, PARTICIPANT.replace("[1|2]", "[-1e400|2]"), "StepAck.participant: minimum -inf must be finite"),
    (PARTICIPANT, PARTICIPANT.replace("(1,0)", "(1,1e400)"), "StepAck.participant: offset inf must be finite"),
    (ARGUMENT, ARGUMENT.replace("[-3.4E+038|3.4E+038]", "[3.4E+038|-3.4E+038]"), "TcArgument.value: range"),
    (ARGUMENT, ARGUMENT.replace("[-3.4E+038|3.4E+038]", "[-1e300|1e300]"),
     "TcArgument.value: range bound -1e+300 does not fit a 32-bit float"),
    (' SG_ along_track_n_s : 0|16@1+ (0.0001,0) [0|6.5534]', ' SG_ along_track_n_s : 0|16@1+ (0.0001,0) [0|6.5535]',
     "HkDups.along_track_n_s: range bound 6.5535 N.s decodes from raw 65535 as 6.5535000000000005, outside"),
], ids=["reversed", "scale-0", "max-1e400", "min-1e400", "offset-1e400", "float-reversed", "float-beyond-float32",
        "bound-off-by-an-ulp"])
def test_unusable_scaling_is_refused_naming_frame_and_signal(tmp_path, capsys, old, new, what):
    rc, dbc = generate(tmp_path, old, new)
    err = capsys.readouterr().err
    assert rc == 1, err
    assert err.startswith(f"{dbc}: {what}"), err
    assert len(err.strip().splitlines()) == 1, err
    assert not (tmp_path / "out").exists()


def test_the_shipped_dbc_generates(tmp_path, capsys):
    assert generate_cpp.main(["generate_cpp.py", str(DBC), str(tmp_path / "out")]) == 0, capsys.readouterr().err
    assert sorted(p.name for p in (tmp_path / "out").iterdir()) == [
        "pixelrig_catalog.hpp", "pixelrig_messages.cpp", "pixelrig_messages.hpp"]
