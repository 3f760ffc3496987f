"""Bridges: the protocols studios already use, as surfaces of the gimbal core.

- :mod:`djir.bridges.visca`: VISCA over IP (UDP, Sony's framing): PTZ keyboards, Bitfocus
  Companion, vMix, OBS PTZ controls (``djir serve --visca HOST:PORT``; docs/visca.md).
- :mod:`djir.bridges.osc`: OSC over UDP: QLab, TouchOSC, Chataigne (``--osc``; docs/osc.md).
- :mod:`djir.bridges.freed`: FreeD D1 camera tracking out: Unreal Live Link FreeD, Aximmetry
  (``--freed``; docs/freed.md).
- :mod:`djir.bridges.gamepad`: Linux evdev gamepads (``djir gamepad``, ``--gamepad``;
  docs/gamepad.md).

The ``*_protocol`` / ``*_mapping`` modules are pure codecs (no sockets, no gimbal); the
bridge modules attach a :class:`djir.core.Surface` and never touch the bus. OSC needs
``python-osc`` and the gamepad ``evdev``: ``pip install 'djir[bridges]'``.
"""
