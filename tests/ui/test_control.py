"""The control lock and the access token: one controller, explicit take and release."""

from __future__ import annotations

from costeer.ui.control import ControlLock, new_token


def test_one_holder_at_a_time() -> None:
    lock = ControlLock()
    assert lock.take(1) and lock.holds(1)
    assert not lock.take(2) and lock.holder == 1
    assert not lock.release(2) and lock.holds(1)
    assert lock.release(1) and lock.holder is None
    assert lock.take(2) and lock.status(1).holder == 2 and not lock.status(1).is_holder


def test_disconnect_releases_control() -> None:
    lock = ControlLock()
    lock.take(3)
    lock.forget(3)
    assert lock.holder is None


def test_token_required_before_control() -> None:
    token = new_token()
    lock = ControlLock(token)
    assert lock.token_required and not lock.is_authorised(1)
    assert not lock.take(1)
    assert not lock.authorise(1, "wrong") and not lock.authorise(1, None)
    assert lock.authorise(1, token) and lock.take(1)
    lock.forget(1)
    assert not lock.is_authorised(1)


def test_no_token_means_everyone_is_authorised() -> None:
    lock = ControlLock()
    assert lock.is_authorised(7) and lock.authorise(7, None)


def test_tokens_are_fresh() -> None:
    assert len({new_token() for _ in range(20)}) == 20
