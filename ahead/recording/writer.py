"""Session recorder: one live session to one MCAP file, JSON messages with JSON Schemas.

The file opens in Foxglove Studio and the ``mcap`` CLI. It is written *unchunked*
(``use_chunking=False``): every record goes straight into the file's write buffer, and the buffer
is handed to the OS at most every ``flush_interval_s`` of wall time (checked on each write, or by
:meth:`Recorder.flush_if_due` while the session is idle) and on close. A process killed with
SIGKILL therefore leaves a file that :func:`ahead.recording.read_messages` reads up to its last
``flush_interval_s`` or so of messages. The OS is not asked to ``fsync``: a killed process loses
nothing the OS already has, a power cut can lose more.

:meth:`Recorder.close` writes the MCAP summary (schemas, channels, statistics, metadata index), so
readers can seek. A file without a summary is still valid MCAP data; the ``mcap recover`` CLI
command rewrites it with one.
"""

from __future__ import annotations

import contextlib
import json
import time
from collections.abc import Callable, Mapping
from pathlib import Path
from types import TracebackType
from typing import IO, Any, Final, Self

import pydantic
from mcap.well_known import MessageEncoding, SchemaEncoding
from mcap.writer import CompressionType, Writer

from ahead import __version__
from ahead.errors import RecordingError

__all__ = ["METADATA_NAME", "Recorder"]

#: Name of the metadata record that holds the session metadata given to :class:`Recorder`.
METADATA_NAME: Final = "ahead.session"

_MESSAGE_ENCODING: Final[str] = MessageEncoding.JSON  # "json"
_SCHEMA_ENCODING: Final[str] = SchemaEncoding.JSONSchema  # "jsonschema"
_MAX_TIME: Final = 2**64  # MCAP timestamps are uint64 nanoseconds
# Our own flush timer decides when bytes reach the OS; a large buffer keeps the OS out of the hot path.
_BUFFER_SIZE: Final = 1 << 20


