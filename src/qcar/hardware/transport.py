"""How datagrams move between host and target: an interface and its UDP and in-memory implementations.

The protocol (:mod:`qcar.hardware.protocol`) only needs "send one datagram"
and "receive one datagram within a timeout", so another link (a serial line
with framing, a vendor DAQ API) is a new :class:`Transport` subclass and
nothing else changes.

Security: :class:`UdpTransport` binds to loopback unless told otherwise and
accepts datagrams only from its configured peer; others are dropped and
counted in ``stats["foreign_dropped"]``.

Examples
--------
>>> from qcar.hardware.transport import MemoryTransport
>>> a, b = MemoryTransport.pair()
>>> a.send(b"ping"); b.recv(0.1)
b'ping'
>>> b.recv(0.0) is None
True
"""

from __future__ import annotations

import abc
import ipaddress
import queue
import socket
import time
from typing import Any

from qcar.hardware.protocol import MAX_DATAGRAM

__all__ = ["LOOPBACK", "ipv4", "TransportError", "Transport", "UdpTransport", "MemoryTransport"]

LOOPBACK = "127.0.0.1"


class TransportError(OSError):
    """The link cannot be opened or used (the message names the address or setting)."""


class Transport(abc.ABC):
    """One datagram per message, unreliable, unordered (UDP semantics).

    Attributes
    ----------
    stats : dict of str to int
        Counters of the link (at least ``sent``, ``received`` and
        ``foreign_dropped``); :meth:`describe` reports them.
    """

    stats: dict[str, int]

    @abc.abstractmethod
    def send(self, data: bytes) -> None:
        """Send one datagram to the peer (never blocks for long; loss is allowed).

        Parameters
        ----------
        data : bytes
            The datagram.
        """

    @abc.abstractmethod
    def recv(self, timeout_s: float) -> bytes | None:
        """One datagram from the peer, or None if none arrived within ``timeout_s`` (0: poll).

        Parameters
        ----------
        timeout_s : float
            Longest wait [s]; 0 returns at once.

        Returns
        -------
        bytes or None
            The datagram, or None on timeout.
        """

    @abc.abstractmethod
    def close(self) -> None:
        """Release the link; further use raises."""

    def describe(self) -> dict[str, Any]:
        """The link's kind and counters, for a recording's metadata.

        Returns
        -------
        dict
            ``{"transport": <class name>, **stats}``.
        """
        return {"transport": type(self).__name__, **self.stats}

    def __enter__(self) -> "Transport":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def ipv4(address: str) -> ipaddress.IPv4Address:
    """An IPv4 address from its dotted-quad text; host names are refused (nothing is resolved).

    Parameters
    ----------
    address : str
        E.g. ``"127.0.0.1"``.

    Returns
    -------
    ipaddress.IPv4Address
        The address.

    Raises
    ------
    ValueError
        ``address`` is not an IPv4 address in dotted-quad form.
    """
    return ipaddress.IPv4Address(address)


def _check_address(address: str, what: str, allow_remote: bool) -> None:
    try:
        ip = ipv4(address)
    except ValueError:
        raise TransportError(f"{what} {address!r}: expected an IPv4 address (dotted quad; host names are not "
                             "resolved)") from None
    if not allow_remote and not ip.is_loopback:
        raise TransportError(f"{what} {address!r} is not loopback; set allow_remote (rig config "
                             "host.allow_remote: true) to use a lab network")


