"""The ``djir`` command line (one module per group of subcommands).

Layout: ``main.py`` (the group, the lazy command table), one ``*_cmds.py`` / ``*_cmd.py``
module per topic (``move_cmds``: move, speed, joystick, dial; ``angles_cmds``: angles,
limits, stiffness; ``mode_cmds``: modes and auto-tune; ``camera_cmds``, ``focus_cmds``,
``param_cmds``, ``push_cmds``, ``info_cmds``; ``watch_cmd``, ``sniff_cmd``, ``decode_cmd``,
``frame_cmd``, ``sim_cmd``, ``demo_cmd``), and the shared scaffolding:

- ``_command.py``: :func:`gimbal_command` and :class:`Action`. A command that talks to a
  gimbal is ``f(settings, **options) -> Action``: check the options (raise exit 2 before
  anything is opened), return the coroutine to run and how to show its result. The
  decorator adds the global options, runs it through :func:`_session.run` and prints.
- ``_session.py``: :func:`run`, the one exit path of every command: bus and session
  opened and closed in layers, each once (``_bus.py``; a failing close never replaces the
  command's error), SIGTERM handled like Ctrl-C (the command's coroutine is cancelled, its
  ``async with``/``finally`` release what it holds), the coroutine raced against
  :meth:`Gimbal.wait_failed` so a vanished adapter ends any command at once (exit 3), and
  every client error mapped to its exit code (``_exit.py``). Commands without an event
  loop use :func:`_session.sigterm_as_interrupt` and :func:`_session.adapter_gone`.
- ``_limits.py``: numeric option types. Take ranges from the API's constants
  (:func:`stream_rate`, :class:`ApiRange` with a ``source``), or mark a CLI-only range
  with :func:`cli_range` (``why=...``); values for codec fields are checked by building
  the codec (:func:`_session.validate`) and listed in ``CODEC_OPTIONS``.
  ``tests/cli/test_limits.py`` fails on a numeric option that is none of these.
- ``_settings.py`` (global options, where bus settings come from), ``_output.py``
  (``emit``: JSON lines or rich text), ``_bus.py`` (adapter, ``--sim``, ``-v`` frame log).

Adding a command module: write it with :func:`gimbal_command`, then add one line per
command to ``main.COMMANDS`` (``"name": ("module:object", "its one-line help")``);
``tests/cli/test_limits.py`` checks that the help text matches the command's own.
"""
