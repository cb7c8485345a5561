"""The RTDE wire format, I/O-free: package header, package bodies both ways, recipes, variable types.

Every package is ``uint16 size`` (header included) ``uint8 type`` then a body, all big-endian. The same
type byte means a request from the client and a reply from the controller, so decoding needs to know
who sent the bytes (:class:`Decoder` takes ``sender``). Protocol version 2 is what every e-series
controller speaks; version 1 differs only in setup outputs (no frequency in the request, no recipe id
in the reply). A stream from a socket may split a package anywhere: :class:`Decoder` buffers.
"""

from __future__ import annotations

import struct
from collections.abc import Iterable, Iterator, Mapping, Sequence
from dataclasses import dataclass
from enum import IntEnum
from functools import cached_property
from typing import ClassVar, Literal, TypeAlias

from ahead.errors import RobotError

HEADER = struct.Struct(">HB")
HEADER_SIZE = HEADER.size
MAX_PACKAGE_SIZE = 0xFFFF
PROTOCOL_VERSION = 2
NOT_FOUND = "NOT_FOUND"
IN_USE = "IN_USE"

Value: TypeAlias = float | int | bool | tuple[float, ...] | tuple[int, ...]
Sender = Literal["client", "controller"]


class RTDEError(RobotError):
    """An RTDE package is malformed, a controller refused a request, or the connection failed."""


class PackageType(IntEnum):
    REQUEST_PROTOCOL_VERSION = ord("V")
    GET_URCONTROL_VERSION = ord("v")
    TEXT_MESSAGE = ord("M")
    DATA_PACKAGE = ord("U")
    CONTROL_PACKAGE_SETUP_OUTPUTS = ord("O")
    CONTROL_PACKAGE_SETUP_INPUTS = ord("I")
    CONTROL_PACKAGE_START = ord("S")
    CONTROL_PACKAGE_PAUSE = ord("P")


# -- variable types ---------------------------------------------------------------------------------

TYPE_FORMATS: dict[str, str] = {
    "DOUBLE": "d",
    "UINT32": "I",
    "INT32": "i",
    "UINT64": "Q",
    "UINT8": "B",
    "BOOL": "?",
    "VECTOR3D": "3d",
    "VECTOR6D": "6d",
    "VECTOR6INT32": "6i",
    "VECTOR6UINT32": "6I",
}
_VECTOR_LENGTH = {"VECTOR3D": 3, "VECTOR6D": 6, "VECTOR6INT32": 6, "VECTOR6UINT32": 6}


def type_size(type_name: str) -> int:
    """Bytes one value of ``type_name`` takes on the wire."""
    try:
        return struct.calcsize(">" + TYPE_FORMATS[type_name])
    except KeyError:
        raise RTDEError(f"unknown RTDE type {type_name!r}; known: {', '.join(TYPE_FORMATS)}") from None


def _vector_length(type_name: str) -> int:
    return _VECTOR_LENGTH.get(type_name, 0)


# -- the variable table -----------------------------------------------------------------------------


