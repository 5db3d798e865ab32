"""Where a submission runs: a temporary copy of its folder, a kernel in a sandbox.

Each submission's kernel starts under

- **bubblewrap** (``bwrap``, Debian's ``bubblewrap``) when the machine has it and it can
  create namespaces: a new mount namespace that shows the submission's copy and the
  grader's exchange folder (writable), the Python installation with the course package and
  its quizzes, and ``/usr`` (read-only), and a fresh ``/proc``, ``/dev`` and ``/tmp``; no
  network (a new network namespace); its own process, IPC and host-name namespaces; killed
  with the grader. A grader running as root gives each kernel an unprivileged user id of
  its own (:func:`kernel_uid`), so that kernels graded at once do not share a process limit.
- **resource limits** everywhere (``prlimit`` from util-linux): address space, CPU time,
  processes and file size, so that a submission that allocates, loops or forks without
  bound fails its own run and the rest of the class is graded. (The process limit counts
  every process and thread of the kernel's user, and Linux does not apply it to root: a
  root grader without bubblewrap has no process limit.)

Without bubblewrap the limits still apply but the kernel sees the instructor's files and
network; :attr:`Sandbox.isolation` and :meth:`Sandbox.describe` say which one ran. The kernel
talks to the grader over Unix sockets (Jupyter's IPC transport), which cross the network
namespace and never open a TCP port.
"""

from __future__ import annotations

import functools
import os
import shutil
import site
import subprocess
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path

from jupyter_client.manager import AsyncKernelManager

from .._validation import check_choice, check_int

# A root grader runs the kernel as user KERNEL_UID_BASE + its pid: far above the ids of
# accounts and of the subordinate ranges (/etc/subuid) that rootless containers use.
KERNEL_UID_BASE = 1_500_000_000
ISOLATIONS = ("auto", "bubblewrap", "rlimits")
# What a copy of a submission's folder leaves out: other notebooks (a class's submissions
# may share a folder) and tool folders.
SKIPPED = (".git", ".venv", "__pycache__", ".ipynb_checkpoints")
MAX_COPY_BYTES = 256 * 2**20


@dataclass(frozen=True)
class Limits:
    """Resource limits of one submission's kernel (rlimits; the kernel and its children).

    Attributes
    ----------
    memory_mb : int
        Address space (``RLIMIT_AS``), in MiB: an allocation past it raises ``MemoryError``.
    cpu_seconds : int
        CPU time (``RLIMIT_CPU``): a kernel past it is killed.
    processes : int
        Processes and threads of the kernel (``RLIMIT_NPROC``, which counts all of its
        user's; the user's others are added when the kernel shares the grader's user); not
        enforced for a kernel that runs as root (a root grader without bubblewrap).
    file_mb : int
        Largest file the kernel may write (``RLIMIT_FSIZE``), in MiB.
    """

    memory_mb: int = 6144
    cpu_seconds: int = 3600
    processes: int = 256
    file_mb: int = 256

    def __post_init__(self) -> None:
        for name in ("memory_mb", "cpu_seconds", "processes", "file_mb"):
            check_int(getattr(self, name), name, minimum=1)

    def prlimit(self, processes: int) -> list[str]:
        """The ``prlimit`` command prefix that applies the limits."""
        return [
            shutil.which("prlimit") or "prlimit",
            f"--as={self.memory_mb * 2**20}",
            f"--cpu={self.cpu_seconds}",
            f"--nproc={processes}",
            f"--fsize={self.file_mb * 2**20}",
            "--",
        ]

    def describe(self) -> str:
        return (
            f"address space {self.memory_mb} MiB, CPU {self.cpu_seconds} s, "
            f"{self.processes} processes, files {self.file_mb} MiB"
        )


@functools.cache
def bubblewrap_works() -> bool:
    """Whether ``bwrap`` is installed and can create the namespaces the sandbox uses (it
    cannot in some containers)."""
    bwrap = shutil.which("bwrap")
    if bwrap is None:
        return False
    probe = [bwrap, "--ro-bind", "/", "/", "--unshare-net", "--unshare-pid", "--", "true"]
    try:
        return subprocess.run(probe, capture_output=True, timeout=30).returncode == 0
    except (OSError, subprocess.SubprocessError):
        return False


