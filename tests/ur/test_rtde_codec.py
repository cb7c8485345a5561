"""The RTDE codec against byte sequences built by hand from the protocol description."""

from __future__ import annotations

import struct

import pytest

from ahead.ur.rtde import codec
from ahead.ur.rtde.codec import (
    VARIABLES,
    ControllerVersion,
    DataPackage,
    Decoder,
    Pause,
    PauseReply,
    ProtocolVersionReply,
    Recipe,
    RequestControllerVersion,
    RequestProtocolVersion,
    RTDEError,
    SetupInputs,
    SetupInputsReply,
    SetupOutputs,
    SetupOutputsReply,
    Start,
    StartReply,
    TextMessage,
)


def pkg(kind: str, body: bytes = b"") -> bytes:
    return struct.pack(">HB", 3 + len(body), ord(kind)) + body


# -- client requests ---------------------------------------------------------------------------------

CLIENT_CASES = [
    (RequestProtocolVersion(2), pkg("V", struct.pack(">H", 2))),
    (RequestControllerVersion(), pkg("v")),
    (
        SetupOutputs(("timestamp", "actual_q"), 500.0),
        pkg("O", struct.pack(">d", 500.0) + b"timestamp,actual_q"),
    ),
    (
        SetupInputs(("input_int_register_24", "speed_slider_mask")),
        pkg("I", b"input_int_register_24,speed_slider_mask"),
    ),
    (Start(), pkg("S")),
    (Pause(), pkg("P")),
    (DataPackage(3, b"\x00\x00\x00\x07"), pkg("U", b"\x03\x00\x00\x00\x07")),
]


@pytest.mark.parametrize(("package", "wire"), CLIENT_CASES, ids=lambda x: type(x).__name__)
def test_client_packages_encode_and_decode(package: object, wire: bytes) -> None:
    assert package.encode() == wire  # type: ignore[attr-defined]
    assert Decoder("client").decode(wire) == [package]


def test_setup_outputs_v1_has_no_frequency() -> None:
    wire = pkg("O", b"timestamp,actual_q")
    assert SetupOutputs(("timestamp", "actual_q"), None).encode() == wire
    assert Decoder("client", 1).decode(wire) == [SetupOutputs(("timestamp", "actual_q"), None)]


def test_trailing_comma_from_ur_rtde_is_ignored() -> None:
    wire = pkg("I", b"input_int_register_23,input_double_register_18,")
    names = ("input_int_register_23", "input_double_register_18")
    assert Decoder("client").decode(wire) == [SetupInputs(names)]


# -- controller replies ------------------------------------------------------------------------------

CONTROLLER_CASES = [
    (ProtocolVersionReply(True), pkg("V", b"\x01")),
    (ProtocolVersionReply(False), pkg("V", b"\x00")),
    (ControllerVersion(5, 15, 0, 0), pkg("v", struct.pack(">IIII", 5, 15, 0, 0))),
    (SetupOutputsReply(1, ("DOUBLE", "VECTOR6D")), pkg("O", b"\x01DOUBLE,VECTOR6D")),
    (SetupInputsReply(2, ("INT32", "IN_USE")), pkg("I", b"\x02INT32,IN_USE")),
    (StartReply(True), pkg("S", b"\x01")),
    (PauseReply(True), pkg("P", b"\x01")),
    (TextMessage("hi", "RTDE", 2), pkg("M", b"\x02hi\x04RTDE\x02")),
]


@pytest.mark.parametrize(("package", "wire"), CONTROLLER_CASES, ids=lambda x: type(x).__name__)
def test_controller_packages_encode_and_decode(package: object, wire: bytes) -> None:
    assert package.encode() == wire  # type: ignore[attr-defined]
    assert Decoder("controller").decode(wire) == [package]


def test_setup_outputs_reply_v1_has_no_recipe_id() -> None:
    wire = pkg("O", b"DOUBLE,NOT_FOUND")
    assert SetupOutputsReply(None, ("DOUBLE", "NOT_FOUND")).encode() == wire
    assert Decoder("controller", 1).decode(wire) == [SetupOutputsReply(None, ("DOUBLE", "NOT_FOUND"))]