def _table() -> tuple[dict[str, str], frozenset[str], frozenset[str]]:
    """Controller outputs and inputs with their types, as the RTDE guide lists them (PolyScope 5.x)."""
    v6 = "VECTOR6D"
    outputs: dict[str, str] = {
        "timestamp": "DOUBLE",
        "target_q": v6,
        "target_qd": v6,
        "target_qdd": v6,
        "target_current": v6,
        "target_moment": v6,
        "actual_q": v6,
        "actual_qd": v6,
        "actual_current": v6,
        "actual_current_window": v6,
        "joint_control_output": v6,
        "actual_TCP_pose": v6,
        "actual_TCP_speed": v6,
        "actual_TCP_force": v6,
        "target_TCP_pose": v6,
        "target_TCP_speed": v6,
        "actual_digital_input_bits": "UINT64",
        "joint_temperatures": v6,
        "actual_execution_time": "DOUBLE",
        "robot_mode": "INT32",
        "joint_mode": "VECTOR6INT32",
        "safety_mode": "INT32",
        "safety_status": "INT32",
        "actual_tool_accelerometer": "VECTOR3D",
        "speed_scaling": "DOUBLE",
        "target_speed_fraction": "DOUBLE",
        "actual_momentum": "DOUBLE",
        "actual_main_voltage": "DOUBLE",
        "actual_robot_voltage": "DOUBLE",
        "actual_robot_current": "DOUBLE",
        "actual_joint_voltage": v6,
        "actual_digital_output_bits": "UINT64",
        "runtime_state": "UINT32",
        "elbow_position": "VECTOR3D",
        "elbow_velocity": "VECTOR3D",
        "robot_status_bits": "UINT32",
        "safety_status_bits": "UINT32",
        "analog_io_types": "UINT32",
        "standard_analog_input0": "DOUBLE",
        "standard_analog_input1": "DOUBLE",
        "standard_analog_output0": "DOUBLE",
        "standard_analog_output1": "DOUBLE",
        "io_current": "DOUBLE",
        "euromap67_input_bits": "UINT32",
        "euromap67_output_bits": "UINT32",
        "euromap67_24V_voltage": "DOUBLE",
        "euromap67_24V_current": "DOUBLE",
        "tool_mode": "UINT32",
        "tool_analog_input_types": "UINT32",
        "tool_analog_input0": "DOUBLE",
        "tool_analog_input1": "DOUBLE",
        "tool_output_voltage": "INT32",
        "tool_output_current": "DOUBLE",
        "tool_temperature": "DOUBLE",
        "tcp_force_scalar": "DOUBLE",
        "output_bit_registers0_to_31": "UINT32",
        "output_bit_registers32_to_63": "UINT32",
        "input_bit_registers0_to_31": "UINT32",
        "input_bit_registers32_to_63": "UINT32",
        "tool_output_mode": "UINT8",
        "tool_digital_output0_mode": "UINT8",
        "tool_digital_output1_mode": "UINT8",
        "payload": "DOUBLE",
        "payload_cog": "VECTOR3D",
        "payload_inertia": v6,
        "script_control_line": "UINT32",
        "ft_raw_wrench": v6,
        "joint_position_deviation_ratio": "DOUBLE",
        "collision_detection_ratio": "DOUBLE",
    }
    for n in range(64, 128):
        outputs[f"output_bit_register_{n}"] = "BOOL"
        outputs[f"input_bit_register_{n}"] = "BOOL"
    for n in range(48):
        outputs[f"output_int_register_{n}"] = "INT32"
        outputs[f"output_double_register_{n}"] = "DOUBLE"
        outputs[f"input_int_register_{n}"] = "INT32"
        outputs[f"input_double_register_{n}"] = "DOUBLE"

    inputs: dict[str, str] = {
        "speed_slider_mask": "UINT32",
        "speed_slider_fraction": "DOUBLE",
        "standard_digital_output_mask": "UINT8",
        "standard_digital_output": "UINT8",
        "configurable_digital_output_mask": "UINT8",
        "configurable_digital_output": "UINT8",
        "tool_digital_output_mask": "UINT8",
        "tool_digital_output": "UINT8",
        "standard_analog_output_mask": "UINT8",
        "standard_analog_output_type": "UINT8",
        "standard_analog_output_0": "DOUBLE",
        "standard_analog_output_1": "DOUBLE",
        "input_bit_registers0_to_31": "UINT32",
        "input_bit_registers32_to_63": "UINT32",
        "external_force_torque": v6,
        "payload_mass": "DOUBLE",
        "payload_cog": "VECTOR3D",
        "payload_inertia": v6,
    }
    for n in range(64, 128):
        inputs[f"input_bit_register_{n}"] = "BOOL"
    for n in range(48):
        inputs[f"input_int_register_{n}"] = "INT32"
        inputs[f"input_double_register_{n}"] = "DOUBLE"
    table = {**outputs, **inputs}
    return table, frozenset(outputs), frozenset(inputs)


VARIABLES, OUTPUTS, INPUTS = _table()
"""``VARIABLES`` maps every name to its type; ``OUTPUTS`` are readable (setup outputs), ``INPUTS``
writable (setup inputs). Input registers are in both: a client may read back what another wrote."""


