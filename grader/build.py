"""Compiling and linking: the submission against the harness, and the reference.

The harness objects and the reference binary are built once per content (the
sources, the flags and the compiler's version) and cached; a submission costs one
compile and one link.
"""

from __future__ import annotations

import hashlib
import os
import re
import shutil
import subprocess
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path

from .cache import INSTALLED_CACHE, built_once, default_cache_dir  # noqa: F401 (default_cache_dir re-exported)
from .limits import COMPILE_LIMITS
from .shipped import reference_dir, template_dir
from .sandbox import Limits, Mount, Sandbox, run_limited
from .timings import Timings

PACKAGE_DIR = Path(__file__).parent
HARNESS_DIR = PACKAGE_DIR / "harness"
CXX = "g++"
CXXFLAGS = ["-std=c++17", "-O0", "-pipe", "-fno-diagnostics-color", "-fmax-errors=20"]
STUDENT_FLAGS = ["-Dmain=kf_student_main", "-w"]
# The harness's own code, trusted and built once: optimised (GLM at -O0 is a call an
# operator, and the harness measures every frame). The same IEEE arithmetic: x86-64's
# baseline has no FMA to contract into, and nothing here allows reassociation.
HARNESS_FLAGS = ["-O2"]
LINK_LIBS = ["-lOSMesa", "-lGLU", "-lm"]
LINK_FLAGS = ["-fuse-ld=gold"]  # ten times faster than ld.bfd here, and linking is on every grading's path
COMPILE_ENV = {"PATH": "/usr/local/bin:/usr/bin:/bin", "LC_ALL": "C"}  # plain ASCII quotes in diagnostics
TRUSTED_LIMITS = Limits(wall_s=120.0, cpu_s=120, memory_bytes=4 << 30, file_bytes=256 << 20)
PUBLIC_HEADERS = ("keyframe.h", "model_mesh.h")
PRECOMPILED = '#include "keyframe.h"\n#include <GL/glut.h>\n'  # what keyframe.h.gch holds


@dataclass(frozen=True)
class Sources:
    """Where the C++ the grader builds lives; an instructor may point reference elsewhere."""

    template_dir: Path = field(default_factory=template_dir)
    reference_file: Path = field(default_factory=lambda: reference_dir() / "keyframe_sample.cpp")
    mutants_file: Path = field(default_factory=lambda: reference_dir() / "mutants.cpp")
    harness_dir: Path = HARNESS_DIR


@dataclass(frozen=True)
class CompileResult:
    """A compile or link: its success, the compiler's words (paths cleaned), the product."""

    ok: bool
    diagnostics: str
    output: Path | None = None
    missing: tuple[str, ...] = ()  # the assignment's functions the link did not find (ASSIGNMENT_FUNCTIONS)


# The functions of the contract the harness calls, by name: a link that cannot find one of
# them is of a file that is not the assignment's program (or changed its parameters).
ASSIGNMENT_FUNCTIONS = ("InterpolatePositionLinear", "InterpolatePositionHermite", "InterpolatePositionBezier",
                        "InterpolatePositionBSpline", "InterpolateOrientationEuler", "InterpolateOrientationSlerp")
UNDEFINED = re.compile(r"undefined reference to [`'](\w+)\(")


def missing_functions(link_output: str) -> tuple[str, ...]:
    """The assignment's functions a link's words say are undefined, in the contract's order."""
    undefined = set(UNDEFINED.findall(link_output))
    return tuple(name for name in ASSIGNMENT_FUNCTIONS if name in undefined)


def passable_by_all(path: Path) -> bool:
    """Whether any uid can pass through ``path`` and every folder above it."""
    return all(os.stat(p).st_mode & 0o001 for p in [path, *path.parents])


def readable_by_all(path: Path) -> bool:
    """Whether any uid can reach and read ``path`` (every folder above it passable)."""
    return passable_by_all(path) and bool(os.stat(path).st_mode & 0o004)


class BuildError(RuntimeError):
    """The grader's own C++ (harness or reference) did not build: the grader's failure."""


def _digest(*parts: bytes) -> str:
    h = hashlib.sha256()
    for p in parts:
        h.update(len(p).to_bytes(8, "little"))
        h.update(p)
    return h.hexdigest()[:20]


