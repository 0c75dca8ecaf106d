"""The ``spaceplane`` command line: a thin layer that parses options, calls the library and prints.

Subcommands live one per module in this package and are imported only when run (or asked for
help), so ``spaceplane --help`` stays fast. Every error a user can cause prints one line
``error: ...`` on standard error and exits with status 2, without a traceback.
"""

from __future__ import annotations

import contextlib
import importlib
import os
import sys
from pathlib import Path

import click

from spaceplane import __version__
from spaceplane.errors import InputFileError, SpaceplaneError, one_line

__all__ = ["COMMANDS", "LazyGroup", "cli", "main", "run"]

#: command name -> (module, short help). The short help is here so that ``--help`` needs no import.
COMMANDS = {
    "trajectory": ("spaceplane.cli.trajectory", "Fly the constant-dynamic-pressure ascent (§3, Fig. 4, Table A.1)."),
    "modes": ("spaceplane.cli.modes", "Linearise and classify the unaugmented modes (§4, eqs 16-21, Fig. 7)."),
    "rotary": (
        "spaceplane.cli.rotary",
        "Rotary derivatives by piston / Newtonian theory on a panel mesh (App. 2, Fig. A-5).",
    ),
    "design": (
        "spaceplane.cli.design",
        "Stability augmentation: pole assignment and min-norm gains in a region (§5, Figs. 8-12).",
    ),
    "margins": (
        "spaceplane.cli.margins",
        "Stability margins of both designs with actuators and delay (beyond the paper).",
    ),
    "qcontrol": (
        "spaceplane.cli.qcontrol",
        "Root loci and closed-loop poles of the dynamic-pressure controller (App. 3, Fig. A-6).",
    ),
    "simulate": ("spaceplane.cli.simulate", "Simulate the augmented ascent in clear-air turbulence (§6, Fig. 14)."),
    "montecarlo": (
        "spaceplane.cli.montecarlo",
        "Monte Carlo campaigns of the turbulent ascent (§6 or 6-DOF), in-process or on Dask.",
    ),
    "report": ("spaceplane.cli.report", "Write the HTML report: every analysis beside the paper."),
    "vehicles": ("spaceplane.cli.vehicles", "List the embedded vehicles, or check a vehicle file."),
    "fly": (
        "spaceplane.cli.fly",
        "Fly a scenario (a rigid body over a planet) or a NASA 6-DOF check case; write its history.",
    ),
    "export": ("spaceplane.cli.export", "Write a vehicle for another tool: export jsbsim (a JSBSim aircraft folder)."),
}


class LazyGroup(click.Group):
    """A click group whose subcommands are imported on first use.

    Examples
    --------
    >>> cli.list_commands(None) == list(COMMANDS)               # listed without importing a subcommand
    True
    >>> cli.get_command(None, "vehicles").name, cli.get_command(None, "no-such-command")
    ('vehicles', None)
    """

    def list_commands(self, ctx):
        return list(COMMANDS)

    def get_command(self, ctx, name):
        if name not in COMMANDS:
            return None
        module = importlib.import_module(COMMANDS[name][0])
        return module.command

    def format_commands(self, ctx, formatter):
        rows = [(name, help_) for name, (_, help_) in COMMANDS.items()]
        with formatter.section("Commands"):
            formatter.write_dl(rows)


@click.group(cls=LazyGroup, context_settings={"help_option_names": ["-h", "--help"], "max_content_width": 100})
@click.version_option(version=__version__, prog_name="spaceplane")  # also when run from a source tree
def cli():
    """Flight dynamics and control of winged vehicles in super- and hypersonic ascent.

    Reproduces and extends "On Stability and Control of SSTO Spaceplane in Super- and Hypersonic
    Ascending Phase" (NAL) for any vehicle described by a TOML file; the NAL Spaceplane is the
    embedded default (--vehicle nal-spaceplane). SI units, angles in degrees at the interface.
    """