def register_names(registers: Iterable[int]) -> frozenset[str]:
    """``input_int_register_N`` and ``input_double_register_N`` for each N (to mark fieldbus-owned)."""
    names: set[str] = set()
    for n in registers:
        if not 0 <= n < 48:
            raise RTDEError(f"input register {n} does not exist: RTDE has input registers 0..47")
        names |= {f"input_int_register_{n}", f"input_double_register_{n}"}
    return frozenset(names)


# -- recipes ----------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Recipe:
    """A negotiated list of variables: ``types[i]`` is the controller's answer for ``names[i]``.

    A type of ``NOT_FOUND`` or ``IN_USE`` marks a refused recipe; :meth:`pack` and :meth:`unpack`
    need every type to be a real one.
    """

    id: int
    names: tuple[str, ...]
    types: tuple[str, ...]

    def __post_init__(self) -> None:
        if len(self.names) != len(self.types):
            raise RTDEError(f"recipe {self.id} has {len(self.names)} names but {len(self.types)} types")

    @property
    def refused(self) -> dict[str, str]:
        """Names the controller would not give, with the reason (``NOT_FOUND`` / ``IN_USE``)."""
        return {n: t for n, t in zip(self.names, self.types, strict=True) if t not in TYPE_FORMATS}

    @cached_property
    def _struct(self) -> struct.Struct:
        if self.refused:
            bad = ", ".join(f"{n} is {t}" for n, t in self.refused.items())
            raise RTDEError(f"recipe {self.id} cannot carry data: {bad}")
        return struct.Struct(">" + "".join(TYPE_FORMATS[t] for t in self.types))

    @property
    def size(self) -> int:
        """Bytes of data in one package of this recipe (recipe id not included)."""
        return self._struct.size

    def pack(self, values: Mapping[str, Value]) -> bytes:
        """The data bytes for ``values`` (every name of the recipe, in any order)."""
        flat: list[Value] = []
        for name, type_name in zip(self.names, self.types, strict=True):
            try:
                value = values[name]
            except KeyError:
                raise RTDEError(f"no value for {name!r} of recipe {self.id}") from None
            length = _vector_length(type_name)
            if length:
                if not isinstance(value, Sequence) or len(value) != length:
                    raise RTDEError(f"{name} is {type_name}: give {length} numbers, not {value!r}")
                flat.extend(value)
            else:
                if isinstance(value, Sequence):
                    raise RTDEError(f"{name} is {type_name}: give one number, not {value!r}")
                flat.append(value)
        try:
            return self._struct.pack(*flat)
        except struct.error as exc:
            raise RTDEError(f"values do not fit recipe {self.id} ({', '.join(self.types)}): {exc}") from None

    def unpack(self, data: bytes) -> dict[str, Value]:
        """Values by name from the data bytes of one package (recipe id already stripped)."""
        if len(data) != self.size:
            raise RTDEError(
                f"size mismatch: recipe {self.id} carries {self.size} bytes of data, "
                f"the package has {len(data)}"
            )
        flat = self._struct.unpack(data)
        out: dict[str, Value] = {}
        i = 0
        for name, type_name in zip(self.names, self.types, strict=True):
            length = _vector_length(type_name)
            if length:
                out[name] = tuple(flat[i : i + length])
                i += length
            else:
                out[name] = flat[i]
                i += 1
        return out


# -- packages ---------------------------------------------------------------------------------------


def frame(package_type: int, body: bytes = b"") -> bytes:
    """Header plus body: one whole package on the wire."""
    size = HEADER_SIZE + len(body)
    if size > MAX_PACKAGE_SIZE:
        raise RTDEError(f"package too large: {size} bytes, the size field holds at most {MAX_PACKAGE_SIZE}")
    return HEADER.pack(size, package_type) + body


def _names_body(names: Sequence[str]) -> bytes:
    for name in names:
        if not name or "," in name:
            raise RTDEError(f"bad variable name {name!r}: names are non-empty and have no commas")
    return ",".join(names).encode("ascii")


def _split_names(body: bytes) -> tuple[str, ...]:
    # ur_rtde ends the list with a comma; the controller ignores empty names.
    return tuple(n for n in body.decode("ascii", errors="replace").split(",") if n)


