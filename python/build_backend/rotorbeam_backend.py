"""The PEP 517 build backend of `pip install .` (pyproject.toml): CMake builds the extension and
the command-line tool, and this module writes the wheel itself. It needs nothing beyond the
standard library and the C++ build's own dependencies (scripts/install-dependencies.sh), so
pip installs rotorbeam with no package index.

    pip install .        rotorbeam/ with rotorbeam/_rotorbeam*.so, the tool as rotorbeam/_bin/rotorbeam
                         and the console script `rotorbeam` (rotorbeam._launcher) that runs it
    pip install -e .     the build tree's package (build/pip/python, the .py files linked to
                         python/rotorbeam) on sys.path: Python edits need no reinstall, C++ edits
                         a `cmake --build build/pip` (or the same pip command again)

The CMake build: Release, no tests and no benchmarks, Python = the interpreter running this
backend (that of the target environment), ccache as compiler launcher when it is on PATH, in
$ROTORBEAM_PIP_BUILD_DIR (default build/pip of the source tree; a relative path is taken from
the source tree). It is kept between installs, so a second `pip install .` rebuilds only what
changed. $CMAKE_BUILD_PARALLEL_LEVEL sets the build's jobs (default: every core).
"""

import base64
import csv
import hashlib
import io
import os
import re
import shutil
import subprocess
import sys
import sysconfig
import tarfile
import time
import zipfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
PACKAGE = ROOT / "python" / "rotorbeam"
NAME = "rotorbeam"
SUMMARY = "A flexible rotor blade on a spinning, climbing hub: simulation, SDRE control, analyses"
ENTRY_POINTS = "[console_scripts]\nrotorbeam = rotorbeam._launcher:main\n"
PACKAGE_FILES = ("*.py", "*.pyi", "py.typed")


def _version():
    """The CMake project's version (CMakeLists.txt: project(rotorbeam VERSION x.y.z ...))."""
    match = re.search(r"project\(\s*rotorbeam\s+VERSION\s+([0-9][0-9.]*)", (ROOT / "CMakeLists.txt").read_text())
    if not match:
        raise RuntimeError("rotorbeam_backend: no `project(rotorbeam VERSION ...)` in CMakeLists.txt")
    return match.group(1)


def _metadata():
    readme = ROOT / "README.md"
    description = readme.read_text(encoding="utf-8") if readme.is_file() else ""
    return (f"Metadata-Version: 2.1\nName: {NAME}\nVersion: {_version()}\nSummary: {SUMMARY}\n"
            "Requires-Python: >=3.9\nRequires-Dist: numpy\nRequires-Dist: matplotlib\n"
            "Provides-Extra: sweep\nRequires-Dist: distributed; extra == \"sweep\"\n"
            f"Description-Content-Type: text/markdown\n\n{description}")


def _tag():
    """cp311-cp311-linux_x86_64: the extension is built for this interpreter and platform."""
    interpreter = f"{sys.implementation.name[:2]}{sys.version_info.major}{sys.version_info.minor}"
    platform = sysconfig.get_platform().replace("-", "_").replace(".", "_")
    return f"{interpreter}-{interpreter}-{platform}"


def _dist_info():
    return f"{NAME}-{_version()}.dist-info"


def _dist_info_files():
    wheel = f"Wheel-Version: 1.0\nGenerator: rotorbeam_backend\nRoot-Is-Purelib: false\nTag: {_tag()}\n"
    return {"METADATA": _metadata(), "WHEEL": wheel, "entry_points.txt": ENTRY_POINTS, "top_level.txt": NAME + "\n"}


# --- The CMake build ------------------------------------------------------------------------


def _build_dir():
    configured = os.environ.get("ROTORBEAM_PIP_BUILD_DIR")
    return (ROOT / configured).resolve() if configured else ROOT / "build" / "pip"


def _run(command):
    print("rotorbeam_backend:", " ".join(map(str, command)), file=sys.stderr, flush=True)
    # The build's output goes to stderr: pip shows it with -v, and on failure.
    subprocess.run([str(c) for c in command], check=True, stdout=sys.stderr, stderr=sys.stderr)


def _cmake_build():
    """Configures and builds the extension and the tool; returns the build directory."""
    cmake = shutil.which("cmake")
    if cmake is None:
        raise RuntimeError("rotorbeam_backend: cmake is not on PATH (scripts/install-dependencies.sh)")
    build = _build_dir()
    configure = [cmake, "-S", ROOT, "-B", build, "-DCMAKE_BUILD_TYPE=Release", "-DROTORBEAM_BUILD_TESTS=OFF",
                 "-DROTORBEAM_BUILD_BENCHMARKS=OFF", "-DROTORBEAM_BUILD_PYTHON=ON",
                 f"-DPython_EXECUTABLE={sys.executable}"]
    if shutil.which("ccache"):
        configure.append("-DCMAKE_CXX_COMPILER_LAUNCHER=ccache")
    _run(configure)
    jobs = os.environ.get("CMAKE_BUILD_PARALLEL_LEVEL") or str(os.cpu_count() or 1)
    # The default target: with tests and benchmarks off it is the libraries, the tool and the
    # extension (one make run, so both final targets compile in parallel).
    _run([cmake, "--build", build, "--parallel", jobs])
    return build