class _Interrupted:
    """SIGINT / SIGTERM handling for one CLI run: remember the signal, unwind, say ``aborted``.

    The handler raises (KeyboardInterrupt for SIGINT, SystemExit for SIGTERM) so that every
    ``with atomic_directory(...)`` removes its temporary folder on the way out. A signal that lands
    while a compiled (numba) kernel runs surfaces as an arbitrary exception (``SystemError: ... returned
    a result with an exception set``) once the kernel returns: :meth:`code` recognises any exception
    raised after a signal as the interruption. A second Ctrl-C exits at once.
    """

    def __init__(self, *, exiting: bool = False):
        self.signum: int | None = None
        self.exiting = exiting
        self._previous: dict = {}

    def __enter__(self):
        import signal
        import threading

        if threading.current_thread() is threading.main_thread():
            for sig in (signal.SIGINT, signal.SIGTERM):
                self._previous[sig] = signal.signal(sig, self._handle)
        return self

    def __exit__(self, *exc):
        import signal

        for sig, handler in self._previous.items():
            # A process about to exit after an interruption ignores further signals: one still
            # pending (or a renderer's echo of it) must not kill the exit with a traceback.
            signal.signal(sig, signal.SIG_IGN if self.exiting and self.signum is not None else handler)
        return False

    def _handle(self, signum, frame):
        import os
        import signal

        if self.signum is not None:
            os._exit(128 + signum)
        if _swallows_exceptions(frame):
            # a weakref callback or a __del__ prints an exception raised in it ("Exception ignored
            # in ...", with its traceback) and goes on: deliver the signal again a moment later
            import threading

            threading.Timer(0.02, os.kill, (os.getpid(), signum)).start()
            return
        self.signum = signum
        if signum == signal.SIGINT:
            raise KeyboardInterrupt
        raise SystemExit(128 + signum)

    def code(self) -> int:
        """Print ``aborted`` and return 130 (SIGINT) or 128 + the signal number."""
        click.echo("aborted", err=True)
        self.signum = self.signum or 2  # also a KeyboardInterrupt re-raised from a child's future
        return 128 + self.signum


class _Warnings:
    """Collect numpy's RuntimeWarnings (overflow, invalid value) so that an error stays one line.

    On an error they are folded into the ``error:`` line; after a success each distinct one is
    printed once as ``warning: ...``. An input's unusual value
    (:class:`~spaceplane.errors.UnusualValueWarning`) is held with the run's notices: one
    ``warning:`` line after a success, none beside an error. Other warnings are shown as usual.
    """

    def __init__(self) -> None:
        import warnings

        self.messages: list[str] = []
        self._cm = warnings.catch_warnings()

    def __enter__(self):
        import warnings

        self._cm.__enter__()
        warnings.simplefilter("always", RuntimeWarning)
        self._show = warnings.showwarning
        warnings.showwarning = self._record
        return self

    def __exit__(self, *exc):
        return self._cm.__exit__(*exc)

    def _record(self, message, category, filename, lineno, file=None, line=None):
        from spaceplane.errors import UnusualValueWarning

        if issubclass(category, UnusualValueWarning):  # an input's unusual value: once, after a success
            from spaceplane.cli._notices import notice

            notice(f"warning: {one_line(message)}")
            return
        if issubclass(category, RuntimeWarning):
            text = f"{message}"
            if text not in self.messages and len(self.messages) < 3:
                self.messages.append(text)
            return
        self._show(message, category, filename, lineno, file, line)

    def folded(self, message: str) -> str:
        if not self.messages:
            return message
        return f"{message} (numpy: {'; '.join(self.messages)})"


#: Where llvmlite's ctypes callbacks run (numba compiling: its object cache's notify and getbuffer):
#: an exception raised there is printed as "Exception ignored on calling ctypes callback function".
_CTYPES_CALLBACK_FILES = (os.path.join("llvmlite", "binding", "executionengine.py"),)


def _swallows_exceptions(frame) -> bool:
    """Whether ``frame`` runs inside a weakref callback, a ``__del__`` or a ctypes callback of
    llvmlite, where Python prints an exception and continues instead of propagating it."""
    while frame is not None:
        code = frame.f_code
        if code.co_name == "__del__" or code.co_filename.endswith(
            ("weakref.py", "_weakrefset.py", *_CTYPES_CALLBACK_FILES)
        ):
            return True
        frame = frame.f_back
    return False


def _error(message: str) -> int:
    click.echo(f"error: {one_line(message)}", err=True)
    return 2


def _with_options(message: str, argv) -> str:
    """Name the options given where an error does not (``... (--final-mach 100)``).

    An error that mentions one of the options or their values (a mesh file's name) is left as it is.
    """
    args = list(sys.argv[1:] if argv is None else argv)[1:]
    given = [a for a in args if a != "--json"]
    flags = [a.split("=", 1)[0] for a in given if a.startswith("-")]
    values = [Path(a).name for a in given if not a.startswith("-") and len(Path(a).name) >= 3]
    if not flags or any(f in message for f in flags + values):
        return message
    text = " ".join(given)
    return f"{message} ({text if len(text) <= 80 else text[:77] + '...'})"