@dataclass(frozen=True)
class RequestProtocolVersion:
    """Client: ask to speak ``version`` (uint16)."""

    TYPE: ClassVar[PackageType] = PackageType.REQUEST_PROTOCOL_VERSION
    version: int = PROTOCOL_VERSION

    def encode(self) -> bytes:
        return frame(self.TYPE, struct.pack(">H", self.version))


@dataclass(frozen=True)
class ProtocolVersionReply:
    """Controller: whether the requested version is accepted (uint8)."""

    TYPE: ClassVar[PackageType] = PackageType.REQUEST_PROTOCOL_VERSION
    accepted: bool

    def encode(self) -> bytes:
        return frame(self.TYPE, struct.pack(">B", int(self.accepted)))


@dataclass(frozen=True)
class RequestControllerVersion:
    TYPE: ClassVar[PackageType] = PackageType.GET_URCONTROL_VERSION

    def encode(self) -> bytes:
        return frame(self.TYPE)


@dataclass(frozen=True)
class ControllerVersion:
    """Controller: PolyScope version as four uint32 (5.15.0.0 is e-series 5.15)."""

    TYPE: ClassVar[PackageType] = PackageType.GET_URCONTROL_VERSION
    major: int
    minor: int
    bugfix: int
    build: int

    def encode(self) -> bytes:
        return frame(self.TYPE, struct.pack(">IIII", self.major, self.minor, self.bugfix, self.build))

    def __str__(self) -> str:
        return f"{self.major}.{self.minor}.{self.bugfix}.{self.build}"


class MessageLevel(IntEnum):
    EXCEPTION = 0
    ERROR = 1
    WARNING = 2
    INFO = 3


@dataclass(frozen=True)
class TextMessage:
    """Either way (v2): uint8 length + message, uint8 length + source, uint8 level."""

    TYPE: ClassVar[PackageType] = PackageType.TEXT_MESSAGE
    message: str
    source: str = ""
    level: int = MessageLevel.INFO

    def encode(self) -> bytes:
        msg = self.message.encode("utf-8")[:255]
        src = self.source.encode("utf-8")[:255]
        return frame(self.TYPE, bytes([len(msg)]) + msg + bytes([len(src)]) + src + bytes([self.level]))


@dataclass(frozen=True)
class SetupOutputs:
    """Client: stream ``names`` at ``frequency`` Hz (v2: float64 first; v1 has no frequency: None)."""

    TYPE: ClassVar[PackageType] = PackageType.CONTROL_PACKAGE_SETUP_OUTPUTS
    names: tuple[str, ...]
    frequency: float | None = 125.0

    def encode(self) -> bytes:
        head = b"" if self.frequency is None else struct.pack(">d", self.frequency)
        return frame(self.TYPE, head + _names_body(self.names))


@dataclass(frozen=True)
class SetupOutputsReply:
    """Controller: recipe id (v2 only; None in v1) and one type per requested name."""

    TYPE: ClassVar[PackageType] = PackageType.CONTROL_PACKAGE_SETUP_OUTPUTS
    recipe_id: int | None
    types: tuple[str, ...]

    def encode(self) -> bytes:
        head = b"" if self.recipe_id is None else bytes([self.recipe_id])
        return frame(self.TYPE, head + _names_body(self.types))


@dataclass(frozen=True)
class SetupInputs:
    TYPE: ClassVar[PackageType] = PackageType.CONTROL_PACKAGE_SETUP_INPUTS
    names: tuple[str, ...]

    def encode(self) -> bytes:
        return frame(self.TYPE, _names_body(self.names))


@dataclass(frozen=True)
class SetupInputsReply:
    """Controller: recipe id (0 when refused) and one type per requested name."""

    TYPE: ClassVar[PackageType] = PackageType.CONTROL_PACKAGE_SETUP_INPUTS
    recipe_id: int
    types: tuple[str, ...]

    def encode(self) -> bytes:
        return frame(self.TYPE, bytes([self.recipe_id]) + _names_body(self.types))


