"""Warm workers for the rule scripts: the imports paid once per build, not once per job.

Snakemake starts a fresh interpreter for every ``script:`` job. A light job (a figure, a table) spends most of its
second importing NumPy, SciPy, Matplotlib, pandas and numba, for a few tenths of a second of work. Every rule
script therefore begins with::

    from squeal_delay.pipeline.warm import hand_over

    hand_over()

:func:`hand_over` passes the job to a *warm worker*: a server process of the same interpreter, environment and
library that has already imported them. The worker forks a child for the job; the child runs the job's script
(the file Snakemake wrote, with its preamble) from the top, where :func:`hand_over` now returns at once, with the
job's working directory, standard input, output and error, and reports the exit status, which the job's own
process then exits with. Signals sent to the job's process (Ctrl-C, Snakemake stopping a job) go on to the child.

A worker serves one user, one interpreter, one set of environment variables and resource limits, and one version
of the library (its files' sizes and times); anything else starts a worker of its own. (Snakemake sets the
thread counts of BLAS and OpenMP to a job's ``threads``, so jobs of more threads share a worker of their own.)
It stops after :data:`IDLE_S` seconds without a job. Where a worker cannot be used, the job simply runs in its own
process, as without this module:

- ``SQUEAL_DELAY_WARM=0`` in the environment;
- not Linux (the workers listen on Linux's abstract socket names);
- inside a cluster job (SLURM, PBS, LSF), where every job has its own node and a fresh process anyway;
- a worker that does not answer within :data:`START_TIMEOUT_S` seconds (it could not start, for example under a
  tight memory limit).

The child is a fork of a process that has only imported modules (and compiled one trivial numba function, to set
up the compiler), so a job's outputs are the same, byte for byte, as from a fresh process: a test of the workflow
builds tables, figures and a notebook both ways and compares every file, and the SLURM tests (whose jobs run in
processes of their own) compare the map and the campaign's events with a local build's. A worker makes its
imports once it has served two jobs, so that a build of one or two jobs pays for none it does not use; a job
that comes while its worker is still importing starts at once with what is imported so far.
"""

from __future__ import annotations

import hashlib
import json
import os
import signal
import socket
import struct
import sys
import time

__all__ = ["hand_over", "IDLE_S", "PRELOAD_AFTER", "START_TIMEOUT_S"]

#: Seconds a warm worker waits for a job before it stops.
IDLE_S = 20.0
#: Jobs a warm worker serves before it makes its imports (:data:`PRELOAD`).
PRELOAD_AFTER = 2
#: Seconds a job waits for a warm worker to start before it runs in its own process.
START_TIMEOUT_S = 20.0
#: The environment variable that turns warm workers off (``0``).
SWITCH = "SQUEAL_DELAY_WARM"
#: The environment variables that mark a cluster job.
CLUSTER_JOB = ("SLURM_JOB_ID", "PBS_JOBID", "LSB_JOBID")
#: What a warm worker imports before its first job, besides every module of the library: what the rule scripts
#: and the library import, lazily, in more than a few jobs.
PRELOAD = (
    "numpy",
    "scipy.linalg",
    "scipy.integrate",
    "scipy.interpolate",
    "scipy.optimize",
    "scipy.signal",
    "scipy.special",
    "pandas",
    "pyarrow.parquet",
    "jsonschema",
    "numba",
    "matplotlib.pyplot",
    "matplotlib.backends.backend_agg",
    "matplotlib.backends.backend_svg",
    "PIL.PngImagePlugin",
    "papermill",
    "nbclient",
    "jupyter_client.manager",
    "ipykernel.kernelapp",
    "matplotlib_inline.backend_inline",
    "snakemake.script",
)
#: Environment variables left out of a worker's name (the job's child still gets them): pytest's, which names the
#: test running, and Jupyter's, which names a kernel's parent (:mod:`squeal_delay.pipeline.kernel`).
_NOT_IN_NAME = ("PYTEST_CURRENT_TEST", "JPY_PARENT_PID")
#: The resource limits a worker shares with its jobs (part of its name).
_LIMITS = ("RLIMIT_AS", "RLIMIT_DATA", "RLIMIT_CPU", "RLIMIT_FSIZE", "RLIMIT_NOFILE", "RLIMIT_STACK")

