"""What every command, reply and push codec shares: enums, validation, JSON fields.

A message is a frozen dataclass in real units. Constructing one validates and quantises
every field (raising :class:`~djir.errors.FieldRangeError`, a ``ValueError``, naming the
field, the value and the allowed range), so an invalid message can never be encoded.
``encode()`` gives the payload (commands: the bytes after CmdSet/CmdID; replies: the body
after CmdSet/CmdID, i.e. starting with the return code); ``decode()`` is its inverse and
raises :class:`~djir.errors.DecodeError` on bytes that do not form a valid message.
"""

from __future__ import annotations

import dataclasses
import enum
import math
from collections.abc import Callable, Mapping
from typing import Any, ClassVar, TypeVar

from ...errors import DecodeError, FieldRangeError

__all__ = [
    "DjirEnum",
    "ReturnCode",
    "Message",
    "Command",
    "Reply",
    "StatusReply",
    "Push",
]

E = TypeVar("E", bound="DjirEnum")
M = TypeVar("M", bound="Message")


class DjirEnum(enum.IntEnum):
    """An integer enum that survives values it does not know.

    Gimbals may send codes newer than this library; decoding keeps them as pseudo-members
    named ``unknown_0xNN`` instead of failing. Commands we *send* only accept known values.
    """

    @classmethod
    def _missing_(cls, value: object) -> Any:
        # Only values the wire field can hold: an unknown 0x100 in a one-byte field would
        # otherwise fail with a bare ValueError at encode time instead of a range error.
        if isinstance(value, int) and not isinstance(value, bool) and 0 <= value <= cls.max_value():
            member = int.__new__(cls, value)
            member._name_ = f"unknown_0x{value:02x}"
            member._value_ = value
            return member
        return None

    @classmethod
    def max_value(cls) -> int:
        """The largest value the field holding this enum can carry (one byte by default)."""
        return 0xFF

    @property
    def is_known(self) -> bool:
        return self._name_ in type(self).__members__

    @classmethod
    def coerce(cls: type[E], field: str, value: object, *, allow_unknown: bool = False) -> E:
        """Accept a member, its name (``"absolute"``) or its integer value."""
        member: E | None = None
        if isinstance(value, cls):
            member = value
        elif isinstance(value, str):
            member = cls.__members__.get(value)
            if member is None and value.startswith("unknown_0x") and allow_unknown:
                try:
                    member = cls(int(value[10:], 16))
                except ValueError:
                    member = None
        elif isinstance(value, int) and not isinstance(value, bool):
            try:
                member = cls(value)
            except ValueError:
                member = None
        if member is None or (not allow_unknown and not member.is_known):
            raise FieldRangeError(field, value, cls.allowed())
        return member

    @classmethod
    def allowed(cls) -> str:
        return ", ".join(f"{m.name.lower()} (0x{m.value:02x})" for m in cls)


class ReturnCode(DjirEnum):
    """Return codes of the document's section 2.3.2."""

    SUCCESS = 0x00
    PARSE_ERROR = 0x01
    EXECUTION_FAILED = 0x02
    UNDEFINED_ERROR = 0xFF

    @property
    def meaning(self) -> str:
        return _RETURN_CODE_MEANING.get(self.value, f"unknown return code 0x{self.value:02x}")


_RETURN_CODE_MEANING = {
    0x00: "command executed",
    0x01: "the gimbal could not parse the command",
    0x02: "the gimbal could not execute the command",
    0xFF: "undefined error",
}


# Lower-case names on the wire-facing side (JSON, CLI); Python code uses the upper-case
# members. DjirEnum subclasses below keep both in step through _json_name.
def _json_name(member: DjirEnum) -> str:
    return member.name.lower() if member.is_known else member.name


def _from_json_name(cls: type[E], field: str, value: object, allow_unknown: bool) -> E:
    if isinstance(value, str) and not value.startswith("unknown_0x"):
        try:
            return cls.coerce(field, value.upper(), allow_unknown=allow_unknown)
        except FieldRangeError:
            raise FieldRangeError(field, value, cls.allowed()) from None
    return cls.coerce(field, value, allow_unknown=allow_unknown)


# --- field helpers, used by __post_init__ of every message ----------------------------


