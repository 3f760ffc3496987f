"""The camera behind the gimbal's camera port: ``camera shutter|record-start|...`` (0D/00)
and ``camera status`` (0D/01)."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import click

from ._command import Action, gimbal_command

if TYPE_CHECKING:
    from ..client.gimbal import Gimbal
    from ._settings import Settings

__all__ = ["camera_group"]


@click.group("camera")
def camera_group() -> None:
    """Camera control through the gimbal's camera port (0D/00, 0D/01)."""


#: CLI name -> the API's CameraCommand member, and its help.
ACTIONS = {
    "shutter": ("shutter", "Take a photo (press the shutter)."),
    "stop-shutter": ("stop_shutter", "Release the shutter."),
    "record-start": ("start_recording", "Start recording."),
    "record-stop": ("stop_recording", "Stop recording."),
    "center-focus": ("center_focus", "Focus on the centre."),
    "end-center-focus": ("end_center_focus", "End centre focus."),
}


def _camera(name: str, command: str, help_text: str) -> None:
    @gimbal_command(name, group=camera_group, help=help_text)
    def cmd(settings: Settings) -> Action:
        async def body(g: Gimbal) -> dict[str, Any]:
            await g.camera(command)
            return {"camera": command}

        return Action(body, lambda obj: f"camera: {command.replace('_', ' ')}")


for _name, (_command, _help) in ACTIONS.items():
    _camera(_name, _command, _help)


@gimbal_command("status", group=camera_group)
def camera_status(settings: Settings) -> Action:
    """Whether the camera is recording."""

    async def body(g: Gimbal) -> dict[str, Any]:
        s = await g.get_camera_status()
        return {"recording": s.recording, "state": s.state.name.lower()}

    return Action(body, lambda obj: "recording" if obj["recording"] else "not recording")