class UdpTransport(Transport):
    """UDP/IPv4 datagrams between ``local`` and ``peer``.

    Parameters
    ----------
    local : (str, int)
        Address and port to bind; port 0 picks a free one (see :attr:`local_address`).
        Binding anything but loopback needs ``allow_remote=True``: a rig on a
        lab network is a deliberate choice, never a default.
    peer : (str, int) or None
        The only address datagrams are accepted from and sent to.  ``None``
        (emulator only) locks onto the sender of the first datagram that
        :meth:`lock_peer` is called with.
    allow_remote : bool
        Permit non-loopback ``local`` and ``peer`` addresses.

    Raises
    ------
    TransportError
        ``local`` or ``peer`` is not an IPv4 address, or not loopback while
        ``allow_remote`` is false, or the address cannot be bound.
    """

    def __init__(self, local: tuple[str, int] = (LOOPBACK, 0), peer: tuple[str, int] | None = None,
                 allow_remote: bool = False) -> None:
        _check_address(local[0], "bind address", allow_remote)
        if peer is not None:
            _check_address(peer[0], "rig address", allow_remote)
        self.peer = None if peer is None else (str(peer[0]), int(peer[1]))
        self._sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        try:
            self._sock.bind((local[0], int(local[1])))
        except OSError as exc:
            self._sock.close()
            raise TransportError(f"cannot bind UDP {local[0]}:{local[1]} ({exc})") from None
        self.stats = {"sent": 0, "received": 0, "foreign_dropped": 0}
        self._last_sender: tuple[str, int] | None = None
        self._local = self._sock.getsockname()   # kept for describe() after close

    @property
    def local_address(self) -> tuple[str, int]:
        """The bound address and port (the actual port when 0 was asked for); kept after :meth:`close`."""
        return self._local

    @property
    def last_sender(self) -> tuple[str, int] | None:
        """Sender of the last datagram returned by :meth:`recv` (for an unlocked emulator)."""
        return self._last_sender

    def lock_peer(self, address: tuple[str, int] | None) -> None:
        """Accept datagrams from ``address`` only from now on (emulator: after a valid HELLO); None unlocks.

        Parameters
        ----------
        address : (str, int) or None
            The new peer (also where :meth:`send` sends), or None to accept any sender.
        """
        self.peer = address

    def send(self, data: bytes) -> None:
        """Send one datagram to the peer.

        An ICMP "port unreachable" reported for an earlier datagram is a lost
        packet (counted in ``stats["send_errors"]``); any other send error
        (no route, network down, a bad address) is raised: the datagram was
        not sent.

        Parameters
        ----------
        data : bytes
            The datagram.

        Raises
        ------
        TransportError
            No peer address is set yet, or the operating system refused to send.
        """
        if self.peer is None:
            raise TransportError("UdpTransport.send: no peer address yet")
        try:
            self._sock.sendto(data, self.peer)
            self.stats["sent"] += 1
        except ConnectionRefusedError:
            # UDP semantics: the target's port was closed for an earlier datagram; this one may still arrive.
            self.stats["send_errors"] = self.stats.get("send_errors", 0) + 1
        except OSError as exc:
            self.stats["send_errors"] = self.stats.get("send_errors", 0) + 1
            raise TransportError(f"cannot send to {self.peer[0]}:{self.peer[1]}: {exc.strerror or exc}") from None

    def recv(self, timeout_s: float) -> bytes | None:
        """One datagram from the peer within ``timeout_s``; datagrams of other senders are dropped and counted.

        Parameters
        ----------
        timeout_s : float
            Longest wait [s]; 0 (or less) polls.

        Returns
        -------
        bytes or None
            The datagram, or None if none from the peer arrived in time.
        """
        deadline = time.monotonic() + max(0.0, timeout_s)
        while True:
            remaining = deadline - time.monotonic()
            self._sock.settimeout(max(0.0, remaining))
            try:
                data, addr = self._sock.recvfrom(MAX_DATAGRAM + 1)
            except (socket.timeout, BlockingIOError):
                return None
            except ConnectionRefusedError:
                # Linux reports an earlier ICMP "port unreachable" here; nothing was received.
                if remaining <= 0:
                    return None
                continue
            if self.peer is not None and addr != self.peer:
                self.stats["foreign_dropped"] += 1
                if remaining <= 0:
                    return None
                continue
            self.stats["received"] += 1
            self._last_sender = addr
            return data

    def close(self) -> None:
        """Close the socket."""
        self._sock.close()

    def describe(self) -> dict[str, Any]:
        """Kind, counters, local and peer address, for a recording's metadata.

        Returns
        -------
        dict
            :meth:`Transport.describe` plus ``local`` and ``peer`` (``[address, port]`` or None).
        """
        return {**super().describe(), "local": list(self.local_address),
                "peer": None if self.peer is None else list(self.peer)}


class MemoryTransport(Transport):
    """An in-process pair of queues (unit tests; no sockets, no timing).

    Parameters
    ----------
    inbox : queue.Queue of bytes
        Where :meth:`recv` takes datagrams from.
    outbox : queue.Queue of bytes
        Where :meth:`send` puts them (the other end's ``inbox``).
    """

    def __init__(self, inbox: "queue.Queue[bytes]", outbox: "queue.Queue[bytes]") -> None:
        self._in, self._out = inbox, outbox
        self.stats = {"sent": 0, "received": 0, "foreign_dropped": 0}
        self.closed = False

    @classmethod
    def pair(cls) -> tuple["MemoryTransport", "MemoryTransport"]:
        """Two connected ends: what one sends, the other receives.

        Returns
        -------
        tuple of (MemoryTransport, MemoryTransport)
            The two ends.
        """
        a: queue.Queue[bytes] = queue.Queue()
        b: queue.Queue[bytes] = queue.Queue()
        return cls(a, b), cls(b, a)

    def send(self, data: bytes) -> None:
        """Put a copy of ``data`` in the other end's inbox (nothing is lost).

        Parameters
        ----------
        data : bytes
            The datagram.

        Raises
        ------
        TransportError
            This end is closed.
        """
        if self.closed:
            raise TransportError("MemoryTransport is closed")
        self._out.put(bytes(data))
        self.stats["sent"] += 1

    def recv(self, timeout_s: float) -> bytes | None:
        """The next datagram in the inbox, waiting up to ``timeout_s``.

        Parameters
        ----------
        timeout_s : float
            Longest wait [s]; 0 (or less) polls.

        Returns
        -------
        bytes or None
            The datagram, or None if the inbox stayed empty.

        Raises
        ------
        TransportError
            This end is closed.
        """
        if self.closed:
            raise TransportError("MemoryTransport is closed")
        try:
            data = self._in.get(timeout=timeout_s) if timeout_s > 0 else self._in.get_nowait()
        except queue.Empty:
            return None
        self.stats["received"] += 1
        return data

    def close(self) -> None:
        """Mark this end closed; later :meth:`send` and :meth:`recv` raise :class:`TransportError`."""
        self.closed = True