class Recorder:
    """Writes one session to an MCAP file. Not thread-safe; call from one task.

    ``path``'s parent directories are created. An existing file is an error unless
    ``overwrite=True``, so a recording is never clobbered by accident. ``metadata`` (string keys
    and values) is stored in one MCAP metadata record named ``"ahead.session"``. ``clock`` gives
    the default log time in nanoseconds (Unix epoch by default, which Foxglove shows as dates).

    Use as a context manager, or call :meth:`close`; a recorder that is never closed leaves a
    readable file without a summary.
    """

    def __init__(
        self,
        path: str | Path,
        *,
        flush_interval_s: float = 0.5,
        metadata: Mapping[str, str] | None = None,
        clock: Callable[[], int] = time.time_ns,
        overwrite: bool = False,
        compress: bool = False,
    ) -> None:
        """``compress=True`` writes zstd-compressed chunks (about 10x smaller): for files written in one
        go, such as dataset episodes. It gives up the crash guarantee above, since a chunk reaches the
        file only when it is complete."""
        if not flush_interval_s >= 0:  # also rejects NaN
            raise RecordingError(f"flush_interval_s must be >= 0 seconds, got {flush_interval_s!r}")
        meta = dict(metadata or {})
        for key, value in meta.items():
            if not isinstance(key, str) or not isinstance(value, str):
                raise RecordingError(
                    f"recording metadata must map str to str; got {key!r}: {value!r}. "
                    "Convert values with str() or json.dumps() first."
                )
        self._path = Path(path)
        self._flush_interval_s = float(flush_interval_s)
        self._clock = clock
        self._closed = False
        self._messages_written = 0
        # (topic, model class) -> channel id; model class -> schema id.
        self._model_channels: dict[tuple[str, type[pydantic.BaseModel]], int] = {}
        self._model_schemas: dict[type[pydantic.BaseModel], int] = {}
        # write_json: (topic, schema id) -> channel id; schema name -> [(schema copy, schema id)].
        self._json_channels: dict[tuple[str, int], int] = {}
        self._json_schemas: dict[str, list[tuple[Any, int]]] = {}

        try:
            self._path.parent.mkdir(parents=True, exist_ok=True)
            mode = "wb" if overwrite else "xb"
            self._file: IO[bytes] = open(self._path, mode, buffering=_BUFFER_SIZE)  # noqa: SIM115
        except FileExistsError as exc:
            raise RecordingError(
                f"recording {self._path} already exists; choose another file name, delete it, "
                "or pass overwrite=True"
            ) from exc
        except OSError as exc:
            raise RecordingError(
                f"cannot create recording {self._path}: {exc.strerror or exc}. "
                "Check that the directory is writable and the disk has space."
            ) from exc
        try:
            self._writer = Writer(
                self._file,
                use_chunking=compress,
                compression=CompressionType.ZSTD if compress else CompressionType.NONE,
            )
            self._writer.start(profile="", library=f"ahead {__version__}")
            self._writer.add_metadata(METADATA_NAME, meta)
            # A valid, empty recording is on disk from the start.
            self._writer.flush()  # type: ignore[no-untyped-call]
        except OSError as exc:
            self._file.close()
            raise self._io_error("start", exc) from exc
        self._last_flush = time.monotonic()

    # -- properties ----------------------------------------------------------------------------

    @property
    def path(self) -> Path:
        """The file being written."""
        return self._path

    @property
    def messages_written(self) -> int:
        """Number of messages written so far (all topics)."""
        return self._messages_written

    @property
    def closed(self) -> bool:
        """Whether :meth:`close` has been called."""
        return self._closed

    # -- writing ---------------------------------------------------------------------------------

    def write(
        self,
        topic: str,
        message: pydantic.BaseModel,
        *,
        log_time_ns: int | None = None,
        publish_time_ns: int | None = None,
    ) -> None:
        """Record ``message`` on ``topic``.

        The payload is ``message.model_dump_json(by_alias=True)``; the first message of each model
        class registers a schema named after the class (its serialization JSON Schema), and the
        first of each (topic, class) pair a channel. ``log_time_ns`` defaults to ``clock()``,
        ``publish_time_ns`` to the log time.
        """
        cls = type(message)
        channel_id = self._model_channels.get((topic, cls))
        if channel_id is None:
            channel_id = self._register_model_channel(topic, cls)
        self._add(channel_id, message.model_dump_json(by_alias=True).encode(), log_time_ns, publish_time_ns)

    def write_json(
        self,
        topic: str,
        schema_name: str,
        schema: Mapping[str, Any],
        data: Mapping[str, Any],
        *,
        log_time_ns: int | None = None,
        publish_time_ns: int | None = None,
    ) -> None:
        """Record a message that is not a pydantic model: ``data`` is a JSON object.

        ``schema`` is its JSON Schema. Messages sharing ``schema_name`` and an equal ``schema``
        share one MCAP schema record; a different schema under the same name gets a new record.
        """
        schema_id = self._json_schema_id(schema_name, schema)
        channel_id = self._json_channels.get((topic, schema_id))
        if channel_id is None:
            channel_id = self._register_channel(topic, schema_id)
            self._json_channels[(topic, schema_id)] = channel_id
        if not isinstance(data, Mapping):
            raise RecordingError(
                f"message on topic {topic!r} must be a JSON object (a Mapping), got {type(data).__name__}"
            )
        try:
            payload = json.dumps(data, separators=(",", ":"), allow_nan=False).encode()
        except (TypeError, ValueError) as exc:
            raise RecordingError(
                f"message on topic {topic!r} is not JSON-serialisable ({exc}); pass only dicts, "
                "lists, str, int, finite float, bool and None (replace NaN/inf with None)"
            ) from exc
        self._add(channel_id, payload, log_time_ns, publish_time_ns)

    def flush(self) -> None:
        """Hand everything written so far to the OS (no fsync)."""
        self._check_open()
        try:
            self._writer.flush()  # type: ignore[no-untyped-call]
        except OSError as exc:
            raise self._io_error("flush", exc) from exc
        self._last_flush = time.monotonic()

    def flush_if_due(self) -> bool:
        """Flush if ``flush_interval_s`` has passed since the last flush; return whether it did.

        :meth:`write` does this itself. Call it from a periodic timer when writes may pause, so
        the last messages before a pause reach the OS too.
        """
        if self._closed or time.monotonic() - self._last_flush < self._flush_interval_s:
            return False
        self.flush()
        return True

    def close(self) -> None:
        """Write the MCAP summary and close the file. Calling it again does nothing."""
        if self._closed:
            return
        self._closed = True
        try:
            self._writer.finish()  # type: ignore[no-untyped-call]
            self._file.flush()
        except OSError as exc:
            raise self._io_error("finish", exc) from exc
        finally:
            with contextlib.suppress(OSError):  # already reported, or the data was flushed above
                self._file.close()

    def __enter__(self) -> Self:
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.close()

    def __repr__(self) -> str:
        state = "closed" if self._closed else "open"
        return f"Recorder({str(self._path)!r}, {state}, messages_written={self._messages_written})"

    # -- internals -------------------------------------------------------------------------------

    def _add(
        self, channel_id: int, payload: bytes, log_time_ns: int | None, publish_time_ns: int | None
    ) -> None:
        if self._closed:
            raise RecordingError(f"recording {self._path} is closed; start a new Recorder to record more")
        log_time = self._clock() if log_time_ns is None else log_time_ns
        publish_time = log_time if publish_time_ns is None else publish_time_ns
        # Checked before the mcap writer sees them: a failed pack would leave half a record behind.
        if not (0 <= log_time < _MAX_TIME and 0 <= publish_time < _MAX_TIME):
            raise RecordingError(
                f"message times must be integer nanoseconds in [0, 2**64); got log_time={log_time!r}, "
                f"publish_time={publish_time!r}"
            )
        try:
            self._writer.add_message(
                channel_id=channel_id,
                log_time=int(log_time),
                data=payload,
                publish_time=int(publish_time),
                sequence=self._messages_written & 0xFFFFFFFF,
            )
        except OSError as exc:
            raise self._io_error("write", exc) from exc
        self._messages_written += 1
        now = time.monotonic()
        if now - self._last_flush >= self._flush_interval_s:
            try:
                self._writer.flush()  # type: ignore[no-untyped-call]
            except OSError as exc:
                raise self._io_error("flush", exc) from exc
            self._last_flush = now

    def _register_model_channel(self, topic: str, cls: type[pydantic.BaseModel]) -> int:
        self._check_open()
        schema_id = self._model_schemas.get(cls)
        if schema_id is None:
            if not (isinstance(cls, type) and issubclass(cls, pydantic.BaseModel)):
                raise RecordingError(
                    f"Recorder.write takes a pydantic model, got {cls.__name__}; "
                    "use write_json for plain dicts"
                )
            if issubclass(cls, pydantic.RootModel):
                raise RecordingError(
                    f"{cls.__name__} is a RootModel; MCAP JSON messages must be JSON objects. "
                    "Wrap the value in a model with a named field."
                )
            try:
                schema = cls.model_json_schema(by_alias=True, mode="serialization")
            except pydantic.PydanticUserError as exc:
                raise RecordingError(
                    f"cannot make a JSON Schema for {cls.__name__} ({exc}); "
                    "give its fields JSON-compatible types, or record it with write_json"
                ) from exc
            schema_id = self._register_schema(cls.__name__, json.dumps(schema))
            self._model_schemas[cls] = schema_id
        channel_id = self._register_channel(topic, schema_id)
        self._model_channels[(topic, cls)] = channel_id
        return channel_id

    def _json_schema_id(self, name: str, schema: Mapping[str, Any]) -> int:
        entries = self._json_schemas.get(name)
        if entries is not None:
            for known, schema_id in entries:
                if known == schema:
                    return schema_id
        self._check_open()
        try:
            text = json.dumps(schema, allow_nan=False)
        except (TypeError, ValueError) as exc:
            raise RecordingError(f"JSON Schema {name!r} is not JSON-serialisable: {exc}") from exc
        schema_id = self._register_schema(name, text)
        self._json_schemas.setdefault(name, []).append((json.loads(text), schema_id))
        return schema_id

    def _register_schema(self, name: str, text: str) -> int:
        try:
            schema_id: int = self._writer.register_schema(
                name=name, encoding=_SCHEMA_ENCODING, data=text.encode()
            )
        except OSError as exc:
            raise self._io_error("write", exc) from exc
        return schema_id

    def _register_channel(self, topic: str, schema_id: int) -> int:
        self._check_open()
        if not isinstance(topic, str) or not topic:
            raise RecordingError(f"topic must be a non-empty string, got {topic!r}")
        try:
            channel_id: int = self._writer.register_channel(
                topic=topic, message_encoding=_MESSAGE_ENCODING, schema_id=schema_id
            )
        except OSError as exc:
            raise self._io_error("write", exc) from exc
        return channel_id

    def _check_open(self) -> None:
        if self._closed:
            raise RecordingError(f"recording {self._path} is closed; start a new Recorder to record more")

    def _io_error(self, what: str, exc: OSError) -> RecordingError:
        return RecordingError(
            f"cannot {what} recording {self._path}: {exc.strerror or exc}. "
            "Check free disk space and that the file system is still mounted; "
            "messages already flushed stay readable."
        )
