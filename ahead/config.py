"""Service configuration: YAML files under configs/, validated by pydantic, overridden by CLI flags.

Every model forbids unknown keys, so a misspelt key is an error that names it. Plugin blocks
(``intent``, ``robot``) are validated by the chosen plugin's own ``Config`` model.
"""

from __future__ import annotations

import ipaddress
import json
from pathlib import Path
from typing import Any
from urllib.parse import urlsplit

import numpy as np
import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator

from ahead.control.policy import PhaseThresholds as PhaseThresholds  # re-exported: config's blocks
from ahead.control.policy import PolicyConfig, ThresholdsConfig
from ahead.core.frames import Calibration
from ahead.errors import ConfigError
from ahead.plugins import CAMERA, INTENT, INTERFACE, ROBOT, PluginConfig

DEFAULT_CONFIG = Path(__file__).resolve().parent.parent / "configs" / "default.yaml"


def is_loopback(host: str) -> bool:
    """``localhost`` or a loopback address (a bind that only this machine can reach)."""
    if host == "localhost":
        return True
    try:
        return ipaddress.ip_address(host).is_loopback
    except ValueError:
        return False


def _is_origin(origin: str) -> bool:
    parts = urlsplit(origin)
    return parts.scheme in ("http", "https") and bool(parts.hostname) and parts.path in ("", "/")


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class ServerConfig(_Strict):
    host: str = Field(default="127.0.0.1", description="address to bind; loopback unless you add a token")
    port: int = Field(default=8765, ge=0, le=65535, description="0 picks a free port")
    auth_token: str | None = Field(default=None, min_length=8, description="clients must send it in hello")
    insecure: bool = Field(default=False, description="allow a non-loopback bind without a token")
    tls_cert: Path | None = Field(default=None, description="PEM certificate; with tls_key serves wss://")
    tls_key: Path | None = None
    max_message_bytes: int = Field(default=64 * 1024, ge=1024, description="larger messages are refused")
    max_rate_hz: float = Field(default=400.0, gt=0, description="sustained messages/s per connection")
    rate_burst_s: float = Field(
        default=5.0,
        gt=0,
        description="a connection may send max_rate_hz x rate_burst_s messages at once (2000: what backs "
        "up over a 20 s Wi-Fi drop at 90 Hz, all shed but the newest); beyond, max_rate_hz on average",
    )
    max_observers: int = Field(default=4, ge=0)
    operator_hz: float = Field(
        default=30.0,
        ge=0,
        description="observers get the operator's head and hand (`operator` messages) this often; 0: never",
    )
    hello_timeout_s: float = Field(
        default=10.0, gt=0, description="a connection without an accepted hello by then is closed"
    )
    max_pending: int = Field(
        default=64,
        ge=1,
        description="connections without an accepted hello, in all; a newer one evicts the oldest of the "
        "address with the most",
    )
    max_pending_per_address: int = Field(
        default=16,
        ge=1,
        description="connections without an accepted hello from one address; a newer one evicts the oldest",
    )
    fragment_timeout_s: float = Field(
        default=5.0,
        gt=0,
        description="a message whose first fragment arrived this long ago and that is still unfinished "
        "closes its connection (1008); silence between messages is never timed",
    )
    max_send_buffer_bytes: int = Field(
        default=256 * 1024,
        ge=4096,
        description="a message to a client whose connection still holds more than this, unsent, is "
        "dropped and counted (a peer that stops reading never slows the pipeline or the arm)",
    )
    max_clock_jump_s: float = Field(
        default=5.0, gt=0, description="a frame whose t jumps further ahead is refused (timestamp_jump)"
    )
    shed_frames: bool = Field(
        default=True,
        description="a live controller's frames that back up (a stall, a burst after a Wi-Fi drop): only "
        "the newest is handled, the others are recorded and counted as shed (docs/protocol.md)",
    )
    overload_window_s: float = Field(
        default=1.0, gt=0, description="the overload rule looks at this much of the newest frames, seconds"
    )
    overload_shed_share: float = Field(
        default=0.25,
        gt=0,
        le=1,
        description="overloaded when this share of a window's frames were shed (or a frame was older "
        "than controller.hold_after_s); recovered once a window has no late frame and under half this share",
    )
    allowed_origins: list[str] = Field(
        default_factory=list,
        description="browser pages on other origins (scheme://host[:port]) that may open the WebSocket; "
        "the page this service serves and native clients (no Origin) always may",
    )

    @model_validator(mode="after")
    def _check_security(self) -> ServerConfig:
        if (self.tls_cert is None) != (self.tls_key is None):
            raise ValueError("tls_cert and tls_key go together: set both or neither")
        for origin in self.allowed_origins:
            if not _is_origin(origin):
                raise ValueError(
                    f"allowed_origins: {origin!r} is not an origin; write scheme://host[:port], "
                    "e.g. https://192.168.1.20:8443"
                )
        if not is_loopback(self.host) and self.auth_token is None and not self.insecure:
            raise ValueError(
                f"binding {self.host} exposes the robot to the network: set server.auth_token "
                "(and give it to the headset) or pass --insecure"
            )
        return self


