"""Shared fixtures: a real service on 127.0.0.1 and scripted headset traffic."""

from __future__ import annotations

from collections.abc import AsyncIterator, Callable, Iterator
from contextlib import AbstractAsyncContextManager, asynccontextmanager
from pathlib import Path
from typing import Any

import pytest

from ahead.config import AheadConfig, load_config
from ahead.core.scene import Scene
from ahead.protocol.messages import Event, Frame
from ahead.scene_io import load_scene
from ahead.server import Service
from ahead.synth.scripted import scripted_trials

ROOT = Path(__file__).resolve().parent.parent
TABLETOP = ROOT / "configs" / "scenes" / "tabletop.yaml"


@pytest.fixture
def scene() -> Scene:
    return load_scene(TABLETOP)


@pytest.fixture
def make_config(tmp_path: Path) -> Callable[..., AheadConfig]:
    """A config with a free port and recordings under tmp_path; keyword args are dotted overrides."""

    def make(**overrides: Any) -> AheadConfig:
        base = {"server.port": 0, "recording.dir": str(tmp_path / "recordings"), "scene": str(TABLETOP)}
        base.update({k.replace("__", "."): v for k, v in overrides.items()})
        config = load_config(ROOT / "configs" / "default.yaml", base)
        if config.intent.get("type") == "ahead" and "intent.adapt_dir" not in base:
            # a named operator's adapter goes under tmp_path, never into the checkout
            base["intent.adapt_dir"] = str(tmp_path / "operators")
            config = load_config(ROOT / "configs" / "default.yaml", base)
        return config

    return make


@pytest.fixture
def running_service(
    make_config: Callable[..., AheadConfig],
) -> Callable[..., AbstractAsyncContextManager[Service]]:
    @asynccontextmanager
    async def run(**overrides: Any) -> AsyncIterator[Service]:
        async with Service(make_config(**overrides)) as service:
            yield service

    return run


@pytest.fixture
def trial_messages(scene: Scene) -> list[Frame | Event]:
    """One scripted pick-and-place of the first object into the first slot, 60 Hz."""
    return list(scripted_trials(scene, [(scene.object_ids[0], scene.slot_ids[0])]))


@pytest.fixture(scope="module")
def one_torch_thread() -> Iterator[None]:
    """Torch on one thread for a module of tiny models: two threads on a busy 2-core machine can make a
    forward pass a hundred times slower."""
    import torch

    threads = torch.get_num_threads()
    torch.set_num_threads(1)
    yield
    torch.set_num_threads(threads)