# -- every type encoding -----------------------------------------------------------------------------

TYPE_CASES = [
    ("DOUBLE", 1.25, struct.pack(">d", 1.25)),
    ("UINT32", 4_000_000_000, struct.pack(">I", 4_000_000_000)),
    ("INT32", -7, struct.pack(">i", -7)),
    ("UINT64", 2**63 + 5, struct.pack(">Q", 2**63 + 5)),
    ("UINT8", 200, b"\xc8"),
    ("BOOL", True, b"\x01"),
    ("VECTOR3D", (1.0, -2.0, 3.5), struct.pack(">3d", 1.0, -2.0, 3.5)),
    ("VECTOR6D", (0.1, 0.2, 0.3, 0.4, 0.5, 0.6), struct.pack(">6d", 0.1, 0.2, 0.3, 0.4, 0.5, 0.6)),
    ("VECTOR6INT32", (-1, 2, -3, 4, -5, 6), struct.pack(">6i", -1, 2, -3, 4, -5, 6)),
    ("VECTOR6UINT32", (1, 2, 3, 4, 5, 2**32 - 1), struct.pack(">6I", 1, 2, 3, 4, 5, 2**32 - 1)),
]


@pytest.mark.parametrize(("type_name", "value", "wire"), TYPE_CASES, ids=[c[0] for c in TYPE_CASES])
def test_type_encodings(type_name: str, value: object, wire: bytes) -> None:
    recipe = Recipe(4, ("x",), (type_name,))
    assert recipe.size == len(wire) == codec.type_size(type_name)
    assert recipe.pack({"x": value}) == wire  # type: ignore[dict-item]
    assert recipe.unpack(wire) == {"x": value}


def test_recipe_packs_in_recipe_order() -> None:
    recipe = Recipe(1, ("timestamp", "robot_mode", "actual_q"), ("DOUBLE", "INT32", "VECTOR6D"))
    q = (0.0, -1.57, 1.57, 0.0, 1.57, 0.0)
    data = recipe.pack({"actual_q": q, "timestamp": 2.5, "robot_mode": 7})
    assert data == struct.pack(">di6d", 2.5, 7, *q)
    assert DataPackage(1, data).encode() == pkg("U", b"\x01" + data)
    assert codec.encode_data(recipe, {"actual_q": q, "timestamp": 2.5, "robot_mode": 7}) == pkg(
        "U", b"\1" + data
    )
    assert recipe.unpack(data) == {"timestamp": 2.5, "robot_mode": 7, "actual_q": q}


def test_variable_table_has_the_expected_types() -> None:
    assert VARIABLES["timestamp"] == "DOUBLE"
    assert VARIABLES["actual_q"] == "VECTOR6D"
    assert VARIABLES["joint_mode"] == "VECTOR6INT32"
    assert VARIABLES["robot_mode"] == VARIABLES["safety_mode"] == "INT32"
    assert VARIABLES["runtime_state"] == VARIABLES["robot_status_bits"] == "UINT32"
    assert VARIABLES["actual_digital_input_bits"] == "UINT64"
    assert VARIABLES["actual_tool_accelerometer"] == VARIABLES["elbow_position"] == "VECTOR3D"
    assert VARIABLES["input_int_register_47"] == "INT32"
    assert VARIABLES["output_double_register_0"] == "DOUBLE"
    assert VARIABLES["input_bit_register_64"] == VARIABLES["output_bit_register_127"] == "BOOL"
    assert VARIABLES["standard_digital_output_mask"] == "UINT8"
    assert VARIABLES["speed_slider_mask"] == "UINT32"
    assert all(t in codec.TYPE_FORMATS for t in VARIABLES.values())
    assert "input_double_register_24" in codec.INPUTS and "input_double_register_24" in codec.OUTPUTS
    assert "actual_q" not in codec.INPUTS


# -- streams -----------------------------------------------------------------------------------------


