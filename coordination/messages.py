"""The coordination message each robot broadcasts at 5 Hz, and its binary wire format.

A message is bytes on the wire (little-endian, 63 bytes in version 3):

    offset size  field
    0      2     magic b"SW"
    2      1     version (3)
    3      1     team (index into arena.dimensions.TEAMS: 0 blue, 1 red)
    4      1     sender (player number, 1..MAX_PLAYERS)
    5      1     role (Role value; 0 = no role yet)
    6      1     flags (bit 0: the ball is the sender's team ball, not its own sighting)
    7      4     sequence number (uint32, wraps)
    11     8     send time (float64, game seconds)
    19     12    pose x, y, heading (float32; team frame, m, m, rad)
    31     8     ball x, y (float32; team frame, m; 0 when no estimate)
    39     4     ball age (float32, s; +inf when the sender has no estimate)
    43     4     ball confidence (float32, [0, 1])
    47     4     ball distance (float32, m; from the ball above; +inf if unknown)
    51     8     pose uncertainty: position std (m), heading std (rad) (float32; 0 = not given)
    59     4     CRC-32 of bytes 0..58

Version 2 added the flags byte: a robot that has lost sight of the ball still
tells its distance to the ball its global model holds (paper §3: "an estimation
of its distance to the ball"), flagged, so that receivers use it for the
utilities but not as a fresh sighting in their shared ball (no echoes).
Version 3 added the pose's uncertainty (self-localisation, `localisation/`):
the standard deviations of the sender's position and heading estimate.

**Relayed rows** (`[coordination] relay_rows`, docs/coordination.md, "Seventh
round"): with flags bit 1 set, the fixed part is followed by a relay block, and
the CRC-32 comes after it and covers everything before it:

    59     1     n, the number of relayed rows (1..MAX_RELAYED)
    60     55·n  rows, each the fields of a teammate's latest message as the
                 sender holds it: sender (uint8), role (uint8), flags (uint8,
                 bit 0 only), sequence (uint32), send time (float64, the row's
                 original one), pose x, y, heading, ball x, y, ball age,
                 confidence, distance, position std, heading std (float32)
    60+55n 4     CRC-32 of bytes 0..59+55n

A relayed row holds exactly the bits its sender broadcast (floats already
float32, the send time float64), so a robot that holds it by relay holds the
same row as one that heard it directly, and the two compute the same matrix.
A message with three relayed rows (a team of four) is 229 bytes; at most
`MAX_RELAYED` rows keep any message within 508 bytes, the UDP payload that a
576-byte IP datagram always carries (576 less 60 bytes of IP and 8 of UDP
header: the bound the SPL standard message, version 7, was sized to; the ERS-7
league's UDP over 802.11b set none of its own here). Without the bit a message is the 63 bytes
above, byte for byte.

A relayed row that is malformed (a field out of range, the relaying sender's
own number, a sender twice, a send time after the relaying message's) is
dropped on its own and counted in `CoordinationMessage.relay_dropped` (the
radio adds them to `RadioCounters.dropped_relayed`); the rest of the message
stands. A damaged block in flight fails the outer CRC: the whole copy is
dropped as corrupt.

`decode` never raises anything but a `MessageError` (a ValueError) on bad
input: `TruncatedMessageError` (too short), `CorruptMessageError` (bad magic,
CRC or field), `VersionMismatchError` (intact but another version),
`ForeignTeamError` (intact but from another team than expected).
"""

from __future__ import annotations

import dataclasses
import math
import struct
import zlib

from arena.dimensions import TEAMS
from coordination.roles import MAX_PLAYERS, Role
from coordination.utilities import Point, Pose

MAGIC = b"SW"
VERSION = 3
_BODY = struct.Struct("<2sBBBBBIdffffffffff")  # Everything the CRC covers.
_CRC = struct.Struct("<I")
SIZE = _BODY.size + _CRC.size  # Bytes of one version-3 message.
FLAG_TEAM_BALL = 0x01  # The ball fields are the sender's team ball (its global model), not its own sighting.
FLAG_RELAYED = 0x02  # A relay block (teammates' rows) follows the fixed part.
_ROW = struct.Struct("<BBBIdffffffffff")  # One relayed row: sender, role, flags, seq, send time, 10 floats.
ROW_SIZE = _ROW.size  # 55 bytes.
# Rows one message relays at most: 64 + 55 * 8 = 504 bytes, within the 508-byte UDP payload a
# 576-byte IP datagram always carries (see the module docstring).
MAX_RELAYED = 8
_FLAGS_OFFSET = 6  # Where the flags byte lies (see the layout above).
_MIN_HEADER = 3  # Magic + version: enough to tell a foreign protocol or version from a short message.
_TEAM_INDEX = {name: k for k, name in enumerate(TEAMS)}
_SEQ_MOD = 1 << 32


