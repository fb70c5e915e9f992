"""Entry point of the ``clearnav`` command."""

from __future__ import annotations

import argparse
import os
import signal
import sys
from collections.abc import Sequence

from clearnav import __version__
from clearnav.cli import batch, bench, bottlenecks, demo, plan, ros, scenarios, serve, simulate
from clearnav.cli._common import UsageError, fail
from clearnav.errors import ClearnavError


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="clearnav",
        description="Clearance-aware path planning for mobile robots.",
    )
    parser.add_argument("--version", action="version", version=f"clearnav {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    plan.register(sub)
    demo.register(sub)
    simulate.register(sub)
    bench.register(sub)
    batch.register(sub)
    scenarios.register(sub)
    bottlenecks.register(sub)
    ros.register(sub)
    serve.register(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit code (0 ok, 1 no path, 2 bad input)."""
    args = build_parser().parse_args(argv)
    try:
        code: int = args.run(args)
    except (ClearnavError, UsageError) as exc:
        return fail(str(exc))
    except MemoryError:
        return fail("out of memory: the map (or the run) is too large for this machine")
    except KeyboardInterrupt:
        return 130
    except BrokenPipeError:
        # The reader went away (``clearnav ... | head``): stop quietly, as cat does.
        # Point stdout at devnull so the interpreter's final flush does not fail too.
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 128 + signal.SIGPIPE
    return code


if __name__ == "__main__":
    sys.exit(main())
