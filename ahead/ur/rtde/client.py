"""An asyncio RTDE client: negotiate protocol 2, set up recipes, stream outputs, write inputs.

One background task reads the socket; requests are one at a time (the controller answers in order),
each with a timeout. Data packages keep only the latest: a teleoperation loop wants the newest state,
never a backlog. Text messages from the controller go to the log. Losing the connection fails every
waiting call with ``RTDEError("connection to HOST:PORT lost")``.
"""

from __future__ import annotations

import asyncio
import contextlib
import logging
from collections.abc import AsyncIterator, Mapping, Sequence
from types import TracebackType
from typing import TypeVar

from ahead.ur.rtde.codec import (
    IN_USE,
    NOT_FOUND,
    PROTOCOL_VERSION,
    ControllerPackage,
    ControllerVersion,
    DataPackage,
    Decoder,
    MessageLevel,
    Pause,
    PauseReply,
    ProtocolVersionReply,
    Recipe,
    RequestControllerVersion,
    RequestProtocolVersion,
    RTDEError,
    SetupInputs,
    SetupInputsReply,
    SetupOutputs,
    SetupOutputsReply,
    Start,
    StartReply,
    TextMessage,
    Value,
    encode_data,
)

log = logging.getLogger(__name__)

DEFAULT_PORT = 30004
MAX_FREQUENCY = 500.0

_Request = RequestProtocolVersion | RequestControllerVersion | SetupOutputs | SetupInputs | Start | Pause
_Reply = TypeVar(
    "_Reply",
    ProtocolVersionReply,
    ControllerVersion,
    SetupOutputsReply,
    SetupInputsReply,
    StartReply,
    PauseReply,
)
_LOG_LEVEL: dict[int, int] = {
    MessageLevel.EXCEPTION: logging.ERROR,
    MessageLevel.ERROR: logging.ERROR,
    MessageLevel.WARNING: logging.WARNING,
    MessageLevel.INFO: logging.INFO,
}


