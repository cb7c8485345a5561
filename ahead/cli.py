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
from ahead.errors import AheadError, ConfigError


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
    serve.add_argument("--bind", help="address the service listens on (default 127.0.0.1)")
    serve.add_argument("--host", help="the robot controller's address (with --robot ur10e)")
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

    demo = sub.add_parser(
        "demo",
        help="service + MuJoCo robot + simulated operator over WebSocket: a timeline, then a replay check",
    )
    _add_config_flags(demo)
    demo.add_argument("--trials", type=int, default=3, help="objects to move (the study layout has 6)")
    demo.add_argument(
        "--speed", type=float, default=1.0, help="1 = real time; 0 = as fast as possible (simulated clock)"
    )
    demo.add_argument("--out", type=Path, help="keep the demo recording in this folder")
    demo.add_argument(
        "--participant",
        default="random:7",
        help="the simulated operator: p1..p5 (the training participants) or random:SEED (an unseen one)",
    )

    dataset = sub.add_parser("dataset", help="synthetic datasets: generate, plot, info")
    dsub = dataset.add_subparsers(dest="dataset_command", required=True, metavar="ACTION")
    gen = dsub.add_parser("generate", help="synthetic operators x generated scenes x cued trials")
    gen.add_argument(
        "--participants",
        default="5",
        help="a count (5 = p1..p5; more adds random ones) or names: p1,p3,random:7, ranges: broad:1-40",
    )
    gen.add_argument("--scenes", type=int, default=40)
    gen.add_argument("--trials", type=int, default=5, help="trials per scene")
    gen.add_argument("--out", type=Path, required=True)
    gen.add_argument("--seed", type=int, default=0)
    gen.add_argument("--rate", type=float, default=60.0, help="tracking rate of the synthetic headset, Hz")
    gen.add_argument("--workers", type=int, help="processes (default: one per core)")
    gen.add_argument(
        "--mix",
        choices=["paper", "broad"],
        default="paper",
        help="paper: one rate, the paper's layout; broad: every participant x scene draws its own rate "
        "(20-120 Hz), hand (rigid or tracked), drop bursts and layout (paper, wide, tray, shelf, box)",
    )
    gen.add_argument("--layout", choices=["paper", "wide", "tray", "shelf", "box"], help="fix the layout")
    gen.add_argument("--rigid-hand", action="store_true", help="fingers keep one shape (a held controller)")
    gen.add_argument("--drop-bursts", type=float, help="bursts of 2-8 dropped frames per second")
    plot = dsub.add_parser("plot", help="top-down paths, speed profiles and head-hand lead of a few trials")
    plot.add_argument("path", type=Path, help="a dataset folder, a folder of recordings, or one recording")
    plot.add_argument("--episodes", type=int, default=6)
    plot.add_argument("--participant", help="only this participant's episodes")
    plot.add_argument("--out", type=Path, help="PNG file (default: PATH/plots/episodes.png)")
    info = dsub.add_parser("info", help="what a dataset holds")
    info.add_argument("path", type=Path)

    op = sub.add_parser(
        "operator", help="a simulated Quest: a synthetic operator over the WebSocket protocol"
    )
    op.add_argument("--url", default="ws://127.0.0.1:8765")
    op.add_argument("--participant", default="p1", help="p1..p5 or random:SEED")
    op.add_argument(
        "--trials", type=int, default=6, help="trials to perform when the server does not cue them"
    )
    op.add_argument("--interface", choices=["natural", "ui", "dwell"], default="natural")
    op.add_argument(
        "--speed", type=float, default=1.0, help="1 = real time, 0 = as fast as the server accepts"
    )
    op.add_argument("--seed", type=int, default=0)
    op.add_argument(
        "--redo-rate", type=float, default=0.0, help="in data collection, chance of redoing a trial"
    )
    op.add_argument("--auth-token")

    collect = sub.add_parser(
        "collect", help="data-collection mode: cue trials to a headset and record a dataset"
    )
    collect.add_argument("--participant", required=True, help="id of the person in the headset (e.g. p6)")
    collect.add_argument("--scenes", type=int, default=40)
    collect.add_argument("--trials", type=int, default=5, help="trials per scene")
    collect.add_argument("--out", type=Path, required=True)
    collect.add_argument("--seed", type=int, default=0)
    collect.add_argument("--config", type=Path)
    collect.add_argument("--bind", help="address to listen on (default 127.0.0.1)")
    collect.add_argument("--port", type=int)
    collect.add_argument("--auth-token")
    collect.add_argument("--insecure", action="store_true")
    collect.add_argument("--tls-cert", type=Path)
    collect.add_argument("--tls-key", type=Path)
    collect.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")

    study = sub.add_parser(
        "study", help="the simulated user study: 4 interfaces x participants, Friedman/Wilcoxon, box plots"
    )
    _add_config_flags(study)
    study.add_argument("--participants", type=int, default=15, help="simulated participants (paper: 15)")
    study.add_argument("--trials", type=int, default=6, help="objects per condition (the layout has 6)")
    study.add_argument("--jobs", type=int, default=2, help="participants simulated in parallel")
    study.add_argument(
        "--seed", type=int, default=1000, help="participants are random:SEED, random:SEED+1..."
    )
    study.add_argument("--out", type=Path, default=Path("bench/results/study"))

    emulate = sub.add_parser("emulate", help="a robot controller emulator on 127.0.0.1 (for tests and demos)")
    emulate.add_argument("robot", choices=["ur10e"])
    emulate.add_argument("--rtde-port", type=int, default=30004)
    emulate.add_argument("--secondary-port", type=int, default=30002)
    emulate.add_argument("--dashboard-port", type=int, default=29999)
    emulate.add_argument("--gripper-port", type=int, default=63352)

    robot = sub.add_parser("robot", help="robot diagnostics")
    rsub = robot.add_subparsers(dest="robot_command", required=True, metavar="ACTION")
    check = rsub.add_parser("check", help="connect, print versions, modes and limits; never moves the arm")
    check.add_argument("--host", required=True, help="the UR controller's address (127.0.0.1: the emulator)")
    check.add_argument("--rtde-port", type=int, default=30004)
    check.add_argument("--dashboard-port", type=int, default=29999)
    check.add_argument("--gripper-port", type=int, default=63352)

    from ahead.model.commands import add_parsers  # train, eval, export (torch is imported when they run)

    add_parsers(sub)
    from ahead.eval import commands as eval_commands  # goal fit, heldout

    eval_commands.add_parsers(sub)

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
        "bind": ("server.host", str),
        "host": ("robot.host", str),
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
        return asyncio.run(
            run_demo(config, trials=args.trials, speed=args.speed, out=args.out, who=args.participant)
        )
    if args.command == "dataset":
        return _dataset(args)
    if args.command == "emulate":
        return asyncio.run(_emulate(args))
    if args.command == "robot":
        from ahead.ur.check import CheckPorts, robot_check

        ports = CheckPorts(args.rtde_port, args.dashboard_port, args.gripper_port)
        return asyncio.run(robot_check(args.host, ports))
    if args.command == "study":
        from ahead.study.command import run_study

        config = load_config(args.config, _overrides(args))
        run_study(
            config,
            participants=args.participants,
            trials=args.trials,
            jobs=args.jobs,
            out=args.out,
            seed=args.seed,
        )
        report = (args.out / "report.md").read_text()
        print(report[report.index("## Reaction time") : report.index("## Task success")].rstrip())
        print(f"\nfull report: {args.out / 'report.md'}")
        return 0
    if args.command == "operator":
        from ahead.synth.quest import run_operator

        return asyncio.run(
            run_operator(
                args.url,
                participant=args.participant,
                trials=args.trials,
                interface=args.interface,
                speed=args.speed,
                seed=args.seed,
                redo_rate=args.redo_rate,
                auth_token=args.auth_token,
            )
        )
    if args.command == "collect":
        return asyncio.run(_collect(args))
    if args.command in ("goal", "heldout"):
        from ahead.eval import commands as eval_commands

        return eval_commands.run(args)
    if args.command in ("train", "eval", "export", "calibrate"):
        from ahead.model import commands

        return commands.run(args)
    if args.command == "protocol-docs":
        from ahead.protocol.docs import write_docs

        return write_docs(args.out, check=args.check)
    raise AssertionError(args.command)