class WindowConfig(_Strict):
    frames: int = Field(default=30, ge=2, description="T, frames per model window")
    seconds: float = Field(default=0.5, gt=0, description="time the window spans")
    max_gap_s: float = Field(
        default=0.3,
        gt=0,
        description="tracking gaps up to this are interpolated; a longer one makes the window not ready "
        "(the arm holds) until it has left the window",
    )


class RecordingConfig(_Strict):
    enabled: bool = True
    dir: Path = Field(default=Path("recordings"), description="one MCAP file per controller session")
    flush_interval_s: float = Field(default=0.5, gt=0, le=1.0)


class CalibrationConfig(_Strict):
    """Headset world -> robot base: see ahead.core.frames for the composition."""

    translation: tuple[float, float, float] = (0.0, 0.0, 0.0)
    rotation: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 1.0)

    @model_validator(mode="after")
    def _check(self) -> CalibrationConfig:
        self.build()  # refuses a non-unit quaternion or non-finite numbers, with the reason
        return self

    def build(self) -> Calibration:
        return Calibration(np.array(self.translation), np.array(self.rotation))


class PerceptionConfig(_Strict):
    """ArUco object tracking (docs/perception.md): a camera plugin, its calibration, the marker layout."""

    camera: dict[str, Any] = Field(description="the camera plugin block, e.g. {type: opencv, source: '0'}")
    intrinsics: Path = Field(description="the camera file: `ahead calibrate camera`, then `calibrate base`")
    markers: Path = Field(description="the marker layout YAML (`ahead markers`)")
    rate_hz: float = Field(default=15.0, gt=0, le=120, description="frames processed per second at most")
    tau_s: float = Field(default=0.15, gt=0, description="the pose filter's time constant")
    lost_after_s: float = Field(
        default=0.5, gt=0, description="unseen this long: kept at its last pose, flagged"
    )
    rest_on_table: bool = Field(
        default=True, description="upright objects slide along the camera ray onto the table"
    )
    scene_change_m: float = Field(
        default=0.01, gt=0, description="a scene update once an object moved this far"
    )
    scene_change_deg: float = Field(default=5.0, gt=0, description="... or turned this much")


class AheadConfig(_Strict):
    """The whole service configuration (configs/default.yaml documents every block)."""

    server: ServerConfig = Field(default_factory=ServerConfig)
    window: WindowConfig = Field(default_factory=WindowConfig)
    scene: Path | None = Field(default=None, description="scene file (.yaml, .json, or a .mcap recording)")
    intent: dict[str, Any] = Field(default_factory=lambda: {"type": "nearest"})
    interface: dict[str, Any] = Field(
        default_factory=lambda: {"type": "headset"},
        description="what counts as a grasp or a selection and what the robot acts on (the study's "
        "ui / dwell / follow conditions); headset: its grasp events and the gated controller",
    )
    robot: dict[str, Any] | None = None
    recording: RecordingConfig = Field(default_factory=RecordingConfig)
    calibration: CalibrationConfig = Field(default_factory=CalibrationConfig)
    thresholds: ThresholdsConfig = Field(default_factory=ThresholdsConfig)
    controller: PolicyConfig = Field(default_factory=PolicyConfig)
    perception: PerceptionConfig | None = None

    def intent_config(self) -> PluginConfig:
        return INTENT.config(self.intent, "intent")

    def interface_config(self) -> PluginConfig:
        return INTERFACE.config(self.interface, "interface")

    def robot_config(self) -> PluginConfig | None:
        return None if self.robot is None else ROBOT.config(self.robot, "robot")

    def camera_config(self) -> PluginConfig | None:
        return None if self.perception is None else CAMERA.config(self.perception.camera, "perception.camera")