class RTDEClient:
    """One RTDE connection. ``async with RTDEClient() as rtde:`` connects and negotiates."""

    def __init__(self, host: str = "127.0.0.1", port: int = DEFAULT_PORT, *, timeout: float = 2.0) -> None:
        self.host = host
        self.port = port
        self.timeout = timeout
        self.output_recipe: Recipe | None = None
        self.input_recipes: dict[int, Recipe] = {}
        self._reader: asyncio.StreamReader | None = None
        self._writer: asyncio.StreamWriter | None = None
        self._task: asyncio.Task[None] | None = None
        self._decoder = Decoder("controller")
        self._lock = asyncio.Lock()
        self._reply: asyncio.Future[ControllerPackage] | None = None
        self._latest: dict[str, Value] | None = None
        self._seq = 0
        self._seen = 0
        self._new_data = asyncio.Event()
        self._error: RTDEError | None = None
        self._closing = False

    @property
    def address(self) -> str:
        return f"{self.host}:{self.port}"

    @property
    def connected(self) -> bool:
        return self._writer is not None and self._error is None and not self._closing

    # -- connection --------------------------------------------------------------------------------

    async def connect(self) -> None:
        """Open the socket and negotiate protocol version 2 (refused: ``RTDEError``)."""
        try:
            async with asyncio.timeout(self.timeout):
                self._reader, self._writer = await asyncio.open_connection(self.host, self.port)
        except (OSError, TimeoutError) as exc:
            raise RTDEError(
                f"cannot connect to RTDE at {self.address}: {exc or 'timed out'}; is the controller "
                "on and reachable, and is nothing else holding the port?"
            ) from exc
        self._closing = False
        self._error = None
        self._task = asyncio.create_task(self._read_loop(), name=f"rtde-reader {self.address}")
        try:
            reply = await self._request(RequestProtocolVersion(PROTOCOL_VERSION), ProtocolVersionReply)
        except BaseException:
            await self.close()
            raise
        if not reply.accepted:
            await self.close()
            raise RTDEError(
                f"the controller at {self.address} refused RTDE protocol version {PROTOCOL_VERSION}; "
                "it needs PolyScope 3.5 / 5.0 or later"
            )
        self._decoder.protocol_version = PROTOCOL_VERSION

    async def close(self) -> None:
        self._closing = True
        if self._writer is not None:
            self._writer.close()
            with contextlib.suppress(OSError):
                await self._writer.wait_closed()
        if self._task is not None:
            self._task.cancel()
            with contextlib.suppress(asyncio.CancelledError):
                await self._task
        self._writer = self._reader = self._task = None

    async def __aenter__(self) -> RTDEClient:
        await self.connect()
        return self

    async def __aexit__(
        self, exc_type: type[BaseException] | None, exc: BaseException | None, tb: TracebackType | None
    ) -> None:
        await self.close()

    # -- requests ----------------------------------------------------------------------------------

    async def controller_version(self) -> ControllerVersion:
        return await self._request(RequestControllerVersion(), ControllerVersion)

    async def setup_outputs(self, names: Sequence[str], frequency: float = MAX_FREQUENCY) -> Recipe:
        """Ask for ``names`` at ``frequency`` Hz; the error names every variable the controller lacks."""
        names = tuple(names)
        if not names:
            raise RTDEError("setup_outputs needs at least one variable name")
        if not 0 < frequency <= MAX_FREQUENCY:
            raise RTDEError(f"output frequency must be in (0, {MAX_FREQUENCY:g}] Hz, not {frequency}")
        reply = await self._request(SetupOutputs(names, frequency), SetupOutputsReply)
        recipe = self._recipe(reply.recipe_id or 0, names, reply.types, "outputs")
        missing = [n for n, t in recipe.refused.items() if t == NOT_FOUND]
        if missing:
            raise RTDEError(
                f"output variables NOT_FOUND on {self.address}: {', '.join(missing)}; check the names and "
                "the RTDE guide for this PolyScope version"
            )
        if recipe.refused or not reply.recipe_id:
            raise RTDEError(
                f"the controller refused the output recipe {dict(zip(names, reply.types, strict=True))}"
            )
        self.output_recipe = recipe
        return recipe

    async def setup_inputs(self, names: Sequence[str]) -> Recipe:
        """Register an input recipe; the error names each input that is ``IN_USE`` or ``NOT_FOUND``."""
        names = tuple(names)
        if not names:
            raise RTDEError("setup_inputs needs at least one variable name")
        reply = await self._request(SetupInputs(names), SetupInputsReply)
        recipe = self._recipe(reply.recipe_id, names, reply.types, "inputs")
        problems = []
        for name, why in recipe.refused.items():
            if why == IN_USE:
                problems.append(
                    f"{name} is IN_USE: another RTDE client (or a fieldbus) owns it; stop it or choose "
                    "other registers"
                )
            elif why == NOT_FOUND:
                problems.append(f"{name} is NOT_FOUND: not an RTDE input of this controller")
            else:
                problems.append(f"{name} is {why}")
        if problems:
            raise RTDEError("; ".join(problems))
        if recipe.id == 0:
            raise RTDEError(f"the controller refused the input recipe {names} without saying why")
        self.input_recipes[recipe.id] = recipe
        return recipe

    async def start(self) -> None:
        """Start the output stream (needs :meth:`setup_outputs` first)."""
        reply = await self._request(Start(), StartReply)
        if not reply.accepted:
            raise RTDEError(f"the controller at {self.address} refused to start: set up outputs first")

    async def pause(self) -> None:
        reply = await self._request(Pause(), PauseReply)
        if not reply.accepted:
            raise RTDEError(f"the controller at {self.address} refused to pause")

    async def send(self, recipe: Recipe, values: Mapping[str, Value]) -> None:
        """Write one input data package (no reply: the controller applies it at its next cycle)."""
        if self.input_recipes.get(recipe.id) != recipe:
            raise RTDEError(f"recipe {recipe.id} is not an input recipe of this connection")
        package = encode_data(recipe, values)
        writer = self._live_writer()
        try:
            writer.write(package)
            await writer.drain()
        except OSError as exc:
            raise self._lost(exc) from exc

    async def receive(self, timeout: float | None = None) -> dict[str, Value]:
        """The newest output package not yet returned (waits for one; older ones are skipped)."""
        wait = self.timeout if timeout is None else timeout
        try:
            async with asyncio.timeout(wait):
                while self._seq == self._seen:
                    if self._error is not None:
                        raise self._error
                    self._live_writer()
                    self._new_data.clear()
                    await self._new_data.wait()
        except TimeoutError:
            raise RTDEError(
                f"no data package from {self.address} within {wait:g} s; did start() succeed?"
            ) from None
        self._seen = self._seq
        assert self._latest is not None
        return self._latest

    def __aiter__(self) -> AsyncIterator[dict[str, Value]]:
        return self._iterate()

    async def _iterate(self) -> AsyncIterator[dict[str, Value]]:
        while True:
            yield await self.receive()

    # -- internals ---------------------------------------------------------------------------------

    def _recipe(self, recipe_id: int, names: tuple[str, ...], types: tuple[str, ...], what: str) -> Recipe:
        if len(types) != len(names):
            raise RTDEError(
                f"setup {what}: asked for {len(names)} variables, the controller answered {len(types)} types"
            )
        return Recipe(recipe_id, names, types)

    def _live_writer(self) -> asyncio.StreamWriter:
        if self._error is not None:
            raise self._error
        if self._writer is None or self._closing:
            raise RTDEError(f"not connected to {self.address}: call connect() first")
        return self._writer

    def _lost(self, cause: BaseException | None = None) -> RTDEError:
        if self._error is None:
            detail = f" ({cause})" if cause else ""
            self._error = RTDEError(f"connection to {self.address} lost{detail}")
        return self._error

    async def _request(self, request: _Request, reply_type: type[_Reply]) -> _Reply:
        async with self._lock:
            writer = self._live_writer()
            future: asyncio.Future[ControllerPackage] = asyncio.get_running_loop().create_future()
            self._reply = future
            what = type(request).__name__
            try:
                writer.write(request.encode())
                async with asyncio.timeout(self.timeout):
                    await writer.drain()
                    reply = await future
            except TimeoutError:
                raise RTDEError(f"{self.address} did not answer {what} within {self.timeout:g} s") from None
            except OSError as exc:
                raise self._lost(exc) from exc
            finally:
                self._reply = None
            if not isinstance(reply, reply_type):
                raise RTDEError(f"{self.address} answered {what} with {type(reply).__name__}")
            return reply

    async def _read_loop(self) -> None:
        assert self._reader is not None
        cause: BaseException | None = None
        try:
            while data := await self._reader.read(65536):
                self._decoder.feed(data)
                for package in self._decoder:
                    self._dispatch(package)  # type: ignore[arg-type]
        except (OSError, RTDEError) as exc:
            cause = exc
        finally:
            if not self._closing:
                error = self._lost(cause)
                log.warning("%s", error)
                if self._reply is not None and not self._reply.done():
                    self._reply.set_exception(error)
                self._new_data.set()

    def _dispatch(self, package: ControllerPackage) -> None:
        if isinstance(package, DataPackage):
            recipe = self.output_recipe
            if recipe is not None and package.recipe_id == recipe.id:
                self._latest = recipe.unpack(package.data)
                self._seq += 1
                self._new_data.set()
            return
        if isinstance(package, TextMessage):
            level = _LOG_LEVEL.get(package.level, logging.INFO)
            log.log(level, "controller %s (%s): %s", self.address, package.source, package.message)
            return
        if self._reply is not None and not self._reply.done():
            self._reply.set_result(package)
        else:
            log.warning("unexpected %s from %s", type(package).__name__, self.address)