#: Set an attribute of a frozen dataclass (in ``__post_init__``, while validating).
set_field: Callable[[object, str, object], None] = object.__setattr__


def check_int(field: str, value: object, lo: int, hi: int, unit: str = "") -> int:
    if isinstance(value, bool) or not isinstance(value, int):
        if isinstance(value, float) and value.is_integer():
            value = int(value)
        else:
            raise FieldRangeError(field, value, f"integer {lo}..{hi}{unit}")
    if not lo <= value <= hi:
        raise FieldRangeError(field, value, f"{lo}..{hi}{unit}")
    return value


def check_bool(field: str, value: object) -> bool:
    if not isinstance(value, bool):
        raise FieldRangeError(field, value, "true or false")
    return value


def _tenths_range(lo: int, hi: int, unit: str) -> str:
    return f"{lo / 10:.1f}..{hi / 10:.1f} {unit}"


def round_half_away(x: float) -> int:
    """Round to the nearest integer, halves away from zero (C's ``lround``; Python's
    ``round`` goes to even, which would make the two implementations disagree on halves)."""
    r = math.floor(abs(x) + 0.5)
    return r if x >= 0 else -r


def to_tenths(field: str, value: object, lo: int, hi: int, unit: str) -> int:
    """Real value (degrees, seconds, ...) to the wire's 0.1 units, range-checked.

    ``lo``/``hi`` are in tenths. Values are rounded to the nearest 0.1 (halves away from
    zero). This runs for every field of every decoded message, so the common path is lean.
    """
    t = type(value)
    if t is not float and t is not int:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise FieldRangeError(field, value, f"a number, {_tenths_range(lo, hi, unit)}")
    # Compare before scaling: NaN fails every comparison, and a huge float would overflow
    # to inf when multiplied (round() would then raise OverflowError, not a range error).
    if not (lo - 1) / 10 <= value <= (hi + 1) / 10:  # type: ignore[operator]
        raise FieldRangeError(field, value, _tenths_range(lo, hi, unit))
    raw = round_half_away(value * 10)  # type: ignore[operator]
    if not lo <= raw <= hi:
        raise FieldRangeError(field, value, _tenths_range(lo, hi, unit))
    return raw


def tenths(field: str, obj: object, lo: int, hi: int, unit: str) -> None:
    """Validate and quantise attribute ``field`` of ``obj`` in place (same rules as
    :func:`to_tenths`, inlined for plain numbers because every decoded angle comes here)."""
    value = getattr(obj, field)
    t = type(value)
    if t is float or t is int:
        scaled = value * 10
        # round_half_away(scaled) lies in lo..hi exactly when lo - 0.5 < scaled < hi + 0.5;
        # NaN and the inf of an overflowing float fail the test.
        if lo - 0.5 < scaled < hi + 0.5:
            raw = int(scaled + 0.5) if scaled >= 0 else -int(0.5 - scaled)
            set_field(obj, field, raw / 10)
            return
    set_field(obj, field, to_tenths(field, value, lo, hi, unit) / 10)


def raw_tenths(value: float) -> int:
    """Wire units of an already-validated tenths field."""
    return round_half_away(value * 10)


def format_version(version: int) -> str:
    """0xAABBCCDD as ``"AA.BB.CC.DD"`` (each byte in two decimal digits)."""
    return ".".join(f"{b:02d}" for b in version.to_bytes(4, "big"))


def parse_version(field: str, value: object) -> int:
    """Accept an integer or an ``"AA.BB.CC.DD"`` string."""
    if isinstance(value, str):
        parts = value.split(".")
        try:
            nums = [int(p, 10) for p in parts]
        except ValueError:
            nums = []
        if len(nums) != 4 or not all(0 <= n <= 255 for n in nums):
            raise FieldRangeError(field, value, "AA.BB.CC.DD with each part 0..255")
        return int.from_bytes(bytes(nums), "big")
    return check_int(field, value, 0, 0xFFFFFFFF)


def need_len(name: str, data: bytes, *lengths: int) -> None:
    if len(data) not in lengths:
        want = " or ".join(str(n) for n in lengths)
        raise DecodeError(f"{name}: payload is {len(data)} bytes, expected {want}")


# --- message base classes ---------------------------------------------------------------


