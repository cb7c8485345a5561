"""wss:// with a certificate made for the test, and the non-loopback bind rule."""

from __future__ import annotations

import shutil
import ssl
from pathlib import Path
from typing import Any

import pytest

from ahead.client import HeadsetClient
from ahead.config import load_config
from ahead.errors import ConfigError

pytestmark = pytest.mark.skipif(shutil.which("openssl") is None, reason="needs the openssl command")


async def test_wss_handshake(running_service: Any, certificate: tuple[Path, Path]) -> None:
    cert, key = certificate
    async with running_service(server__tls_cert=str(cert), server__tls_key=str(key)) as service:
        assert service.url.startswith("wss://")
        ctx = ssl.create_default_context(cafile=str(cert))
        async with HeadsetClient(service.url, ssl=ctx) as client:
            assert client.received.welcome is not None
        # A plain ws:// client cannot talk to a TLS server.
        with pytest.raises(Exception):  # noqa: B017 - the exact error depends on where the handshake breaks
            async with HeadsetClient(service.url.replace("wss://", "ws://")):
                pass


def test_tls_needs_cert_and_key(certificate: tuple[Path, Path]) -> None:
    with pytest.raises(ConfigError, match="tls_cert and tls_key go together"):
        load_config(None, {"server.tls_cert": str(certificate[0])})


def test_missing_certificate_file_is_a_clear_error(tmp_path: Path) -> None:
    from ahead.server.tls import server_context

    with pytest.raises(ConfigError, match="does not exist"):
        server_context(tmp_path / "nope.pem", tmp_path / "nope.key")


@pytest.mark.parametrize("host", ["0.0.0.0", "192.168.1.20", "::"])
def test_non_loopback_bind_needs_a_token_or_insecure(host: str) -> None:
    with pytest.raises(ConfigError, match="auth_token"):
        load_config(None, {"server.host": host})
    assert load_config(None, {"server.host": host, "server.auth_token": "a-long-token"}).server.host == host
    assert load_config(None, {"server.host": host, "server.insecure": True}).server.insecure