class MessageError(ValueError):
    """Bytes that are not a valid coordination message for this receiver."""


class CorruptMessageError(MessageError):
    """Bad magic, checksum or field value."""


class TruncatedMessageError(CorruptMessageError):
    """Shorter than a message of its version."""


class VersionMismatchError(MessageError):
    """An intact message of another wire-format version."""


class ForeignTeamError(MessageError):
    """An intact message from another team than the receiver's."""


def _finite(*values: float) -> bool:
    return all(math.isfinite(v) for v in values)


@dataclasses.dataclass(frozen=True, slots=True)
class CoordinationMessage:
    """What one robot tells its teammates: its own pose, its own ball estimate, its role.

    Attributes:
        team: "blue" or "red".
        sender: player number of the sender (1 = goalkeeper).
        seq: sequence number, 0..2**32-1 (the sender counts up by one a message).
        send_time: game time (s) when it was sent.
        pose: sender's (x, y, heading) in the team frame.
        ball: sender's own ball estimate (x, y) in the team frame, or None.
        ball_age: seconds since the sender last saw the ball (inf when ball is None).
        ball_confidence: the sender's confidence in its ball estimate, [0, 1].
        ball_distance: the sender's distance to `ball` (m); inf when unknown.
        role: the role the sender holds now, or None before its first decision.
        team_ball: True when `ball` is not the sender's own sighting but the
            ball of its global model (it has lost sight of the ball): good for
            its utilities, not for fusing into the receiver's shared ball.
        pose_std: standard deviation of the sender's position estimate, m (0: not given).
        heading_std: standard deviation of its heading estimate, rad (0: not given).
        relayed: teammates' latest messages as the sender holds them (`relay_rows`), each
            with its own sender and original send time, without relayed rows of their own;
            at most `MAX_RELAYED`, by sender number.
        relay_dropped: relayed rows `decode` dropped from this copy as malformed (not part
            of the message's value: it is what the receiver found, not what was sent).
    """

    team: str
    sender: int
    seq: int
    send_time: float
    pose: Pose
    ball: Point | None = None
    ball_age: float = math.inf
    ball_confidence: float = 0.0
    ball_distance: float = math.inf
    role: Role | None = None
    team_ball: bool = False
    pose_std: float = 0.0
    heading_std: float = 0.0
    relayed: tuple["CoordinationMessage", ...] = ()
    relay_dropped: int = dataclasses.field(default=0, compare=False)

    def __post_init__(self) -> None:
        if self.team not in _TEAM_INDEX:
            raise ValueError(f"CoordinationMessage.team must be one of {TEAMS}, got {self.team!r}")
        if isinstance(self.sender, bool) or not isinstance(self.sender, int) or not 1 <= self.sender <= MAX_PLAYERS:
            raise ValueError(f"CoordinationMessage.sender must be in 1..{MAX_PLAYERS}, got {self.sender!r}")
        if isinstance(self.seq, bool) or not isinstance(self.seq, int) or not 0 <= self.seq < _SEQ_MOD:
            raise ValueError(f"CoordinationMessage.seq must be in 0..2**32-1, got {self.seq!r}")
        if not math.isfinite(self.send_time):
            raise ValueError(f"CoordinationMessage.send_time must be finite, got {self.send_time!r}")
        if len(self.pose) != 3 or not _finite(*self.pose):
            raise ValueError(f"CoordinationMessage.pose must be 3 finite numbers, got {self.pose!r}")
        if self.ball is not None:
            if len(self.ball) != 2 or not _finite(*self.ball):
                raise ValueError(f"CoordinationMessage.ball must be 2 finite numbers or None, got {self.ball!r}")
            if not (self.ball_age >= 0 and math.isfinite(self.ball_age)):
                raise ValueError(f"CoordinationMessage.ball_age must be finite and >= 0 with a ball, "
                                 f"got {self.ball_age!r}")
        elif self.ball_age != math.inf:
            raise ValueError(f"CoordinationMessage.ball_age must be inf without a ball, got {self.ball_age!r}")
        if not 0.0 <= self.ball_confidence <= 1.0:
            raise ValueError(f"CoordinationMessage.ball_confidence must be in [0, 1], got {self.ball_confidence!r}")
        if not self.ball_distance >= 0:  # inf allowed (unknown); NaN refused.
            raise ValueError(f"CoordinationMessage.ball_distance must be >= 0, got {self.ball_distance!r}")
        if not isinstance(self.team_ball, bool) or (self.team_ball and self.ball is None):
            raise ValueError(f"CoordinationMessage.team_ball must be a bool, True only with a ball, "
                             f"got {self.team_ball!r}")
        if not (self.pose_std >= 0 and self.heading_std >= 0 and _finite(self.pose_std, self.heading_std)):
            raise ValueError(f"CoordinationMessage.pose_std and heading_std must be finite and >= 0, "
                             f"got {self.pose_std!r}, {self.heading_std!r}")
        if self.role is not None and not isinstance(self.role, Role):
            raise ValueError(f"CoordinationMessage.role must be a Role or None, got {self.role!r}")
        if not isinstance(self.relayed, tuple) or len(self.relayed) > MAX_RELAYED:
            raise ValueError(f"CoordinationMessage.relayed must be a tuple of at most {MAX_RELAYED} messages, "
                             f"got {self.relayed!r}")
        seen = set()
        for row in self.relayed:
            problem = _relayed_problem(self, row, seen)
            if problem:
                raise ValueError(f"CoordinationMessage.relayed: {problem}")
            seen.add(row.sender)