@dataclass(frozen=True)
class Start:
    TYPE: ClassVar[PackageType] = PackageType.CONTROL_PACKAGE_START

    def encode(self) -> bytes:
        return frame(self.TYPE)


@dataclass(frozen=True)
class StartReply:
    TYPE: ClassVar[PackageType] = PackageType.CONTROL_PACKAGE_START
    accepted: bool

    def encode(self) -> bytes:
        return frame(self.TYPE, bytes([int(self.accepted)]))


@dataclass(frozen=True)
class Pause:
    TYPE: ClassVar[PackageType] = PackageType.CONTROL_PACKAGE_PAUSE

    def encode(self) -> bytes:
        return frame(self.TYPE)


@dataclass(frozen=True)
class PauseReply:
    TYPE: ClassVar[PackageType] = PackageType.CONTROL_PACKAGE_PAUSE
    accepted: bool

    def encode(self) -> bytes:
        return frame(self.TYPE, bytes([int(self.accepted)]))


@dataclass(frozen=True)
class DataPackage:
    """Either way: uint8 recipe id, then the recipe's values (decode them with :meth:`Recipe.unpack`)."""

    TYPE: ClassVar[PackageType] = PackageType.DATA_PACKAGE
    recipe_id: int
    data: bytes

    def encode(self) -> bytes:
        return frame(self.TYPE, bytes([self.recipe_id]) + self.data)


def encode_data(recipe: Recipe, values: Mapping[str, Value]) -> bytes:
    """One whole data package of ``recipe`` carrying ``values``."""
    return DataPackage(recipe.id, recipe.pack(values)).encode()


ClientPackage: TypeAlias = (
    RequestProtocolVersion
    | RequestControllerVersion
    | TextMessage
    | SetupOutputs
    | SetupInputs
    | Start
    | Pause
    | DataPackage
)
ControllerPackage: TypeAlias = (
    ProtocolVersionReply
    | ControllerVersion
    | TextMessage
    | SetupOutputsReply
    | SetupInputsReply
    | StartReply
    | PauseReply
    | DataPackage
)
Package: TypeAlias = ClientPackage | ControllerPackage


def _need(kind: PackageType, body: bytes, size: int) -> None:
    if len(body) < size:
        raise RTDEError(
            f"truncated {chr(kind)} package ({kind.name}): needs {size} body bytes, has {len(body)}"
        )


def _exact(kind: PackageType, body: bytes, size: int) -> None:
    _need(kind, body, size)
    if len(body) != size:
        raise RTDEError(
            f"size mismatch in {chr(kind)} package ({kind.name}): body is {len(body)} bytes, expected {size}"
        )


def _package_type(type_byte: int) -> PackageType:
    try:
        return PackageType(type_byte)
    except ValueError:
        shown = repr(chr(type_byte)) if 32 <= type_byte < 127 else "unprintable"
        raise RTDEError(
            f"unknown package type {type_byte} ({shown}); RTDE has V, v, M, O, I, U, S, P"
        ) from None


def _decode_text(body: bytes) -> TextMessage:
    try:
        n = body[0]
        message = body[1 : 1 + n]
        m = body[1 + n]
        source = body[2 + n : 2 + n + m]
        level = body[2 + n + m]
        if len(message) != n or len(source) != m:
            raise IndexError
    except IndexError:
        # Not the v2 layout (v1 controllers send level + text): keep the text rather than fail.
        return TextMessage(body.decode("utf-8", errors="replace"), "", MessageLevel.INFO)
    text, origin = message.decode("utf-8", errors="replace"), source.decode("utf-8", errors="replace")
    return TextMessage(text, origin, level)


