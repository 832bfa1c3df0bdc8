"""Who may command the robot: access tokens and the single control lock.

Any number of browsers may watch the operator station; exactly one of them at a time holds
control and may send motion commands, plan, execute or switch autonomy. Control is taken and
released explicitly (a disconnect releases it too). When the station is served with an access
token (required off loopback), a client must present the token before it may take control,
plan, or press Stop; watching needs no token.
"""

from __future__ import annotations

import hmac
import secrets
import threading
from dataclasses import dataclass

__all__ = ["ControlLock", "ControlStatus", "new_token"]


def new_token() -> str:
    """A fresh random access token (URL-safe, 128 bits)."""
    return secrets.token_urlsafe(16)


@dataclass(frozen=True)
class ControlStatus:
    """What one client may do, for its panel."""

    authorised: bool
    """It presented the token (or none is required)."""
    holder: int | None
    """The client id holding control, None when nobody does."""
    is_holder: bool


class ControlLock:
    """Thread-safe token check and control lock over client ids."""

    def __init__(self, token: str | None = None):
        self._token = token
        self._authorised: set[int] = set()
        self._holder: int | None = None
        self._lock = threading.Lock()

    @property
    def token_required(self) -> bool:
        return self._token is not None

    def authorise(self, client: int, token: str | None) -> bool:
        """Record ``client`` as authorised when ``token`` matches (constant-time compare)."""
        ok = self._token is None or (
            token is not None and hmac.compare_digest(token.encode(), self._token.encode()))
        if ok:
            with self._lock:
                self._authorised.add(client)
        return ok

    def trust(self, client: int) -> None:
        """Authorise a client without a token (a device on the station's own computer)."""
        with self._lock:
            self._authorised.add(client)

    def is_authorised(self, client: int) -> bool:
        return self._token is None or client in self._authorised

    def take(self, client: int) -> bool:
        """Take control if authorised and nobody else holds it; True when ``client`` holds it."""
        if not self.is_authorised(client):
            return False
        with self._lock:
            if self._holder is None:
                self._holder = client
            return self._holder == client

    def release(self, client: int) -> bool:
        """Release control if ``client`` holds it; True when it did."""
        with self._lock:
            if self._holder == client:
                self._holder = None
                return True
            return False

    def forget(self, client: int) -> None:
        """A client disconnected: drop its authorisation and any control it held."""
        with self._lock:
            self._authorised.discard(client)
            if self._holder == client:
                self._holder = None

    def holds(self, client: int) -> bool:
        return self._holder is not None and self._holder == client

    def require(self, client: int) -> None:
        """Raise the station's one-line answer unless ``client`` holds control."""
        from costeer.errors import InputError

        if not self.is_authorised(client):
            raise InputError("not authorised: open the page with ?token=... or enter the token")
        if not self.holds(client):
            raise InputError("take control first (Control > Take control)")

    def take_or_refuse(self, client: int) -> None:
        """Give ``client`` control, or raise the one-line answer saying why not."""
        from costeer.errors import InputError

        if not self.is_authorised(client):
            raise InputError("not authorised: enter the access token first")
        if not self.take(client):
            raise InputError(f"client {self._holder} holds control; they must release it")

    @property
    def holder(self) -> int | None:
        return self._holder

    def status(self, client: int) -> ControlStatus:
        holder = self._holder
        return ControlStatus(self.is_authorised(client), holder, holder == client)