#: The signals a job's process passes on to its child (unless it ignores them, and then the child does too).
_PASSED_ON = (signal.SIGINT, signal.SIGTERM, signal.SIGHUP, signal.SIGQUIT)

_in_worker = False  # True in a warm worker's child, where hand_over returns


def hand_over() -> None:
    """Run the calling rule script in a warm worker and exit with its status; return where the script runs here.

    In a warm worker's child this returns at once and the script goes on. Elsewhere it hands the job's script
    (``sys.argv[0]``, the file Snakemake wrote) to a warm worker, waits for it and exits the process with the
    job's exit status; where no worker can be used, it returns and the script runs in this process.
    """
    if _in_worker or not _usable():
        return
    try:
        script, cwd = os.path.abspath(sys.argv[0]), os.getcwd()
    except OSError:  # a working directory removed under the job: it runs here, as it would without workers
        return
    if not os.path.isfile(script):
        return
    conn = _connect(_address())
    if conn is None:
        return
    status = _run_remote(conn, script, cwd)
    if status is None:  # the worker went away before the job began: run it here
        return
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(status)


def _usable() -> bool:
    return (
        os.environ.get(SWITCH, "1") != "0"
        and sys.platform.startswith("linux")
        and not any(v in os.environ for v in CLUSTER_JOB)
    )


def _library_root() -> str:
    """The folder of the ``squeal_delay`` package this process imports."""
    return os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def _library_signature() -> list:
    """The library's files as (path, size, mtime): a worker started before an edit does not serve after it."""
    root = _library_root()
    found = []
    for folder, dirs, files in os.walk(root):
        dirs[:] = sorted(d for d in dirs if d != "__pycache__")
        for name in sorted(files):
            if name.endswith(".py"):
                st = os.stat(os.path.join(folder, name))
                found.append([os.path.relpath(os.path.join(folder, name), root), st.st_size, st.st_mtime_ns])
    return found


def _address() -> bytes:
    """The worker's abstract socket name, from everything a job's imports could depend on."""
    import resource

    identity = {
        "uid": os.getuid(),
        "python": sys.executable,  # with the environment (PYTHONPATH), where its imports come from
        "flags": _interpreter_flags(),
        "root": _library_root(),
        "environment": sorted((k, v) for k, v in os.environ.items() if k not in _NOT_IN_NAME),
        "limits": [resource.getrlimit(getattr(resource, n)) for n in _LIMITS],
        "umask": _umask(),
        "library": _library_signature(),
    }
    digest = hashlib.sha256(json.dumps(identity, sort_keys=True).encode()).hexdigest()[:32]
    return b"\0squeal-delay-warm-" + digest.encode()


def _interpreter_flags() -> list[str]:
    """The command-line options of this interpreter (``-X dev``, ``-W error``, ``-O``, ...), for its worker's."""
    import subprocess

    return subprocess._args_from_interpreter_flags()  # what multiprocessing starts its processes with


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def _connect(address: bytes):
    """A connection to the worker at ``address``, starting one if none answers; None if none answers in time."""
    conn = _try_connect(address)
    if conn is not None:
        return conn
    import subprocess

    try:
        worker = subprocess.Popen(
            [
                sys.executable,
                *_interpreter_flags(),
                "-m",
                "squeal_delay.pipeline.warm",
                address[1:].decode(),
                _library_root(),
            ],
            stdin=subprocess.DEVNULL,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
            start_new_session=True,
            cwd="/",
        )
    except OSError:
        return None
    deadline = time.monotonic() + START_TIMEOUT_S
    while time.monotonic() < deadline:
        time.sleep(0.02)
        conn = _try_connect(address)
        if conn is not None:
            return conn
        # status 0: another job's worker of the same name was first, and will answer; else it failed to start
        if worker.poll() not in (None, 0):
            return None
    return None


def _try_connect(address: bytes):
    conn = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
    try:
        conn.connect(address)
    except OSError:
        conn.close()
        return None
    return conn