def _participants(spec: str) -> list[str]:
    if spec.isdigit():
        n = int(spec)
        return [f"p{k}" for k in range(1, min(n, 5) + 1)] + [f"random:{k}" for k in range(n - 5)]
    names: list[str] = []
    for item in (p.strip() for p in spec.split(",")):
        kind, _, seeds = item.partition(":")
        lo, dash, hi = seeds.partition("-")
        if dash and lo.isdigit() and hi.isdigit():  # random:1-40 / broad:1-40, both ends included
            if int(hi) < int(lo):
                raise ConfigError(f"--participants {item!r}: write LOW-HIGH with LOW <= HIGH")
            names += [f"{kind}:{k}" for k in range(int(lo), int(hi) + 1)]
        elif item:
            names.append(item)
    return names


def _condition_overrides(args: argparse.Namespace) -> dict[str, object]:
    fixed: dict[str, object] = {}
    if args.layout is not None:
        fixed["layout"] = args.layout
    if args.rigid_hand:
        fixed["rigid_hand"] = True
    if args.drop_bursts is not None:
        fixed["drop_bursts_per_s"] = args.drop_bursts
    if args.mix == "broad" and args.rate != 60.0:
        fixed["rate_hz"] = args.rate
    return fixed


def _dataset(args: argparse.Namespace) -> int:
    if args.dataset_command == "generate":
        import time

        from ahead.data.dataset import generate_dataset

        start = time.perf_counter()
        manifest = generate_dataset(
            args.out,
            participants=_participants(args.participants),
            scenes=args.scenes,
            trials=args.trials,
            seed=args.seed,
            rate_hz=args.rate,
            workers=args.workers,
            mix=args.mix,
            overrides=_condition_overrides(args),
        )
        eps = manifest["episodes"]
        mean = sum(e["duration_s"] for e in eps) / max(1, len(eps))
        print(
            f"wrote {len(eps)} episodes ({sum(e['frames'] for e in eps)} frames, mean trial {mean:.2f} s) "
            f"to {args.out} in {time.perf_counter() - start:.1f} s"
        )
        return 0
    from ahead.data.dataset import load_episodes

    episodes = load_episodes(args.path, progress=args.dataset_command == "info")
    if args.dataset_command == "info":
        from collections import Counter

        people = Counter(e.participant for e in episodes)
        durations = [e.duration for e in episodes]
        print(
            f"{args.path}: {len(episodes)} episodes from {len(people)} participants "
            f"({', '.join(f'{p}: {n}' for p, n in sorted(people.items()))}); trial duration "
            f"mean {sum(durations) / len(durations):.2f} s, min {min(durations):.2f} s, "
            f"max {max(durations):.2f} s"
        )
        return 0
    from ahead.data.plot import plot_episodes

    mine = [e for e in episodes if args.participant in (None, e.participant)]
    chosen = (
        [e for e in mine if e.info.scene_index == mine[0].info.scene_index][: args.episodes] if mine else []
    )
    if not chosen:
        raise AheadError(f"no episodes of participant {args.participant!r} in {args.path}")
    base = args.path if args.path.is_dir() else args.path.parent
    out = plot_episodes(chosen, args.out or base / "plots" / "episodes.png", title=str(args.path))
    print(f"wrote {out}")
    return 0