def _relayed_problem(outer: CoordinationMessage, row: object, seen: set[int]) -> str | None:
    """Why `row` cannot be relayed in `outer` (None if it can): not a plain message of
    another teammate, relayed twice, or sent after `outer`."""
    if not isinstance(row, CoordinationMessage):
        return f"a row must be a CoordinationMessage, got {type(row).__name__}"
    if row.relayed:
        return f"row of player {row.sender} carries relayed rows of its own"
    if row.team != outer.team:
        return f"row of team {row.team!r} in a message of team {outer.team!r}"
    if row.sender == outer.sender:
        return f"row of the relaying sender {row.sender} itself"
    if row.sender in seen:
        return f"player {row.sender} relayed twice"
    if row.send_time > outer.send_time:
        return f"row of player {row.sender} sent at {row.send_time!r}, after its relaying message ({outer.send_time!r})"
    return None


def encode(message: CoordinationMessage) -> bytes:
    """The message as bytes on the wire (floats are rounded to float32)."""
    flags = (FLAG_TEAM_BALL if message.team_ball else 0) | (FLAG_RELAYED if message.relayed else 0)
    try:
        body = _BODY.pack(MAGIC, VERSION, _TEAM_INDEX[message.team], message.sender, _role_code(message),
                          flags, message.seq, message.send_time, *_floats(message))
        if message.relayed:
            body += bytes([len(message.relayed)]) + b"".join(_pack_row(r) for r in message.relayed)
    except (struct.error, OverflowError) as exc:  # A float beyond float32's range.
        raise ValueError(f"cannot encode {message!r}: {exc}") from None
    return body + _CRC.pack(zlib.crc32(body))


def _role_code(message: CoordinationMessage) -> int:
    return 0 if message.role is None else int(message.role)


def _floats(message: CoordinationMessage) -> tuple[float, ...]:
    """The ten float32 fields, in wire order, of a message or a relayed row (no ball: zeros)."""
    ball = message.ball if message.ball is not None else (0.0, 0.0)
    return (*message.pose, *ball, message.ball_age, message.ball_confidence, message.ball_distance,
            message.pose_std, message.heading_std)


def _pack_row(row: CoordinationMessage) -> bytes:
    return _ROW.pack(row.sender, _role_code(row), FLAG_TEAM_BALL if row.team_ball else 0, row.seq, row.send_time,
                     *_floats(row))


def _crc_ok(data: bytes) -> bool:
    if len(data) < _MIN_HEADER + _CRC.size:
        return False
    return zlib.crc32(data[:-_CRC.size]) == _CRC.unpack_from(data, len(data) - _CRC.size)[0]


