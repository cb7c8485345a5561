"""TLS for https:// and wss:// (a Quest's browser only opens WebXR pages and sockets over TLS): the
server context, and ``--tls auto``'s self-signed certificate for this machine's addresses.

``cryptography`` is imported only when ``--tls auto`` runs.
"""

from __future__ import annotations

import datetime
import ipaddress
import os
import socket
import ssl
from collections.abc import Sequence
from dataclasses import dataclass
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


# ------------------------------------------------------------------------------- --tls auto

VALID_DAYS = 365
RENEW_BEFORE_DAYS = 30


def tls_dir() -> Path:
    """Where ``--tls auto`` keeps its certificate: ``$AHEAD_TLS_DIR``, else the per-user data folder."""
    if env := os.environ.get("AHEAD_TLS_DIR"):
        return Path(env)
    data = os.environ.get("XDG_DATA_HOME") or str(Path.home() / ".local" / "share")
    return Path(data) / "ahead" / "tls"


@dataclass(frozen=True)
class AutoCertificate:
    cert: Path
    key: Path
    created: bool  # False: an existing certificate still covered every address and was reused


def auto_certificate(
    directory: Path | None = None,
    *,
    addresses: Sequence[str] | None = None,
    now: datetime.datetime | None = None,
) -> AutoCertificate:
    """A self-signed certificate (and its key, mode 0600) for localhost, 127.0.0.1 and *addresses*
    (default: this machine's LAN IPv4 addresses), made once and reused until it misses an address or
    expires within 30 days. A headset's browser warns about it once, then proceeds."""
    from ahead.server.web import lan_addresses

    folder = directory or tls_dir()
    cert, key = folder / "cert.pem", folder / "key.pem"
    now = now or datetime.datetime.now(datetime.UTC)
    ips = sorted({"127.0.0.1", *(lan_addresses() if addresses is None else addresses)})
    if _still_good(cert, key, ips, now):
        return AutoCertificate(cert, key, created=False)
    try:
        folder.mkdir(parents=True, exist_ok=True, mode=0o700)
        cert_pem, key_pem = _make_self_signed(ips, now)
        _write(key, key_pem, 0o600)
        _write(cert, cert_pem, 0o644)
    except OSError as exc:
        raise ConfigError(
            f"--tls auto cannot write its certificate to {folder} ({exc.strerror}); "
            "set AHEAD_TLS_DIR to a writable folder or pass --tls-cert/--tls-key"
        ) from None
    return AutoCertificate(cert, key, created=True)


def _still_good(cert: Path, key: Path, ips: Sequence[str], now: datetime.datetime) -> bool:
    from cryptography import x509
    from cryptography.hazmat.primitives import serialization

    try:
        certificate = x509.load_pem_x509_certificate(cert.read_bytes())
        private = serialization.load_pem_private_key(key.read_bytes(), password=None)
        san = certificate.extensions.get_extension_for_class(x509.SubjectAlternativeName).value
    except (OSError, ValueError, x509.ExtensionNotFound):
        return False  # missing, unreadable or not ours: make a new one
    covered = {str(ip) for ip in san.get_values_for_type(x509.IPAddress)}
    same_key = private.public_key().public_bytes(
        serialization.Encoding.DER, serialization.PublicFormat.SubjectPublicKeyInfo
    ) == certificate.public_key().public_bytes(
        serialization.Encoding.DER, serialization.PublicFormat.SubjectPublicKeyInfo
    )
    fresh = certificate.not_valid_after_utc - now > datetime.timedelta(days=RENEW_BEFORE_DAYS)
    return same_key and fresh and set(ips) <= covered


def _make_self_signed(ips: Sequence[str], now: datetime.datetime) -> tuple[bytes, bytes]:
    from cryptography import x509
    from cryptography.hazmat.primitives import hashes, serialization
    from cryptography.hazmat.primitives.asymmetric import ec
    from cryptography.x509.oid import ExtendedKeyUsageOID, NameOID

    private = ec.generate_private_key(ec.SECP256R1())
    name = x509.Name([x509.NameAttribute(NameOID.COMMON_NAME, f"AHEAD on {socket.gethostname()}"[:64])])
    san = x509.SubjectAlternativeName(
        [x509.DNSName("localhost"), *(x509.IPAddress(ipaddress.ip_address(ip)) for ip in ips)]
    )
    public = private.public_key()
    certificate = (
        x509.CertificateBuilder()
        .subject_name(name)
        .issuer_name(name)
        .public_key(public)
        .serial_number(x509.random_serial_number())
        .not_valid_before(now - datetime.timedelta(minutes=5))
        .not_valid_after(now + datetime.timedelta(days=VALID_DAYS))
        .add_extension(san, critical=False)
        .add_extension(x509.BasicConstraints(ca=False, path_length=None), critical=True)
        .add_extension(
            x509.KeyUsage(
                digital_signature=True,
                content_commitment=False,
                key_encipherment=False,
                data_encipherment=False,
                key_agreement=False,
                key_cert_sign=False,
                crl_sign=False,
                encipher_only=False,
                decipher_only=False,
            ),
            critical=True,
        )
        .add_extension(x509.ExtendedKeyUsage([ExtendedKeyUsageOID.SERVER_AUTH]), critical=False)
        .add_extension(x509.SubjectKeyIdentifier.from_public_key(public), critical=False)
        .sign(private, hashes.SHA256())
    )
    key_pem = private.private_bytes(
        serialization.Encoding.PEM, serialization.PrivateFormat.PKCS8, serialization.NoEncryption()
    )
    return certificate.public_bytes(serialization.Encoding.PEM), key_pem


def _write(path: Path, data: bytes, mode: int) -> None:
    """Write *data* to a temporary file of *mode* beside *path*, then rename it over *path*."""
    tmp = path.with_name(f".{path.name}.tmp")
    fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, mode)
    try:
        os.fchmod(fd, mode)  # an old temporary file keeps its mode through O_CREAT
        os.write(fd, data)
    finally:
        os.close(fd)
    os.replace(tmp, path)