def decode_client(type_byte: int, body: bytes, protocol_version: int = PROTOCOL_VERSION) -> ClientPackage:
    """A package sent by a client (what a controller, or the emulator, reads)."""
    kind = _package_type(type_byte)
    if kind is PackageType.REQUEST_PROTOCOL_VERSION:
        _exact(kind, body, 2)
        return RequestProtocolVersion(struct.unpack(">H", body)[0])
    if kind is PackageType.GET_URCONTROL_VERSION:
        _exact(kind, body, 0)
        return RequestControllerVersion()
    if kind is PackageType.TEXT_MESSAGE:
        return _decode_text(body)
    if kind is PackageType.CONTROL_PACKAGE_SETUP_OUTPUTS:
        if protocol_version < 2:
            return SetupOutputs(_split_names(body), None)
        _need(kind, body, 8)
        return SetupOutputs(_split_names(body[8:]), struct.unpack(">d", body[:8])[0])
    if kind is PackageType.CONTROL_PACKAGE_SETUP_INPUTS:
        return SetupInputs(_split_names(body))
    if kind is PackageType.CONTROL_PACKAGE_START:
        _exact(kind, body, 0)
        return Start()
    if kind is PackageType.CONTROL_PACKAGE_PAUSE:
        _exact(kind, body, 0)
        return Pause()
    _need(kind, body, 1)
    return DataPackage(body[0], bytes(body[1:]))


def decode_controller(
    type_byte: int, body: bytes, protocol_version: int = PROTOCOL_VERSION
) -> ControllerPackage:
    """A package sent by the controller (what a client reads)."""
    kind = _package_type(type_byte)
    if kind is PackageType.REQUEST_PROTOCOL_VERSION:
        _exact(kind, body, 1)
        return ProtocolVersionReply(bool(body[0]))
    if kind is PackageType.GET_URCONTROL_VERSION:
        _exact(kind, body, 16)
        return ControllerVersion(*struct.unpack(">IIII", body))
    if kind is PackageType.TEXT_MESSAGE:
        return _decode_text(body)
    if kind is PackageType.CONTROL_PACKAGE_SETUP_OUTPUTS:
        if protocol_version < 2:
            return SetupOutputsReply(None, _split_names(body))
        _need(kind, body, 1)
        return SetupOutputsReply(body[0], _split_names(body[1:]))
    if kind is PackageType.CONTROL_PACKAGE_SETUP_INPUTS:
        _need(kind, body, 1)
        return SetupInputsReply(body[0], _split_names(body[1:]))
    if kind is PackageType.CONTROL_PACKAGE_START:
        _exact(kind, body, 1)
        return StartReply(bool(body[0]))
    if kind is PackageType.CONTROL_PACKAGE_PAUSE:
        _exact(kind, body, 1)
        return PauseReply(bool(body[0]))
    _need(kind, body, 1)
    return DataPackage(body[0], bytes(body[1:]))


class Decoder:
    """Whole packages from a byte stream fed in arbitrary chunks.

    ``sender`` says whose packages these are. Set ``protocol_version`` once negotiated (it changes how
    setup outputs is laid out). Use as ``decoder.feed(data); for package in decoder: ...``. A malformed
    package raises :class:`RTDEError` from the iteration; it has been dropped by then, so a caller
    that wants to go on iterates again.
    """

    def __init__(self, sender: Sender, protocol_version: int = PROTOCOL_VERSION) -> None:
        self.sender: Sender = sender
        self.protocol_version = protocol_version
        self._buffer = bytearray()

    @property
    def pending(self) -> int:
        """Bytes buffered towards the next package."""
        return len(self._buffer)

    def feed(self, data: bytes) -> None:
        self._buffer += data

    def next_package(self) -> Package | None:
        """The next whole package, or None until more bytes arrive."""
        if len(self._buffer) < HEADER_SIZE:
            return None
        size, type_byte = HEADER.unpack_from(self._buffer)
        if size < HEADER_SIZE:
            self._buffer.clear()  # the stream has lost its framing: nothing after this is trustworthy
            raise RTDEError(f"bad package header: size {size} is smaller than the 3-byte header")
        if len(self._buffer) < size:
            return None
        body = bytes(self._buffer[HEADER_SIZE:size])
        del self._buffer[:size]
        if self.sender == "client":
            return decode_client(type_byte, body, self.protocol_version)
        return decode_controller(type_byte, body, self.protocol_version)

    def __iter__(self) -> Iterator[Package]:
        while (package := self.next_package()) is not None:
            yield package

    def decode(self, data: bytes) -> list[Package]:
        """Feed ``data`` and return every package it completes (raises on the first bad one)."""
        self.feed(data)
        return list(self)