class Message:
    """Base of every codec. Subclasses are frozen dataclasses."""

    CMD_SET: ClassVar[int]
    CMD_ID: ClassVar[int]
    NAME: ClassVar[str]
    #: Enum fields may hold values this library does not know (replies and pushes).
    ALLOW_UNKNOWN: ClassVar[bool] = False

    def encode(self) -> bytes:
        raise NotImplementedError

    @classmethod
    def decode(cls: type[M], data: bytes) -> M:
        raise NotImplementedError

    @classmethod
    def _build(cls: type[M], **kwargs: Any) -> M:
        """Construct while decoding: a validation failure is a :class:`DecodeError`."""
        try:
            return cls(**kwargs)
        except FieldRangeError as exc:
            raise DecodeError(f"{cls.NAME}: {exc}") from exc

    def to_fields(self) -> dict[str, Any]:
        """The JSON ``fields`` object of ``vectors/README.md``."""
        out: dict[str, Any] = {}
        for f in dataclasses.fields(self):  # type: ignore[arg-type]
            out[f.name] = to_json(getattr(self, f.name))
        return out

    @classmethod
    def from_fields(cls: type[M], fields: Mapping[str, Any]) -> M:
        """Inverse of :meth:`to_fields` (JSON names of enums accepted)."""
        kwargs: dict[str, Any] = {}
        hints = {f.name: f for f in dataclasses.fields(cls)}  # type: ignore[arg-type]
        for key, value in fields.items():
            if key not in hints:
                raise FieldRangeError(key, value, f"a field of {cls.NAME}: {', '.join(hints)}")
            kwargs[key] = value
        return cls(**kwargs)


def to_json(value: Any) -> Any:
    if isinstance(value, DjirEnum):
        return _json_name(value)
    if isinstance(value, (bytes, bytearray)):
        return bytes(value).hex()
    if isinstance(value, (list, tuple)):
        return [v.to_fields() if isinstance(v, Message) or hasattr(v, "to_fields") else to_json(v) for v in value]
    return value


def enum_field(obj: object, field: str, cls: type[E]) -> None:
    """Validate/coerce enum attribute ``field`` of message ``obj`` in place."""
    value = getattr(obj, field)
    if type(value) is int:
        # Fast path (every decoded message): a known value, looked up without Enum.__call__.
        member = cls._value2member_map_.get(value)
        if member is not None:
            set_field(obj, field, member)
            return
    allow = bool(getattr(obj, "ALLOW_UNKNOWN", False))
    set_field(obj, field, _from_json_name(cls, field, value, allow))


class Command(Message):
    """A command frame's payload, host to gimbal (``encode`` omits CmdSet/CmdID)."""

    #: Whether the gimbal answers this command.
    HAS_REPLY: ClassVar[bool] = True

    def expects_reply(self) -> bool:
        """Whether the gimbal answers this particular command."""
        return self.HAS_REPLY


class Push(Command):
    """A command frame the gimbal sends on its own (0E/08, 0E/10): never answered."""

    HAS_REPLY: ClassVar[bool] = False
    ALLOW_UNKNOWN: ClassVar[bool] = True


class Reply(Message):
    """A reply body (starting with the return code)."""

    ALLOW_UNKNOWN: ClassVar[bool] = True
    return_code: ReturnCode

    @property
    def ok(self) -> bool:
        return self.return_code == ReturnCode.SUCCESS


@dataclasses.dataclass(frozen=True, slots=True)
class StatusReply(Reply):
    """A reply that is only a return code (and the form any failed reply may take)."""

    NAME: ClassVar[str] = "status"
    return_code: ReturnCode = ReturnCode.SUCCESS

    def __post_init__(self) -> None:
        enum_field(self, "return_code", ReturnCode)

    def encode(self) -> bytes:
        return bytes([self.return_code])

    @classmethod
    def decode(cls, data: bytes) -> StatusReply:
        need_len(cls.NAME, data, 1)
        if cls is StatusReply:
            # Frozen values: one shared instance per return code (a quarter of all replies).
            shared = _STATUS_REPLIES.get(data[0])
            if shared is None:
                shared = _STATUS_REPLIES[data[0]] = cls(return_code=ReturnCode(data[0]))
            return shared
        return cls._build(return_code=data[0])


_STATUS_REPLIES: dict[int, StatusReply] = {}