class Toolchain:
    """g++ with the harness's include paths, and the cache of what never changes."""

    def __init__(self, sources: Sources = Sources(), cache_dir: Path | None = None):
        self.sources = sources
        self.cache_dir = cache_dir or default_cache_dir()

    @cached_property
    def compiler_version(self) -> bytes:
        """`g++ --version`, part of every cache key."""
        return subprocess.run([CXX, "--version"], capture_output=True, check=True).stdout

    @property
    def include_flags(self) -> list[str]:
        """The template's headers (keyframe.h) and the harness's."""
        return ["-I", str(self.sources.template_dir), "-I", str(self.sources.harness_dir)]

    def _compile(self, source: Path, output: Path, extra: list[str]) -> CompileResult:
        """Compile the grader's own C++ (trusted: no sandbox)."""
        argv = [CXX, *CXXFLAGS, *extra, *self.include_flags, "-c", str(source), "-o", str(output)]
        return _result(run_limited(argv, output.parent, TRUSTED_LIMITS, COMPILE_ENV), output)

    def link(self, objects: list[Path], output: Path) -> CompileResult:
        """Link the grader's own objects with OSMesa and GLU (the harness's GLUT is in its objects)."""
        argv = [CXX, *LINK_FLAGS, *map(str, objects), *LINK_LIBS, "-o", str(output)]
        return _result(run_limited(argv, output.parent, TRUSTED_LIMITS, COMPILE_ENV), output)

    def _cached(self, kind: str, inputs: list[Path], build, recipe: str = "") -> Path:
        """The directory of a cached build, made by build(tmpdir) on a miss (atomically);
        keyed by the compiler, the flags, the inputs and whatever else the recipe says."""
        key = _digest(self.compiler_version, " ".join(CXXFLAGS + STUDENT_FLAGS + LINK_FLAGS + LINK_LIBS).encode(),
                      recipe.encode(), *(p.name.encode() + p.read_bytes() for p in inputs))
        return built_once(self.cache_dir, f"{kind}-{key}", build)

    def _harness_inputs(self) -> list[Path]:
        t, h = self.sources.template_dir, self.sources.harness_dir
        return [t / "keyframe.h", t / "model_mesh.h", t / "keyframe_framework.cpp",
                h / "harness.h", h / "harness_main.cpp", h / "offscreen_glut.cpp", h / "simulated_clocks.cpp"]

    HARNESS_UNITS = ("harness_main", "offscreen_glut", "simulated_clocks", "keyframe_framework")

    def harness_objects(self) -> list[Path]:
        """The harness's own objects (main, offscreen GLUT, the framework), cached."""
        sources = {"harness_main": self.sources.harness_dir / "harness_main.cpp",
                   "offscreen_glut": self.sources.harness_dir / "offscreen_glut.cpp",
                   "simulated_clocks": self.sources.harness_dir / "simulated_clocks.cpp",
                   "keyframe_framework": self.sources.template_dir / "keyframe_framework.cpp"}

        def build(tmp: Path) -> None:
            for unit in self.HARNESS_UNITS:
                result = self._compile(sources[unit], tmp / f"{unit}.o", HARNESS_FLAGS)
                if not result.ok:
                    raise BuildError(f"the harness does not build ({unit}):\n{result.diagnostics}")

        folder = self._cached("harness", self._harness_inputs(), build, " ".join(HARNESS_FLAGS))
        return [folder / f"{unit}.o" for unit in self.HARNESS_UNITS]

    def reference_binary(self) -> Path:
        """The reference answer with the mutants, linked against the harness, cached."""
        harness = self.harness_objects()
        inputs = self._harness_inputs() + [self.sources.reference_file, self.sources.mutants_file]

        def build(tmp: Path) -> None:
            ref = self._compile(self.sources.reference_file, tmp / "reference.o", STUDENT_FLAGS)
            mut = self._compile(self.sources.mutants_file, tmp / "mutants.o", [])
            for result in (ref, mut):
                if not result.ok:
                    raise BuildError(f"the reference does not build:\n{result.diagnostics}")
            linked = self.link([ref.output, mut.output, *harness], tmp / "reference")
            if not linked.ok:
                raise BuildError(f"the reference does not link:\n{linked.diagnostics}")

        return self._cached("reference", inputs, build, harness[0].parent.name) / "reference"

    def precompiled_header(self) -> Path:
        """A folder with keyframe.h, model_mesh.h and keyframe.h.gch: the provided header, GLM
        and GLUT (which the sample program includes next), precompiled with the submission's
        own flags. Searched first, so that g++ takes the .gch wherever it is valid (keyframe.h
        included first, no macro that changes it) and reads keyframe.h beside it where it is
        not. The one difference: with the .gch, GLUT is declared even in a file that forgot
        to include it."""
        headers = [self.sources.template_dir / name for name in PUBLIC_HEADERS]

        def build(tmp: Path) -> None:
            for header in headers:
                shutil.copy(header, tmp / header.name)
            (tmp / "precompiled.h").write_text(PRECOMPILED)
            argv = [CXX, *CXXFLAGS, *STUDENT_FLAGS, "-x", "c++-header", str(tmp / "precompiled.h"),
                    "-o", str(tmp / "keyframe.h.gch")]
            result = _result(run_limited(argv, tmp, TRUSTED_LIMITS, COMPILE_ENV), tmp / "keyframe.h.gch")
            if not result.ok:
                raise BuildError(f"keyframe.h does not precompile:\n{result.diagnostics}")
            for f in tmp.iterdir():
                f.chmod(0o644)
            tmp.chmod(0o755)  # read by the prisoner uid, through a read-only mount

        return self._cached("pch", headers, build, recipe=PRECOMPILED)

    def build_submission(self, source_text: str, build: Path, sandbox: Sandbox,
                         limits: Limits = COMPILE_LIMITS, timings: Timings | None = None,
                         extra_flags: tuple[str, ...] = ()) -> CompileResult:
        """Compile the submission (its main renamed) and link it against the harness, in the sandbox.

        The sandbox sees only ``build``: the source, copies of the public headers
        (keyframe.h, the Windows shims) and of the harness's objects; and, read-only,
        the precompiled header. ``extra_flags`` go to the compile (tests pass -H).
        """
        include = build / "include"
        shutil.copytree(self.sources.harness_dir / "compat", include / "compat")
        for name in PUBLIC_HEADERS:
            shutil.copy(self.sources.template_dir / name, include / name)
        objects = [Path(shutil.copy(obj, build / obj.name)) for obj in self.harness_objects()]
        source = build / "keyframe_sample.cpp"
        source.write_text(source_text, encoding="utf-8")
        mounts = [Mount(build, writable=True)]
        pch = self.precompiled_header()
        if not sandbox.uses_other_uid or readable_by_all(pch):  # else compile without it: slower, the same
            mounts.append(Mount(pch))
            include_flags = ["-I", str(pch)]
        else:
            include_flags = []
        compile_argv = [CXX, *CXXFLAGS, *STUDENT_FLAGS, *include_flags, "-I", str(include), "-I", str(include / "compat"),
                        *extra_flags, "-c", str(source), "-o", str(build / "keyframe_sample.o")]
        timings = timings or Timings()
        with timings.span("compile"):
            compiled = _result(sandbox.run(compile_argv, build, limits, COMPILE_ENV, mounts),
                               build / "keyframe_sample.o")
        if not compiled.ok:
            return CompileResult(False, self.clean(compiled.diagnostics, build))
        link_argv = [CXX, *LINK_FLAGS, str(compiled.output), *map(str, objects), *LINK_LIBS, "-o", str(build / "harness")]
        with timings.span("link"):
            linked = _result(sandbox.run(link_argv, build, limits, COMPILE_ENV, mounts), build / "harness")
        return CompileResult(linked.ok, self.clean(compiled.diagnostics + linked.diagnostics, build), linked.output,
                             () if linked.ok else missing_functions(linked.diagnostics))

    def clean(self, text: str, build: Path) -> str:
        """Compiler output without the grader's paths, the way a student reads it."""
        text = text.replace(str(build / "include" / "compat") + "/", "").replace(str(build / "include") + "/", "")
        text = text.replace(str(build) + "/", "").replace(str(self.sources.template_dir) + "/", "")
        for cache in {str(self.cache_dir), str(INSTALLED_CACHE)}:
            text = re.sub(re.escape(cache) + r"/pch-\w+/", "", text)
            text = text.replace(cache, "<cache>")
        text = re.sub(r"/usr/bin/ld: [^\n]*?keyframe_sample\.o: in function", "in function", text)
        return text.replace("kf_student_main", "main")


def _result(outcome, output: Path) -> CompileResult:
    text = (outcome.stdout + outcome.stderr).decode("utf-8", "replace")
    if outcome.timed_out:
        text += "\n(the compiler was stopped: it ran out of time)"
    elif outcome.signal:
        text += f"\n(the compiler was stopped by signal {outcome.signal}: out of memory or time)"
    return CompileResult(outcome.ok, text, output if outcome.ok else None)