def _stream() -> tuple[bytes, list[object]]:
    recipe = Recipe(1, ("timestamp", "actual_q"), ("DOUBLE", "VECTOR6D"))
    packages: list[object] = [
        ProtocolVersionReply(True),
        ControllerVersion(5, 15, 0, 0),
        SetupOutputsReply(1, ("DOUBLE", "VECTOR6D")),
        StartReply(True),
        DataPackage(1, recipe.pack({"timestamp": 1.0, "actual_q": (1.0,) * 6})),
        TextMessage("watch out", "RTDE", 2),
        DataPackage(1, recipe.pack({"timestamp": 1.002, "actual_q": (2.0,) * 6})),
    ]
    return b"".join(p.encode() for p in packages), packages  # type: ignore[attr-defined]


def test_decoder_handles_a_split_at_every_offset() -> None:
    wire, packages = _stream()
    for cut in range(len(wire) + 1):
        decoder = Decoder("controller")
        got = decoder.decode(wire[:cut]) + decoder.decode(wire[cut:])
        assert got == packages, cut
        assert decoder.pending == 0


def test_decoder_handles_one_byte_at_a_time() -> None:
    wire, packages = _stream()
    decoder = Decoder("controller")
    got = []
    for i in range(len(wire)):
        got += decoder.decode(wire[i : i + 1])
    assert got == packages


# -- errors ------------------------------------------------------------------------------------------


def test_unknown_package_type_is_named() -> None:
    with pytest.raises(RTDEError, match=r"unknown package type 88 \('X'\)"):
        Decoder("controller").decode(pkg("X", b"\x00"))


def test_a_bad_package_is_dropped_and_the_stream_goes_on() -> None:
    decoder = Decoder("controller")
    decoder.feed(pkg("X") + StartReply(True).encode())
    with pytest.raises(RTDEError):
        list(decoder)
    assert list(decoder) == [StartReply(True)]


def test_truncated_package_is_named() -> None:
    with pytest.raises(RTDEError, match=r"truncated v package .*needs 16 body bytes, has 8"):
        Decoder("controller").decode(pkg("v", struct.pack(">II", 5, 15)))
    with pytest.raises(RTDEError, match="truncated O package"):
        Decoder("client").decode(pkg("O", b"\x00\x01"))


def test_size_mismatch_is_named() -> None:
    with pytest.raises(RTDEError, match=r"size mismatch in V package .*body is 2 bytes, expected 1"):
        Decoder("controller").decode(pkg("V", b"\x01\x01"))
    recipe = Recipe(1, ("actual_q",), ("VECTOR6D",))
    with pytest.raises(RTDEError, match="recipe 1 carries 48 bytes of data, the package has 40"):
        recipe.unpack(b"\x00" * 40)


def test_header_smaller_than_itself_is_refused() -> None:
    with pytest.raises(RTDEError, match="size 2 is smaller than the 3-byte header"):
        Decoder("client").decode(b"\x00\x02U")


def test_recipe_errors_name_the_variable() -> None:
    recipe = Recipe(1, ("actual_q", "robot_mode"), ("VECTOR6D", "INT32"))
    with pytest.raises(RTDEError, match="actual_q is VECTOR6D: give 6 numbers"):
        recipe.pack({"actual_q": (1.0, 2.0), "robot_mode": 7})
    with pytest.raises(RTDEError, match="no value for 'robot_mode'"):
        recipe.pack({"actual_q": (0.0,) * 6})
    with pytest.raises(RTDEError, match="values do not fit"):
        Recipe(1, ("x",), ("UINT8",)).pack({"x": 300})
    with pytest.raises(RTDEError, match="input_double_register_24 is IN_USE"):
        Recipe(2, ("input_double_register_24",), ("IN_USE",)).pack({"input_double_register_24": 1.0})
    with pytest.raises(RTDEError, match="unknown RTDE type 'FLOAT'"):
        codec.type_size("FLOAT")
    with pytest.raises(RTDEError, match="2 names but 1 types"):
        Recipe(1, ("a", "b"), ("DOUBLE",))


def test_names_with_commas_are_refused() -> None:
    with pytest.raises(RTDEError, match="bad variable name"):
        SetupInputs(("a,b",)).encode()
