"""The robot's own URDF, read over the Franka Control Interface's command channel.

libfranka builds its dynamics model client-side from the URDF the robot serves (protocol
version 10, command ``GetRobotModel``), but pylibfranka 0.21 binds no call that returns that
URDF. This asks for it directly, on a short connection of its own before pylibfranka
connects: ``Connect`` (protocol version, a UDP port for the state stream, which is bound and
ignored), then ``GetRobotModel``; the answer is a status byte and the URDF as UTF-8.

Wire format (little-endian, packed, as libfranka's ``research_interface::robot``): every
message starts with a 12-byte header ``(command: u32, command_id: u32, size: u32)``, ``size``
counting the header.
"""

from __future__ import annotations

import socket
import struct

from configs.errors import RgcError

COMMAND_PORT = 1337
PROTOCOL_VERSION = 10  # libfranka 0.21's research_interface::robot::kVersion
_CONNECT, _GET_ROBOT_MODEL = 0, 11
_HEADER = struct.Struct("<III")


class RobotConnectionError(RgcError):
    """The robot could not be reached or answered outside the protocol."""


def fetch_urdf(host: str, timeout: float = 5.0) -> str:
    """The URDF that the robot at ``host`` serves.

    Raises:
        RobotConnectionError: no robot answers at ``host``, it speaks another protocol
            version, or it refuses the model.
    """
    udp = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    try:
        udp.bind(("", 0))
        with socket.create_connection((host, COMMAND_PORT), timeout=timeout) as tcp:
            tcp.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
            _send(tcp, _CONNECT, 1, struct.pack("<HH", PROTOCOL_VERSION, udp.getsockname()[1]))
            status, version = struct.unpack("<BH", _receive(tcp, _CONNECT, host)[:3])
            if status != 0:
                raise RobotConnectionError(
                    f"robot {host}: speaks FCI protocol version {version}, this client "
                    f"{PROTOCOL_VERSION} (libfranka 0.21): update the robot's system or pylibfranka"
                )
            _send(tcp, _GET_ROBOT_MODEL, 2, b"")
            payload = _receive(tcp, _GET_ROBOT_MODEL, host)
    except OSError as exc:
        raise RobotConnectionError(
            f"robot {host}: cannot connect to port {COMMAND_PORT} ({exc.strerror or exc}); "
            "is FCI activated in Desk and the robot reachable?"
        ) from None
    finally:
        udp.close()
    if not payload or payload[0] != 0:
        raise RobotConnectionError(f"robot {host}: refused to serve its model (GetRobotModel)")
    return payload[1:].decode("utf-8")


def _send(sock: socket.socket, command: int, command_id: int, body: bytes) -> None:
    sock.sendall(_HEADER.pack(command, command_id, _HEADER.size + len(body)) + body)


def _receive(sock: socket.socket, command: int, host: str) -> bytes:
    """The payload of the next message, which must answer ``command``."""
    got, _, size = _HEADER.unpack(_exactly(sock, _HEADER.size, host))
    payload = _exactly(sock, size - _HEADER.size, host)
    if got != command:
        raise RobotConnectionError(f"robot {host}: answered command {got}, expected {command}")
    return payload


def _exactly(sock: socket.socket, n: int, host: str) -> bytes:
    data = bytearray()
    while len(data) < n:
        chunk = sock.recv(n - len(data))
        if not chunk:
            raise RobotConnectionError(f"robot {host}: closed the connection mid-message")
        data.extend(chunk)
    return bytes(data)