def decode(data: bytes, expected_team: str | None = None) -> CoordinationMessage:
    """Parse bytes from the wire; raise a `MessageError` subclass (and nothing else) if they are not valid.

    `expected_team`, when given, makes an intact message of another team a
    `ForeignTeamError`.
    """
    if not isinstance(data, (bytes, bytearray, memoryview)):
        raise CorruptMessageError(f"a message is bytes, got {type(data).__name__}")
    data = bytes(data)
    if len(data) < _MIN_HEADER:
        raise TruncatedMessageError(f"{len(data)} bytes is shorter than any message header")
    if data[:2] != MAGIC:
        raise CorruptMessageError(f"bad magic {data[:2]!r}")
    version = data[2]
    if version != VERSION:
        # Only an intact message of another version is a version mismatch; a damaged one is corrupt.
        if not _crc_ok(data):
            raise CorruptMessageError(f"bad checksum (version byte {version})")
        raise VersionMismatchError(f"wire-format version {version}, expected {VERSION}")
    if len(data) < SIZE:
        raise TruncatedMessageError(f"{len(data)} bytes, a version-{VERSION} message has {SIZE}")
    relaying = bool(data[_FLAGS_OFFSET] & FLAG_RELAYED)
    n = data[_BODY.size] if relaying else 0
    size = SIZE + 1 + n * ROW_SIZE if relaying else SIZE
    if len(data) < size:
        raise TruncatedMessageError(f"{len(data)} bytes, a version-{VERSION} message with {n} relayed rows "
                                    f"has {size}")
    if len(data) > size:
        raise CorruptMessageError(f"{len(data)} bytes, a version-{VERSION} message has {size}")
    if not _crc_ok(data):
        raise CorruptMessageError("bad checksum")
    (_, _, team_index, sender, role_code, flags, seq, send_time, x, y, heading, bx, by, ball_age, confidence,
     ball_distance, pose_std, heading_std) = _BODY.unpack_from(data)
    if team_index >= len(TEAMS):
        raise CorruptMessageError(f"bad team index {team_index}")
    if role_code != 0 and role_code not in Role._value2member_map_:
        raise CorruptMessageError(f"bad role code {role_code}")
    if flags & ~(FLAG_TEAM_BALL | FLAG_RELAYED):
        raise CorruptMessageError(f"bad flags {flags:#04x}")
    if relaying and not 1 <= n <= MAX_RELAYED:
        raise CorruptMessageError(f"bad relayed row count {n} (1..{MAX_RELAYED})")
    try:
        message = _message(TEAMS[team_index], sender, role_code, flags & FLAG_TEAM_BALL, seq, send_time,
                           (x, y, heading, bx, by, ball_age, confidence, ball_distance, pose_std, heading_std))
    except ValueError as exc:
        raise CorruptMessageError(f"bad field: {exc}") from None
    if expected_team is not None and message.team != expected_team:
        raise ForeignTeamError(f"message from team {message.team!r}, receiver is on {expected_team!r}")
    if relaying:
        rows, seen = [], set()
        for k in range(n):
            row = _unpack_row(message, data, _BODY.size + 1 + k * ROW_SIZE)
            if row is None or _relayed_problem(message, row, seen) is not None:
                continue  # Malformed: dropped on its own, counted below.
            seen.add(row.sender)
            rows.append(row)
        message = dataclasses.replace(message, relayed=tuple(rows), relay_dropped=n - len(rows))
    return message


def _message(team: str, sender: int, role_code: int, team_ball: int, seq: int, send_time: float,
             floats: tuple[float, ...]) -> CoordinationMessage:
    """A message from its decoded fields; ValueError if a field is bad."""
    x, y, heading, bx, by, ball_age, confidence, ball_distance, pose_std, heading_std = floats
    if role_code != 0 and role_code not in Role._value2member_map_:
        raise ValueError(f"bad role code {role_code}")
    has_ball = ball_age != math.inf
    return CoordinationMessage(
            team=team, sender=sender, seq=seq, send_time=send_time, pose=(x, y, heading),
            ball=(bx, by) if has_ball else None, ball_age=ball_age, ball_confidence=confidence,
            ball_distance=ball_distance, role=Role(role_code) if role_code else None,
            team_ball=bool(team_ball) and has_ball, pose_std=pose_std, heading_std=heading_std)


def _unpack_row(outer: CoordinationMessage, data: bytes, offset: int) -> CoordinationMessage | None:
    """The relayed row at `offset`, or None when a field is bad."""
    sender, role_code, flags, seq, send_time, *floats = _ROW.unpack_from(data, offset)
    if flags & ~FLAG_TEAM_BALL:
        return None
    try:
        return _message(outer.team, sender, role_code, flags & FLAG_TEAM_BALL, seq, send_time, tuple(floats))
    except ValueError:
        return None