def _usage_message(exc: click.UsageError) -> str:
    ctx = exc.ctx
    hint = f" (see '{ctx.command_path} --help')" if ctx is not None and ctx.command_path else ""
    return exc.format_message() + hint


def main(argv=None, *, _exiting: bool = False) -> int:
    """Console-script entry point: run the CLI, turning user errors into one line and exit 2.

    Every user error -- a bad option (click's usage errors included), a malformed file, an
    impossible flight condition -- prints one line ``error: ...`` on standard error and returns 2;
    Ctrl-C prints ``aborted`` and returns 130. The run's notices (the reference points' source and
    why, ``spaceplane.cli._notices.notice``) follow a successful command on standard error.

    Parameters
    ----------
    argv : list of str, optional
        Arguments (default: ``sys.argv[1:]``).

    Examples
    --------
    >>> import contextlib, io
    >>> out, err = io.StringIO(), io.StringIO()
    >>> with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
    ...     codes = main(["--version"]), main(["--frobnicate"])
    >>> codes, out.getvalue() == f"spaceplane, version {__version__}\\n"
    ((0, 2), True)
    >>> line = err.getvalue()                                   # one line, no traceback
    >>> line.count("\\n"), line.startswith("error: No such option"), "--frobnicate" in line
    (1, True, True)
    """
    from spaceplane.cli._notices import Notices

    with _Interrupted(exiting=_exiting) as interrupted, _Warnings() as caught, Notices() as notices:
        try:
            # make_context + invoke rather than cli.main: click's main answers Ctrl-C by printing an
            # empty line before its Abort, which would make 'aborted' the second line on stderr.
            with cli.make_context("spaceplane", list(sys.argv[1:] if argv is None else argv)) as ctx:
                cli.invoke(ctx)
        except BaseException as exc:  # sorted below; anything else is re-raised
            if interrupted.signum is not None or isinstance(exc, (KeyboardInterrupt, click.exceptions.Abort)):
                return interrupted.code()
            if isinstance(exc, click.exceptions.Exit):
                return exc.exit_code
            if isinstance(
                exc, click.exceptions.NoArgsIsHelpError if hasattr(click.exceptions, "NoArgsIsHelpError") else ()
            ):
                click.echo(exc.format_message())  # bare `spaceplane`: its help, a successful answer
                return 0
            if isinstance(exc, click.UsageError):
                return _error(caught.folded(_usage_message(exc)))
            if isinstance(exc, click.ClickException):
                return _error(caught.folded(exc.format_message())) if exc.exit_code in (1, 2) else exc.exit_code
            if isinstance(exc, SpaceplaneError):
                message = str(exc) if isinstance(exc, InputFileError) else _with_options(str(exc), argv)
                return _error(caught.folded(message))
            raise
        if interrupted.signum is not None:  # the KeyboardInterrupt was swallowed (a weakref callback)
            return interrupted.code()
        for line in notices:
            click.echo(line, err=True)
        for message in caught.messages:
            click.echo(f"warning: {one_line(message)}", err=True)
    return 0


def run() -> None:  # pragma: no cover - console script
    """Console-script entry point: :func:`main` on ``sys.argv``, its status as the process's exit status.

    An interrupted run exits at once after its clean-up (``os._exit``), before the interpreter's
    finalisation could let a late signal kill the exit.

    Examples
    --------
    >>> import contextlib, io, sys
    >>> from unittest import mock
    >>> with mock.patch.object(sys, "argv", ["spaceplane", "--frobnicate"]), contextlib.redirect_stderr(io.StringIO()):
    ...     try:
    ...         run()
    ...     except SystemExit as exc:
    ...         code = exc.code
    >>> code                                                    # main's status, as the process's exit status
    2
    """
    import os

    code = main(_exiting=True)
    if code >= 128:
        # Interrupted, cleanup done (temporary folders removed, renderers shut down): exit now rather
        # than through the interpreter's finalisation, where signal handlers are reset to the
        # default and a late SIGINT would kill the exit (status -2) after 'aborted' was printed.
        # unlink what multiprocessing registered (the section process's semaphores), or its resource
        # tracker prints a "leaked semaphore" warning after 'aborted'
        mp_util = sys.modules.get("multiprocessing.util")
        if mp_util is not None:
            with contextlib.suppress(Exception):  # best effort on the way out
                mp_util._run_finalizers(0)
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(code)
    sys.exit(code)
