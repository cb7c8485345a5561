"""A registry per plugin kind: finds plugins through entry points, checks them against the contract,
refuses duplicates, and names what exists when a lookup fails."""

from __future__ import annotations

import inspect
import typing
from collections.abc import Mapping
from importlib.metadata import entry_points
from typing import Any, Generic, TypeVar

from pydantic import ValidationError

from ahead.errors import ConfigError, PluginError, PluginNotAvailable
from ahead.plugins.base import CameraPlugin, IntentModel, Interface, PluginConfig, RobotPlugin

P = TypeVar("P", IntentModel, Interface, RobotPlugin, CameraPlugin)


class Registry(Generic[P]):
    def __init__(
        self,
        kind: str,
        group: str,
        base: type[Any],
        planned: Mapping[str, str] | None = None,
        moved: Mapping[str, str] | None = None,
    ) -> None:
        self.kind = kind
        self.group = group
        self.base: type[Any] = base  # abstract by design, which ``type[P]`` would not admit
        # Names AHEAD plans but has not built: looking one up says so instead of "unknown".
        self.planned = dict(planned or {})
        # Names that now live elsewhere (e.g. an interface once configured as an intent plugin).
        self.moved = dict(moved or {})
        self._plugins: dict[str, type[P]] = {}
        self._loaded = False

    def names(self) -> list[str]:
        self._load()
        return sorted(self._plugins)

    def register(self, name: str, cls: type[P]) -> None:
        self._load()
        self._add(name, cls)

    def get(self, name: str) -> type[P]:
        self._load()
        if name in self._plugins:
            return self._plugins[name]
        if name in self.moved:
            raise PluginError(f"{name!r} is not {_a(self.kind)} plugin any more: {self.moved[name]}")
        if name in self.planned:
            raise PluginNotAvailable(
                f"{self.kind} plugin {name!r} is not available yet ({self.planned[name]}); "
                f"available: {', '.join(self.names()) or 'none'}"
            )
        raise PluginError(
            f"unknown {self.kind} plugin {name!r}; available: {', '.join(self.names()) or 'none'}"
            + (f" (planned: {', '.join(sorted(self.planned))})" if self.planned else "")
        )

    def config(self, spec: Mapping[str, Any], field: str) -> PluginConfig:
        """Validate a plugin config block (``{"type": name, ...}``); errors name ``field``."""
        name = spec.get("type")
        if not isinstance(name, str):
            raise ConfigError(f"{field}.type: required; choose one of {', '.join(self.names())}")
        try:
            cls = self.get(name)
        except PluginError as exc:
            raise ConfigError(f"{field}.type: {exc}") from None
        try:
            return cls.Config.model_validate(dict(spec))
        except ValidationError as exc:
            raise ConfigError(_describe(exc, field)) from None

    def create(self, config: PluginConfig) -> P:
        return self.get(config.type)(config)

    # ------------------------------------------------------------------ internals

    def _load(self) -> None:
        if self._loaded:
            return
        self._loaded = True
        for ep in entry_points(group=self.group):
            try:
                cls = ep.load()
            except Exception as exc:
                raise PluginError(
                    f"{self.kind} plugin {ep.name!r} ({ep.value}) failed to import: {exc}; "
                    "reinstall the package that provides it"
                ) from exc
            self._add(ep.name, cls)

    def _add(self, name: str, cls: Any) -> None:
        if name in self._plugins and self._plugins[name] is not cls:
            raise PluginError(
                f"two {self.kind} plugins are both named {name!r}: "
                f"{_where(self._plugins[name])} and {_where(cls)}"
            )
        self._check(name, cls)
        self._plugins[name] = cls

    def _check(self, name: str, cls: Any) -> None:
        where = f"{self.kind} plugin {name!r} ({_where(cls)})"
        if not (inspect.isclass(cls) and issubclass(cls, self.base)):
            raise PluginError(f"{where} must subclass {self.base.__module__}.{self.base.__qualname__}")
        if inspect.isabstract(cls):
            missing = ", ".join(sorted(getattr(cls, "__abstractmethods__", ())))
            raise PluginError(f"{where} does not implement {missing}")
        if getattr(cls, "name", None) != name:
            raise PluginError(f"{where} must set name = {name!r} (has {getattr(cls, 'name', None)!r})")
        config = getattr(cls, "Config", None)
        if not (inspect.isclass(config) and issubclass(config, PluginConfig)):
            raise PluginError(f"{where} must define Config, a subclass of ahead.plugins.PluginConfig")
        annotation = config.model_fields["type"].annotation
        if typing.get_origin(annotation) is not typing.Literal or typing.get_args(annotation) != (name,):
            raise PluginError(f'{where}: Config.type must be declared as Literal["{name}"]')
        if config.model_config.get("extra") != "forbid":
            raise PluginError(f'{where}: Config must forbid unknown keys (model_config extra="forbid")')


def _a(kind: str) -> str:
    return ("an " if kind[0] in "aeiou" else "a ") + kind


def _where(cls: Any) -> str:
    return f"{getattr(cls, '__module__', '?')}.{getattr(cls, '__qualname__', repr(cls))}"


def _describe(exc: ValidationError, field: str) -> str:
    parts = []
    for err in exc.errors(include_url=False):
        path = ".".join([field, *(str(p) for p in err["loc"])])
        parts.append(f"{path}: {err['msg']}")
    return "; ".join(parts)


INTENT: Registry[IntentModel] = Registry(
    "intent",
    "ahead.intent",
    IntentModel,
    moved={
        name: f"it is an interface; set interface.type: {to} (and intent.type to a model, e.g. nearest)"
        for name, to in (("ui", "ui"), ("dwell", "dwell"))
    },
)
INTERFACE: Registry[Interface] = Registry("interface", "ahead.interface", Interface)
ROBOT: Registry[RobotPlugin] = Registry("robot", "ahead.robot", RobotPlugin)
CAMERA: Registry[CameraPlugin] = Registry("camera", "ahead.camera", CameraPlugin)