class Sandbox:
    """How every submission's kernel is started (see the module's docstring).

    Parameters
    ----------
    isolation : {"auto", "bubblewrap", "rlimits"}
        "auto" uses bubblewrap when it works here (:func:`bubblewrap_works`), else rlimits
        alone; "bubblewrap" insists on it.
    limits : Limits, optional
        The resource limits.

    Raises
    ------
    RuntimeError
        If bubblewrap is asked for and cannot run here, or ``prlimit`` is missing.
    """

    def __init__(self, isolation: str = "auto", limits: Limits | None = None) -> None:
        check_choice(isolation, "isolation", ISOLATIONS)
        if shutil.which("prlimit") is None:
            raise RuntimeError("the grader needs prlimit (util-linux) to limit each submission")
        if isolation == "bubblewrap" and not bubblewrap_works():
            raise RuntimeError(
                "isolation='bubblewrap': bwrap is not installed or cannot create namespaces "
                "here (Debian/Ubuntu: apt install bubblewrap)"
            )
        use_bwrap = isolation == "bubblewrap" or (isolation == "auto" and bubblewrap_works())
        self.isolation = "bubblewrap" if use_bwrap else "rlimits"
        self.limits = limits or Limits()
        self.as_root = os.geteuid() == 0

    def describe(self) -> str:
        """One line for the grader's report: what isolates a submission."""
        if self.isolation == "bubblewrap":
            who = "an unprivileged user of its own, " if self.as_root else ""
            how = (
                f"bubblewrap ({who}no network, only the submission's folder, the Python "
                "installation and the course package visible)"
            )
        else:
            how = "resource limits only (no bubblewrap: your files and the network are open"
            how += ", and the submissions run as root)" if self.as_root else ")"
        return f"{how}; limits: {self.limits.describe()}"

    def prepare(self, notebook: Path) -> Path:
        """A fresh temporary folder holding a copy of ``notebook``'s folder (without other
        notebooks), writable by the kernel's user; the caller removes it."""
        root = Path(tempfile.mkdtemp(prefix="ilcourse-grade-"))
        work = root / "submission"
        try:
            _copy_folder(notebook.parent, work, keep=notebook.name)
        except BaseException:
            shutil.rmtree(root, ignore_errors=True)
            raise
        (root / "run").mkdir()
        if self.isolation == "bubblewrap" and self.as_root:
            for path in [root / "run", *work.rglob("*"), work]:
                os.chown(path, kernel_uid(), kernel_uid(), follow_symlinks=False)
        return root

    def kernel_manager(self, root: Path) -> AsyncKernelManager:
        """A kernel manager that starts the kernel in this sandbox, with its connection file
        and IPC sockets in ``root/run``."""
        km = SandboxKernelManager(kernel_name="python3", transport="ipc")
        km.ip = str(root / "run" / "kernel")
        km.connection_file = str(root / "run" / "kernel.json")
        km.sandbox, km.root = self, root
        # Interrupt a cell by a message on the control channel (ipykernel then signals its
        # own process group inside the sandbox): a SIGINT from outside would reach bwrap.
        km.kernel_spec.interrupt_mode = "message"
        return km

    def environment(self, root: Path) -> dict[str, str]:
        """The kernel's whole environment (nothing of the instructor's leaks in)."""
        work = str(root / "submission")
        return {
            "HOME": work,
            "PATH": f"{Path(sys.executable).parent}:/usr/bin:/bin",
            "LANG": "C.UTF-8",
            "USER": "learner",  # (a root grader's kernel user has no account to look up)
            "LOGNAME": "learner",
            "MPLCONFIGDIR": f"{work}/.config/matplotlib",
            "IPYTHONDIR": f"{work}/.ipython",
            "JUPYTER_RUNTIME_DIR": str(root / "run"),
            "PYDEVD_DISABLE_FILE_VALIDATION": "1",
            "OMP_NUM_THREADS": "1",
        }

    def command_prefix(self, root: Path) -> list[str]:
        """What runs before the kernel's own command: bubblewrap (if used) and prlimit."""
        # RLIMIT_NPROC counts every process and thread of the kernel's user: when that is the
        # instructor's own user, allow for the ones already running.
        shared_user = self.limits.processes + _threads_of_user()
        if self.isolation != "bubblewrap":
            return self.limits.prlimit(shared_user)
        if not self.as_root:
            return [*_bwrap_mounts(root), "--", *self.limits.prlimit(shared_user)]
        uid = kernel_uid()
        user = ["--cap-add", "CAP_SETUID", "--cap-add", "CAP_SETGID", "--"]
        user += ["setpriv", f"--reuid={uid}", f"--regid={uid}", "--clear-groups"]
        return [*_bwrap_mounts(root), *user, *self.limits.prlimit(self.limits.processes)]


class SandboxKernelManager(AsyncKernelManager):
    """A kernel manager whose kernel command starts inside its :class:`Sandbox`."""

    sandbox: Sandbox
    root: Path

    def format_kernel_cmd(self, extra_arguments: list[str] | None = None) -> list[str]:
        cmd = super().format_kernel_cmd(extra_arguments)
        if self.sandbox.isolation == "bubblewrap" and self.sandbox.as_root:
            os.chown(self.connection_file, kernel_uid(), kernel_uid())  # for the kernel to read
        return [*self.sandbox.command_prefix(self.root), *cmd]