async def _collect(args: argparse.Namespace) -> int:
    from ahead.collect.stage import run_collect
    from ahead.config import load_config

    config = load_config(args.config, _overrides(args))
    stop = asyncio.Event()
    loop = asyncio.get_running_loop()
    for sig in (signal.SIGINT, signal.SIGTERM):
        with contextlib.suppress(NotImplementedError):
            loop.add_signal_handler(sig, stop.set)
    n = await run_collect(
        config,
        participant=args.participant,
        scenes=args.scenes,
        trials=args.trials,
        out=args.out,
        seed=args.seed,
        stop=stop,
        on_ready=lambda url: print(
            f"collecting for {args.participant} on {url}: {args.scenes} scenes x "
            f"{args.trials} trials; Ctrl-C to stop",
            flush=True,
        ),
    )
    print(f"recorded {n} episodes to {args.out}")
    return 0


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


async def _emulate(args: argparse.Namespace) -> int:
    from ahead.ur.emulator.controller import EmulatedController, EmulatorPorts

    ports = EmulatorPorts(args.rtde_port, args.secondary_port, args.dashboard_port, args.gripper_port)
    stop = asyncio.Event()
    loop = asyncio.get_running_loop()
    for sig in (signal.SIGINT, signal.SIGTERM):
        with contextlib.suppress(NotImplementedError):
            loop.add_signal_handler(sig, stop.set)
    try:
        async with EmulatedController(ports) as ur:
            print(
                f"UR10e emulator on 127.0.0.1: RTDE {ur.rtde.port}, secondary {ur.secondary.port}, "
                f"dashboard {ur.dashboard.port}, gripper {ur.gripper.port}; Ctrl-C to stop",
                flush=True,
            )
            await stop.wait()
    except OSError as exc:
        raise AheadError(
            f"cannot start the emulator: {exc}; is another emulator or a robot driver running?"
        ) from None
    print("stopped")
    return 0
