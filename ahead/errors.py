"""One exception tree for AHEAD. Every error a user can meet says what to do next.

::

    AheadError
    ├── ConfigError(ValueError)        a config file or CLI flag is wrong
    ├── PluginError(LookupError)       a plugin is unknown, not built yet, or breaks its contract
    │   └── PluginNotAvailable         a planned plugin that has not landed
    ├── ProtocolError(ValueError)      a headset message is malformed (carries code and field)
    ├── SessionError                   a message is valid but not allowed now (hello, role, auth)
    ├── RecordingError(OSError)        a recording cannot be written or read
    ├── ControllerError                the controller was asked for an illegal transition (a bug)
    ├── RobotError                     a robot driver refuses or fails (safety, connection)
    ├── PerceptionError(ValueError)    a camera, camera file, marker layout or board cannot be used
    └── StudyDataError(ValueError)     a user study's ratings or React file cannot be analysed
"""

from __future__ import annotations


class AheadError(Exception):
    """Base class of every error raised on purpose by AHEAD."""


class ConfigError(AheadError, ValueError):
    """A configuration value is invalid; the message names the field and the fix."""


class PluginError(AheadError, LookupError):
    """A plugin cannot be found, loaded or used."""


class PluginNotAvailable(PluginError):
    """A plugin that AHEAD plans but that is not built yet."""


class ProtocolError(AheadError, ValueError):
    """A client message that breaks the headset protocol.

    ``code`` is a stable machine-readable string, ``field`` a dotted path to the offending field
    (``"$"`` for the message as a whole).
    """

    def __init__(self, code: str, message: str, field: str = "$") -> None:
        super().__init__(message)
        self.code = code
        self.field = field
        self.message = message


class SessionError(ProtocolError):
    """A well-formed message that the session cannot accept in its current state."""


class RecordingError(AheadError, OSError):
    """A recording cannot be written or read."""


class ControllerError(AheadError):
    """The preview/commit controller refused a transition that its state table does not allow."""


class RobotError(AheadError):
    """A robot driver refused a command or lost its robot."""


class PerceptionError(AheadError, ValueError):
    """A camera, calibration file, marker layout or board that perception cannot use (named in the text)."""


class StudyDataError(AheadError, ValueError):
    """A user study's ratings or React file that cannot be analysed; the message names row, column and fix."""
