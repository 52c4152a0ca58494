"""One run in a fresh Python process, handed its :class:`~rampgame_run.run_config.RunConfig` value.

The sweep starts each run this way (locally and on Dask workers): libsumo holds one simulation
per process, and a Dask worker's process may not fork children of its own through
multiprocessing. The value travels pickled on the child's standard input, so nothing is
re-encoded as options or files; the child runs it as ``rampgame run`` would (same output,
same exit codes, ``FAILED`` on failure, SIGINT/SIGTERM stop a ROS graph cleanly).
"""

from __future__ import annotations

import os
import pickle
import subprocess
import sys
from typing import IO

from rampgame_run.run_config import RunConfig


def start_run(config: RunConfig, log: IO) -> subprocess.Popen:
    """Start ``config`` in a child process whose output goes to ``log``."""
    # no ROS_DOMAIN_ID: each run reserves a free domain of its own (ros_mode.reserved_domain)
    env = {k: v for k, v in os.environ.items() if k != "ROS_DOMAIN_ID"}
    process = subprocess.Popen([sys.executable, "-m", "rampgame_run.fresh_process"], stdin=subprocess.PIPE,
                               stdout=log, stderr=subprocess.STDOUT, env=env)
    process.stdin.write(pickle.dumps(config))
    process.stdin.close()
    return process


def main() -> int:
    """The child: read the configuration from standard input and run it."""
    from rampgame_run.commands import execute_run, guarded

    config = pickle.load(sys.stdin.buffer)
    return guarded(execute_run, config)


if __name__ == "__main__":
    sys.exit(main())