def _run_remote(conn, script: str, cwd: str) -> int | None:
    """Send the job, pass on signals to its child, and return its exit status (None if it never started)."""
    ignored = [int(sig) for sig in _PASSED_ON if signal.getsignal(sig) is signal.SIG_IGN]
    request = {"script": script, "cwd": cwd, "argv": sys.argv, "path": sys.path, "ignored": ignored}
    request = json.dumps({**request, "environment": dict(os.environ)}).encode()
    try:
        socket.send_fds(conn, [struct.pack("!I", len(request)) + request], [0, 1, 2])
        pid = _read_int(conn)
    except OSError:
        pid = None
    if pid is None:
        conn.close()
        return None

    forwarded = []

    def forward(signum, _frame):
        forwarded.append(signum)
        try:
            os.kill(pid, signum)
        except ProcessLookupError:
            pass

    for sig in _PASSED_ON:
        if int(sig) not in ignored:  # as a fresh process would, the child ignores what this one ignores
            signal.signal(sig, forward)
    status = _read_int(conn)
    if status is None and forwarded:  # the child ended on a signal sent to this process: end on it too
        signal.signal(forwarded[-1], signal.SIG_DFL)
        os.kill(os.getpid(), forwarded[-1])
    if status is None:
        sys.stderr.write("squeal-delay: the job's warm worker ended without an exit status (killed?)\n")
        return 1
    return status


def _read_int(conn) -> int | None:
    data = b""
    while len(data) < 4:
        chunk = conn.recv(4 - len(data))
        if not chunk:
            return None
        data += chunk
    return struct.unpack("!i", data)[0]


# ---------------------------------------------------------------------------------------------------- the worker


def serve(address: bytes, root: str) -> int:
    """Listen at ``address``, fork a child for each job, and stop after :data:`IDLE_S` idle seconds.

    The worker starts bare and makes its imports once it has served :data:`PRELOAD_AFTER` jobs (a build of one
    or two jobs costs no imports that no job uses); jobs are served all the while, one that comes during the
    imports getting a child with what is imported so far. Returns the worker's exit status: 0 if another worker
    of the same name was first, 1 if this one imports the library from elsewhere than ``root``.
    """
    server = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
    try:
        server.bind(address)
    except OSError:  # another worker of the same name was quicker
        return 0
    if _library_root() != root:  # the jobs would import another copy of the library
        return 1
    server.listen(64)
    signal.signal(signal.SIGCHLD, signal.SIG_IGN)  # children are reaped by the system
    served, steps = 0, None
    while True:
        if steps is None and served >= PRELOAD_AFTER:
            steps = _preload()
        step = next(steps, None) if steps is not None else None
        if step is not None:  # an import, then whatever jobs have come meanwhile
            step()
            server.setblocking(False)
            served += _serve(server)
            continue
        server.settimeout(IDLE_S)
        try:
            served += _serve(server)  # the next job
        except TimeoutError:
            return 0


def _serve(server) -> int:
    """Fork a child for each job waiting, or (a socket with a timeout) for the next job; how many were served."""
    served = 0
    while True:
        try:
            conn, _ = server.accept()
        except BlockingIOError:
            return served
        conn.setblocking(True)
        creds = conn.getsockopt(socket.SOL_SOCKET, socket.SO_PEERCRED, struct.calcsize("3i"))
        if struct.unpack("3i", creds)[1] != os.getuid():
            conn.close()
            continue
        sys.stdout.flush()
        sys.stderr.flush()
        if os.fork() == 0:
            server.close()
            _child(conn)  # never returns
        conn.close()
        served += 1
        if server.gettimeout():  # waiting for one job: it has come
            return served


def _preload():
    """The steps of the worker's imports: :data:`PRELOAD`, every module of the library, and numba's compiler set
    up (which every compiled kernel needs)."""
    import importlib
    import pkgutil

    def load(name):
        def step():
            try:
                importlib.import_module(name)
            except Exception:  # a module the job may not need: it imports it itself, and meets any error there
                pass

        return step

    yield from (load(name) for name in PRELOAD)
    import squeal_delay

    for m in pkgutil.walk_packages(squeal_delay.__path__, "squeal_delay."):
        if m.name.rsplit(".", 1)[-1] not in ("__main__", "warm"):
            yield load(m.name)

    def compiler():
        try:
            import numba

            numba.njit(lambda x: x + 1)(1)
        except Exception:
            pass

    yield compiler


