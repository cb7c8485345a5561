"""The ``ahead`` command. ``main(argv)`` parses, then hands over to the module that does the work."""

from __future__ import annotations

import argparse
import asyncio
import contextlib
import logging
import signal
import sys
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import yaml

from ahead import __version__
from ahead.errors import AheadError


def _add_config_flags(p: argparse.ArgumentParser) -> None:
    p.add_argument("--config", type=Path, help="YAML config (default: configs/default.yaml)")
    p.add_argument("--intent", help="intent plugin (e.g. nearest)")
    p.add_argument("--scene", type=Path, help="scene file: .yaml, .json, or a .mcap recording")
    p.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="override any config key, e.g. --set window.max_gap_s=0.15 (repeatable)",
    )


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="ahead", description=__doc__)
    parser.add_argument("--version", action="version", version=f"ahead {__version__}")
    parser.add_argument("-v", "--verbose", action="count", default=0, help="more log output (-vv: debug)")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    serve = sub.add_parser("serve", help="run the service: WebSocket ingest, intent prediction, robot")
    _add_config_flags(serve)
    serve.add_argument("--robot", help="robot plugin: sim or ur10e (default from config: none)")
    serve.add_argument("--host", help="address to bind (default 127.0.0.1)")
    serve.add_argument("--port", type=int, help="port to bind (default 8765; 0 = any free port)")
    serve.add_argument("--auth-token", help="token clients must send in hello")
    serve.add_argument("--insecure", action="store_true", help="allow a non-loopback bind without a token")
    serve.add_argument("--tls-cert", type=Path, help="PEM certificate (serves wss://)")
    serve.add_argument("--tls-key", type=Path, help="PEM private key of --tls-cert")
    serve.add_argument("--record-dir", type=Path, help="where session recordings go (default recordings/)")
    serve.add_argument("--no-record", action="store_true", help="do not record sessions")

    replay = sub.add_parser("replay", help="stream a recorded session to a server, as the headset did")
    replay.add_argument("file", type=Path)
    where = replay.add_mutually_exclusive_group(required=True)
    where.add_argument("--url", help="server to replay into, e.g. ws://127.0.0.1:8765")
    where.add_argument(
        "--serve",
        action="store_true",
        help="start a service in this process (with the recording's scene) and replay into it",
    )
    replay.add_argument(
        "--speed", type=float, default=1.0, help="1 = real time, 4 = four times faster, 0 = unpaced"
    )
    replay.add_argument("--auth-token", help="token for a server that requires one")
    _add_config_flags(replay)

    inspect = sub.add_parser("inspect", help="summarise a recording")
    inspect.add_argument("file", type=Path)

    demo = sub.add_parser("demo", help="service + scripted operator over WebSocket, then a replay check")
    _add_config_flags(demo)
    demo.add_argument("--trials", type=int, default=3)
    demo.add_argument("--speed", type=float, default=1.0, help="1 = real time, 0 = unpaced")
    demo.add_argument("--out", type=Path, help="keep the demo recording in this folder")

    docs = sub.add_parser("protocol-docs", help="write docs/protocol.md and docs/protocol.schema.json")
    docs.add_argument("--out", type=Path, default=Path("docs"))
    docs.add_argument("--check", action="store_true", help="fail if the files are out of date")
    return parser


def _overrides(args: argparse.Namespace) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for item in args.set:
        key, sep, value = item.partition("=")
        if not sep or not key:
            raise AheadError(f"--set {item!r}: write KEY=VALUE, e.g. --set server.port=9000")
        out[key] = yaml.safe_load(value)
    flag_keys: dict[str, tuple[str, Callable[[Any], Any]]] = {
        "intent": ("intent", lambda v: {"type": v}),
        "scene": ("scene", str),
        "robot": ("robot", lambda v: None if v == "none" else {"type": v}),
        "host": ("server.host", str),
        "port": ("server.port", int),
        "auth_token": ("server.auth_token", str),
        "tls_cert": ("server.tls_cert", str),
        "tls_key": ("server.tls_key", str),
        "record_dir": ("recording.dir", str),
    }
    for attr, (key, convert) in flag_keys.items():
        value = getattr(args, attr, None)
        if value is not None:
            out[key] = convert(value)
    if getattr(args, "insecure", False):
        out["server.insecure"] = True
    if getattr(args, "no_record", False):
        out["recording.enabled"] = False
    return out


def main(argv: Sequence[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    level = [logging.WARNING, logging.INFO, logging.DEBUG][min(args.verbose, 2)]
    logging.basicConfig(level=level, format="%(asctime)s %(levelname)s %(name)s: %(message)s")
    try:
        return _run(args)
    except AheadError as exc:
        print(f"ahead {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        return 130


def _run(args: argparse.Namespace) -> int:
    from ahead.config import load_config

    if args.command == "serve":
        config = load_config(args.config, _overrides(args))
        return asyncio.run(_serve(config))
    if args.command == "replay":
        return asyncio.run(_replay(args))
    if args.command == "inspect":
        from ahead.recording import format_summary, summarize

        print(format_summary(summarize(args.file)))
        return 0
    if args.command == "demo":
        from ahead.demo import run_demo

        config = load_config(args.config, _overrides(args))
        return asyncio.run(run_demo(config, trials=args.trials, speed=args.speed, out=args.out))
    if args.command == "protocol-docs":
        from ahead.protocol.docs import write_docs

        return write_docs(args.out, check=args.check)
    raise AssertionError(args.command)


async def _serve(config: Any) -> int:
    from ahead.server import Service

    service = Service(config)
    async with service:
        print(
            f"AHEAD {__version__} serving on {service.url} (intent: {service.intent.name}, "
            f"robot: {service.robot.name if service.robot else 'none'}); Ctrl-C to stop",
            flush=True,
        )
        stop = asyncio.Event()
        loop = asyncio.get_running_loop()
        for sig in (signal.SIGINT, signal.SIGTERM):
            with contextlib.suppress(NotImplementedError):
                loop.add_signal_handler(sig, stop.set)
        await stop.wait()
    print("stopped", flush=True)
    return 0


async def _replay(args: argparse.Namespace) -> int:
    from ahead.config import load_config
    from ahead.replay import replay

    if args.url:
        result = await replay(
            args.file, args.url, speed=args.speed, auth_token=args.auth_token, progress=True
        )
    else:
        from ahead.server import Service

        overrides = {"server.port": 0, "recording.enabled": False, "scene": str(args.scene or args.file)}
        config = load_config(args.config, {**overrides, **_overrides(args)})
        async with Service(config) as service:
            result = await replay(args.file, service.url, speed=args.speed, progress=True)
    print(
        f"sent {result.sent} messages ({result.frames} frames) in {result.wall_s:.2f} s; "
        f"received {len(result.received.intents)} intents, {len(result.received.errors)} errors"
    )
    for err in result.received.errors[:5]:
        print(f"  error {err['code']} at {err['field']}: {err['message']}")
    if result.recorded_intents:
        print(result.compare().describe())
    return 0