def _extension(build):
    suffix = sysconfig.get_config_var("EXT_SUFFIX") or ".so"
    path = build / "python" / "rotorbeam" / f"_rotorbeam{suffix}"
    if not path.is_file():
        raise RuntimeError(f"rotorbeam_backend: the build made no {path}")
    return path


# --- The wheel --------------------------------------------------------------------------------


class _Wheel:
    """A wheel being written: every file is recorded with its hash and size for RECORD."""

    def __init__(self, path):
        self.zip = zipfile.ZipFile(path, "w", compression=zipfile.ZIP_DEFLATED)
        self.records = []

    def add(self, name, data, executable=False):
        if isinstance(data, str):
            data = data.encode("utf-8")
        info = zipfile.ZipInfo(name, date_time=time.localtime(time.time())[:6])
        info.external_attr = (0o100755 if executable else 0o100644) << 16
        info.compress_type = zipfile.ZIP_DEFLATED
        self.zip.writestr(info, data)
        digest = base64.urlsafe_b64encode(hashlib.sha256(data).digest()).rstrip(b"=").decode("ascii")
        self.records.append((name, f"sha256={digest}", str(len(data))))

    def close(self, dist_info):
        record = f"{dist_info}/RECORD"
        text = io.StringIO()
        writer = csv.writer(text, lineterminator="\n")
        writer.writerows(self.records + [(record, "", "")])
        self.zip.writestr(zipfile.ZipInfo(record, date_time=time.localtime(time.time())[:6]), text.getvalue())
        self.zip.close()


def _package_sources():
    for pattern in PACKAGE_FILES:
        for path in sorted(PACKAGE.rglob(pattern)):
            if "__pycache__" not in path.parts:
                yield path


def _write_wheel(wheel_directory, contents):
    """Writes the wheel with `contents(wheel)` adding the package files; returns its file name."""
    name = f"{NAME}-{_version()}-{_tag()}.whl"
    wheel = _Wheel(Path(wheel_directory) / name)
    contents(wheel)
    for file_name, text in _dist_info_files().items():
        wheel.add(f"{_dist_info()}/{file_name}", text)
    wheel.close(_dist_info())
    return name


def build_wheel(wheel_directory, config_settings=None, metadata_directory=None):
    build = _cmake_build()

    def contents(wheel):
        for path in _package_sources():
            wheel.add(f"rotorbeam/{path.relative_to(PACKAGE).as_posix()}", path.read_bytes())
        extension = _extension(build)
        wheel.add(f"rotorbeam/{extension.name}", extension.read_bytes(), executable=True)
        wheel.add("rotorbeam/_bin/rotorbeam", (build / "rotorbeam").read_bytes(), executable=True)

    return _write_wheel(wheel_directory, contents)


def build_editable(wheel_directory, config_settings=None, metadata_directory=None):
    build = _cmake_build()
    _extension(build)
    # The build tree's package has the extension and links to the sources; the launcher finds
    # the tool at rotorbeam/_bin/rotorbeam there too.
    tool_link = build / "python" / "rotorbeam" / "_bin" / "rotorbeam"
    tool_link.parent.mkdir(exist_ok=True)
    if tool_link.is_symlink() or tool_link.exists():
        tool_link.unlink()
    tool_link.symlink_to(build / "rotorbeam")

    def contents(wheel):
        wheel.add("rotorbeam_editable.pth", f"{build / 'python'}\n")

    return _write_wheel(wheel_directory, contents)


def _prepare_metadata(metadata_directory):
    folder = Path(metadata_directory) / _dist_info()
    folder.mkdir(parents=True, exist_ok=True)
    for file_name, text in _dist_info_files().items():
        (folder / file_name).write_text(text, encoding="utf-8")
    return folder.name


def prepare_metadata_for_build_wheel(metadata_directory, config_settings=None):
    return _prepare_metadata(metadata_directory)


def prepare_metadata_for_build_editable(metadata_directory, config_settings=None):
    return _prepare_metadata(metadata_directory)


def get_requires_for_build_wheel(config_settings=None):
    return []  # cmake, a C++ compiler and the libraries: Debian packages, not Python ones


def get_requires_for_build_editable(config_settings=None):
    return []


def get_requires_for_build_sdist(config_settings=None):
    return []


# --- The source distribution -------------------------------------------------------------------


def _source_files():
    """The files git tracks (a checkout), else every file but build/ and .git/ (an sdist)."""
    if (ROOT / ".git").exists() and shutil.which("git"):
        listed = subprocess.run(["git", "-C", str(ROOT), "ls-files", "-z"], check=True, capture_output=True).stdout
        return [ROOT / name for name in listed.decode().split("\0") if name and (ROOT / name).is_file()]
    skipped = {"build", ".git", "__pycache__"}
    return [p for p in sorted(ROOT.rglob("*"))
            if p.is_file() and not skipped.intersection(p.relative_to(ROOT).parts)]


def build_sdist(sdist_directory, config_settings=None):
    base = f"{NAME}-{_version()}"
    name = f"{base}.tar.gz"
    with tarfile.open(Path(sdist_directory) / name, "w:gz", format=tarfile.PAX_FORMAT) as archive:
        for path in _source_files():
            archive.add(path, arcname=f"{base}/{path.relative_to(ROOT).as_posix()}", recursive=False)
        info = tarfile.TarInfo(f"{base}/PKG-INFO")
        data = _metadata().encode("utf-8")
        info.size, info.mtime, info.mode = len(data), int(time.time()), 0o644
        archive.addfile(info, io.BytesIO(data))
    return name
