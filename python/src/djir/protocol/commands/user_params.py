"""0E/0B and 0E/0C: user parameters as TLV lists (hand-written: variable-length lists;
declared in :mod:`djir.protocol.spec`, :class:`RollMode` is generated).

Each TLV is ``id: uint8 | length: uint8 | value``. (The 0x0C table prints a 2-byte length;
firmware uses one byte.) Known IDs decode to typed parameters; any other ID, or a known ID
with an unexpected length, is kept as :class:`RawParam` and re-encodes byte for byte, since
newer gimbals (RS 5) answer undocumented IDs such as 0x14 and 0x15.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any, ClassVar

from ...errors import DecodeError, FieldRangeError
from ._base import Command, Reply, ReturnCode, check_bool, check_int, enum_field, set_field, to_json

# <codegen:imports> generated from protocol/spec.py by python/tools/codegen.py (make gen); do not edit
from ._generated import (
    RollMode,
)

# </codegen:imports>

__all__ = [
    # <codegen:all> generated from protocol/spec.py by python/tools/codegen.py (make gen); do not edit
    "RollMode",
    # </codegen:all>
    "GIMBAL",
    "PARAM_TABLE",
    "FOLLOW_FUNCTION",
    "MOTOR_FUNCTION",
    "MAX_PAYLOAD",
    "ParameterTable",
    "FollowFunction",
    "MotorFunction",
    "RawParam",
    "UserParam",
    "parse_param",
    "encode_tlvs",
    "decode_tlvs",
    "param_from_fields",
    "GetUserParams",
    "SetUserParams",
    "UserParamsReply",
]

GIMBAL = 0x0E

PARAM_TABLE = 0x00
FOLLOW_FUNCTION = 0x22
MOTOR_FUNCTION = 0x23


@dataclass(frozen=True)
class ParameterTable:
    """TLV 0x00: which parameter table (0, 1 or 2) is active."""

    ID: ClassVar[int] = PARAM_TABLE
    NAME: ClassVar[str] = "parameter_table"
    table: int = 0

    def __post_init__(self) -> None:
        set_field(self, "table", check_int("table", self.table, 0, 2))

    @property
    def id(self) -> int:
        return self.ID

    @property
    def value(self) -> bytes:
        return bytes([self.table])

    def to_fields(self) -> dict[str, Any]:
        return {"id": self.ID, "name": self.NAME, "raw": self.value.hex(), "table": self.table}


@dataclass(frozen=True)
class FollowFunction:
    """TLV 0x22: bits 5..3 roll mode; the other bits are reserved and kept as given."""

    ID: ClassVar[int] = FOLLOW_FUNCTION
    NAME: ClassVar[str] = "follow_function"
    #: Bits 5..3 hold 0..7 but only 0..3 have names; a gimbal may report the others, and
    #: a read-modify-write must be able to send them back, so unknown modes are kept.
    ALLOW_UNKNOWN: ClassVar[bool] = True
    roll_mode: RollMode = RollMode.THREE_AXIS
    reserved: int = 0

    def __post_init__(self) -> None:
        enum_field(self, "roll_mode", RollMode)
        set_field(self, "reserved", check_int("reserved", self.reserved, 0, 0xFF))
        if self.reserved & 0x38:
            raise FieldRangeError("reserved", self.reserved, "a byte with bits 5..3 clear")

    @property
    def id(self) -> int:
        return self.ID

    @property
    def value(self) -> bytes:
        return bytes([self.roll_mode << 3 | self.reserved])

    def to_fields(self) -> dict[str, Any]:
        return {
            "id": self.ID,
            "name": self.NAME,
            "raw": self.value.hex(),
            "roll_mode": to_json(self.roll_mode),
            "reserved": self.reserved,
        }


@dataclass(frozen=True)
class MotorFunction:
    """TLV 0x23: bit0 motors powered off (sleep); bits 7..1 reserved, kept as given."""

    ID: ClassVar[int] = MOTOR_FUNCTION
    NAME: ClassVar[str] = "motor_function"
    motor_off: bool = False
    reserved: int = 0

    def __post_init__(self) -> None:
        check_bool("motor_off", self.motor_off)
        set_field(self, "reserved", check_int("reserved", self.reserved, 0, 0x7F))

    @property
    def id(self) -> int:
        return self.ID

    @property
    def value(self) -> bytes:
        return bytes([int(self.motor_off) | self.reserved << 1])

    def to_fields(self) -> dict[str, Any]:
        return {
            "id": self.ID,
            "name": self.NAME,
            "raw": self.value.hex(),
            "motor_off": self.motor_off,
            "reserved": self.reserved,
        }


@dataclass(frozen=True)
class RawParam:
    """Any TLV this library has no type for, kept byte for byte."""

    NAME: ClassVar[None] = None
    id: int
    value: bytes

    def __post_init__(self) -> None:
        set_field(self, "id", check_int("id", self.id, 0, 0xFF))
        if isinstance(self.value, str):
            try:
                set_field(self, "value", bytes.fromhex(self.value))
            except ValueError:
                raise FieldRangeError("raw", self.value, "hex bytes") from None
        if not isinstance(self.value, (bytes, bytearray)) or len(self.value) > 0xFF:
            raise FieldRangeError("value", self.value, "0..255 bytes")
        set_field(self, "value", bytes(self.value))

    def to_fields(self) -> dict[str, Any]:
        return {"id": self.id, "name": None, "raw": self.value.hex()}


UserParam = ParameterTable | FollowFunction | MotorFunction | RawParam


def parse_param(param_id: int, value: bytes) -> UserParam:
    """Type a TLV when we know its ID and length; otherwise keep it raw."""
    if len(value) == 1:
        v = value[0]
        if param_id == PARAM_TABLE and v <= 2:
            return ParameterTable(v)
        if param_id == FOLLOW_FUNCTION:
            return FollowFunction(RollMode((v >> 3) & 7), v & ~0x38 & 0xFF)
        if param_id == MOTOR_FUNCTION:
            return MotorFunction(bool(v & 1), v >> 1)
    return RawParam(param_id, value)


def encode_tlvs(params: Iterable[UserParam]) -> bytes:
    out = bytearray()
    for p in params:
        value = p.value
        out += bytes([p.id, len(value)]) + value
    return bytes(out)


def decode_tlvs(name: str, data: bytes) -> tuple[UserParam, ...]:
    params: list[UserParam] = []
    i = 0
    while i < len(data):
        if i + 2 > len(data):
            raise DecodeError(f"{name}: TLV at offset {i} is cut short (need id and length)")
        pid, plen = data[i], data[i + 1]
        if i + 2 + plen > len(data):
            raise DecodeError(f"{name}: TLV 0x{pid:02x} at offset {i} says {plen} bytes, {len(data) - i - 2} left")
        params.append(parse_param(pid, bytes(data[i + 2 : i + 2 + plen])))
        i += 2 + plen
    return tuple(params)


def param_from_fields(d: Mapping[str, Any] | UserParam) -> UserParam:
    """A TLV from its JSON object (``vectors/README.md``) or an already-typed parameter."""
    if isinstance(d, (ParameterTable, FollowFunction, MotorFunction, RawParam)):
        return d
    if not isinstance(d, Mapping) or "id" not in d:
        raise FieldRangeError("params", d, "objects with at least 'id' and 'raw'")
    pid = check_int("id", d["id"], 0, 0xFF)
    typed = {k: v for k, v in d.items() if k not in ("id", "name", "raw")}
    if pid == PARAM_TABLE and "table" in typed:
        return ParameterTable(**typed)
    if pid == FOLLOW_FUNCTION and "roll_mode" in typed:
        return FollowFunction(**typed)
    if pid == MOTOR_FUNCTION and "motor_off" in typed:
        return MotorFunction(**typed)
    if "raw" not in d:
        raise FieldRangeError("raw", None, f"hex value bytes for parameter 0x{pid:02x}")
    return parse_param(pid, RawParam(pid, d["raw"]).value)


#: The most payload bytes a packet carries after CmdSet/CmdID (1023 - 12 - 4 - 2). A reply
#: body (return code + TLVs) is as long in the latest layout; the legacy layout, without
#: CmdSet/CmdID, could carry two more TLV bytes, but such a reply could not be re-framed in
#: the latest layout, so replies are held to the same limit: 1004 TLV bytes.
MAX_PAYLOAD = 1005


def _params(field: str, value: object, *, min_count: int, max_bytes: int) -> tuple[UserParam, ...]:
    if isinstance(value, (str, bytes)) or not isinstance(value, Iterable):
        raise FieldRangeError(field, value, "a list of parameters")
    # A RawParam holding what a typed parameter describes (known ID, 1 byte) becomes that
    # typed parameter, so a message equals what decoding its own bytes gives back.
    params = tuple(
        parse_param(p.id, p.value) if isinstance(p, RawParam) else p for p in (param_from_fields(q) for q in value)
    )
    if len(params) < min_count:
        raise FieldRangeError(field, list(params), f"at least {min_count} parameter(s)")
    size = len(encode_tlvs(params))
    if size > max_bytes:
        raise FieldRangeError(field, f"{len(params)} parameters ({size} bytes)", f"at most {max_bytes} bytes of TLVs")
    return params


@dataclass(frozen=True)
class GetUserParams(Command):
    """0E/0B. ``ids: uint8[1..N]``: the parameter IDs to read."""

    CMD_SET: ClassVar[int] = GIMBAL
    CMD_ID: ClassVar[int] = 0x0B
    NAME: ClassVar[str] = "get_user_params"

    ids: Sequence[int] = (PARAM_TABLE,)

    def __post_init__(self) -> None:
        if isinstance(self.ids, (str, bytes)) or not isinstance(self.ids, Iterable):
            raise FieldRangeError("ids", self.ids, "a list of parameter IDs 0..255")
        ids = tuple(check_int("ids", i, 0, 0xFF) for i in self.ids)
        if not 1 <= len(ids) <= MAX_PAYLOAD:
            raise FieldRangeError("ids", f"{len(ids)} IDs", f"1..{MAX_PAYLOAD} parameter IDs")
        set_field(self, "ids", ids)

    def encode(self) -> bytes:
        return bytes(self.ids)

    @classmethod
    def decode(cls, data: bytes) -> GetUserParams:
        if not data:
            raise DecodeError(f"{cls.NAME}: no parameter IDs")
        return cls._build(ids=tuple(data))

    def to_fields(self) -> dict[str, Any]:
        return {"ids": list(self.ids)}


@dataclass(frozen=True)
class SetUserParams(Command):
    """0E/0C. A TLV list of parameters to write (at least one)."""

    CMD_SET: ClassVar[int] = GIMBAL
    CMD_ID: ClassVar[int] = 0x0C
    NAME: ClassVar[str] = "set_user_params"

    params: Sequence[UserParam] = ()

    def __post_init__(self) -> None:
        set_field(self, "params", _params("params", self.params, min_count=1, max_bytes=MAX_PAYLOAD))

    def encode(self) -> bytes:
        return encode_tlvs(self.params)

    @classmethod
    def decode(cls, data: bytes) -> SetUserParams:
        return cls._build(params=decode_tlvs(cls.NAME, data))


@dataclass(frozen=True)
class UserParamsReply(Reply):
    """Reply to 0E/0B and 0E/0C. ``return_code | TLV list``."""

    NAME: ClassVar[str] = "user_params"

    return_code: ReturnCode = ReturnCode.SUCCESS
    params: Sequence[UserParam] = ()

    def __post_init__(self) -> None:
        enum_field(self, "return_code", ReturnCode)
        set_field(self, "params", _params("params", self.params, min_count=0, max_bytes=MAX_PAYLOAD - 1))

    def get(self, param_id: int) -> UserParam | None:
        """The parameter with this ID, if the reply carries it."""
        return next((p for p in self.params if p.id == param_id), None)

    def encode(self) -> bytes:
        return bytes([self.return_code]) + encode_tlvs(self.params)

    @classmethod
    def decode(cls, data: bytes) -> UserParamsReply:
        if not data:
            raise DecodeError(f"{cls.NAME}: empty reply")
        return cls._build(return_code=data[0], params=decode_tlvs(cls.NAME, data[1:]))