def load_config(
    path: Path | None = None,
    overrides: dict[str, Any] | None = None,
    *,
    fill: dict[str, Any] | None = None,
) -> AheadConfig:
    """Read ``path`` (default configs/default.yaml if present), apply dotted ``overrides``, then the
    dotted ``fill`` keys that neither set (``ahead demo``'s ``robot.type: sim``), validate.

    Plugin blocks are validated too, so every config mistake surfaces here, before anything starts.
    """
    data: dict[str, Any] = {}
    source = path if path is not None else (DEFAULT_CONFIG if DEFAULT_CONFIG.exists() else None)
    if source is not None:
        try:
            loaded = yaml.safe_load(Path(source).read_text()) or {}
        except FileNotFoundError:
            raise ConfigError(f"config file {source} does not exist") from None
        except yaml.YAMLError as exc:
            raise ConfigError(f"config file {source} is not valid YAML: {exc}") from None
        if not isinstance(loaded, dict):
            raise ConfigError(f"config file {source} must hold a mapping at the top level")
        data = loaded
        base = Path(source).resolve().parent
        if isinstance(data.get("scene"), str) and not Path(data["scene"]).is_absolute():
            # Relative scene paths in a file are relative to that file, not to the cwd.
            candidate = base / data["scene"]
            data["scene"] = str(candidate if candidate.exists() else Path(data["scene"]))
    for dotted, value in (overrides or {}).items():
        _set(data, dotted, value)
    for dotted, value in (fill or {}).items():
        if _get(data, dotted) is None:
            _set(data, dotted, value)
    try:
        config = AheadConfig.model_validate(data)
    except ValidationError as exc:
        raise ConfigError(_describe(exc, source, bool(overrides))) from None
    config.intent_config()
    config.interface_config()
    config.robot_config()
    config.camera_config()
    return config


def _set(data: dict[str, Any], dotted: str, value: Any) -> None:
    keys = dotted.split(".")
    node = data
    for key in keys[:-1]:
        child = node.get(key)
        if not isinstance(child, dict):
            child = {}
            node[key] = child
        node = child
    node[keys[-1]] = value


def _get(data: dict[str, Any], dotted: str) -> Any:
    node: Any = data
    for key in dotted.split("."):
        if not isinstance(node, dict):
            return None
        node = node.get(key)
    return node


def _describe(exc: ValidationError, source: Path | None, flags: bool) -> str:
    where = " from " + " and ".join(
        ([str(source)] if source else []) + (["command-line flags"] if flags else [])
    )
    where = "" if where == " from " else where
    parts = [
        f"{'.'.join(str(p) for p in err['loc']) or '$'}: {err['msg']}"
        for err in exc.errors(include_url=False)
    ]
    return f"invalid config{where}: " + "; ".join(parts)


def write_thresholds(path: Path, limits: dict[str, dict[str, float | None]], *, source: str) -> None:
    """Replace (or append) the ``thresholds:`` block of a YAML config, keeping the rest as written.

    The new block is validated first, and the whole file is re-read afterwards, so a bad write
    cannot leave a config that the service refuses.
    """
    block = ThresholdsConfig.model_validate({**limits, "source": source})
    text = Path(path).read_text() if Path(path).exists() else ""
    lines = text.splitlines()
    start = next((i for i, line in enumerate(lines) if line.startswith("thresholds:")), None)
    if start is not None:
        end = start + 1
        while end < len(lines) and lines[end][:1] in (" ", "\t"):  # the block's indented lines
            end += 1
        del lines[start:end]
    else:
        start = len(lines)
    new = ["thresholds:              # from `ahead eval --write-config`; read by the controller"]
    for phase in ("object", "slot"):
        v: PhaseThresholds = getattr(block, phase)
        new.append(f"  {phase}: {{d_top1: {_yaml_num(v.d_top1)}, d_top3: {_yaml_num(v.d_top3)}}}")
    new.append(f"  source: {json.dumps(block.source)}")
    lines[start:start] = new
    Path(path).write_text("\n".join(lines) + "\n")
    load_config(Path(path))


def _yaml_num(v: float | None) -> str:
    return "null" if v is None else f"{v:.3f}"