def kernel_uid() -> int:
    """The user (and group) id a root grader gives the kernels it starts: one no other
    grading process uses at the same time (:data:`KERNEL_UID_BASE` plus this process's id),
    with no account and no files of its own outside the sandbox."""
    return KERNEL_UID_BASE + os.getpid()


def _bwrap_mounts(root: Path) -> list[str]:
    """bubblewrap's arguments: namespaces, and the few folders the kernel sees."""
    args = [
        shutil.which("bwrap") or "bwrap",
        "--die-with-parent",  # (so the kernel must not watch for its parent: a new PID
        "--unsetenv", "JPY_PARENT_PID",  # namespace gives it another one)
        # No --new-session: jupyter_client already starts the kernel in a session of its own,
        # with no terminal.
        "--unshare-net",
        "--unshare-pid",
        "--unshare-ipc",
        "--unshare-uts",
        "--unshare-cgroup-try",
        "--ro-bind", "/usr", "/usr",
        "--proc", "/proc",
        "--dev", "/dev",
        "--tmpfs", "/tmp",
    ]  # fmt: skip
    for name in ("bin", "lib", "lib64", "sbin"):  # merged-/usr links, or the real folders
        path = Path("/") / name
        if path.is_symlink():
            args += ["--symlink", os.readlink(path), str(path)]
        elif path.is_dir():
            args += ["--ro-bind", str(path), str(path)]
    readable = _python_folders()
    writable = [root / "submission", root / "run"]
    for folder in _parents([*readable, *writable]):  # parents readable by the kernel's user
        args += ["--perms", "0755", "--dir", str(folder)]
    for folder in readable:
        args += ["--ro-bind", str(folder), str(folder)]
    for folder in writable:
        args += ["--bind", str(folder), str(folder)]
    return [*args, "--chdir", str(root / "submission")]


def _python_folders() -> list[Path]:
    """The Python installation the kernel needs: the interpreter's prefixes, the
    site-packages folders, and the course package with its quizzes (an editable install
    lives outside site-packages)."""
    import ilcourse
    from ilcourse.quiz import QUIZ_DIR

    package = Path(ilcourse.__file__).resolve().parent
    candidates = [
        Path(sys.prefix),
        Path(sys.base_prefix),
        *map(Path, site.getsitepackages()),
        package,
        QUIZ_DIR,
    ]
    folders: list[Path] = []
    for path in (p.resolve() for p in candidates if p.is_dir()):
        if not any(path == f or f in path.parents for f in folders) and not str(path).startswith(
            "/usr/"
        ):
            folders = [f for f in folders if path not in f.parents] + [path]
    return folders


def _parents(folders: list[Path]) -> list[Path]:
    """Every ancestor of ``folders`` below ``/`` (outside ``/usr`` and ``/tmp``), parents
    first, once each."""
    out: list[Path] = []
    for folder in folders:
        for parent in reversed(folder.parents[:-1]):
            if parent not in out and parent not in (Path("/usr"), Path("/tmp")):
                out.append(parent)
    return out


def _copy_folder(source: Path, target: Path, keep: str) -> None:
    """Copy ``source`` to ``target``, leaving out other notebooks and :data:`SKIPPED`.

    Raises
    ------
    ValueError
        If the folder holds more than :data:`MAX_COPY_BYTES` (a submission's folder, not a
        home directory, is what the grader copies).
    """

    def ignore(folder: str, names: list[str]) -> set[str]:
        return {n for n in names if n in SKIPPED or (n.endswith(".ipynb") and n != keep)}

    size = 0
    for folder, names, files in os.walk(source):  # what the copy would hold
        names[:] = sorted(set(names) - ignore(folder, names))
        kept = set(files) - ignore(folder, files)
        size += sum(os.lstat(os.path.join(folder, f)).st_size for f in kept)
    if size > MAX_COPY_BYTES:
        raise ValueError(
            f"the folder {source} holds {size / 2**20:.0f} MiB: put each submission in a "
            "folder of its own"
        )
    shutil.copytree(source, target, ignore=ignore, symlinks=True)


def _threads_of_user() -> int:
    """How many processes and threads the current user runs now (from /proc), which
    ``RLIMIT_NPROC`` counts."""
    uid = os.getuid()
    count = 0
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                if entry.stat().st_uid == uid:
                    count += sum(1 for _ in (entry / "task").iterdir())
            except OSError:
                continue
    return count
