"""The ``semantic-map`` command.

Each command module owns its subcommands and exposes ``register(top, groups)``: ``top`` is the
top-level subparsers object (for ``replay``, ``query`` ...), ``groups`` maps the group commands
``train``, ``evaluate`` and ``simulate`` to their subparsers. A handler is set with
``parser.set_defaults(func=handler)`` and returns the exit code. Command modules import heavy
dependencies (rosbags, mujoco, open3d, matplotlib) inside their handlers, so ``--help`` stays fast.

Bad input: a :class:`~semantic_map.errors.SemanticMapError` (or a missing file) prints ``error: ...``
and exits 2 — never a traceback. So does a missing optional extra: a command declares the extras it always
needs with ``set_defaults(extras=(Extra.ROS, ...))`` (checked before it runs); an extra needed only on some
path is caught as the ImportError of its module (``semantic_map.extras``).
"""

from __future__ import annotations

import argparse
import importlib
import logging
import signal
import sys
import threading
from collections.abc import Sequence

from ..errors import MissingExtraError, SemanticMapError
from ..extras import extra_for_import_error, missing_extra, require

__all__ = ["build_parser", "main"]

COMMAND_MODULES: tuple[str, ...] = (
    "semantic_map.cli.places",
    "semantic_map.cli.replay",
    "semantic_map.cli.tabletop",
    "semantic_map.cli.apartment_sim",
    "semantic_map.cli.tabletop_sim",
    "semantic_map.cli.fleet",
    "semantic_map.cli.export",
)
GROUPS: dict[str, str] = {
    "train": "train a model from a dataset",
    "evaluate": "evaluate on a dataset or protocol",
    "simulate": "generate data in a MuJoCo world",
}


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # type: ignore[override]
        self.print_usage(sys.stderr)
        sys.stderr.write(f"error: {message}\n")
        raise SystemExit(2)


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="semantic-map", description="Semantic maps for mobile robots.")
    parser.add_argument("-v", "--verbose", action="count", default=0, help="more log output (-vv: debug)")
    top = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    top.required = True
    groups = {}
    for name, help_text in GROUPS.items():
        p = top.add_parser(name, help=help_text)
        sub = p.add_subparsers(dest=f"{name}_what", metavar="WHAT", parser_class=_Parser)
        sub.required = True
        groups[name] = sub
    for module in COMMAND_MODULES:
        importlib.import_module(module).register(top, groups)
    return parser


class Terminated(KeyboardInterrupt):
    """SIGTERM, raised in the main thread so that every ``finally`` (atomic writes' clean-up) runs."""


def _on_sigterm(signum: int, frame: object) -> None:
    raise Terminated


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if threading.current_thread() is threading.main_thread():
        signal.signal(signal.SIGTERM, _on_sigterm)
    level = logging.WARNING - 10 * min(int(args.verbose), 2)
    logging.basicConfig(level=level, format="%(levelname)s %(name)s: %(message)s")
    what = " ".join(str(w) for w in (args.command, getattr(args, f"{args.command}_what", None)) if w)
    try:
        require(what, *getattr(args, "extras", ()))  # a command's declared extras, before it writes anything
        return int(args.func(args))
    except MissingExtraError as exc:  # named for the command (or an option of it), not the module that found it
        named = exc if exc.what.startswith(what) else MissingExtraError(exc.extra, what)
        sys.stderr.write(f"error: {named}\n")
        return 2
    except SemanticMapError as exc:
        sys.stderr.write(f"error: {exc}\n")
        return 2
    except (FileNotFoundError, FileExistsError, IsADirectoryError, NotADirectoryError, PermissionError) as exc:
        # a path the user gave cannot be read or made (e.g. --out below an existing file)
        sys.stderr.write(f"error: {exc.strerror}: {exc.filename}; check the path\n")
        return 2
    except Terminated:
        sys.stderr.write("error: terminated\n")
        return 128 + signal.SIGTERM
    except ImportError as exc:  # an optional dependency the command needs only on some path
        extra = extra_for_import_error(exc)
        if extra is None:
            raise
        sys.stderr.write(f"error: {missing_extra(extra, what)}\n")
        return 2
    except KeyboardInterrupt:
        sys.stderr.write("error: interrupted\n")
        return 130