def _child(conn) -> None:
    """Set up the job's process state, tell the job the child's pid, run the script and report its status. A child
    that fails before it has told its pid ends without a word, and the job runs in its own process."""
    global _in_worker
    status, started = 1, False
    try:
        signal.signal(signal.SIGCHLD, signal.SIG_DFL)
        conn.settimeout(None)
        header, fds, _flags, _addr = socket.recv_fds(conn, 4, 3)
        (size,) = struct.unpack("!I", header)
        body = b""
        while len(body) < size:
            body += conn.recv(size - len(body))
        request = json.loads(body)
        for target, fd in enumerate(fds):
            os.dup2(fd, target)
            os.close(fd)
        _fresh_stdio()
        os.chdir(request["cwd"])
        sys.path[:] = request["path"]
        for sig in _PASSED_ON:
            default = signal.default_int_handler if sig == signal.SIGINT else signal.SIG_DFL
            signal.signal(sig, signal.SIG_IGN if int(sig) in request["ignored"] else default)
        os.environ.clear()
        os.environ.update(request["environment"])
        sys.argv = list(request["argv"])
        conn.sendall(struct.pack("!i", os.getpid()))
        started = True
        _watch(conn)
        _in_worker = True
        status = _run_script(request["script"])
    except BaseException:
        if started:
            import traceback

            traceback.print_exc()
    finally:
        try:
            sys.stdout.flush()
            sys.stderr.flush()
            if started:
                conn.sendall(struct.pack("!i", status))
        except BaseException:
            pass
        os._exit(status)


def _fresh_stdio() -> None:
    """Standard streams on the job's descriptors, buffered as a fresh interpreter would buffer them."""
    import io

    encoding = sys.stdout.encoding if sys.stdout else "utf-8"
    sys.stdin = io.TextIOWrapper(open(0, "rb", closefd=False), encoding=encoding)
    out = os.isatty(1) or os.environ.get("PYTHONUNBUFFERED")
    sys.stdout = io.TextIOWrapper(open(1, "wb", closefd=False), encoding=encoding, line_buffering=bool(out))
    sys.stderr = io.TextIOWrapper(
        open(2, "wb", closefd=False),
        encoding=encoding,
        errors="backslashreplace",
        line_buffering=True,
    )
    sys.__stdin__, sys.__stdout__, sys.__stderr__ = sys.stdin, sys.stdout, sys.stderr


def _watch(conn) -> None:
    """End the child if the job's process goes away (the connection closes) before the job is done."""
    import threading

    def wait():
        try:
            while conn.recv(1):
                pass
        except OSError:
            pass
        os._exit(1)

    threading.Thread(target=wait, daemon=True).start()


def _run_script(script: str) -> int:
    """Run ``script`` as ``__main__``; its exit status as a fresh interpreter would give it."""
    import atexit
    import runpy

    try:
        runpy.run_path(script, run_name="__main__")
        status = 0
    except SystemExit as end:
        code = end.code
        if code is None:
            status = 0
        elif isinstance(code, int):
            status = code
        else:
            print(code, file=sys.stderr)
            status = 1
    except KeyboardInterrupt:
        import traceback

        traceback.print_exc()
        status = 130
    except BaseException:
        import traceback

        traceback.print_exc()
        status = 1
    import threading

    threading._shutdown()  # as the interpreter ends: wait for the job's threads, then its exit functions
    atexit._run_exitfuncs()
    return status & 0xFF


def _main(argv) -> None:
    sys.exit(serve(b"\0" + argv[1].encode(), argv[2]))


if __name__ == "__main__":  # run as this module, not as __main__, so that its jobs see _in_worker
    from squeal_delay.pipeline import warm

    warm._main(sys.argv)
