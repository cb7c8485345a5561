"""TLS for wss:// (a Quest's browser only opens WebXR pages and sockets over TLS)."""

from __future__ import annotations

import ssl
from pathlib import Path

from ahead.errors import ConfigError


def server_context(cert: Path, key: Path) -> ssl.SSLContext:
    ctx = ssl.SSLContext(ssl.PROTOCOL_TLS_SERVER)
    ctx.minimum_version = ssl.TLSVersion.TLSv1_2
    try:
        ctx.load_cert_chain(certfile=str(cert), keyfile=str(key))
    except FileNotFoundError as exc:
        raise ConfigError(f"server.tls_cert/tls_key: {exc.filename} does not exist") from None
    except ssl.SSLError as exc:
        raise ConfigError(
            f"server.tls_cert/tls_key cannot be loaded ({exc}); give a PEM cert and its key"
        ) from None
    return ctx
