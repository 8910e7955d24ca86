"""Build twin's compiled core, the extension twin._core, from twin/native (C99, libm) with cffi.

twin/native/build_core.py declares the extension (cffi in API mode, out of line): the core's
public headers are its cdef, every twin/native/*.c except the FMU's own glue (fmi*.c, fmu_*.c)
its sources. It is compiled here, at install time, never at run time. The build needs a C
compiler, Python's headers and cffi (pyproject.toml's build requirements), no numpy headers.
Project metadata lives in pyproject.toml.
"""

from setuptools import setup
from setuptools.command.build_ext import build_ext


class BuildCore(build_ext):
    """C99 and libm on gcc/clang; MSVC needs neither flag."""

    def build_extensions(self):
        if self.compiler.compiler_type != "msvc":
            for ext in self.extensions:
                ext.extra_compile_args += ["-std=c99", "-O2"]
                ext.libraries.append("m")
        super().build_extensions()


setup(
    cffi_modules=["twin/native/build_core.py:ffibuilder"],
    cmdclass={"build_ext": BuildCore},
)
